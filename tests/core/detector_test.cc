// §4.2 annulus detector: annulus boundaries, the N_p-scaled threshold, decisions exactly at the
// thresholds, and no false detection on a noisy oval straight pipe.
#include <gtest/gtest.h>

#include <limits>

#include "etde/annulus_detector.h"
#include "etde/elbow_estimator.h"
#include "etde/partition.h"
#include "etde/tee_estimator.h"
#include "support/feature_clouds.h"
#include "support/pipe_raycast.h"

namespace etde {
namespace {

TEST(AnnulusOf, Boundaries) {
  DetectionParams d;  // margin 20 mm, δ_r 20 mm, 5 + 5 annuli
  const double m = d.wall_margin_m, w = d.annulus_width_m, eps = 1e-9;
  EXPECT_EQ(AnnulusOf(0.0, d), 0);
  EXPECT_EQ(AnnulusOf(-m, d), 0);  // the margin is the pipe
  EXPECT_EQ(AnnulusOf(m, d), 0);
  EXPECT_EQ(AnnulusOf(-m - eps, d), -1);
  EXPECT_EQ(AnnulusOf(m + eps, d), 1);
  EXPECT_EQ(AnnulusOf(-m - w + eps, d), -1);
  EXPECT_EQ(AnnulusOf(-m - w - eps, d), -2);
  EXPECT_EQ(AnnulusOf(m + 3 * w - eps, d), 3);
  EXPECT_EQ(AnnulusOf(m + 5 * w - eps, d), 5);
  EXPECT_EQ(AnnulusOf(m + 5 * w + eps, d), 0);  // beyond the last annulus
  EXPECT_EQ(AnnulusOf(-m - 5 * w - eps, d), 0);
}

// Points far off the wall (a corrupt work item; tests/fuzz/regressions/dds_sample) are in no
// annulus: the annulus index once overflowed int and counted into memory far outside the
// counters.
TEST(AnnulusOf, FarOffTheWallIsInNoAnnulus) {
  DetectionParams d;
  for (double offset : {1e10, 3.3e20, 1e300, std::numeric_limits<double>::infinity(),
                        std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_EQ(AnnulusOf(offset, d), 0) << offset;
    EXPECT_EQ(AnnulusOf(-offset, d), 0) << -offset;
  }
}

TEST(AnnulusThreshold, ScalesWithPointSkipping) {
  DetectionParams d;
  d.min_points_per_annulus = 64;
  EXPECT_EQ(AnnulusThreshold(d, 1), 64);
  EXPECT_EQ(AnnulusThreshold(d, 8), 8);
  d.min_points_per_annulus = 65;
  EXPECT_EQ(AnnulusThreshold(d, 8), 9);  // rounded up
  d.min_points_per_annulus = 3;
  EXPECT_EQ(AnnulusThreshold(d, 8), 1);  // never below one point
}

// A cloud with `counts[k]` points in inner (sign < 0) or outer annulus k+1 of a circular wall.
ScsCloud AnnulusCloud(const DetectionParams& d, double r, int sign,
                      const std::vector<int>& counts) {
  ScsCloud cloud(1024);
  for (std::size_t k = 0; k < counts.size(); ++k) {
    const double offset =
        sign * (d.wall_margin_m + (static_cast<double>(k) + 0.5) * d.annulus_width_m);
    for (int i = 0; i < counts[k]; ++i) {
      const double a = 0.1 * i;
      cloud.Push({1.5f, static_cast<float>((r + offset) * std::cos(a)),
                  static_cast<float>((r + offset) * std::sin(a)), 1.0f});
    }
  }
  return cloud;
}

TEST(AnnulusDetector, DecisionsAtTheThresholds) {
  DetectionParams d;
  d.min_points_per_annulus = 64;  // 64 points at N_p = 1 → 8 at N_p = 8
  d.min_inner_annuli = 2;
  d.min_outer_annuli = 2;
  const int np = 8;
  const double r = 0.24;
  const EllipticWall wall(test::CircularSection(r));
  AnnulusDetector det(d, np);
  ASSERT_EQ(det.threshold(), 8);

  det.Count(AnnulusCloud(d, r, -1, {8, 8, 0, 0, 0}), wall);  // two annuli exactly at threshold
  EXPECT_EQ(det.Coverage().inner_occupied, 2);
  EXPECT_TRUE(det.ElbowDetected());
  EXPECT_FALSE(det.TeeDetected());

  det.Count(AnnulusCloud(d, r, -1, {8, 7, 0, 0, 0}), wall);  // one point short in one annulus
  EXPECT_EQ(det.Coverage().inner_occupied, 1);
  EXPECT_FALSE(det.ElbowDetected());

  det.Count(AnnulusCloud(d, r, -1, {7, 0, 7, 0, 7}), wall);  // many points, no annulus full
  EXPECT_EQ(det.Coverage().inner_occupied, 0);
  EXPECT_FALSE(det.ElbowDetected());

  det.Count(AnnulusCloud(d, r, +1, {0, 8, 0, 0, 8}), wall);  // outer: tee at threshold
  EXPECT_EQ(det.Coverage().outer_occupied, 2);
  EXPECT_TRUE(det.TeeDetected());
  EXPECT_FALSE(det.ElbowDetected());

  det.Count(AnnulusCloud(d, r, +1, {0, 8, 0, 0, 7}), wall);
  EXPECT_FALSE(det.TeeDetected());
}

TEST(AnnulusDetector, ElbowHasPriorityInTheReport) {
  ElbowEstimate elbow;
  TeeEstimate tee;
  elbow.detected = true;
  tee.detected = true;
  EXPECT_EQ(Classify(&elbow, &tee), PipeType::kElbow);
  elbow.detected = false;
  EXPECT_EQ(Classify(&elbow, &tee), PipeType::kTee);
  tee.detected = false;
  EXPECT_EQ(Classify(&elbow, &tee), PipeType::kStraight);
}

TEST(EllipticWall, MatchesPipeSectionWallRadius) {
  const PipeSection s{0.50, 0.46, DegToRad(35.0)};
  const EllipticWall wall(s);
  for (int k = -18; k <= 18; ++k) {
    const double theta = DegToRad(10.0 * k);
    const double rho = 0.3;
    const double y = rho * std::cos(theta), z = rho * std::sin(theta);
    EXPECT_NEAR(wall.Radius(y, z), s.WallRadius(theta), 1e-12);
    EXPECT_NEAR(wall.RadialOffset(y, z), rho - s.WallRadius(theta), 1e-12);
  }
}

TEST(AnnulusDetector, NoisyOvalStraightPipeGivesNoDetection) {
  // Range noise 1 mm + 3 mm·ρ² (13 mm at 2 m), 0.5 % flying pixels, 2 % dropouts, an oval
  // pipe (D 490/470 mm) and a tilted, offset camera, judged with the true pose: neither an
  // elbow nor a tee, at N_p = 1 and 8, over several frames.
  PipePose pose;
  pose.d_max = 0.49;
  pose.d_min = 0.47;
  pose.ovality_angle = DegToRad(30.0);
  pose.roll = DegToRad(20.0);
  pose.pitch = DegToRad(2.0);
  pose.yaw = DegToRad(-1.5);
  pose.dy = 0.02;
  pose.dz = -0.015;
  PoseResult result;
  result.status = PoseStatus::kOk;
  result.pose = pose;
  for (int np : {1, 8}) {
    Params p;
    p.point_skip = np;
    EtdePartitioner partitioner(p);
    ElbowWorkItem elbow;
    TeeWorkItem tee;
    partitioner.ReserveWorkItems(elbow, tee);
    ElbowEstimator ede(p);
    TeeEstimator tde(p);
    Frame frame;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      test::RenderStraightPipe(p.camera, pose, test::RaycastNoise::Default(), seed, frame);
      partitioner.Partition(frame, result, elbow, tee);
      ASSERT_GT(elbow.points.size(), 100u);
      const ElbowEstimate& e = ede.Process(elbow);
      const TeeEstimate& t = tde.Process(tee);
      EXPECT_FALSE(e.detected) << "N_p " << np << " seed " << seed << " inner annuli "
                               << e.coverage.inner_occupied;
      EXPECT_FALSE(t.detected) << "N_p " << np << " seed " << seed << " outer annuli "
                               << t.coverage.outer_occupied;
    }
  }
}

}  // namespace
}  // namespace etde
