#include "etde/eval/summary.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>

namespace etde::eval {
namespace {

void Finish(KindResult& k) {
  k.theta_deg = Summarize(k.samples.theta_deg);
  k.radius_pct = Summarize(k.samples.radius_pct);
  k.distance_m = Summarize(k.samples.distance_m);
  k.length_pct = Summarize(k.samples.length_pct);
}

void Accumulate(CaseResult& into, const RunRecord& run, const MetricOptions& options) {
  ++into.runs;
  into.frames += run.frames.size();
  for (const FrameRecord& f : run.frames) {
    if (!f.pose_ok) ++into.pose_failures;
    if (RoleOf(f, options) == FrameRole::kRunEnd) ++into.run_end_frames;
  }
  const std::vector<PoseFailure> failures = CollectPoseFailures(run, options);
  into.pose_failure_frames.insert(into.pose_failure_frames.end(), failures.begin(), failures.end());
  std::vector<FeatureOutcome> outcomes = EvaluateFeatures(run, options);
  into.outcomes.insert(into.outcomes.end(), outcomes.begin(), outcomes.end());
  into.straight.Add(EvaluateStraight(run, options));
  const RunErrors errors = CollectErrors(run, options);
  into.elbow.samples.Add(errors.elbow);
  into.tee.samples.Add(errors.tee);
  into.inside.samples.Add(CollectInsideErrors(run));
  std::vector<BendOutcome> bends = EvaluateBends(run);
  into.bends.insert(into.bends.end(), bends.begin(), bends.end());
}

void FinishCase(CaseResult& c) {
  c.elbow.detection = SummarizeDetection(c.outcomes, FeatureKind::kElbow);
  c.tee.detection = SummarizeDetection(c.outcomes, FeatureKind::kTee);
  Finish(c.elbow);
  Finish(c.tee);
  Finish(c.inside);
  std::vector<double> length = c.elbow.samples.length_pct;
  length.insert(length.end(), c.inside.samples.length_pct.begin(),
                c.inside.samples.length_pct.end());
  c.length_all_pct = Summarize(length);
}

// Through-the-bend figures of a set of bends.
struct BendFigures {
  int bends = 0, known_at_exit = 0, reached_end = 0, reacquired = 0;
  std::vector<double> exit_pct, first_arc_m, reacquire_m;
};

BendFigures Figures(const std::vector<BendOutcome>& bends) {
  BendFigures f;
  for (const BendOutcome& b : bends) {
    ++f.bends;
    if (b.length_known_at_exit) {
      ++f.known_at_exit;
      f.exit_pct.push_back(*b.length_at_exit_pct);
    }
    if (b.first_length_arc_m) f.first_arc_m.push_back(*b.first_length_arc_m);
    if (b.reached_end) ++f.reached_end;
    if (b.reacquire_m) {
      ++f.reacquired;
      f.reacquire_m.push_back(*b.reacquire_m);
    }
  }
  return f;
}

}  // namespace

SuiteResult Summarize(const Suite& suite, const std::vector<RunRecord>& runs,
                      const MetricOptions& options) {
  SuiteResult result;
  result.name = suite.name;
  result.description = suite.description;
  result.check_targets = suite.check_targets;
  result.options = options;
  std::map<std::string, std::size_t> index;
  for (const EvalCase& c : suite.cases) {
    index[c.name] = result.cases.size();
    CaseResult r;
    r.name = c.name;
    r.group = c.group;
    r.description = c.description;
    result.cases.push_back(r);
  }
  result.all.name = "ALL";
  std::vector<double> pose, partition, ede, tde, total;
  for (const RunRecord& run : runs) {
    auto it = index.find(run.case_name);
    if (it == index.end()) {
      index[run.case_name] = result.cases.size();
      CaseResult r;
      r.name = run.case_name;
      r.group = run.group;
      result.cases.push_back(r);
      it = index.find(run.case_name);
    }
    Accumulate(result.cases[it->second], run, options);
    Accumulate(result.all, run, options);
    for (const FrameRecord& f : run.frames) {
      if (f.times.pose_ms >= 0) pose.push_back(f.times.pose_ms);
      if (f.times.partition_ms >= 0) partition.push_back(f.times.partition_ms);
      if (f.times.ede_ms >= 0) ede.push_back(f.times.ede_ms);
      if (f.times.tde_ms >= 0) tde.push_back(f.times.tde_ms);
      if (f.times.total_ms >= 0) total.push_back(f.times.total_ms);
    }
  }
  for (CaseResult& c : result.cases) FinishCase(c);
  FinishCase(result.all);
  result.times = {SummarizeTimes(pose), SummarizeTimes(partition), SummarizeTimes(ede),
                  SummarizeTimes(tde), SummarizeTimes(total)};
  return result;
}

std::vector<TargetCheck> CheckTargets(const SuiteResult& result) {
  std::vector<TargetCheck> checks;
  const CaseResult& all = result.all;
  for (FeatureKind kind : {FeatureKind::kElbow, FeatureKind::kTee}) {
    const DetectionSummary& d = all.of(kind).detection;
    const std::string name = std::string(ToString(kind)) + "s";
    if (d.covered == 0) {
      checks.push_back({name + " detected", "no " + name + " in the suite", "100 %", false});
      checks.push_back(
          {name + " classified right", "no " + name + " in the suite", "100 %", false});
      continue;
    }
    checks.push_back(
        {name + " detected",
         fmt::format("{}/{} ({:.1f} %)", d.detected, d.covered, 100 * d.DetectionRate()), "100 %",
         d.detected == d.covered});
    checks.push_back(
        {name + " classified right",
         fmt::format("{}/{} ({:.1f} %)", d.classified, d.covered, 100 * d.ClassificationRate()),
         "100 %", d.classified == d.covered});
  }
  const StraightStats& s = all.straight;
  checks.push_back({"straight pipe scored", fmt::format("{:.3f} km", s.length_m / 1000.0),
                    ">= 1 km", s.length_m >= 1000.0});
  checks.push_back({"false detections on straight pipe",
                    fmt::format("{} frames ({:.2f} /km)", s.false_frames, s.FalsePerKm()), "0",
                    s.false_frames == 0 && s.frames > 0});

  auto first = [&](FeatureKind kind, double min_m, const char* point) {
    const DetectionSummary& d = all.of(kind).detection;
    const std::string what =
        fmt::format("first {} detection before {} (min)", ToString(kind), point);
    if (!d.first_min_m) {
      checks.push_back({what, "never detected", fmt::format(">= {:.1f} m", min_m), false});
      return;
    }
    checks.push_back({what, fmt::format("{:.3f} m (mean {:.3f})", *d.first_min_m, *d.first_mean_m),
                      fmt::format(">= {:.1f} m", min_m), *d.first_min_m >= min_m});
  };
  first(FeatureKind::kElbow, 1.2, "S_E");
  first(FeatureKind::kTee, 1.4, "O_T");

  auto error = [&](const std::string& what, const ErrorSummary& e, bool p95, double limit,
                   const std::string& unit, double scale) {
    if (e.count == 0) {
      checks.push_back({what, "no estimates", fmt::format("<= {} {}", limit, unit), false});
      return;
    }
    const double value = (p95 ? e.p95_abs : e.median_abs) * scale;
    checks.push_back({what, fmt::format("{:.3f} {} (n={})", value, unit, e.count),
                      fmt::format("<= {} {}", limit, unit), value <= limit});
  };
  error("theta_E |error| p95", all.elbow.theta_deg, true, 3.0, "deg", 1.0);
  error("theta_T |error| p95", all.tee.theta_deg, true, 3.0, "deg", 1.0);
  error("R_E |error| median", all.elbow.radius_pct, false, 5.0, "%", 1.0);
  error("l_E |error| median", all.elbow.length_pct, false, 5.0, "%", 1.0);
  error("r_B |error| median", all.tee.radius_pct, false, 5.0, "%", 1.0);
  error("dx_E |error| median", all.elbow.distance_m, false, 5.0, "cm", 100.0);
  error("dx_T |error| median", all.tee.distance_m, false, 5.0, "cm", 100.0);

  // Issue 11, through the bend (only when the suite enters a bend).
  const BendFigures b = Figures(all.bends);
  if (b.bends > 0) {
    const double known = 100.0 * b.known_at_exit / b.bends;
    checks.push_back({"l_E known before leaving the bend",
                      fmt::format("{}/{} ({:.1f} %)", b.known_at_exit, b.bends, known), ">= 90 %",
                      known >= 90.0});
    double worst = -1.0;
    std::string worst_case = "no estimates";
    bool every = true;
    for (const CaseResult& c : result.cases) {
      if (c.bends.empty()) continue;
      if (c.length_all_pct.count == 0) {
        every = false;
        worst_case = c.name + ": none";
        continue;
      }
      if (c.length_all_pct.median_abs > worst) {
        worst = c.length_all_pct.median_abs;
        if (every) worst_case = fmt::format("{:.2f} % ({})", worst, c.name);
      }
    }
    checks.push_back({"l_E |error| median, worst bend case", worst_case, "<= 5 %",
                      every && worst >= 0.0 && worst <= 5.0});
    if (b.reached_end > 0) {
      const TimeSummary r = SummarizeTimes(b.reacquire_m);
      checks.push_back({"pose re-acquired after the elbow end",
                        r.count == 0 ? fmt::format("0/{}", b.reached_end)
                                     : fmt::format("{}/{}, median {:.2f} max {:.2f} m",
                                                   b.reacquired, b.reached_end, r.median, r.max),
                        "all, <= 0.5 m",
                        b.reacquired == b.reached_end && r.count > 0 && r.max <= 0.5});
    }
  }
  return checks;
}

namespace {

std::string Rate(int n, int of) {
  if (of == 0) return "-";
  return fmt::format("{}/{} {:.0f}%", n, of, 100.0 * n / of);
}

std::string Opt(const std::optional<double>& v, const char* spec = "{:.2f}") {
  return v ? fmt::format(fmt::runtime(spec), *v) : std::string("-");
}

// "median / p95 / bias" scaled, or "-" when there are no samples.
std::string Errors(const ErrorSummary& e, double scale, int decimals) {
  if (e.count == 0) return "-";
  return fmt::format("{:.{}f} / {:.{}f} / {:+.{}f}", e.median_abs * scale, decimals,
                     e.p95_abs * scale, decimals, e.bias * scale, decimals);
}

std::string Known(const ErrorSamples& s) {
  if (s.frames == 0) return "-";
  auto pct = [&](int unknown) { return 100.0 * (s.frames - unknown) / s.frames; };
  return fmt::format("{:.0f}/{:.0f}/{:.0f}/{:.0f}", pct(s.theta_unknown), pct(s.radius_unknown),
                     pct(s.distance_unknown), pct(s.length_unknown));
}

std::string Time(const TimeSummary& t) {
  if (t.count == 0) return "-";
  return fmt::format("{:.3f} / {:.3f} / {:.3f}", t.median, t.p95, t.max);
}

}  // namespace

std::string FormatTable(const SuiteResult& r) {
  std::string out;
  auto line = [&out](const std::string& s) { out += s + "\n"; };
  std::vector<const CaseResult*> rows;
  for (const CaseResult& c : r.cases) rows.push_back(&c);
  rows.push_back(&r.all);
  std::size_t width = 4;
  for (const CaseResult* c : rows) width = std::max(width, c->name.size());

  line(fmt::format("Suite {}: {} cases, {} runs, {} frames{}", r.name, r.cases.size(), r.all.runs,
                   r.all.frames, r.description.empty() ? "" : " - " + r.description));
  line("");
  line(fmt::format(
      "Detection (window: camera in straight pipe, 0 < true dx <= {:.2f} m; detected = {} adjacent "
      "frames; first det. = true dx at the first of them)",
      r.options.horizon_m, r.options.persistence_frames));
  line(fmt::format("{:<{}}  {:>4}  {:<5}  {:>12}  {:>12}  {:>24}  {:>11}", "case", width, "runs",
                   "kind", "detected", "classified", "first det. m min/mean/max", "wrong-class"));
  if (r.all.elbow.detection.features + r.all.tee.detection.features == 0)
    line("  (no elbows or tees in this suite)");
  for (const CaseResult* c : rows) {
    bool first_row = true;
    for (FeatureKind kind : {FeatureKind::kElbow, FeatureKind::kTee}) {
      const DetectionSummary& d = c->of(kind).detection;
      if (d.features == 0) continue;
      std::string covered_note =
          d.covered < d.features ? fmt::format(" ({} not covered)", d.features - d.covered) : "";
      line(fmt::format(
          "{:<{}}  {:>4}  {:<5}  {:>12}  {:>12}  {:>24}  {:>11}{}", first_row ? c->name : "", width,
          first_row ? std::to_string(c->runs) : "", ToString(kind), Rate(d.detected, d.covered),
          Rate(d.classified, d.covered),
          fmt::format("{} / {} / {}", Opt(d.first_min_m), Opt(d.first_mean_m), Opt(d.first_max_m)),
          fmt::format("{}/{}", d.wrong_class_frames, d.window_frames), covered_note));
      first_row = false;
    }
  }
  line("");
  line(fmt::format(
      "False detections on straight pipe (camera in straight pipe, no feature start within "
      "{:.2f} m ahead)",
      r.options.horizon_m));
  if (r.all.straight.frames == 0)
    line("  (no straight-pipe frames in this suite)");
  else
    line(fmt::format("{:<{}}  {:>9}  {:>7}  {:>12}  {:>6}  {:>7}  {:>13}", "case", width, "km",
                     "frames", "false frames", "events", "per km", "pose failures"));
  for (const CaseResult* c : rows) {
    const StraightStats& s = c->straight;
    if (s.frames == 0) continue;
    line(fmt::format("{:<{}}  {:>9.3f}  {:>7}  {:>12}  {:>6}  {:>7.2f}  {:>13}", c->name, width,
                     s.length_m / 1000.0, s.frames, s.false_frames, s.false_events, s.FalsePerKm(),
                     s.pose_failures));
  }
  for (FeatureKind kind : {FeatureKind::kElbow, FeatureKind::kTee}) {
    const bool elbow = kind == FeatureKind::kElbow;
    if (r.all.of(kind).detection.features == 0) continue;  // no such feature in the suite
    line("");
    line(fmt::format(
        "{} estimates: |error| median / p95 / signed bias, over window frames classified {} "
        "with the parameter known (error = estimate - truth)",
        elbow ? "Elbow" : "Tee", ToString(kind)));
    line(fmt::format("{:<{}}  {:>6}  {:>22}  {:>22}  {:>22}  {:>22}  {:>15}", "case", width,
                     "frames", elbow ? "theta_E deg" : "theta_T deg", elbow ? "R_E %" : "r_B %",
                     elbow ? "dx_E cm" : "dx_T cm", elbow ? "l_E %" : "l_T %", "known% t/R/dx/l"));
    for (const CaseResult* c : rows) {
      const KindResult& k = c->of(kind);
      if (k.detection.features == 0) continue;
      line(fmt::format("{:<{}}  {:>6}  {:>22}  {:>22}  {:>22}  {:>22}  {:>15}", c->name, width,
                       k.samples.frames, Errors(k.theta_deg, 1.0, 2), Errors(k.radius_pct, 1.0, 1),
                       Errors(k.distance_m, 100.0, 1), Errors(k.length_pct, 1.0, 1),
                       Known(k.samples)));
    }
  }
  if (r.all.bends.size() > 0) {
    line("");
    line(
        "Inside the bend: every frame with the camera inside an elbow (truth dx_E = -arc "
        "travelled), |error| median / p95 / signed bias; a frame not classified elbow is unknown");
    line(fmt::format("{:<{}}  {:>6}  {:>22}  {:>22}  {:>22}  {:>22}  {:>15}", "case", width,
                     "frames", "theta_E deg", "R_E %", "dx_E(-arc) cm", "l_E %",
                     "known% t/R/dx/l"));
    for (const CaseResult* c : rows) {
      const KindResult& k = c->inside;
      if (k.samples.frames == 0) continue;
      line(fmt::format("{:<{}}  {:>6}  {:>22}  {:>22}  {:>22}  {:>22}  {:>15}", c->name, width,
                       k.samples.frames, Errors(k.theta_deg, 1.0, 2), Errors(k.radius_pct, 1.0, 1),
                       Errors(k.distance_m, 100.0, 1), Errors(k.length_pct, 1.0, 1),
                       Known(k.samples)));
    }
    line("");
    line(
        "Through the bend, per bend case: l_E over every elbow frame reporting it (approach and "
        "inside) |error| median / p95 / bias; known at exit = l_E reported at the last inside "
        "frame classified elbow; first known = arc travelled when first reported inside; "
        "re-acquired = true "
        "distance past the elbow end of the first trusted fitted pose");
    line(fmt::format("{:<{}}  {:>5}  {:>22}  {:>13}  {:>17}  {:>13}  {:>22}", "case", width,
                     "bends", "l_E % all frames", "known at exit", "exit |err| % max",
                     "first known m", "re-acquired m med/max"));
    for (const CaseResult* c : rows) {
      if (c->bends.empty()) continue;
      const BendFigures b = Figures(c->bends);
      const TimeSummary exit = SummarizeTimes([&] {
        std::vector<double> a;
        for (double e : b.exit_pct) a.push_back(std::abs(e));
        return a;
      }());
      const TimeSummary first = SummarizeTimes(b.first_arc_m);
      const TimeSummary reacq = SummarizeTimes(b.reacquire_m);
      line(fmt::format("{:<{}}  {:>5}  {:>22}  {:>13}  {:>17}  {:>13}  {:>22}", c->name, width,
                       b.bends, Errors(c->length_all_pct, 1.0, 1), Rate(b.known_at_exit, b.bends),
                       exit.count ? fmt::format("{:.1f}", exit.max) : "-",
                       first.count ? fmt::format("{:.2f}", first.max) : "-",
                       b.reached_end == 0 ? "(run ends inside)"
                       : reacq.count      ? fmt::format("{}/{} {:.2f} / {:.2f}", b.reacquired,
                                                        b.reached_end, reacq.median, reacq.max)
                                          : fmt::format("0/{}", b.reached_end)));
    }
  }
  line("");
  line(
      "Stage time per frame, ms (this machine; reporting only): median / p95 / max over frames "
      "where the stage ran");
  line(fmt::format("  pose        {:>28}  (n={})", Time(r.times.pose), r.times.pose.count));
  line(fmt::format("  partition   {:>28}  (n={})", Time(r.times.partition),
                   r.times.partition.count));
  line(fmt::format("  EDE         {:>28}  (n={})", Time(r.times.ede), r.times.ede.count));
  line(fmt::format("  TDE         {:>28}  (n={})", Time(r.times.tde), r.times.tde.count));
  line(fmt::format("  pipeline    {:>28}  (n={}, EtdePipeline::Process)", Time(r.times.total),
                   r.times.total.count));
  line(fmt::format("  pose fit failed in {} of {} frames", r.all.pose_failures, r.all.frames));
  if (r.all.run_end_frames > 0)
    line(fmt::format(
        "  {} frames at the end of a simulated pipeline (its end inside the pose range) are not "
        "scored as straight pipe",
        r.all.run_end_frames));
  if (!r.all.pose_failure_frames.empty()) {
    const std::vector<PoseFailure>& all = r.all.pose_failure_frames;
    line(
        fmt::format("  the other {} failed fits (case seed frame: role, true station, past the "
                    "end of the last feature passed):",
                    all.size()));
    constexpr std::size_t kShown = 40;
    for (std::size_t i = 0; i < std::min(kShown, all.size()); ++i) {
      const PoseFailure& f = all[i];
      line(fmt::format(
          "    {} {} {}: {}, {:.3f} m, {}", f.case_name, f.seed, f.frame, ToString(f.role),
          f.station_m,
          f.past_feature_end_m
              ? fmt::format("{:.3f} m past the {}", *f.past_feature_end_m, ToString(*f.passed_kind))
              : std::string("no feature passed")));
    }
    if (all.size() > kShown) line(fmt::format("    ... and {} more", all.size() - kShown));
  }
  if (r.check_targets) {
    line("");
    line("Targets (issue 5, over the whole suite)");
    int met = 0;
    const std::vector<TargetCheck> checks = CheckTargets(r);
    for (const TargetCheck& t : checks) {
      met += t.met ? 1 : 0;
      line(fmt::format("  [{}] {:<42} {:>30}   target {}", t.met ? "met " : "MISS", t.what,
                       t.measured, t.target));
    }
    line(fmt::format("  {} of {} targets met", met, checks.size()));
  }
  return out;
}

namespace {

using Json = nlohmann::ordered_json;

Json OptJson(const std::optional<double>& v) {
  return v ? Json(*v) : Json(nullptr);
}

Json ErrorJson(const ErrorSummary& e) {
  Json j;
  j["count"] = e.count;
  if (e.count == 0) {
    j["median_abs"] = j["p95_abs"] = j["bias"] = j["max_abs"] = nullptr;
  } else {
    j["median_abs"] = e.median_abs;
    j["p95_abs"] = e.p95_abs;
    j["bias"] = e.bias;
    j["max_abs"] = e.max_abs;
  }
  return j;
}

Json KindJson(const KindResult& k) {
  const DetectionSummary& d = k.detection;
  Json j;
  j["features"] = d.features;
  j["covered"] = d.covered;
  j["detected"] = d.detected;
  j["classified"] = d.classified;
  j["detection_rate"] = d.covered ? Json(d.DetectionRate()) : Json(nullptr);
  j["classification_rate"] = d.covered ? Json(d.ClassificationRate()) : Json(nullptr);
  j["first_detection_m"] = {{"min", OptJson(d.first_min_m)},
                            {"mean", OptJson(d.first_mean_m)},
                            {"max", OptJson(d.first_max_m)}};
  j["window_frames"] = d.window_frames;
  j["wrong_class_frames"] = d.wrong_class_frames;
  j["estimate_frames"] = k.samples.frames;
  j["errors"] = {{"theta_deg", ErrorJson(k.theta_deg)},
                 {"radius_pct", ErrorJson(k.radius_pct)},
                 {"distance_m", ErrorJson(k.distance_m)},
                 {"length_pct", ErrorJson(k.length_pct)}};
  j["unknown_frames"] = {{"theta", k.samples.theta_unknown},
                         {"radius", k.samples.radius_unknown},
                         {"distance", k.samples.distance_unknown},
                         {"length", k.samples.length_unknown}};
  return j;
}

Json CaseJson(const CaseResult& c, bool with_outcomes) {
  Json j;
  j["name"] = c.name;
  if (!c.group.empty()) j["group"] = c.group;
  if (!c.description.empty()) j["description"] = c.description;
  j["runs"] = c.runs;
  j["frames"] = c.frames;
  j["pose_failures"] = c.pose_failures;
  j["run_end_frames"] = c.run_end_frames;
  j["straight"] = {{"frames", c.straight.frames},
                   {"length_m", c.straight.length_m},
                   {"false_frames", c.straight.false_frames},
                   {"false_events", c.straight.false_events},
                   {"false_per_km", c.straight.FalsePerKm()},
                   {"pose_failures", c.straight.pose_failures}};
  j["elbow"] = KindJson(c.elbow);
  j["tee"] = KindJson(c.tee);
  j["inside"] = {{"frames", c.inside.samples.frames},
                 {"errors",
                  {{"theta_deg", ErrorJson(c.inside.theta_deg)},
                   {"radius_pct", ErrorJson(c.inside.radius_pct)},
                   {"distance_m", ErrorJson(c.inside.distance_m)},
                   {"length_pct", ErrorJson(c.inside.length_pct)}}},
                 {"length_all_frames_pct", ErrorJson(c.length_all_pct)}};
  Json bends = Json::array();
  for (const BendOutcome& b : c.bends) {
    bends.push_back({{"seed", b.seed},
                     {"id", b.truth.id},
                     {"radius_m", b.truth.radius_m},
                     {"length_m", b.truth.length_m},
                     {"inside_frames", b.inside_frames},
                     {"length_known_at_exit", b.length_known_at_exit},
                     {"length_at_exit_pct", OptJson(b.length_at_exit_pct)},
                     {"first_length_arc_m", OptJson(b.first_length_arc_m)},
                     {"reached_end", b.reached_end},
                     {"reacquire_m", OptJson(b.reacquire_m)}});
  }
  j["bends"] = bends;
  if (with_outcomes) {
    Json features = Json::array();
    for (const FeatureOutcome& o : c.outcomes) {
      features.push_back({{"seed", o.seed},
                          {"id", o.truth.id},
                          {"kind", ToString(o.truth.kind)},
                          {"window_frames", o.window_frames},
                          {"covered", o.covered},
                          {"detected", o.detected},
                          {"classified", o.classified},
                          {"first_detection_m", OptJson(o.first_detection_m)},
                          {"wrong_class_frames", o.wrong_class_frames}});
    }
    j["features"] = features;
  }
  return j;
}

Json TimeJson(const TimeSummary& t) {
  if (t.count == 0) return {{"count", 0}, {"median", nullptr}, {"p95", nullptr}, {"max", nullptr}};
  return {{"count", t.count}, {"median", t.median}, {"p95", t.p95}, {"max", t.max}};
}

}  // namespace

nlohmann::ordered_json ToJson(const SuiteResult& r) {
  Json j;
  j["suite"] = r.name;
  j["description"] = r.description;
  j["definitions"] = {{"horizon_m", r.options.horizon_m},
                      {"cover_far_m", r.options.cover_far_m},
                      {"cover_near_m", r.options.cover_near_m},
                      {"persistence_frames", r.options.persistence_frames}};
  Json cases = Json::array();
  for (const CaseResult& c : r.cases) cases.push_back(CaseJson(c, true));
  j["cases"] = cases;
  j["all"] = CaseJson(r.all, false);
  j["stage_time_ms"] = {{"pose", TimeJson(r.times.pose)},
                        {"partition", TimeJson(r.times.partition)},
                        {"ede", TimeJson(r.times.ede)},
                        {"tde", TimeJson(r.times.tde)},
                        {"pipeline", TimeJson(r.times.total)}};
  if (r.check_targets) {
    Json targets = Json::array();
    for (const TargetCheck& t : CheckTargets(r))
      targets.push_back(
          {{"what", t.what}, {"measured", t.measured}, {"target", t.target}, {"met", t.met}});
    j["targets"] = targets;
  }
  return j;
}

}  // namespace etde::eval
