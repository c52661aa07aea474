#include "etde/eval/tracked.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <utility>

#include "etde/io/crash_safe_output.h"
#include "etde/io/errors.h"
#include "etde/params.h"

namespace etde::eval {
namespace {

// Adds the errors of `e` (an estimate or a track) against `truth` to `s`; with σ (a track),
// counts each known parameter into `calibration`.
void AddErrors(const TruthFeature& truth, std::optional<double> theta, std::optional<double> radius,
               std::optional<double> distance, std::optional<double> length, ErrorSamples& s) {
  ++s.frames;
  if (theta)
    s.theta_deg.push_back(AngleErrorDeg(*theta, truth.theta));
  else
    ++s.theta_unknown;
  if (radius)
    s.radius_pct.push_back(100.0 * (*radius - truth.radius_m) / truth.radius_m);
  else
    ++s.radius_unknown;
  if (distance)
    s.distance_m.push_back(*distance - truth.distance_m);
  else
    ++s.distance_unknown;
  if (length)
    s.length_pct.push_back(100.0 * (*length - truth.length_m) / truth.length_m);
  else
    ++s.length_unknown;
}

void Calibrate(const TruthFeature& truth, const TrackedRecord& t, Calibration& c) {
  auto check = [&c](std::optional<double> value, std::optional<double> sigma, double error) {
    if (!value || !sigma) return;
    ++c.checked;
    if (std::abs(error) <= 2.0 * *sigma) ++c.within;
  };
  if (t.theta) check(t.theta, t.theta_sigma, DegToRad(AngleErrorDeg(*t.theta, truth.theta)));
  if (t.radius) check(t.radius, t.radius_sigma, *t.radius - truth.radius_m);
  if (t.distance) check(t.distance, t.distance_sigma, *t.distance - truth.distance_m);
  if (t.length) check(t.length, t.length_sigma, *t.length - truth.length_m);
}

void Finish(TrackedKind& k) {
  k.per_frame_theta = Summarize(k.per_frame.theta_deg);
  k.per_frame_radius = Summarize(k.per_frame.radius_pct);
  k.per_frame_distance = Summarize(k.per_frame.distance_m);
  k.per_frame_length = Summarize(k.per_frame.length_pct);
  k.tracked_theta = Summarize(k.tracked.theta_deg);
  k.tracked_radius = Summarize(k.tracked.radius_pct);
  k.tracked_distance = Summarize(k.tracked.distance_m);
  k.tracked_length = Summarize(k.tracked.length_pct);
}

}  // namespace

TrackedResult EvaluateTracked(const std::vector<RunRecord>& runs, const MetricOptions& options,
                              double at_m) {
  TrackedResult result;
  result.at_m = at_m;
  for (const RunRecord& run : runs) {
    result.confirmed_tracks += run.confirmed_tracks;
    result.false_tracks += run.false_tracks;
    bool any_feature = false;
    std::set<int> done;  // features whose frame at the distance was scored
    for (const FrameRecord& f : run.frames) {
      if (f.next) any_feature = true;
      if (RoleOf(f, options) != FrameRole::kApproach) continue;
      const TruthFeature& truth = *f.next;
      TrackedKind& k = truth.kind == FeatureKind::kElbow ? result.elbow : result.tee;
      const bool tracked = f.tracked && f.tracked->confirmed;
      if (tracked) Calibrate(truth, *f.tracked, k.all_frames);
      if (truth.distance_m > at_m || done.count(truth.id)) continue;
      done.insert(truth.id);
      ++k.features;
      if (f.pipe_type == PipeTypeOf(truth.kind)) {
        const EstimateRecord& e = f.estimate;
        AddErrors(truth, e.theta, e.radius, e.distance, e.length, k.per_frame);
      }
      if (!tracked) continue;
      ++k.with_track;
      const TrackedRecord& t = *f.tracked;
      AddErrors(truth, t.theta, t.radius, t.distance, t.length, k.tracked);
      Calibrate(truth, t, k.at_distance);
    }
    if (!any_feature) result.false_tracks_straight_runs += run.false_tracks;
  }
  Finish(result.elbow);
  Finish(result.tee);
  return result;
}

std::vector<TrackedCheck> CheckTrackedTargets(const TrackedResult& r) {
  std::vector<TrackedCheck> checks;
  const std::string at = fmt::format("{:.1f} m", r.at_m);
  auto half = [&](const char* what, const ErrorSummary& per_frame, const ErrorSummary& tracked) {
    if (per_frame.count == 0 || tracked.count == 0) {
      checks.push_back({what, "no samples", "<= 1/2 per-frame median", false});
      return;
    }
    checks.push_back(
        {what,
         fmt::format("{:.2f} % vs per-frame {:.2f} %", tracked.median_abs, per_frame.median_abs),
         "<= 1/2 per-frame median", tracked.median_abs <= 0.5 * per_frame.median_abs});
  };
  half("tracked R_E median error", r.elbow.per_frame_radius, r.elbow.tracked_radius);
  half("tracked r_B median error", r.tee.per_frame_radius, r.tee.tracked_radius);
  for (const auto* k : {&r.elbow, &r.tee}) {
    const char* name = k == &r.elbow ? "elbow" : "tee";
    const ErrorSummary& d = k->tracked_distance;
    checks.push_back({fmt::format("tracked {} dx median error", name),
                      d.count ? fmt::format("{:.4f} m", d.median_abs) : "no samples", "<= 0.02 m",
                      d.count > 0 && d.median_abs <= 0.02});
    const ErrorSummary& t = k->tracked_theta;
    checks.push_back({fmt::format("tracked {} theta 95th percentile", name),
                      t.count ? fmt::format("{:.3f} deg", t.p95_abs) : "no samples", "<= 1 deg",
                      t.count > 0 && t.p95_abs <= 1.0});
    checks.push_back({fmt::format("{}s with a confirmed track at {}", name, at),
                      fmt::format("{}/{}", k->with_track, k->features), "all",
                      k->features > 0 && k->with_track == k->features});
  }
  const Calibration c = r.Overall();
  checks.push_back({"tracked parameters within 2 sigma",
                    fmt::format("{}/{} ({:.1f} %)", c.within, c.checked, 100 * c.Fraction()),
                    "90-98 %", c.checked > 0 && c.Fraction() >= 0.90 && c.Fraction() <= 0.98});
  checks.push_back({"false tracks",
                    fmt::format("{} of {} confirmed", r.false_tracks, r.confirmed_tracks), "0",
                    r.false_tracks == 0});
  return checks;
}

namespace {

std::string Row(const char* name, const ErrorSummary& pf, const ErrorSummary& tr,
                const char* unit) {
  auto cell = [](const ErrorSummary& s) {
    return s.count ? fmt::format("{:8.3f} {:8.3f} {:4d}", s.median_abs, s.p95_abs, s.count)
                   : fmt::format("{:>8} {:>8} {:4d}", "-", "-", 0);
  };
  return fmt::format("  {:<12} {:<4} {} | {}\n", name, unit, cell(pf), cell(tr));
}

}  // namespace

std::string FormatTracked(const TrackedResult& r) {
  std::string out = fmt::format(
      "\nTracked features at {:.1f} m before S_E / O_T (per-frame estimate of that frame | its "
      "confirmed track):\n",
      r.at_m);
  out += fmt::format("  {:<12} {:<4} {:>8} {:>8} {:>4} | {:>8} {:>8} {:>4}\n", "parameter", "unit",
                     "median", "p95", "n", "median", "p95", "n");
  for (const auto* k : {&r.elbow, &r.tee}) {
    const bool elbow = k == &r.elbow;
    out += fmt::format(" {} ({} features, {} with a confirmed track)\n", elbow ? "elbow" : "tee",
                       k->features, k->with_track);
    out += Row(elbow ? "theta_E" : "theta_T", k->per_frame_theta, k->tracked_theta, "deg");
    out += Row(elbow ? "R_E" : "r_B", k->per_frame_radius, k->tracked_radius, "%");
    out += Row(elbow ? "dx_E" : "dx_T", k->per_frame_distance, k->tracked_distance, "m");
    out += Row(elbow ? "l_E" : "l_T", k->per_frame_length, k->tracked_length, "%");
    out += fmt::format("  within 2 sigma: {}/{} at {:.1f} m, {}/{} over all approach frames\n",
                       k->at_distance.within, k->at_distance.checked, r.at_m, k->all_frames.within,
                       k->all_frames.checked);
  }
  out += fmt::format("  confirmed tracks {}, false tracks {} ({} on runs without a feature)\n",
                     r.confirmed_tracks, r.false_tracks, r.false_tracks_straight_runs);
  return out;
}

nlohmann::ordered_json TrackedToJson(const TrackedResult& r) {
  using Json = nlohmann::ordered_json;
  auto summary = [](const ErrorSummary& s) {
    return Json{{"count", s.count},
                {"median_abs", s.median_abs},
                {"p95_abs", s.p95_abs},
                {"bias", s.bias},
                {"max_abs", s.max_abs}};
  };
  auto kind = [&](const TrackedKind& k) {
    Json j;
    j["features"] = k.features;
    j["with_track"] = k.with_track;
    j["per_frame"] = {{"theta_deg", summary(k.per_frame_theta)},
                      {"radius_pct", summary(k.per_frame_radius)},
                      {"distance_m", summary(k.per_frame_distance)},
                      {"length_pct", summary(k.per_frame_length)}};
    j["tracked"] = {{"theta_deg", summary(k.tracked_theta)},
                    {"radius_pct", summary(k.tracked_radius)},
                    {"distance_m", summary(k.tracked_distance)},
                    {"length_pct", summary(k.tracked_length)}};
    j["within_2sigma"] = {{"at_distance", {k.at_distance.within, k.at_distance.checked}},
                          {"all_frames", {k.all_frames.within, k.all_frames.checked}}};
    return j;
  };
  Json j;
  j["at_m"] = r.at_m;
  j["elbow"] = kind(r.elbow);
  j["tee"] = kind(r.tee);
  j["confirmed_tracks"] = r.confirmed_tracks;
  j["false_tracks"] = r.false_tracks;
  j["false_tracks_straight_runs"] = r.false_tracks_straight_runs;
  return j;
}

void WriteFramesCsv(const std::vector<RunRecord>& runs, const MetricOptions& options,
                    const std::string& path) {
  // Complete or absent (crash_safe_output.h): written as PATH.partial, renamed at the end.
  std::ofstream out(io::PartialPath(path));
  if (!out) throw io::IoError(io::PartialPath(path).string() + ": cannot write the frames CSV");
  auto opt = [](std::optional<double> v, double scale = 1.0) {
    return v ? fmt::format("{:.9g}", *v * scale) : std::string();
  };
  const double deg = 180.0 / std::numbers::pi;
  out << "case,seed,frame,kind,feature,true_distance_m,true_theta_deg,true_radius_m,"
         "true_length_m,classified,theta_deg,radius_m,distance_m,length_m,pose_rms_m,pose_radius_m,"
         "track_id,"
         "track_confirmed,track_theta_deg,track_theta_sigma_deg,track_radius_m,"
         "track_radius_sigma_m,track_distance_m,track_distance_sigma_m,track_length_m,"
         "track_length_sigma_m\n";
  for (const RunRecord& run : runs) {
    for (const FrameRecord& f : run.frames) {
      if (RoleOf(f, options) != FrameRole::kApproach) continue;
      const TruthFeature& t = *f.next;
      const bool classified = f.pipe_type == PipeTypeOf(t.kind);
      const EstimateRecord e = classified ? f.estimate : EstimateRecord{};
      out << run.case_name << ',' << run.seed << ',' << f.frame << ',' << ToString(t.kind) << ','
          << t.id << ','
          << fmt::format("{:.9g},{:.9g},{:.9g},{:.9g}", t.distance_m, t.theta * deg, t.radius_m,
                         t.length_m)
          << ',' << classified << ',' << opt(e.theta, deg) << ',' << opt(e.radius) << ','
          << opt(e.distance) << ',' << opt(e.length) << ','
          << fmt::format("{:.9g},{:.9g}", f.pose_rms_m, f.pose_radius_m);
      if (f.tracked) {
        const TrackedRecord& k = *f.tracked;
        out << ',' << k.id << ',' << k.confirmed << ',' << opt(k.theta, deg) << ','
            << opt(k.theta_sigma, deg) << ',' << opt(k.radius) << ',' << opt(k.radius_sigma) << ','
            << opt(k.distance) << ',' << opt(k.distance_sigma) << ',' << opt(k.length) << ','
            << opt(k.length_sigma);
      } else {
        out << ",,,,,,,,,,";
      }
      out << '\n';
    }
  }
  out.close();
  if (!out) throw io::IoError(io::PartialPath(path).string() + ": write failed");
  io::CommitPartial(path);
}

}  // namespace etde::eval
