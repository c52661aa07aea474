#include "etde/eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "etde/params.h"

namespace etde::eval {

const char* ToString(FeatureKind kind) {
  return kind == FeatureKind::kElbow ? "elbow" : "tee";
}

PipeType PipeTypeOf(FeatureKind kind) {
  return kind == FeatureKind::kElbow ? PipeType::kElbow : PipeType::kTee;
}

FrameRole RoleOf(const FrameRecord& record, const MetricOptions& options) {
  if (!record.in_straight) return FrameRole::kInside;
  if (record.next && record.next->distance_m > 0.0 &&
      record.next->distance_m <= options.horizon_m) {
    return FrameRole::kApproach;
  }
  if (record.pipe_ends_in_pose_range) return FrameRole::kRunEnd;
  return FrameRole::kStraight;
}

const char* ToString(FrameRole role) {
  switch (role) {
    case FrameRole::kStraight:
      return "straight";
    case FrameRole::kApproach:
      return "approach";
    case FrameRole::kInside:
      return "inside";
    case FrameRole::kRunEnd:
      return "run end";
  }
  return "?";
}

std::vector<PoseFailure> CollectPoseFailures(const RunRecord& run, const MetricOptions& options) {
  std::vector<PoseFailure> out;
  std::optional<TruthFeature> ahead, passed;  // the feature ahead, the last one passed
  for (const FrameRecord& f : run.frames) {
    if (ahead && (!f.next || f.next->id != ahead->id)) passed = ahead;
    if (f.next) ahead = f.next;
    const FrameRole role = RoleOf(f, options);
    if (f.pose_ok || role == FrameRole::kRunEnd) continue;
    PoseFailure failure{run.case_name, run.seed, f.frame, f.station_m, role, {}, {}};
    if (passed) {
      failure.past_feature_end_m = f.station_m - (passed->start_station_m + passed->length_m);
      failure.passed_kind = passed->kind;
    }
    out.push_back(failure);
  }
  return out;
}

double AngleErrorDeg(double estimate_rad, double truth_rad) {
  double e = std::remainder(RadToDeg(estimate_rad - truth_rad), 360.0);  // [-180, 180]
  if (e <= -180.0) e += 360.0;
  return e;
}

namespace {

bool InWindowOf(const FrameRecord& record, int id, const MetricOptions& options) {
  return RoleOf(record, options) == FrameRole::kApproach && record.next->id == id;
}

}  // namespace

std::vector<FeatureOutcome> EvaluateFeatures(const RunRecord& run, const MetricOptions& options) {
  std::vector<FeatureOutcome> outcomes;
  std::map<int, std::size_t> index_of;  // feature id → outcome
  const std::vector<FrameRecord>& frames = run.frames;
  const int persistence = std::max(1, options.persistence_frames);

  // Per feature: min/max window distance for coverage, and the runs of classified frames.
  std::map<int, double> min_distance, max_distance;
  std::map<int, int> any_run, right_run;  // current run lengths of adjacent detections
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const FrameRecord& f = frames[k];
    if (RoleOf(f, options) != FrameRole::kApproach) continue;
    const TruthFeature& truth = *f.next;
    auto [it, inserted] = index_of.try_emplace(truth.id, outcomes.size());
    if (inserted) {
      FeatureOutcome outcome;
      outcome.case_name = run.case_name;
      outcome.seed = run.seed;
      outcome.truth = truth;
      outcomes.push_back(outcome);
      min_distance[truth.id] = truth.distance_m;
      max_distance[truth.id] = truth.distance_m;
    }
    FeatureOutcome& outcome = outcomes[it->second];
    ++outcome.window_frames;
    min_distance[truth.id] = std::min(min_distance[truth.id], truth.distance_m);
    max_distance[truth.id] = std::max(max_distance[truth.id], truth.distance_m);

    // Adjacent means the previous record is the previous frame of this same window.
    const bool continues = k > 0 && InWindowOf(frames[k - 1], truth.id, options);
    const bool any = f.pipe_type != PipeType::kStraight;
    const bool right = f.pipe_type == PipeTypeOf(truth.kind);
    if (any && !right) ++outcome.wrong_class_frames;
    int& any_len = any_run[truth.id];
    int& right_len = right_run[truth.id];
    any_len = any ? (continues ? any_len + 1 : 1) : 0;
    right_len = right ? (continues ? right_len + 1 : 1) : 0;
    if (any_len >= persistence) outcome.detected = true;
    if (right_len >= persistence && !outcome.classified) {
      outcome.classified = true;
      // The first frame of this run of right-class frames.
      outcome.first_detection_m =
          frames[k - static_cast<std::size_t>(persistence - 1)].next->distance_m;
    }
  }
  for (FeatureOutcome& outcome : outcomes) {
    const int id = outcome.truth.id;
    outcome.covered =
        max_distance[id] >= options.cover_far_m && min_distance[id] <= options.cover_near_m;
  }
  return outcomes;
}

void StraightStats::Add(const StraightStats& other) {
  frames += other.frames;
  length_m += other.length_m;
  false_frames += other.false_frames;
  false_events += other.false_events;
  pose_failures += other.pose_failures;
}

StraightStats EvaluateStraight(const RunRecord& run, const MetricOptions& options) {
  StraightStats stats;
  bool previous_straight = false;
  bool previous_false = false;
  for (std::size_t k = 0; k < run.frames.size(); ++k) {
    const FrameRecord& f = run.frames[k];
    const bool straight = RoleOf(f, options) == FrameRole::kStraight;
    if (!straight) {
      previous_straight = previous_false = false;
      continue;
    }
    ++stats.frames;
    if (previous_straight) stats.length_m += std::abs(f.station_m - run.frames[k - 1].station_m);
    const bool is_false = f.pipe_type != PipeType::kStraight;
    if (is_false) {
      ++stats.false_frames;
      if (!previous_false) ++stats.false_events;
    }
    if (!f.pose_ok) ++stats.pose_failures;
    previous_straight = true;
    previous_false = is_false;
  }
  return stats;
}

void ErrorSamples::Add(const ErrorSamples& other) {
  auto append = [](std::vector<double>& to, const std::vector<double>& from) {
    to.insert(to.end(), from.begin(), from.end());
  };
  append(theta_deg, other.theta_deg);
  append(radius_pct, other.radius_pct);
  append(distance_m, other.distance_m);
  append(length_pct, other.length_pct);
  frames += other.frames;
  theta_unknown += other.theta_unknown;
  radius_unknown += other.radius_unknown;
  distance_unknown += other.distance_unknown;
  length_unknown += other.length_unknown;
}

namespace {

void AddErrors(const EstimateRecord& e, const TruthFeature& truth, ErrorSamples& s) {
  if (e.theta) {
    s.theta_deg.push_back(AngleErrorDeg(*e.theta, truth.theta));
  } else {
    ++s.theta_unknown;
  }
  if (e.radius) {
    s.radius_pct.push_back(100.0 * (*e.radius - truth.radius_m) / truth.radius_m);
  } else {
    ++s.radius_unknown;
  }
  if (e.distance) {
    s.distance_m.push_back(*e.distance - truth.distance_m);
  } else {
    ++s.distance_unknown;
  }
  if (e.length) {
    s.length_pct.push_back(100.0 * (*e.length - truth.length_m) / truth.length_m);
  } else {
    ++s.length_unknown;
  }
}

}  // namespace

RunErrors CollectErrors(const RunRecord& run, const MetricOptions& options) {
  RunErrors errors;
  for (const FrameRecord& f : run.frames) {
    if (RoleOf(f, options) != FrameRole::kApproach) continue;
    const TruthFeature& truth = *f.next;
    if (f.pipe_type != PipeTypeOf(truth.kind)) continue;
    ErrorSamples& s = errors.of(truth.kind);
    ++s.frames;
    AddErrors(f.estimate, truth, s);
  }
  return errors;
}

ErrorSamples CollectInsideErrors(const RunRecord& run) {
  ErrorSamples s;
  for (const FrameRecord& f : run.frames) {
    if (!f.inside) continue;
    ++s.frames;
    if (f.pipe_type == PipeType::kElbow) {
      AddErrors(f.estimate, *f.inside, s);
    } else {
      ++s.theta_unknown;
      ++s.radius_unknown;
      ++s.distance_unknown;
      ++s.length_unknown;
    }
  }
  return s;
}

std::vector<BendOutcome> EvaluateBends(const RunRecord& run) {
  std::vector<BendOutcome> outcomes;
  const std::vector<FrameRecord>& frames = run.frames;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const FrameRecord& f = frames[k];
    if (!f.inside || (k > 0 && frames[k - 1].inside && frames[k - 1].inside->id == f.inside->id))
      continue;  // not the first frame inside an elbow
    BendOutcome o;
    o.case_name = run.case_name;
    o.seed = run.seed;
    o.truth = *f.inside;
    std::size_t j = k;
    for (; j < frames.size() && frames[j].inside && frames[j].inside->id == o.truth.id; ++j) {
      const FrameRecord& g = frames[j];
      ++o.inside_frames;
      if (g.pipe_type != PipeType::kElbow) continue;  // e.g. leaving early: fitted as straight
      const bool known = g.estimate.length.has_value();
      if (known && !o.first_length_arc_m)
        o.first_length_arc_m = std::max(0.0, -g.inside->distance_m);
      o.length_known_at_exit = known;
      o.length_at_exit_pct =
          known ? std::optional<double>(100.0 * (*g.estimate.length - o.truth.length_m) /
                                        o.truth.length_m)
                : std::nullopt;
    }
    const double end = o.truth.start_station_m + o.truth.length_m;
    for (; j < frames.size(); ++j) {
      const FrameRecord& g = frames[j];
      if (g.inside) break;  // the next elbow
      if (g.station_m < end) continue;
      o.reached_end = true;
      if (g.pose_ok && !g.pose_held && g.bend_state != BendState::kInside) {
        o.reacquire_m = g.station_m - end;
        break;
      }
    }
    outcomes.push_back(o);
  }
  return outcomes;
}

std::optional<double> Quantile(std::span<const double> values, double q) {
  if (values.empty()) return std::nullopt;
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  const double position = std::clamp(q, 0.0, 1.0) * static_cast<double>(sorted.size() - 1);
  const auto lower = static_cast<std::size_t>(std::floor(position));
  const std::size_t upper = std::min(lower + 1, sorted.size() - 1);
  const double fraction = position - static_cast<double>(lower);
  return sorted[lower] + fraction * (sorted[upper] - sorted[lower]);
}

ErrorSummary Summarize(std::span<const double> errors) {
  ErrorSummary summary;
  summary.count = errors.size();
  if (errors.empty()) return summary;
  std::vector<double> magnitudes(errors.size());
  std::transform(errors.begin(), errors.end(), magnitudes.begin(),
                 [](double e) { return std::abs(e); });
  summary.median_abs = *Quantile(magnitudes, 0.5);
  summary.p95_abs = *Quantile(magnitudes, 0.95);
  summary.max_abs = *std::max_element(magnitudes.begin(), magnitudes.end());
  summary.bias =
      std::accumulate(errors.begin(), errors.end(), 0.0) / static_cast<double>(errors.size());
  return summary;
}

TimeSummary SummarizeTimes(std::span<const double> samples) {
  TimeSummary summary;
  summary.count = samples.size();
  if (samples.empty()) return summary;
  summary.median = *Quantile(samples, 0.5);
  summary.p95 = *Quantile(samples, 0.95);
  summary.max = *std::max_element(samples.begin(), samples.end());
  return summary;
}

DetectionSummary SummarizeDetection(std::span<const FeatureOutcome> outcomes, FeatureKind kind) {
  DetectionSummary summary;
  double sum = 0;
  int n = 0;
  for (const FeatureOutcome& o : outcomes) {
    if (o.truth.kind != kind) continue;
    ++summary.features;
    summary.window_frames += o.window_frames;
    summary.wrong_class_frames += o.wrong_class_frames;
    if (!o.covered) continue;
    ++summary.covered;
    if (o.detected) ++summary.detected;
    if (!o.classified) continue;
    ++summary.classified;
    const double d = *o.first_detection_m;
    summary.first_min_m = summary.first_min_m ? std::min(*summary.first_min_m, d) : d;
    summary.first_max_m = summary.first_max_m ? std::max(*summary.first_max_m, d) : d;
    sum += d;
    ++n;
  }
  if (n > 0) summary.first_mean_m = sum / n;
  return summary;
}

}  // namespace etde::eval
