// FeatureTracker against closed forms: the inverse-variance weighted mean and its variance, the
// odometry random walk, χ² gating, the life cycle and the fixed capacity (no allocation).
#include "etde/feature_tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "support/alloc_counter.h"

namespace etde {
namespace {

// Simple, exactly known models: σ = a + b·d (no extent term), floor f.
Params TestParams() {
  Params p;
  TrackerParams& t = p.tracker;
  t.elbow_theta = {DegToRad(1.0), DegToRad(2.0), 0.0, DegToRad(0.2)};
  t.elbow_radius = {0.02, 0.05, 0.0, 0.01};
  t.elbow_distance = {0.01, 0.02, 0.0, 0.005};
  t.elbow_length = {0.05, 0.0, 0.0, 0.02};
  t.tee_theta = t.elbow_theta;
  t.tee_radius = t.elbow_radius;
  t.tee_distance = t.elbow_distance;
  t.tee_length = t.elbow_length;
  t.odometry_sigma_per_m = 0.01;
  t.pose_rms_ref_m = 0.01;
  return p;
}

FrameReport Straight(std::uint64_t k, double odometer) {
  FrameReport r;
  r.frame_index = k;
  r.odometer_m = odometer;
  r.pose.status = PoseStatus::kOk;
  r.pose.rms_residual_m = 0.0;  // evidence factor 1
  r.pipe_type = PipeType::kStraight;
  r.elbow = ElbowEstimate{};
  r.tee = TeeEstimate{};
  return r;
}

FrameReport ElbowFrame(std::uint64_t k, double odometer, std::optional<double> theta,
                       std::optional<double> radius, std::optional<double> distance,
                       std::optional<double> length = std::nullopt) {
  FrameReport r = Straight(k, odometer);
  r.pipe_type = PipeType::kElbow;
  r.elbow->frame_index = k;
  r.elbow->detected = true;
  r.elbow->theta = theta;
  r.elbow->radius = radius;
  r.elbow->distance = distance;
  r.elbow->length = length;
  return r;
}

FrameReport TeeFrame(std::uint64_t k, double odometer, double theta, double radius,
                     double distance) {
  FrameReport r = Straight(k, odometer);
  r.pipe_type = PipeType::kTee;
  r.tee->frame_index = k;
  r.tee->detected = true;
  r.tee->theta = theta;
  r.tee->radius = radius;
  r.tee->distance = distance;
  r.tee->length = 2.0 * radius;
  return r;
}

const FeatureTrack* Find(const FeatureTracks& t, std::uint32_t id) {
  for (int i = 0; i < t.count; ++i)
    if (t.tracks[static_cast<std::size_t>(i)].id == id)
      return &t.tracks[static_cast<std::size_t>(i)];
  return nullptr;
}

TEST(FeatureTracker, FusedValueIsTheInverseVarianceWeightedMean) {
  const Params params = TestParams();
  FeatureTracker tracker(params);
  // The camera approaches a start at odometer 10.0 m; the measurements scatter around the truth.
  const double start = 10.0;
  const std::vector<double> theta_err = {0.01, -0.015, 0.005, 0.02, -0.01, 0.0};
  const std::vector<double> radius_err = {0.01, -0.02, 0.015, -0.005, 0.0, 0.01};
  const std::vector<double> dist_err = {0.02, -0.01, 0.015, -0.02, 0.01, 0.0};
  double sw_t = 0, swx_t = 0, sw_r = 0, swx_r = 0, sw_s = 0, swx_s = 0;
  const FeatureTracks* out = nullptr;
  for (std::size_t k = 0; k < theta_err.size(); ++k) {
    const double odo = 8.0 + 0.1 * static_cast<double>(k);
    const double d = start - odo + dist_err[k];
    const double theta = 0.3 + theta_err[k];
    const double radius = 0.76 + radius_err[k];
    out = &tracker.Update(ElbowFrame(k, odo, theta, radius, d));
    // The documented model, computed independently: σ = a + b·d (relative for R).
    const double st = DegToRad(1.0) + DegToRad(2.0) * d;
    const double sr = (0.02 + 0.05 * d) * radius;
    const double ss = 0.01 + 0.02 * d;
    sw_t += 1 / (st * st);
    swx_t += theta / (st * st);
    sw_r += 1 / (sr * sr);
    swx_r += radius / (sr * sr);
    sw_s += 1 / (ss * ss);
    swx_s += (odo + d) / (ss * ss);
  }
  ASSERT_EQ(out->count, 1);
  const FeatureTrack& t = out->tracks[0];
  EXPECT_EQ(t.id, 1u);
  EXPECT_EQ(t.kind, TrackKind::kElbow);
  EXPECT_EQ(t.status, TrackStatus::kConfirmed);
  EXPECT_EQ(t.detections, 6);
  EXPECT_DOUBLE_EQ(t.first_seen_odometer_m, 8.0);
  EXPECT_NEAR(t.theta.value, swx_t / sw_t, 1e-12);
  const double ft = DegToRad(0.2);
  EXPECT_NEAR(t.theta.sigma, std::sqrt(1 / sw_t + ft * ft), 1e-12);
  EXPECT_NEAR(t.radius.value, swx_r / sw_r, 1e-12);
  const double fr = 0.01 * t.radius.value;
  EXPECT_NEAR(t.radius.sigma, std::sqrt(1 / sw_r + fr * fr), 1e-12);
  // Distance: the start fused on the odometer, with the random walk added between frames.
  // With a random walk the estimate is not the plain weighted mean; check it stays near it and
  // recompute the exact Kalman recursion.
  double x = 0, p = 0, last = 0;
  for (std::size_t k = 0; k < dist_err.size(); ++k) {
    const double odo = 8.0 + 0.1 * static_cast<double>(k);
    const double d = start - odo + dist_err[k];
    const double ss = 0.01 + 0.02 * d;
    const double z = odo + d;
    if (k == 0) {
      x = z;
      p = ss * ss;
    } else {
      p += 0.01 * 0.01 * (odo - last);
      const double g = p / (p + ss * ss);
      x += g * (z - x);
      p = p * ss * ss / (p + ss * ss);
    }
    last = odo;
  }
  EXPECT_NEAR(t.distance.value, x - 8.5, 1e-12);
  EXPECT_NEAR(t.distance.sigma, std::sqrt(p + 0.005 * 0.005), 1e-12);
  EXPECT_NEAR(t.distance.value, swx_s / sw_s - 8.5, 2e-3);
  EXPECT_FALSE(t.length.known);
}

TEST(FeatureTracker, DistancePropagatesByOdometryWithoutDetections) {
  const Params params = TestParams();
  FeatureTracker tracker(params);
  for (int k = 0; k < 3; ++k) tracker.Update(ElbowFrame(k, 5.0, 0.0, 0.76, 2.0));
  const double s0 = tracker.tracks().tracks[0].distance.sigma;
  const double p0 = s0 * s0 - 0.005 * 0.005;
  // Straight frames (no detection): Δx = 2.0 − travelled; variance grows by q·travelled.
  const FeatureTracks& out = tracker.Update(Straight(3, 5.7));
  ASSERT_EQ(out.count, 1);
  EXPECT_NEAR(out.tracks[0].distance.value, 2.0 - 0.7, 1e-12);
  EXPECT_NEAR(out.tracks[0].distance.sigma, std::sqrt(p0 + 1e-4 * 0.7 + 0.005 * 0.005), 1e-12);
  EXPECT_EQ(out.tracks[0].detections, 3);
  EXPECT_EQ(out.tracks[0].status, TrackStatus::kConfirmed);
  // A degraded report (the elbow path's result missing) is no detection either.
  FrameReport degraded = ElbowFrame(4, 5.9, 0.0, 0.76, 1.1);
  degraded.elbow.reset();
  degraded.degraded = true;
  EXPECT_NEAR(tracker.Update(degraded).tracks[0].distance.value, 2.0 - 0.9, 1e-12);
  EXPECT_EQ(tracker.tracks().tracks[0].detections, 3);
}

TEST(FeatureTracker, OutlierIsGatedAndRepeatedOutliersReinitialise) {
  Params params = TestParams();
  params.tracker.max_rejections = 3;
  FeatureTracker tracker(params);
  for (int k = 0; k < 4; ++k)
    tracker.Update(ElbowFrame(k, 5.0 + 0.1 * k, 0.5, 0.76, 1.8 - 0.1 * k));
  const FeatureTrack before = tracker.tracks().tracks[0];
  // R = 3.8 m is ~50 σ off: gated out, nothing else changes but the counters.
  const FeatureTrack& after = tracker.Update(ElbowFrame(4, 5.4, 0.5, 3.8, 1.4)).tracks[0];
  EXPECT_EQ(tracker.tracks().count, 1);
  EXPECT_DOUBLE_EQ(after.radius.value, before.radius.value);
  EXPECT_DOUBLE_EQ(after.radius.sigma, before.radius.sigma);
  EXPECT_EQ(after.radius.rejected, 1);
  EXPECT_EQ(after.radius.fused, 4);
  EXPECT_EQ(after.theta.fused, 5);  // the frame's other parameters are fused
  EXPECT_EQ(after.detections, 5);
  // More outliers in a row: gated while they are fewer than the four fused measurements
  // (max_rejections 3 is reached on the third); the fifth restarts R from it.
  for (int k = 5; k < 8; ++k) {
    tracker.Update(ElbowFrame(k, 5.0 + 0.1 * k, 0.5, 3.8, 1.8 - 0.1 * k));
    EXPECT_DOUBLE_EQ(tracker.tracks().tracks[0].radius.value, before.radius.value) << k;
  }
  const FeatureTrack& restarted = tracker.Update(ElbowFrame(8, 5.8, 0.5, 3.8, 1.0)).tracks[0];
  EXPECT_DOUBLE_EQ(restarted.radius.value, 3.8);
  EXPECT_EQ(restarted.radius.fused, 1);
  EXPECT_EQ(restarted.radius.rejected, 5);
  EXPECT_NEAR(restarted.radius.sigma, std::hypot((0.02 + 0.05 * 1.0) * 3.8, 0.01 * 3.8), 1e-12);
}

TEST(FeatureTracker, SigmaGrowsAsLessOfTheFeatureIsVisibleBeyondItsFarPoint) {
  Params params = TestParams();
  params.tracker.elbow_radius = {0.02, 0.05, 0.004, 0.0};
  params.tracker.tee_radius = {0.02, 0.05, 0.004, 0.0};
  params.tracker.pose_rms_ref_m = 0.01;
  const double r = 0.242;  // pose D = 0.484 m
  for (const bool elbow : {true, false}) {
    for (const double d : {1.0, 1.3, 1.6}) {
      FeatureTracker tracker(params);
      FrameReport f = elbow ? ElbowFrame(0, 0.0, 0.0, 0.76, d) : TeeFrame(0, 0.0, 0.0, 0.24, d);
      f.pose.pose.d_max = f.pose.pose.d_min = 2 * r;
      f.pose.rms_residual_m = 0.005;  // g = √(1 + 0.5²)
      const double radius = elbow ? 0.76 : 0.24;
      // The far point the estimate needs: T_E = S_E + √(r² + 2 R r), E_T = O_T + 2 r_B.
      const double far = d + (elbow ? std::sqrt(r * r + 2 * radius * r) : 2 * radius);
      const double e = std::max(params.bands.etde_far_m - far, 0.0);
      const double g = std::sqrt(1.25);
      const double sigma = (0.02 + 0.05 * d + 0.004 / (e + 0.05)) * g * radius;
      EXPECT_NEAR(tracker.Update(f).tracks[0].radius.sigma, sigma, 1e-12)
          << (elbow ? "elbow" : "tee") << " d " << d;
    }
  }
}

TEST(FeatureTracker, MeanErrorAtTheVisibleExtentIsRemovedBeforeFusing) {
  // Measurements that carry exactly the modelled mean error β(e) = bias + bias_edge / (e + 0.05)
  // at extents from 0 to 0.6 m: relative for R (z = truth / (1 − β)), absolute for Δx (z = truth
  // + β). With the model removed every frame measures the truth, so the track holds it exactly.
  Params params = TestParams();
  params.tracker.elbow_radius = {0.02, 0.0, 0.004, 0.0, -0.004, -0.0005};
  params.tracker.tee_radius = {0.02, 0.0, 0.004, 0.0, 0.006, -0.001};
  params.tracker.elbow_distance = {0.01, 0.0, 0.0, 0.0, 0.002, 0.0001};
  params.tracker.tee_distance = params.tracker.elbow_distance;
  params.tracker.odometry_sigma_per_m = 0.0;
  const double r = 0.242;  // pose D = 0.484 m
  for (const bool elbow : {true, false}) {
    const SigmaModel& mr = elbow ? params.tracker.elbow_radius : params.tracker.tee_radius;
    const SigmaModel& md = params.tracker.elbow_distance;
    const double radius = elbow ? 0.76 : 0.24;
    const double start = 5.0;  // S_E / O_T on the odometer
    FeatureTracker tracker(params);
    const FeatureTracks* out = nullptr;
    for (int k = 0; k < 8; ++k) {
      const double odo = 3.4 + 0.05 * k;
      const double d = start - odo;
      // The tracker computes the extent from the measured values: solve for them (fixed point).
      double zr = radius, zd = d;
      for (int it = 0; it < 50; ++it) {
        const double far_z = zd + (elbow ? std::sqrt(r * r + 2 * zr * r) : 2 * zr);
        const double ez = std::max(params.bands.etde_far_m - far_z, 0.0);
        zr = radius / (1.0 - (mr.bias + mr.bias_edge / (ez + 0.05)));
        zd = d + md.bias + md.bias_edge / (ez + 0.05);
      }
      FrameReport f = elbow ? ElbowFrame(k, odo, 0.0, zr, zd) : TeeFrame(k, odo, 0.0, zr, zd);
      f.pose.pose.d_max = f.pose.pose.d_min = 2 * r;
      out = &tracker.Update(f);
    }
    ASSERT_EQ(out->count, 1);
    EXPECT_NEAR(out->tracks[0].radius.value, radius, 1e-9) << (elbow ? "elbow" : "tee");
    EXPECT_NEAR(out->tracks[0].distance.value, start - (3.4 + 0.05 * 7), 1e-9)
        << (elbow ? "elbow" : "tee");
    EXPECT_EQ(out->tracks[0].radius.fused, 8);
  }
}

TEST(FeatureTracker, ConfirmedTrackWithoutDistanceClosesAfterLostAfter) {
  // θ only (Δx never measured): the track cannot be closed by position, so it closes once
  // tracker.lost_after_m of odometer has passed without a detection, and not before.
  const Params params = TestParams();
  FeatureTracker tracker(params);
  for (int k = 0; k < 3; ++k)
    tracker.Update(ElbowFrame(k, 1.0 + 0.05 * k, 0.2, std::nullopt, std::nullopt));
  const double last = 1.1;
  const double lost = params.tracker.lost_after_m;
  const FeatureTracks& before = tracker.Update(Straight(3, last + lost - 0.01));
  ASSERT_EQ(before.count, 1);
  EXPECT_EQ(before.tracks[0].status, TrackStatus::kConfirmed);
  const FeatureTracks& after = tracker.Update(Straight(4, last + lost + 0.01));
  ASSERT_EQ(after.count, 1);
  EXPECT_EQ(after.tracks[0].status, TrackStatus::kClosed);
  EXPECT_EQ(tracker.Update(Straight(5, last + lost + 0.05)).count, 0);
}

TEST(FeatureTracker, ChiSquareGatesMatchTheirQuantiles) {
  // One σ beyond the gate is rejected, just inside is fused (1 degree of freedom: gate_sigma²).
  for (const double k : {2.0, 3.0}) {
    Params params = TestParams();
    params.tracker.gate_sigma = k;
    params.tracker.elbow_theta = {0.01, 0.0, 0.0, 0.0};
    for (const double off : {0.99, 1.01}) {
      FeatureTracker tracker(params);
      tracker.Update(ElbowFrame(0, 0.0, 0.0, std::nullopt, 1.5));
      // Innovation variance: P (0.01²) + R (0.01²). Associated by Δx (equal), gated on θ.
      const double nu = off * k * std::sqrt(2.0) * 0.01;
      const FeatureTracks& out = tracker.Update(ElbowFrame(1, 0.0, nu, std::nullopt, 1.5));
      ASSERT_EQ(out.count, 1) << "k " << k << " off " << off;
      EXPECT_EQ(out.tracks[0].theta.rejected, off > 1.0 ? 1 : 0) << "k " << k << " off " << off;
    }
  }
}

TEST(FeatureTracker, TentativeUntilConfirmedAndDroppedWhenNotSeenAgain) {
  Params params = TestParams();
  params.tracker.confirm_detections = 3;
  params.tracker.tentative_timeout_m = 0.5;
  FeatureTracker tracker(params);
  // A false detection: one frame, then straight pipe.
  EXPECT_EQ(tracker.Update(ElbowFrame(0, 1.0, 0.0, 0.76, 1.5)).tracks[0].status,
            TrackStatus::kTentative);
  EXPECT_EQ(tracker.Update(Straight(1, 1.4)).count, 1);
  EXPECT_EQ(tracker.Update(Straight(2, 1.6)).count, 0);  // 0.6 m unseen: dropped, never closed
  // A real one is confirmed by its third detection.
  tracker.Update(ElbowFrame(3, 2.0, 0.0, 0.76, 1.8));
  EXPECT_EQ(tracker.Update(ElbowFrame(4, 2.1, 0.0, 0.76, 1.7)).tracks[0].status,
            TrackStatus::kTentative);
  const FeatureTrack& t = tracker.Update(ElbowFrame(5, 2.2, 0.0, 0.76, 1.6)).tracks[0];
  EXPECT_EQ(t.status, TrackStatus::kConfirmed);
  EXPECT_EQ(t.id, 2u);  // ids are not reused
}

TEST(FeatureTracker, ClosedWhenPassedReportedOnceThenGone) {
  Params params = TestParams();
  params.tracker.close_margin_m = 0.2;
  FeatureTracker tracker(params);
  // A tee: l_T = 2 r_B = 0.3 m, O_T at odometer 3.0.
  for (int k = 0; k < 3; ++k) tracker.Update(TeeFrame(k, 1.0 + 0.1 * k, 1.0, 0.15, 2.0 - 0.1 * k));
  EXPECT_EQ(tracker.tracks().tracks[0].kind, TrackKind::kTee);
  // Closed once Δx < −(0.3 + 0.2): odometer > 3.5.
  EXPECT_EQ(tracker.Update(Straight(3, 3.45)).tracks[0].status, TrackStatus::kConfirmed);
  const FeatureTracks& closing = tracker.Update(Straight(4, 3.55));
  ASSERT_EQ(closing.count, 1);
  EXPECT_EQ(closing.tracks[0].status, TrackStatus::kClosed);
  EXPECT_NEAR(closing.tracks[0].distance.value, 3.0 - 3.55, 1e-12);
  EXPECT_EQ(tracker.Update(Straight(5, 3.65)).count, 0);
}

TEST(FeatureTracker, InsideTheFeatureDetectionsAreNeitherFusedNorNewTracks) {
  const Params params = TestParams();
  FeatureTracker tracker(params);
  for (int k = 0; k < 5; ++k)
    tracker.Update(ElbowFrame(k, 4.6 + 0.1 * k, 0.0, 0.762, 1.4 - 0.1 * k));
  const FeatureTrack before = tracker.tracks().tracks[0];
  // Past S_E (odometer 6.0): the per-frame estimates go wild (issue 11): R 3.8, Δx 0.45, θ −4°.
  for (int k = 5; k < 12; ++k) {
    const double odo = 6.0 + 0.05 * (k - 4);
    tracker.Update(ElbowFrame(k, odo, DegToRad(-4.0), 3.8, 0.45));
  }
  const FeatureTracks& out = tracker.tracks();
  ASSERT_EQ(out.count, 1);
  EXPECT_EQ(out.tracks[0].id, before.id);
  EXPECT_DOUBLE_EQ(out.tracks[0].radius.value, before.radius.value);
  EXPECT_DOUBLE_EQ(out.tracks[0].theta.value, before.theta.value);
  EXPECT_EQ(out.tracks[0].detections, 12);
  // Closed after R·π/2 + margin past S_E (a 90° bend of the tracked radius).
  const double end = 6.0 + 0.762 * std::numbers::pi / 2.0 + params.tracker.close_margin_m;
  EXPECT_EQ(tracker.Update(Straight(12, end - 0.01)).tracks[0].status, TrackStatus::kConfirmed);
  EXPECT_EQ(tracker.Update(Straight(13, end + 0.01)).tracks[0].status, TrackStatus::kClosed);
}

TEST(FeatureTracker, TwoFeaturesTwoTracksInOrderOfId) {
  Params params = TestParams();
  params.tracker.confirm_detections = 1;  // single detections stay (no tentative timeout)
  FeatureTracker tracker(params);
  // An elbow 1.5 m ahead and a tee; then a second elbow seen 1.9 m ahead while the first is at
  // 0.7 m: outside the first one's distance gate, a track of its own.
  tracker.Update(ElbowFrame(0, 0.0, 0.0, 0.76, 1.5));
  tracker.Update(TeeFrame(1, 0.1, 0.5, 0.15, 1.9));
  tracker.Update(ElbowFrame(2, 0.8, 1.0, 0.76, 1.9));
  const FeatureTracks& out = tracker.tracks();
  ASSERT_EQ(out.count, 3);
  EXPECT_EQ(out.tracks[0].id, 1u);
  EXPECT_EQ(out.tracks[1].id, 2u);
  EXPECT_EQ(out.tracks[2].id, 3u);
  EXPECT_EQ(out.tracks[1].kind, TrackKind::kTee);
  EXPECT_NEAR(Find(out, 1)->distance.value, 0.7, 1e-12);
  EXPECT_NEAR(Find(out, 3)->distance.value, 1.9, 1e-12);
  EXPECT_EQ(Find(out, 1)->detections, 1);
}

// One tee, one track: the approach of `etde-offline` on the simulated prototype's equal tee with
// the circumcircle r_B (odometer, per-frame Δx_T; O_T at 13.336 m), calibrated σ model. At
// 12.451 m the frame's Δx_T is 25 mm short, beyond the gate of the track, whose σ is 4 mm by
// then: it opened a second tee track, which then took the tee's next detections.
TEST(FeatureTracker, OneTeeOneTrackThroughAnOutlyingDistance) {
  const Params params;  // the calibration
  FeatureTracker tracker(params);
  const double odometer[] = {11.852, 11.9,   11.95, 11.997, 12.05,  12.1,   12.152, 12.201,
                             12.25,  12.299, 12.35, 12.4,   12.451, 12.496, 12.551};
  const double distance[] = {1.508, 1.43,  1.388, 1.35, 1.27, 1.248, 1.188, 1.139,
                             1.088, 1.038, 0.988, 0.93, 0.86, 0.827, 0.781};
  std::uint64_t k = 0;
  for (double odo = 11.0; odo < 11.85; odo += 0.05) tracker.Update(Straight(k++, odo));
  int outliers = 0;
  for (std::size_t i = 0; i < std::size(odometer); ++i) {
    const double truth = 13.336 - odometer[i];
    outliers += std::abs(distance[i] - truth) > 0.02;
    const FeatureTracks& out = tracker.Update(TeeFrame(k++, odometer[i], 0.0, 0.242, distance[i]));
    ASSERT_EQ(out.count, 1) << "at odometer " << odometer[i];
  }
  // Beyond 20 mm: the first frame (wide σ, fused) and the one the test is about.
  EXPECT_EQ(outliers, 2);
  const FeatureTracks* out = nullptr;
  for (double odo = 12.6; odo < 13.0; odo += 0.05) out = &tracker.Update(Straight(k++, odo));
  ASSERT_EQ(out->count, 1);
  const FeatureTrack& t = out->tracks[0];
  EXPECT_EQ(t.id, 1u);
  EXPECT_EQ(t.status, TrackStatus::kConfirmed);
  EXPECT_EQ(t.detections, static_cast<int>(std::size(odometer)));
  EXPECT_EQ(t.distance.rejected, 1);  // the outlying Δx_T is associated, not fused
  EXPECT_NEAR(t.distance.value, 13.336 - out->odometer_m, 0.01);
}

// The overlap rule does not merge distinct tees: a second tee whose O_T lies beyond the first
// one's E_T (O_T + 2 r_B) is a track of its own.
TEST(FeatureTracker, SecondTeeBeyondTheFirstOnesExtentIsItsOwnTrack) {
  Params params = TestParams();
  params.tracker.confirm_detections = 1;
  FeatureTracker tracker(params);
  for (int k = 0; k < 5; ++k) tracker.Update(TeeFrame(k, 0.05 * k, 0.0, 0.15, 1.5 - 0.05 * k));
  // The first tee's O_T at 1.5 m on the odometer, E_T at 1.8 m; the second's O_T at 1.85 m.
  const FeatureTracks& out = tracker.Update(TeeFrame(5, 0.25, 0.0, 0.15, 1.6));
  ASSERT_EQ(out.count, 2);
  EXPECT_NEAR(Find(out, 1)->distance.value, 1.25, 1e-9);
  EXPECT_NEAR(Find(out, 2)->distance.value, 1.6, 1e-9);
}

TEST(FeatureTracker, DistanceUnknownDetectionsJoinTheTrackAndInitialiseLater) {
  const Params params = TestParams();
  FeatureTracker tracker(params);
  tracker.Update(ElbowFrame(0, 0.0, 0.2, std::nullopt, std::nullopt));
  tracker.Update(ElbowFrame(1, 0.1, 0.21, std::nullopt, std::nullopt));
  const FeatureTracks& out = tracker.Update(ElbowFrame(2, 0.2, 0.19, 0.76, 1.3));
  ASSERT_EQ(out.count, 1);
  EXPECT_EQ(out.tracks[0].detections, 3);
  EXPECT_EQ(out.tracks[0].theta.fused, 3);
  EXPECT_TRUE(out.tracks[0].distance.known);
  EXPECT_NEAR(out.tracks[0].distance.value, 1.3, 1e-12);
}

TEST(FeatureTracker, ThetaFusesAcrossTheWrap) {
  const Params params = TestParams();
  FeatureTracker tracker(params);
  const double pi = std::numbers::pi;
  tracker.Update(ElbowFrame(0, 0.0, pi - 0.01, 0.76, 1.5));
  const FeatureTrack& t = tracker.Update(ElbowFrame(1, 0.0, -pi + 0.01, 0.76, 1.5)).tracks[0];
  EXPECT_EQ(t.theta.rejected, 0);
  EXPECT_NEAR(std::abs(t.theta.value), pi, 1e-9);
}

TEST(FeatureTracker, DeterministicAndNoAllocation) {
  const Params params;  // the shipped calibration
  FeatureTracker a(params), b(params);
  std::vector<FrameReport> reports;
  for (int k = 0; k < 200; ++k) {
    const double odo = 0.1 * k;
    const double ahead = std::fmod(100.0 - odo, 7.0);  // a feature every 7 m
    if (ahead < 2.0)
      reports.push_back(k % 3 ? ElbowFrame(k, odo, 0.01 * (k % 5), 0.76 + 0.01 * (k % 7), ahead)
                              : TeeFrame(k, odo, 1.0, 0.15, ahead));
    else
      reports.push_back(Straight(k, odo));
  }
  a.Update(reports[0]);
  b.Update(reports[0]);
  test::ScopedAllocationCount count;
  for (std::size_t k = 1; k < reports.size(); ++k) {
    const FeatureTracks& x = a.Update(reports[k]);
    const FeatureTracks& y = b.Update(reports[k]);
    ASSERT_EQ(x.count, y.count);
    for (int i = 0; i < x.count; ++i) {
      const auto& p = x.tracks[static_cast<std::size_t>(i)];
      const auto& q = y.tracks[static_cast<std::size_t>(i)];
      ASSERT_EQ(p.id, q.id);
      ASSERT_EQ(p.distance.value, q.distance.value);
      ASSERT_EQ(p.theta.sigma, q.theta.sigma);
    }
  }
  EXPECT_EQ(count.count(), 0u);
  EXPECT_LE(a.tracks().count, kMaxTracks);
}

}  // namespace
}  // namespace etde
