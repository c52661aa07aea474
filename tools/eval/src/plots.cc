#include "etde/eval/plots.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>

#include "etde/io/crash_safe_output.h"
#include "etde/io/errors.h"
#include "etde/params.h"

namespace etde::eval {
namespace {

constexpr const char* kElbowColor = "#1f77b4";
constexpr const char* kTeeColor = "#ff7f0e";
constexpr const char* kRunColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                      "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22",
                                      "#17becf", "#ff7f0e", "#393b79", "#637939"};

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// A linear map from data to pixels.
struct Scale {
  double lo, hi, px_lo, px_hi;
  double operator()(double v) const {
    if (hi == lo) return 0.5 * (px_lo + px_hi);
    return px_lo + (v - lo) / (hi - lo) * (px_hi - px_lo);
  }
};

// About `n` round tick values covering [lo, hi].
std::vector<double> Ticks(double lo, double hi, int n) {
  std::vector<double> ticks;
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / n;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw) break;
  }
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step)
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  return ticks;
}

std::string Number(double v) {
  std::string s = fmt::format("{:.6g}", v);
  return s == "-0" ? "0" : s;
}

class Svg {
 public:
  Svg(int width, int height) {
    out_ += fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" "
        "viewBox=\"0 0 {0} {1}\" font-family=\"sans-serif\" font-size=\"12\">\n"
        "<rect width=\"{0}\" height=\"{1}\" fill=\"white\"/>\n",
        width, height);
  }
  void Raw(const std::string& s) { out_ += s + "\n"; }
  void Line(double x1, double y1, double x2, double y2, const char* color, double w = 1,
            const char* dash = nullptr) {
    out_ += fmt::format(
        "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" "
        "stroke-width=\"{}\"{}/>\n",
        x1, y1, x2, y2, color, w, dash ? fmt::format(" stroke-dasharray=\"{}\"", dash) : "");
  }
  void Text(double x, double y, const std::string& text, const char* anchor = "start",
            int size = 12, const char* extra = "") {
    out_ += fmt::format(
        "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"{}\" font-size=\"{}\"{}>{}</text>\n", x, y,
        anchor, size, extra, Escape(text));
  }
  void Rect(double x, double y, double w, double h, const char* fill, double opacity) {
    out_ += fmt::format(
        "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\" "
        "fill-opacity=\"{}\"/>\n",
        x, y, std::max(w, 0.5), h, fill, opacity);
  }
  void Circle(double x, double y, double r, const char* fill) {
    out_ +=
        fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{}\" fill=\"{}\"/>\n", x, y, r, fill);
  }
  void Polyline(const std::vector<std::pair<double, double>>& points, const char* color, double w) {
    if (points.empty()) return;
    std::string p;
    for (const auto& [x, y] : points) p += fmt::format("{:.1f},{:.1f} ", x, y);
    out_ += fmt::format(
        "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" "
        "stroke-linejoin=\"round\"/>\n",
        p, color, w);
  }
  std::string Finish() { return out_ + "</svg>\n"; }

 private:
  std::string out_;
};

// Frame and x ticks of a panel; returns the y scale.
void DrawPanel(Svg& svg, const Scale& x, const Scale& y, const std::string& x_label,
               const std::string& y_label, bool y_ticks = true) {
  const double left = x.px_lo, right = x.px_hi, top = y.px_hi, bottom = y.px_lo;
  svg.Rect(left, top, right - left, bottom - top, "#f8f8f8", 1.0);
  for (double t : Ticks(x.lo, x.hi, 10)) {
    svg.Line(x(t), top, x(t), bottom, "#e0e0e0");
    svg.Text(x(t), bottom + 15, Number(t), "middle", 11);
  }
  if (y_ticks) {
    for (double t : Ticks(y.lo, y.hi, 5)) {
      svg.Line(left, y(t), right, y(t), "#e0e0e0");
      svg.Text(left - 6, y(t) + 4, Number(t), "end", 11);
    }
  }
  svg.Line(left, bottom, right, bottom, "black");
  svg.Line(left, top, left, bottom, "black");
  if (!x_label.empty()) svg.Text(0.5 * (left + right), bottom + 32, x_label, "middle");
  svg.Text(left - 62, 0.5 * (top + bottom), y_label, "middle", 12,
           fmt::format(" transform=\"rotate(-90 {:.1f} {:.1f})\"", left - 62, 0.5 * (top + bottom))
               .c_str());
}

int Level(PipeType t) {
  switch (t) {
    case PipeType::kStraight:
      return 0;
    case PipeType::kElbow:
      return 1;
    case PipeType::kTee:
      return 2;
  }
  return 0;
}

// Contiguous stretches of frames where the camera is inside a feature: (from, to, kind) in
// odometer metres. The kind is the one of the feature whose window preceded the stretch.
struct Stretch {
  double from, to;
  FeatureKind kind;
};
std::vector<Stretch> InsideStretches(const RunRecord& run) {
  std::vector<Stretch> out;
  std::optional<FeatureKind> last_ahead;
  bool inside = false;
  for (const FrameRecord& f : run.frames) {
    if (f.in_straight) {
      inside = false;
      if (f.next) last_ahead = f.next->kind;
      continue;
    }
    if (!inside)
      out.push_back({f.odometer_m, f.odometer_m, last_ahead.value_or(FeatureKind::kElbow)});
    out.back().to = f.odometer_m;
    inside = true;
  }
  return out;
}

std::string FileStem(std::string s) {
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) c = '_';
  return s;
}

}  // namespace

std::string PipeTypePlotSvg(const std::string& title, const std::vector<const RunRecord*>& runs) {
  const int width = 960;
  const int legend_rows = static_cast<int>((runs.size() + 3) / 4);
  const int height = 345 + 18 * legend_rows;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const RunRecord* r : runs)
    for (const FrameRecord& f : r->frames) {
      lo = std::min(lo, f.odometer_m);
      hi = std::max(hi, f.odometer_m);
    }
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  if (hi <= lo) hi = lo + 1;
  Svg svg(width, height);
  svg.Text(width / 2.0, 22, title, "middle", 15, " font-weight=\"bold\"");
  const Scale x{lo, hi, 110, width - 20.0};
  const Scale y{-0.5, 2.5, 270, 40};
  DrawPanel(svg, x, y, "odometer distance (m)", "", false);
  const char* labels[] = {"Straight pipe", "Elbow", "T-junction"};
  for (int level = 0; level < 3; ++level) {
    svg.Line(x.px_lo, y(level), x.px_hi, y(level), "#d0d0d0", 1, "4 3");
    svg.Text(x.px_lo - 6, y(level) + 4, labels[level], "end");
  }
  // Truth: where each run's camera is inside an elbow (blue) or a tee (orange).
  for (const RunRecord* r : runs)
    for (const Stretch& s : InsideStretches(*r))
      svg.Rect(x(s.from), y.px_hi, x(s.to) - x(s.from), y.px_lo - y.px_hi,
               s.kind == FeatureKind::kElbow ? kElbowColor : kTeeColor,
               std::max(0.04, 0.15 / static_cast<double>(runs.size())));
  // One step line per run, slightly offset so that coinciding runs stay visible.
  const double spread = runs.size() > 1 ? 0.24 : 0.0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const double offset =
        runs.size() > 1 ? -0.5 * spread + spread * static_cast<double>(i) / (runs.size() - 1) : 0.0;
    const char* color = kRunColors[i % std::size(kRunColors)];
    std::vector<std::pair<double, double>> points;
    int previous = -1;
    for (const FrameRecord& f : runs[i]->frames) {
      const int level = Level(f.pipe_type);
      if (level != previous && previous >= 0)
        points.emplace_back(x(f.odometer_m), y(previous + offset));  // vertical step
      if (level != previous || &f == &runs[i]->frames.back())
        points.emplace_back(x(f.odometer_m), y(level + offset));
      previous = level;
    }
    svg.Polyline(points, color, 1.5);
    const int row = static_cast<int>(i / 4), col = static_cast<int>(i % 4);
    const double lx = 110 + col * 215.0, ly = 325 + row * 18.0;
    svg.Line(lx, ly - 4, lx + 20, ly - 4, color, 2.5);
    svg.Text(lx + 25, ly, fmt::format("{} (seed {})", runs[i]->case_name, runs[i]->seed), "start",
             11);
  }
  svg.Text(width - 20.0, height - 6.0,
           "shaded: where the camera is truly inside an elbow (blue) / tee (orange)", "end", 10,
           " fill=\"#555\"");
  return svg.Finish();
}

namespace {

// The truth a frame's estimates are scored against: the feature ahead in its window, or the
// elbow the camera is inside (Δx_E = −arc travelled); nullptr elsewhere.
const TruthFeature* ScoredTruth(const FrameRecord& f, const MetricOptions& options) {
  if (RoleOf(f, options) == FrameRole::kApproach) return &*f.next;
  if (f.inside) return &*f.inside;
  return nullptr;
}

}  // namespace

std::string EstimatesPlotSvg(const RunRecord& run, const MetricOptions& options) {
  const int width = 960, panel = 170, top0 = 40, gap = 45;
  const int height = top0 + 4 * (panel + gap) + 30;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const FrameRecord& f : run.frames) {
    if (RoleOf(f, options) == FrameRole::kStraight) continue;  // zoom on the features
    lo = std::min(lo, f.odometer_m);
    hi = std::max(hi, f.odometer_m);
  }
  if (!std::isfinite(lo)) {
    lo = run.frames.empty() ? 0 : run.frames.front().odometer_m;
    hi = run.frames.empty() ? 1 : run.frames.back().odometer_m;
  }
  lo -= 0.5;
  hi += 0.5;
  Svg svg(width, height);
  svg.Text(width / 2.0, 22,
           fmt::format("{} (seed {}): estimates (dots) and truth of the feature ahead or the "
                       "elbow the camera is in (line)",
                       run.case_name, run.seed),
           "middle", 15, " font-weight=\"bold\"");
  const Scale x{lo, hi, 120, width - 20.0};

  struct Quantity {
    const char* label;
    std::optional<double> (*estimate)(const EstimateRecord&);
    double (*truth)(const TruthFeature&);
  };
  const Quantity quantities[] = {
      {"theta (deg)",
       [](const EstimateRecord& e) -> std::optional<double> {
         return e.theta ? std::optional<double>(RadToDeg(*e.theta)) : std::nullopt;
       },
       [](const TruthFeature& t) { return RadToDeg(t.theta); }},
      {"R_E / r_B (m)", [](const EstimateRecord& e) { return e.radius; },
       [](const TruthFeature& t) { return t.radius_m; }},
      {"dx_E / dx_T (m)", [](const EstimateRecord& e) { return e.distance; },
       [](const TruthFeature& t) { return t.distance_m; }},
      {"l_E / l_T (m)", [](const EstimateRecord& e) { return e.length; },
       [](const TruthFeature& t) { return t.length_m; }},
  };
  for (int q = 0; q < 4; ++q) {
    const Quantity& quantity = quantities[q];
    // Values in view, for the y range.
    double vlo = std::numeric_limits<double>::infinity(), vhi = -vlo;
    for (const FrameRecord& f : run.frames) {
      if (f.odometer_m < lo || f.odometer_m > hi) continue;
      if (auto v = quantity.estimate(f.estimate); v && f.pipe_type != PipeType::kStraight) {
        vlo = std::min(vlo, *v);
        vhi = std::max(vhi, *v);
      }
      if (const TruthFeature* truth = ScoredTruth(f, options)) {
        const double t = quantity.truth(*truth);
        vlo = std::min(vlo, t);
        vhi = std::max(vhi, t);
      }
    }
    if (!std::isfinite(vlo)) vlo = 0, vhi = 1;
    const double pad = std::max(0.08 * (vhi - vlo), 1e-3 * std::max(1.0, std::abs(vhi)));
    const double top = top0 + q * (panel + gap);
    const Scale y{vlo - pad, vhi + pad, top + panel, top};
    DrawPanel(svg, x, y, q == 3 ? "odometer distance (m)" : "", quantity.label);
    // Truth: one line per window (break where the feature ahead changes or the window ends).
    std::vector<std::pair<double, double>> line;
    int current = -1;
    auto flush = [&]() {
      svg.Polyline(line, "black", 1.5);
      line.clear();
    };
    bool current_inside = false;
    for (const FrameRecord& f : run.frames) {
      const TruthFeature* truth = ScoredTruth(f, options);
      const bool inside = truth != nullptr && f.inside.has_value();
      if (truth == nullptr || truth->id != current || inside != current_inside) {
        flush();
        current = truth ? truth->id : -1;
        current_inside = inside;
      }
      if (truth) line.emplace_back(x(f.odometer_m), y(quantity.truth(*truth)));
    }
    flush();
    for (const FrameRecord& f : run.frames) {
      if (f.pipe_type == PipeType::kStraight) continue;
      const auto v = quantity.estimate(f.estimate);
      if (!v || f.odometer_m < lo || f.odometer_m > hi) continue;
      svg.Circle(x(f.odometer_m), y(std::clamp(*v, y.lo, y.hi)), 2.2,
                 f.pipe_type == PipeType::kElbow ? kElbowColor : kTeeColor);
    }
  }
  svg.Text(width - 20.0, height - 12.0,
           "dots: elbow estimate (blue), tee estimate (orange); line: truth", "end", 10,
           " fill=\"#555\"");
  return svg.Finish();
}

std::vector<std::filesystem::path> WritePlots(const std::vector<RunRecord>& runs,
                                              const MetricOptions& options,
                                              const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw io::IoError(dir.string() + ": cannot create the plot folder: " + ec.message());
  std::vector<std::filesystem::path> written;
  auto write = [&](const std::filesystem::path& file, const std::string& text) {
    io::WriteCompleteOrAbsent(file, text);  // a killed etde-eval leaves no half plot
    written.push_back(file);
  };
  std::map<std::string, std::vector<const RunRecord*>> groups;
  std::vector<std::string> order;
  for (const RunRecord& r : runs) {
    if (groups.find(r.group) == groups.end()) order.push_back(r.group);
    groups[r.group].push_back(&r);
  }
  for (const std::string& g : order)
    write(
        dir / (FileStem(g.empty() ? "runs" : g) + "_pipe_type.svg"),
        PipeTypePlotSvg(fmt::format("{}: pipe type against odometer (cf. Fig. 20)", g), groups[g]));
  for (const RunRecord& r : runs) {
    const bool has_feature = std::any_of(r.frames.begin(), r.frames.end(),
                                         [](const FrameRecord& f) { return f.next.has_value(); });
    if (!has_feature) continue;
    write(dir / fmt::format("{}_s{}_estimates.svg", FileStem(r.case_name), r.seed),
          EstimatesPlotSvg(r, options));
  }
  return written;
}

}  // namespace etde::eval
