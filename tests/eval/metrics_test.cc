// The evaluation's figures on hand-made report/truth sequences whose answers are worked out by
// hand: roles at the horizon, detection with persistence, first-detection distance, false
// detections per km, coverage, error statistics, and the targets check.
#include "etde/eval/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "etde/eval/plots.h"
#include "etde/eval/records.h"
#include "etde/eval/summary.h"
#include "etde/params.h"

namespace etde::eval {
namespace {

constexpr double kStep = 0.05;  // 0.5 m/s at 10 Hz

struct Feature {
  FeatureKind kind;
  int id;
  double start;   // station of S_E / O_T
  double extent;  // how long the camera is inside it
  double theta, radius, length;
};

// Frames every kStep from `from` to `to` (stations), truth from `features` (sorted by start).
RunRecord MakeRun(double from, double to, const std::vector<Feature>& features) {
  RunRecord run;
  run.case_name = "synthetic";
  run.group = "test";
  run.seed = 7;
  const int n = static_cast<int>(std::lround((to - from) / kStep));
  for (int k = 0; k <= n; ++k) {
    FrameRecord f;
    f.frame = static_cast<std::uint64_t>(k);
    f.station_m = from + k * kStep;
    f.odometer_m = f.station_m;
    f.pose_ok = true;
    for (const Feature& feature : features) {
      if (f.station_m >= feature.start - 1e-9 && f.station_m <= feature.start + feature.extent)
        f.in_straight = false;
    }
    for (const Feature& feature : features) {
      const double d = feature.start - f.station_m;
      if (d > 1e-9) {
        f.next = TruthFeature{feature.kind,  feature.id,     d,
                              feature.theta, feature.radius, feature.length};
        break;
      }
    }
    run.frames.push_back(f);
  }
  return run;
}

// Index of the frame whose true distance to the feature ahead is `d` (to the step grid).
std::size_t FrameAt(const RunRecord& run, double d) {
  for (std::size_t k = 0; k < run.frames.size(); ++k)
    if (run.frames[k].next && std::abs(run.frames[k].next->distance_m - d) < 1e-6) return k;
  ADD_FAILURE() << "no frame at distance " << d;
  return 0;
}

// Extents end between frames (x.x25 m) so no frame sits on a boundary.
const Feature kElbow{FeatureKind::kElbow, 1, 6.0, 1.225, DegToRad(30.0), 0.762, 1.197};
const Feature kTee{FeatureKind::kTee, 3, 12.0, 0.525, DegToRad(-90.0), 0.2421, 0.4842};

TEST(RoleOf, HorizonIsInclusiveAndInsideWins) {
  MetricOptions options;  // H = 2.5
  FrameRecord f;
  f.next = TruthFeature{FeatureKind::kElbow, 1, 2.5, 0, 1, 1};
  EXPECT_EQ(RoleOf(f, options), FrameRole::kApproach);
  f.next->distance_m = 2.5000001;
  EXPECT_EQ(RoleOf(f, options), FrameRole::kStraight);
  f.next->distance_m = 0.01;
  EXPECT_EQ(RoleOf(f, options), FrameRole::kApproach);
  f.in_straight = false;
  EXPECT_EQ(RoleOf(f, options), FrameRole::kInside);
  f.in_straight = true;
  f.next.reset();
  EXPECT_EQ(RoleOf(f, options), FrameRole::kStraight);
  f.pipe_ends_in_pose_range = true;  // the simulated pipe ends inside the pose range
  EXPECT_EQ(RoleOf(f, options), FrameRole::kRunEnd);
  f.next = TruthFeature{FeatureKind::kTee, 2, 1.0, 0, 1, 1};
  EXPECT_EQ(RoleOf(f, options), FrameRole::kApproach);  // a window is still a window
}

TEST(AngleError, WrapsAcrossTheBranchCut) {
  EXPECT_NEAR(AngleErrorDeg(DegToRad(179.0), DegToRad(-179.0)), -2.0, 1e-9);
  EXPECT_NEAR(AngleErrorDeg(DegToRad(-179.0), DegToRad(179.0)), 2.0, 1e-9);
  EXPECT_NEAR(AngleErrorDeg(DegToRad(10.0), DegToRad(7.5)), 2.5, 1e-9);
  EXPECT_NEAR(AngleErrorDeg(DegToRad(90.0), DegToRad(-90.0)), 180.0, 1e-9);  // (-180, 180]
}

TEST(EvaluateFeatures, FirstDetectionIsTheFirstOfTwoAdjacentRightFrames) {
  RunRecord run = MakeRun(0.0, 8.0, {kElbow});
  // An isolated elbow frame at 2.2 m (not confirmed), then elbow from 1.5 m down to S_E.
  run.frames[FrameAt(run, 2.2)].pipe_type = PipeType::kElbow;
  for (FrameRecord& f : run.frames)
    if (f.in_straight && f.next && f.next->distance_m <= 1.5 + 1e-9) f.pipe_type = PipeType::kElbow;

  const auto outcomes = EvaluateFeatures(run, MetricOptions{});
  ASSERT_EQ(outcomes.size(), 1u);
  const FeatureOutcome& o = outcomes[0];
  EXPECT_EQ(o.truth.id, 1);
  EXPECT_EQ(o.truth.kind, FeatureKind::kElbow);
  EXPECT_EQ(o.window_frames, 50);  // distances 2.50, 2.45, ..., 0.05
  EXPECT_TRUE(o.covered);
  EXPECT_TRUE(o.detected);
  EXPECT_TRUE(o.classified);
  ASSERT_TRUE(o.first_detection_m);
  EXPECT_NEAR(*o.first_detection_m, 1.5, 1e-9);
  EXPECT_EQ(o.wrong_class_frames, 0);

  // Confirming the early sighting with its neighbour moves the first detection to 2.2 m.
  run.frames[FrameAt(run, 2.15)].pipe_type = PipeType::kElbow;
  EXPECT_NEAR(*EvaluateFeatures(run, MetricOptions{})[0].first_detection_m, 2.2, 1e-9);

  // With persistence 1 the isolated frame alone counts.
  run.frames[FrameAt(run, 2.15)].pipe_type = PipeType::kStraight;
  MetricOptions one;
  one.persistence_frames = 1;
  EXPECT_NEAR(*EvaluateFeatures(run, one)[0].first_detection_m, 2.2, 1e-9);
}

TEST(EvaluateFeatures, WrongClassIsDetectedButNotClassified) {
  RunRecord run = MakeRun(0.0, 8.0, {kElbow});
  int tee_frames = 0;
  for (FrameRecord& f : run.frames) {
    if (f.in_straight && f.next && f.next->distance_m <= 1.0 + 1e-9) {
      f.pipe_type = PipeType::kTee;
      ++tee_frames;
    }
  }
  EXPECT_EQ(tee_frames, 20);
  const FeatureOutcome o = EvaluateFeatures(run, MetricOptions{})[0];
  EXPECT_TRUE(o.detected);
  EXPECT_FALSE(o.classified);
  EXPECT_FALSE(o.first_detection_m);
  EXPECT_EQ(o.wrong_class_frames, 20);
}

TEST(EvaluateFeatures, AlternatingClassesNeverConfirm) {
  RunRecord run = MakeRun(0.0, 8.0, {kElbow});
  bool elbow = true;
  for (FrameRecord& f : run.frames) {
    if (!(f.in_straight && f.next && f.next->distance_m <= 2.0 + 1e-9)) continue;
    f.pipe_type = elbow ? PipeType::kElbow : PipeType::kStraight;
    elbow = !elbow;
  }
  const FeatureOutcome o = EvaluateFeatures(run, MetricOptions{})[0];
  EXPECT_FALSE(o.detected);
  EXPECT_FALSE(o.classified);
}

TEST(EvaluateFeatures, ARunCutShortLeavesTheFeatureUncovered) {
  // The run ends when the elbow is still 1.5 m ahead: the window never reaches 1.2 m.
  RunRecord run = MakeRun(0.0, 4.5, {kElbow});
  for (FrameRecord& f : run.frames)
    if (f.next && f.next->distance_m <= 2.5) f.pipe_type = PipeType::kElbow;
  const auto outcomes = EvaluateFeatures(run, MetricOptions{});
  ASSERT_EQ(outcomes.size(), 1u);
  EXPECT_FALSE(outcomes[0].covered);
  const DetectionSummary d = SummarizeDetection(outcomes, FeatureKind::kElbow);
  EXPECT_EQ(d.features, 1);
  EXPECT_EQ(d.covered, 0);
  EXPECT_EQ(d.classified, 0);  // an uncovered feature counts neither way
  EXPECT_FALSE(d.first_min_m);
}

TEST(EvaluateStraight, CountsFalseFramesEventsAndLength) {
  // Stations 0..20 m, an elbow at 10 m (window 7.5..10, inside 10..11.2).
  RunRecord run = MakeRun(0.0, 20.0, {Feature{FeatureKind::kElbow, 1, 10.0, 1.225, 0, 0.762, 1.2}});
  // Straight frames: stations 0.00..7.45 (150 frames) and 11.25..20.00 (176 frames).
  const MetricOptions options;
  int straight = 0;
  for (const FrameRecord& f : run.frames) straight += RoleOf(f, options) == FrameRole::kStraight;
  EXPECT_EQ(straight, 150 + 176);
  // Three adjacent false frames, one isolated, one in the window (not false), one pose failure.
  for (int k : {20, 21, 22, 60}) run.frames[k].pipe_type = PipeType::kElbow;
  run.frames[FrameAt(run, 1.0)].pipe_type = PipeType::kElbow;
  run.frames[40].pose_ok = false;
  const StraightStats s = EvaluateStraight(run, options);
  EXPECT_EQ(s.frames, 326);
  EXPECT_EQ(s.false_frames, 4);
  EXPECT_EQ(s.false_events, 2);
  EXPECT_EQ(s.pose_failures, 1);
  // Adjacent pairs: 149 in the first stretch, 175 in the second.
  EXPECT_NEAR(s.length_m, (149 + 175) * kStep, 1e-9);
  EXPECT_NEAR(s.FalsePerKm(), 4.0 / ((149 + 175) * kStep / 1000.0), 1e-9);
}

TEST(CollectPoseFailures, RoleAndDistancePastTheLastFeature) {
  // An elbow from station 10 m, l_E 1.2 m (its end at 11.2 m); the camera inside until 11.225.
  RunRecord run = MakeRun(0.0, 20.0, {Feature{FeatureKind::kElbow, 1, 10.0, 1.225, 0, 0.762, 1.2}});
  for (FrameRecord& f : run.frames)
    if (f.next) f.next->start_station_m = 10.0;
  const MetricOptions options;
  auto at = [&](double station) -> FrameRecord& {
    return run.frames[static_cast<std::size_t>(std::lround(station / kStep))];
  };
  at(2.0).pose_ok = false;   // straight, before the elbow
  at(9.0).pose_ok = false;   // approach
  at(11.5).pose_ok = false;  // the following straight, 0.3 m past the end
  at(20.0).pose_ok = false;  // run end: not listed
  at(20.0).pipe_ends_in_pose_range = true;
  const std::vector<PoseFailure> failures = CollectPoseFailures(run, options);
  ASSERT_EQ(failures.size(), 3u);
  EXPECT_EQ(failures[0].role, FrameRole::kStraight);
  EXPECT_FALSE(failures[0].past_feature_end_m);
  EXPECT_EQ(failures[1].role, FrameRole::kApproach);
  EXPECT_FALSE(failures[1].past_feature_end_m);
  EXPECT_EQ(failures[2].role, FrameRole::kStraight);
  ASSERT_TRUE(failures[2].past_feature_end_m);
  EXPECT_NEAR(*failures[2].past_feature_end_m, 0.3, 1e-9);
  EXPECT_EQ(failures[2].passed_kind, FeatureKind::kElbow);
  EXPECT_EQ(failures[2].frame, at(11.5).frame);
}

TEST(Quantile, InterpolatesBetweenClosestRanks) {
  const std::vector<double> v{4.0, 1.0, 3.0, 2.0};
  EXPECT_DOUBLE_EQ(*Quantile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(*Quantile(v, 0.95), 3.85);  // x[2.85] = 3 + 0.85 (4 - 3)
  EXPECT_DOUBLE_EQ(*Quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(*Quantile(v, 1.0), 4.0);
  EXPECT_FALSE(Quantile(std::vector<double>{}, 0.5));
  EXPECT_DOUBLE_EQ(*Quantile(std::vector<double>{7.0}, 0.95), 7.0);
}

TEST(Summarize, MedianAndP95OfMagnitudesBiasSigned) {
  const std::vector<double> e{1.0, -2.0, 3.0, -4.0, 5.0};
  const ErrorSummary s = Summarize(e);
  EXPECT_EQ(s.count, 5u);
  EXPECT_DOUBLE_EQ(s.median_abs, 3.0);
  EXPECT_DOUBLE_EQ(s.p95_abs, 4.8);  // |e| sorted 1..5, x[3.8] = 4 + 0.8
  EXPECT_DOUBLE_EQ(s.bias, 0.6);
  EXPECT_DOUBLE_EQ(s.max_abs, 5.0);
  EXPECT_EQ(Summarize(std::vector<double>{}).count, 0u);
}

TEST(CollectErrors, UsesRightClassWindowFramesWithKnownParameters) {
  RunRecord run = MakeRun(0.0, 8.0, {kElbow});
  const std::size_t a = FrameAt(run, 1.5), b = FrameAt(run, 1.45), c = FrameAt(run, 1.4);
  for (std::size_t k : {a, b, c}) run.frames[k].pipe_type = PipeType::kElbow;
  run.frames[a].estimate = {DegToRad(31.0), 0.8, 1.52, 1.1};
  run.frames[b].estimate = {DegToRad(28.0), std::nullopt, 1.40, std::nullopt};
  run.frames[c].estimate = {std::nullopt, 0.7, std::nullopt, 1.3};
  // A tee frame in the elbow's window and an elbow frame on straight pipe are not scored.
  run.frames[FrameAt(run, 1.0)].pipe_type = PipeType::kTee;
  run.frames[FrameAt(run, 1.0)].estimate = {0.0, 1.0, 1.0, 1.0};
  run.frames[3].pipe_type = PipeType::kElbow;
  run.frames[3].estimate = {0.0, 1.0, 1.0, 1.0};

  const RunErrors errors = CollectErrors(run, MetricOptions{});
  const ErrorSamples& s = errors.elbow;
  EXPECT_EQ(s.frames, 3);
  ASSERT_EQ(s.theta_deg.size(), 2u);
  EXPECT_NEAR(s.theta_deg[0], 1.0, 1e-9);
  EXPECT_NEAR(s.theta_deg[1], -2.0, 1e-9);
  ASSERT_EQ(s.radius_pct.size(), 2u);
  EXPECT_NEAR(s.radius_pct[0], 100.0 * (0.8 - 0.762) / 0.762, 1e-9);
  EXPECT_NEAR(s.radius_pct[1], 100.0 * (0.7 - 0.762) / 0.762, 1e-9);
  ASSERT_EQ(s.distance_m.size(), 2u);
  EXPECT_NEAR(s.distance_m[0], 0.02, 1e-9);
  EXPECT_NEAR(s.distance_m[1], -0.05, 1e-9);
  ASSERT_EQ(s.length_pct.size(), 2u);
  EXPECT_NEAR(s.length_pct[1], 100.0 * (1.3 - 1.197) / 1.197, 1e-9);
  EXPECT_EQ(s.theta_unknown, 1);
  EXPECT_EQ(s.radius_unknown, 1);
  EXPECT_EQ(s.distance_unknown, 1);
  EXPECT_EQ(s.length_unknown, 1);
  EXPECT_EQ(errors.tee.frames, 0);
}

TEST(SummarizeDetection, MinMeanMaxOverClassifiedFeatures) {
  std::vector<FeatureOutcome> outcomes(4);
  for (FeatureOutcome& o : outcomes) {
    o.covered = o.detected = o.classified = true;
    o.truth.kind = FeatureKind::kTee;
  }
  outcomes[0].first_detection_m = 1.5;
  outcomes[1].first_detection_m = 1.3;
  outcomes[2].first_detection_m = 1.9;
  outcomes[3].classified = false;  // detected as an elbow
  outcomes[3].wrong_class_frames = 5;
  const DetectionSummary d = SummarizeDetection(outcomes, FeatureKind::kTee);
  EXPECT_EQ(d.covered, 4);
  EXPECT_EQ(d.detected, 4);
  EXPECT_EQ(d.classified, 3);
  EXPECT_DOUBLE_EQ(d.ClassificationRate(), 0.75);
  EXPECT_DOUBLE_EQ(*d.first_min_m, 1.3);
  EXPECT_DOUBLE_EQ(*d.first_max_m, 1.9);
  EXPECT_NEAR(*d.first_mean_m, (1.5 + 1.3 + 1.9) / 3.0, 1e-12);
  EXPECT_EQ(d.wrong_class_frames, 5);
  EXPECT_EQ(SummarizeDetection(outcomes, FeatureKind::kElbow).features, 0);
}

// A perfect pipeline on an elbow + tee run and a kilometre of straight pipe meets every target;
// one false frame and a late tee detection each fail exactly their target.
TEST(CheckTargets, PerfectRunsMeetEveryTargetAndEachFaultFailsItsOwn) {
  Suite suite;
  suite.name = "synthetic";
  suite.check_targets = true;
  suite.cases.push_back({});
  suite.cases[0].name = "synthetic";
  suite.cases.push_back({});
  suite.cases[1].name = "km";

  RunRecord features = MakeRun(0.0, 16.0, {kElbow, kTee});
  for (FrameRecord& f : features.frames) {
    if (!(f.in_straight && f.next && f.next->distance_m <= 1.6 + 1e-9)) continue;
    f.pipe_type = PipeTypeOf(f.next->kind);
    f.estimate = {f.next->theta, f.next->radius_m, f.next->distance_m, f.next->length_m};
  }
  RunRecord km = MakeRun(0.0, 1000.0, {});
  km.case_name = "km";

  const MetricOptions options;
  SuiteResult result = Summarize(suite, {features, km}, options);
  std::vector<TargetCheck> checks = CheckTargets(result);
  ASSERT_FALSE(checks.empty());
  for (const TargetCheck& t : checks) EXPECT_TRUE(t.met) << t.what << ": " << t.measured;
  EXPECT_EQ(result.all.straight.false_frames, 0);
  EXPECT_GE(result.all.straight.length_m, 1000.0 - 1e-6);

  km.frames[5000].pipe_type = PipeType::kTee;
  for (FrameRecord& f : features.frames)  // the tee is seen only from 1.3 m
    if (f.next && f.next->kind == FeatureKind::kTee && f.next->distance_m > 1.3 + 1e-9)
      f.pipe_type = PipeType::kStraight;
  result = Summarize(suite, {features, km}, options);
  for (const TargetCheck& t : CheckTargets(result)) {
    const bool should_fail = t.what == "false detections on straight pipe" ||
                             t.what == "first tee detection before O_T (min)";
    EXPECT_EQ(t.met, !should_fail) << t.what << ": " << t.measured;
  }
  EXPECT_NEAR(*result.all.tee.detection.first_min_m, 1.3, 1e-9);
  // Straight pipe: the kilometre plus 69 + 44 + 69 steps of the feature run (0-3.45 m,
  // 7.25-9.45 m, 12.55-16 m).
  EXPECT_NEAR(result.all.straight.length_m, 1000.0 + 182 * kStep, 1e-6);
  EXPECT_NEAR(result.all.straight.FalsePerKm(), 1.0 / 1.0091, 1e-9);

  const std::string table = FormatTable(result);
  EXPECT_NE(table.find("MISS"), std::string::npos);
  EXPECT_NE(table.find("synthetic"), std::string::npos);
  const auto json = ToJson(result);
  EXPECT_EQ(json["all"]["straight"]["false_frames"], 1);
  EXPECT_EQ(json["cases"].size(), 2u);
  EXPECT_EQ(json["cases"][0]["elbow"]["classified"], 1);
}

TEST(Plots, OneLinePerRunAndWellFormedSvg) {
  RunRecord a = MakeRun(0.0, 16.0, {kElbow, kTee});
  RunRecord b = a;
  b.seed = 8;
  for (FrameRecord& f : a.frames)
    if (f.next && f.next->distance_m < 1.5 && f.in_straight) {
      f.pipe_type = PipeTypeOf(f.next->kind);
      f.estimate = {f.next->theta, f.next->radius_m, f.next->distance_m, f.next->length_m};
    }
  const std::string types = PipeTypePlotSvg("t", {&a, &b});
  auto count = [](const std::string& s, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
    return n;
  };
  EXPECT_EQ(types.rfind("<svg", 0), 0u);
  EXPECT_NE(types.find("</svg>"), std::string::npos);
  EXPECT_EQ(count(types, "<polyline"), 2u);
  const std::string estimates = EstimatesPlotSvg(a, MetricOptions{});
  // Four panels, each with two truth lines (elbow window, tee window).
  EXPECT_EQ(count(estimates, "<polyline"), 8u);
  EXPECT_GT(count(estimates, "<circle"), 4u * 20u);
}

}  // namespace
}  // namespace etde::eval

namespace etde::eval {
namespace {

// An elbow entered at station 6.0 (l_E 1.197 m, end 7.197): frames every kStep from 5.0 to 8.0
// with the truth inside it; the reports carry l_E from arc 0.3 m on (+2 %), one inside frame is
// classified straight, and the pose is fitted and trusted again from station 7.35 on.
RunRecord ThroughTheBend() {
  RunRecord run;
  run.case_name = "bend";
  run.seed = 3;
  const double start = 6.0, length = 1.197;
  for (int k = 0; k <= 60; ++k) {
    FrameRecord f;
    f.frame = static_cast<std::uint64_t>(k);
    f.station_m = 5.0 + k * kStep;
    f.odometer_m = f.station_m;
    f.pose_ok = true;
    const double arc = f.station_m - start;
    if (arc > -1e-9 && arc < length) {
      f.in_straight = false;
      f.inside = TruthFeature{FeatureKind::kElbow, 1, -arc, 0.1, 0.762, length, start};
      f.pose_held = true;
      f.bend_state = BendState::kInside;
      f.pipe_type = k == 25 ? PipeType::kStraight : PipeType::kElbow;
      if (f.pipe_type == PipeType::kElbow) {
        f.estimate.theta = 0.1;
        f.estimate.radius = 0.762;
        f.estimate.distance = -arc + 0.01;
        if (arc > 0.3 - 1e-9) f.estimate.length = 1.02 * length;
      }
    } else if (arc >= length && f.station_m < 7.35 - 1e-9) {
      f.pose_ok = false;  // leaving: not re-acquired yet
      f.bend_state = BendState::kLeaving;
    }
    run.frames.push_back(f);
  }
  return run;
}

TEST(ThroughTheBend, InsideFramesAreScoredAgainstTheElbowTheCameraIsIn) {
  const ErrorSamples s = CollectInsideErrors(ThroughTheBend());
  EXPECT_EQ(s.frames, 24);        // stations 6.00 .. 7.15
  EXPECT_EQ(s.theta_unknown, 1);  // the frame classified straight
  EXPECT_EQ(s.distance_unknown, 1);
  EXPECT_EQ(s.length_unknown, 6);  // arc < 0.3 (6.00 .. 6.25, the straight frame among them)
  ASSERT_EQ(s.distance_m.size(), 23u);
  for (double e : s.distance_m) EXPECT_NEAR(e, 0.01, 1e-9);
  ASSERT_EQ(s.length_pct.size(), 18u);
  EXPECT_NEAR(s.length_pct.front(), 2.0, 1e-9);
}

TEST(ThroughTheBend, LengthAtExitFirstKnownArcAndReacquisition) {
  const std::vector<BendOutcome> bends = EvaluateBends(ThroughTheBend());
  ASSERT_EQ(bends.size(), 1u);
  const BendOutcome& b = bends[0];
  EXPECT_EQ(b.inside_frames, 24);
  EXPECT_TRUE(b.length_known_at_exit);
  EXPECT_NEAR(*b.length_at_exit_pct, 2.0, 1e-9);
  EXPECT_NEAR(*b.first_length_arc_m, 0.3, 1e-9);
  EXPECT_TRUE(b.reached_end);
  EXPECT_NEAR(*b.reacquire_m, 7.35 - 7.197, 1e-9);
}

// The report leaves the bend a few frames before the true end (classified straight there): l_E
// is known at exit when the last frame still reported inside carried it.
TEST(ThroughTheBend, LeavingEarlyStillCountsTheLastInsideReport) {
  RunRecord run = ThroughTheBend();
  int early = 0;
  for (FrameRecord& f : run.frames) {
    if (f.inside && -f.inside->distance_m > 1.0) {
      f.pipe_type = PipeType::kStraight;
      f.estimate = EstimateRecord{};
      ++early;
    }
  }
  ASSERT_EQ(early, 3);  // arcs 1.05, 1.10, 1.15
  const std::vector<BendOutcome> bends = EvaluateBends(run);
  ASSERT_EQ(bends.size(), 1u);
  EXPECT_TRUE(bends[0].length_known_at_exit);
  EXPECT_NEAR(*bends[0].length_at_exit_pct, 2.0, 1e-9);
  EXPECT_EQ(bends[0].inside_frames, 24);
}

TEST(ThroughTheBend, NoTrustedPoseAfterTheEndIsNotReacquired) {
  RunRecord run = ThroughTheBend();
  for (FrameRecord& f : run.frames)
    if (!f.inside && f.station_m > 7.2) f.pose_held = true;  // only held poses after the end
  const std::vector<BendOutcome> bends = EvaluateBends(run);
  ASSERT_EQ(bends.size(), 1u);
  EXPECT_TRUE(bends[0].reached_end);
  EXPECT_FALSE(bends[0].reacquire_m);
}

}  // namespace
}  // namespace etde::eval
