// Ray–surface geometry against closed forms: straight circular and elliptic pipes, torus
// elbows (hits satisfy the torus equation; the first root is found), tees (hits lie on the
// main or branch cylinder, or the branch cap).
#include <gtest/gtest.h>

#include <cmath>

#include "etde/sim/pipeline_geometry.h"
#include "etde/sim/ray_surface.h"
#include "etde/sim/rng.h"
#include "etde/sim/simulator.h"
#include "sim_test_util.h"

namespace etde::sim {
namespace {

using testing::NoWobble;
using testing::PhysicsOff;
using testing::SmallCamera;

struct WorldPoint {
  Eigen::Vector3d p;
  Eigen::Vector3d ray;  // unit, world
  double range;
};

// Valid points of a rendered frame, back in the world frame.
std::vector<WorldPoint> WorldPoints(const Simulator& sim, const Frame& f, double station) {
  const Simulator::WorldPose pose = sim.CameraPoseAt(station);
  std::vector<WorldPoint> out;
  for (std::uint32_t row = 0; row < f.height; ++row) {
    for (std::uint32_t col = 0; col < f.width; ++col) {
      const PointXYZI& q = f.at(row, col);
      if (!q.valid()) continue;
      const Eigen::Vector3d c(q.x, q.y, q.z);
      out.push_back(
          {pose.position + pose.rotation * c, pose.rotation * sim.PixelRay(row, col), c.norm()});
    }
  }
  return out;
}

TEST(StraightPipe, CircularHitRangesMatchClosedForm) {
  Scenario s;
  s.segments = {Segment::Straight(50.0)};
  PhysicsOff(s);
  s.trajectory.dy_offset_m = 0.03;
  s.trajectory.dz_offset_m = -0.02;
  s.trajectory.roll = DegToRad(37.0);
  const Simulator sim(s, SmallCamera(), 1);
  for (double station : {1.0, 7.3, 20.0}) {
    Frame f;
    FrameTruth truth;
    sim.Render(station, 0, f, truth);
    const Simulator::WorldPose pose = sim.CameraPoseAt(station);
    int checked = 0;
    for (std::uint32_t row = 0; row < f.height; row += 7) {
      for (std::uint32_t col = 0; col < f.width; col += 5) {
        const PointXYZI& q = f.at(row, col);
        ASSERT_TRUE(q.valid()) << row << "," << col;
        const Eigen::Vector3d d = pose.rotation * sim.PixelRay(row, col);
        const double expected = testing::CircleExit(pose.position, d, 0.2421);
        EXPECT_NEAR(Eigen::Vector3d(q.x, q.y, q.z).norm(), expected, 2e-6 * expected);
        ++checked;
      }
    }
    EXPECT_GT(checked, 400);
  }
}

TEST(StraightPipe, EllipticHitRangesMatchClosedForm) {
  Scenario s;
  s.segments = {Segment::Straight(50.0)};
  s.pipe.d_max_m = 0.50;
  s.pipe.d_min_m = 0.46;
  s.pipe.ovality_angle = DegToRad(30.0);
  PhysicsOff(s);
  s.trajectory.dy_offset_m = -0.04;
  s.trajectory.dz_offset_m = 0.01;
  const Simulator sim(s, SmallCamera(), 1);
  const double station = 3.0;
  Frame f;
  FrameTruth truth;
  sim.Render(station, 0, f, truth);
  const double a = 0.25;
  const double b = 0.23;
  const double c = std::cos(DegToRad(30.0));
  const double sn = std::sin(DegToRad(30.0));
  for (const WorldPoint& w : WorldPoints(sim, f, station)) {
    // Independent check: the hit lies on u²/a² + w²/b² = 1 and on the ray.
    const double u = c * w.p.y() + sn * w.p.z();
    const double v = -sn * w.p.y() + c * w.p.z();
    EXPECT_NEAR(u * u / (a * a) + v * v / (b * b), 1.0, 1e-6);
  }
  // And the range of the pixel on the optical axis solves the quadratic along the ray.
  const Simulator::WorldPose pose = sim.CameraPoseAt(station);
  const std::uint32_t row = f.height / 4;
  const std::uint32_t col = f.width / 3;
  const Eigen::Vector3d d = pose.rotation * sim.PixelRay(row, col);
  const Eigen::Vector3d o = pose.position;
  const auto uf = [&](const Eigen::Vector3d& x) { return c * x.y() + sn * x.z(); };
  const auto vf = [&](const Eigen::Vector3d& x) { return -sn * x.y() + c * x.z(); };
  const double qa = std::pow(uf(d) / a, 2) + std::pow(vf(d) / b, 2);
  const double qb = 2.0 * (uf(o) * uf(d) / (a * a) + vf(o) * vf(d) / (b * b));
  const double qc = std::pow(uf(o) / a, 2) + std::pow(vf(o) / b, 2) - 1.0;
  const double expected = (-qb + std::sqrt(qb * qb - 4.0 * qa * qc)) / (2.0 * qa);
  const PointXYZI& q = f.at(row, col);
  EXPECT_NEAR(Eigen::Vector3d(q.x, q.y, q.z).norm(), expected, 1e-6);
  // Truth carries the ellipse.
  EXPECT_DOUBLE_EQ(truth.pose.d_max, 0.50);
  EXPECT_DOUBLE_EQ(truth.pose.d_min, 0.46);
}

TEST(Torus, ExitTorusFindsTheFirstRootOfTheQuartic) {
  // Brute force: march the implicit function finely and compare with the solver.
  Rng rng(5, 6);
  const double big_r = 0.762;
  const double r = 0.2421;
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    const double alpha = rng.Uniform() * 1.5;
    const double rr = 0.2 * std::sqrt(rng.Uniform());
    const double beta = rng.Uniform() * 6.283;
    const Eigen::Vector3d radial(std::cos(alpha), std::sin(alpha), 0.0);
    const Eigen::Vector3d o =
        big_r * radial + rr * (std::cos(beta) * radial + std::sin(beta) * Eigen::Vector3d::UnitZ());
    const Eigen::Vector3d d =
        Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
    const double t = ExitTorus(big_r, r, o, d, 5.0);
    double t_brute = kNoHit;
    for (double tt = 0.0; tt <= 5.0; tt += 1e-4) {
      if (TorusImplicit(big_r, r, o + tt * d) >= 0.0) {
        t_brute = tt;
        break;
      }
    }
    ASSERT_NE(t_brute, kNoHit);
    ASSERT_NE(t, kNoHit);
    EXPECT_NEAR(t, t_brute, 1.1e-4) << i;
    EXPECT_LT(std::abs(TorusSurfaceDistance(big_r, r, o + t * d)), 1e-6);
    ++hits;
  }
  EXPECT_EQ(hits, 2000);
}

struct ElbowCase {
  double bend_radius;
  double angle_deg;
  double direction_deg;
  double station_offset;  // camera station relative to S_E
};

class ElbowHits : public ::testing::TestWithParam<ElbowCase> {};

TEST_P(ElbowHits, PointsOnTheElbowSatisfyTheTorusEquation) {
  const ElbowCase c = GetParam();
  Scenario s;
  s.segments = {Segment::Straight(3.0),
                Segment::Elbow(c.bend_radius, DegToRad(c.angle_deg), DegToRad(c.direction_deg)),
                Segment::Straight(5.0)};
  PhysicsOff(s);
  s.trajectory.roll = DegToRad(20.0);
  const Simulator sim(s, SmallCamera(), 3);
  const double station = 3.0 + c.station_offset;
  Frame f;
  FrameTruth truth;
  sim.Render(station, 0, f, truth);
  const PlacedSegment& elbow = sim.geometry().segments()[1];
  const double phi = DegToRad(c.angle_deg);
  int on_elbow = 0;
  for (const WorldPoint& w : WorldPoints(sim, f, station)) {
    const Eigen::Vector3d local = elbow.local_axes.transpose() * (w.p - elbow.local_origin);
    const double alpha = std::atan2(local.y(), local.x());
    if (alpha < 1e-3 || alpha > phi - 1e-3) continue;  // not on the elbow piece
    EXPECT_LT(std::abs(TorusSurfaceDistance(c.bend_radius, 0.2421, local)), 1e-6);
    ++on_elbow;
  }
  EXPECT_GT(on_elbow, 500);
}

INSTANTIATE_TEST_SUITE_P(Bends, ElbowHits,
                         ::testing::Values(ElbowCase{0.762, 90, 0, -1.3},
                                           ElbowCase{0.508, 90, 90, -1.0},
                                           ElbowCase{1.524, 45, -135, -0.8},
                                           ElbowCase{2.540, 90, 180, -0.5},
                                           ElbowCase{0.762, 90, -90, 0.6}));

TEST(Tee, HitsLieOnTheMainOrTheBranchCylinder) {
  for (double direction_deg : {0.0, 90.0, -150.0}) {
    for (double r_b : {0.2421, 0.15}) {
      for (TeeType type : {TeeType::kSmooth, TeeType::kShaft}) {
        Scenario s;
        s.segments = {Segment::Straight(3.0), Segment::Tee(r_b, DegToRad(direction_deg), type),
                      Segment::Straight(5.0)};
        PhysicsOff(s);
        const Simulator sim(s, SmallCamera(), 3);
        const double station = 3.0 + 0.381 - r_b - 1.2;
        Frame f;
        FrameTruth truth;
        sim.Render(station, 0, f, truth);
        const PlacedSegment& tee = sim.geometry().segments()[1];
        int main_hits = 0;
        int branch_hits = 0;
        for (const WorldPoint& w : WorldPoints(sim, f, station)) {
          const Eigen::Vector3d local = tee.local_axes.transpose() * (w.p - tee.local_origin);
          if (local.x() < 0.0 || local.x() > tee.length) continue;
          const double main_r = std::hypot(local.y(), local.z());
          const Eigen::Vector3d v = local - tee.branch_base;
          const double along = v.dot(tee.branch_axis);
          const double branch_r = (v - along * tee.branch_axis).norm();
          const bool on_main = std::abs(main_r - 0.2421) < 1e-6;
          const bool on_branch = std::abs(branch_r - r_b) < 1e-6 && main_r >= 0.2421 - 1e-6;
          const bool on_cap =
              std::abs(along - tee.spec.branch_length_m) < 1e-6 && branch_r <= r_b + 1e-6;
          EXPECT_TRUE(on_main || on_branch || on_cap)
              << "main_r " << main_r << " branch_r " << branch_r << " along " << along;
          if (on_main) {
            // Not inside the opening.
            EXPECT_FALSE(along > 0.0 && branch_r < r_b - 1e-6);
            ++main_hits;
          } else {
            ++branch_hits;
          }
        }
        EXPECT_GT(main_hits, 100);
        EXPECT_GT(branch_hits, 20) << "direction " << direction_deg << " r_B " << r_b;
      }
    }
  }
}

TEST(Tee, RaysBeyondTheTeeContinueIntoTheRun) {
  // Looking straight down the run, the far straight's wall is hit beyond the tee.
  Scenario s;
  s.segments = {Segment::Straight(2.0), Segment::Tee(0.2421, 0.0), Segment::Straight(30.0)};
  PhysicsOff(s);
  NoWobble(s);
  const Simulator sim(s, SmallCamera(), 3);
  Frame f;
  FrameTruth truth;
  sim.Render(1.0, 0, f, truth);
  const Simulator::WorldPose pose = sim.CameraPoseAt(1.0);
  // A pixel looking up-left (away from the branch at +Y) at a shallow angle.
  const std::uint32_t row = f.height / 2 - 6;
  const std::uint32_t col = f.width / 2 - 6;
  const Eigen::Vector3d d = pose.rotation * sim.PixelRay(row, col);
  const double expected = testing::CircleExit(pose.position, d, 0.2421);
  ASSERT_GT(pose.position.x() + expected * d.x(), 2.762);  // beyond the tee piece
  const PointXYZI& q = f.at(row, col);
  EXPECT_NEAR(Eigen::Vector3d(q.x, q.y, q.z).norm(), expected, 1e-6);
}

}  // namespace
}  // namespace etde::sim
