// ToF physics against the configured parameters: depth-noise σ, intensity model, invalid
// returns, dropouts, multipath bias, flying pixels, the rope occluder.
#include <gtest/gtest.h>

#include <cmath>

#include "etde/sim/pipeline_geometry.h"
#include "etde/sim/simulator.h"
#include "sim_test_util.h"

namespace etde::sim {
namespace {

using testing::NoWobble;
using testing::PhysicsOff;

// Frames of a long straight with the camera centred (no wobble): the exact range of each
// pixel is the closed-form circle exit, and its amplitude albedo·cos(incidence)/range².
struct StraightRig {
  Scenario scenario;
  explicit StraightRig() {
    // Long enough that even the pixels nearest the optical axis hit the wall (≈ 110 m ahead).
    scenario.segments = {Segment::Straight(500.0)};
    PhysicsOff(scenario);
    NoWobble(scenario);
  }
};

struct Expected {
  double range;
  double amplitude;
};

Expected ExactPixel(const Simulator& sim, double station, std::uint32_t row, std::uint32_t col) {
  const Simulator::WorldPose pose = sim.CameraPoseAt(station);
  const Eigen::Vector3d d = pose.rotation * sim.PixelRay(row, col);
  const double t = testing::CircleExit(pose.position, d, 0.2421);
  const Eigen::Vector3d p = pose.position + t * d;
  const Eigen::Vector3d normal(0.0, p.y(), p.z());
  const double cos_inc = std::abs(d.dot(normal)) / normal.norm();
  return {t, sim.scenario().pipe.reflectivity * cos_inc / (t * t)};
}

TEST(Noise, DepthSigmaMatchesTheAmplitudeModel) {
  StraightRig rig;
  PhysicsSpec& p = rig.scenario.physics;
  p.depth_noise = true;
  p.depth_sigma_unit_m = 0.0005;
  p.depth_sigma_floor_m = 0.0005;
  p.depth_sigma_max_m = 0.1;
  p.depth_noise_scale = 2.0;
  const CameraParams camera = testing::SmallCamera(320, 240);
  const Simulator sim(rig.scenario, camera, 11);
  // z-scores (measured − exact) / σ_expected over every pixel: std 1, mean 0.
  double sum = 0.0;
  double sum2 = 0.0;
  long n = 0;
  double floor_sum2 = 0.0;
  long floor_n = 0;
  Frame f;
  FrameTruth truth;
  for (std::uint64_t k = 0; k < 3; ++k) {
    sim.Render(5.0, k, f, truth);
    for (std::uint32_t row = 0; row < f.height; ++row) {
      for (std::uint32_t col = 0; col < f.width; ++col) {
        const PointXYZI& q = f.at(row, col);
        ASSERT_TRUE(q.valid());
        const Expected e = ExactPixel(sim, 5.0, row, col);
        const double sigma =
            2.0 * std::clamp(0.0005 / e.amplitude, 0.0005, 0.1);  // configured model
        const double z = (Eigen::Vector3d(q.x, q.y, q.z).norm() - e.range) / sigma;
        sum += z;
        sum2 += z * z;
        ++n;
        if (0.0005 / e.amplitude < 0.0005) {  // near walls: at the floor
          floor_sum2 += z * z;
          ++floor_n;
        }
      }
    }
  }
  const double mean = sum / n;
  const double std_dev = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(std_dev, 1.0, 0.02);
  ASSERT_GT(floor_n, 1000);
  EXPECT_NEAR(std::sqrt(floor_sum2 / floor_n), 1.0, 0.03);
}

TEST(Noise, IntensityFollowsCosOverRangeSquared) {
  StraightRig rig;
  rig.scenario.physics.intensity_gain = 1000.0;
  const Simulator sim(rig.scenario, testing::SmallCamera(), 2);
  Frame f;
  FrameTruth truth;
  sim.Render(3.0, 0, f, truth);
  for (std::uint32_t row = 0; row < f.height; row += 9) {
    for (std::uint32_t col = 0; col < f.width; col += 9) {
      const Expected e = ExactPixel(sim, 3.0, row, col);
      EXPECT_NEAR(f.at(row, col).intensity, 1000.0 * e.amplitude, 1e-3 * 1000.0 * e.amplitude);
    }
  }
  // With noise: relative spread as configured.
  rig.scenario.physics.intensity_noise = true;
  rig.scenario.physics.intensity_noise_rel = 0.05;
  const Simulator noisy(rig.scenario, testing::SmallCamera(), 2);
  noisy.Render(3.0, 0, f, truth);
  double sum2 = 0.0;
  long n = 0;
  for (std::uint32_t row = 0; row < f.height; ++row) {
    for (std::uint32_t col = 0; col < f.width; ++col) {
      const double rel =
          f.at(row, col).intensity / (1000.0 * ExactPixel(noisy, 3.0, row, col).amplitude) - 1.0;
      sum2 += rel * rel;
      ++n;
    }
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.05, 0.05 * 0.03);
}

TEST(Noise, InvalidReturnsBeyondRangeGrazingAndWeak) {
  StraightRig rig;
  PhysicsSpec& p = rig.scenario.physics;
  p.invalid_returns = true;
  p.max_incidence = DegToRad(85.0);
  p.min_amplitude = 0.0;
  CameraParams camera = testing::SmallCamera();
  camera.max_range_m = 2.0;
  const Simulator sim(rig.scenario, camera, 2);
  Frame f;
  FrameTruth truth;
  sim.Render(3.0, 0, f, truth);
  int checked = 0;
  for (std::uint32_t row = 0; row < f.height; ++row) {
    for (std::uint32_t col = 0; col < f.width; ++col) {
      const Expected e = ExactPixel(sim, 3.0, row, col);
      const Simulator::WorldPose pose = sim.CameraPoseAt(3.0);
      const Eigen::Vector3d d = pose.rotation * sim.PixelRay(row, col);
      const Eigen::Vector3d hit = pose.position + e.range * d;
      const double cos_inc = std::abs(d.dot(Eigen::Vector3d(0, hit.y(), hit.z()).normalized()));
      const bool expect_valid = e.range <= 2.0 && cos_inc >= std::cos(DegToRad(85.0));
      EXPECT_EQ(f.at(row, col).valid(), expect_valid) << row << "," << col;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 160 * 120);
  // Weak returns: a threshold above the centre pixels' amplitude drops them.
  p.max_incidence = DegToRad(90.0);
  p.min_amplitude = 0.01;
  camera.max_range_m = 8.3;
  const Simulator weak(rig.scenario, camera, 2);
  weak.Render(3.0, 0, f, truth);
  for (std::uint32_t row = 0; row < f.height; row += 3) {
    for (std::uint32_t col = 0; col < f.width; col += 3) {
      const Expected e = ExactPixel(weak, 3.0, row, col);
      if (e.range > 8.3) continue;
      EXPECT_EQ(f.at(row, col).valid(), e.amplitude >= 0.01);
    }
  }
}

TEST(Noise, DropoutRate) {
  StraightRig rig;
  rig.scenario.physics.dropouts = true;
  rig.scenario.physics.dropout_probability = 0.05;
  const Simulator sim(rig.scenario, testing::SmallCamera(320, 240), 4);
  Frame f;
  FrameTruth truth;
  sim.Render(3.0, 0, f, truth);
  long invalid = 0;
  for (const PointXYZI& p : f.points) invalid += p.valid() ? 0 : 1;
  const double n = static_cast<double>(f.points.size());
  const double rate = invalid / n;
  EXPECT_NEAR(rate, 0.05, 4.0 * std::sqrt(0.05 * 0.95 / n));  // 4σ binomial
}

TEST(Noise, MultipathBiasOnTheElbowExtrados) {
  Scenario s;
  s.segments = {Segment::Straight(3.0), Segment::Elbow(0.762, DegToRad(90), 0.0),
                Segment::Straight(4.0)};
  PhysicsOff(s);
  NoWobble(s);
  const CameraParams camera = testing::SmallCamera();
  const Simulator clean(s, camera, 4);
  s.physics.multipath = true;
  s.physics.multipath_bias_m = 0.04;
  const Simulator biased(s, camera, 4);
  Frame a;
  Frame b;
  FrameTruth truth;
  clean.Render(1.8, 0, a, truth);
  biased.Render(1.8, 0, b, truth);
  const PlacedSegment& elbow = clean.geometry().segments()[1];
  const Simulator::WorldPose pose = clean.CameraPoseAt(1.8);
  int concave = 0;
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const PointXYZI& p = a.points[i];
    if (!p.valid()) continue;
    const Eigen::Vector3d c(p.x, p.y, p.z);
    const Eigen::Vector3d local =
        elbow.local_axes.transpose() * (pose.position + pose.rotation * c - elbow.local_origin);
    const double alpha = std::atan2(local.y(), local.x());
    double expected_bias = 0.0;
    if (alpha > 1e-4 && alpha < DegToRad(90) - 1e-4) {
      const double cos_psi = (std::hypot(local.x(), local.y()) - 0.762) / 0.2421;
      expected_bias = 0.04 * std::clamp(cos_psi, 0.0, 1.0);  // the documented model
    }
    const double bias =
        Eigen::Vector3d(b.points[i].x, b.points[i].y, b.points[i].z).norm() - c.norm();
    EXPECT_NEAR(bias, expected_bias, 1e-5);
    if (expected_bias > 0.02) ++concave;
  }
  EXPECT_GT(concave, 200);
}

TEST(Noise, FlyingPixelsLieBetweenTheEdgeDepths) {
  Scenario s;
  s.segments = {Segment::Straight(2.0), Segment::Tee(0.2421, 0.0), Segment::Straight(4.0)};
  PhysicsOff(s);
  NoWobble(s);
  const CameraParams camera = testing::SmallCamera();
  const Simulator clean(s, camera, 4);
  s.physics.flying_pixels = true;
  s.physics.flying_probability = 1.0;
  s.physics.flying_edge_m = 0.05;
  const Simulator flying(s, camera, 4);
  Frame a;
  Frame b;
  FrameTruth truth;
  clean.Render(1.0, 0, a, truth);
  flying.Render(1.0, 0, b, truth);
  const auto range = [](const PointXYZI& p) { return Eigen::Vector3d(p.x, p.y, p.z).norm(); };
  int mixed = 0;
  for (std::uint32_t row = 1; row + 1 < a.height; ++row) {
    for (std::uint32_t col = 1; col + 1 < a.width; ++col) {
      const std::size_t i = row * a.width + col;
      if (!a.points[i].valid()) {  // no return (down the run, out of the pipeline)
        EXPECT_FALSE(b.points[i].valid());
        continue;
      }
      const double r = range(a.points[i]);
      double lo = r;
      double hi = r;
      for (std::size_t k : {i - 1, i + 1, i - a.width, i + a.width}) {
        if (!a.points[k].valid()) continue;  // no light from there to mix
        lo = std::min(lo, range(a.points[k]));
        hi = std::max(hi, range(a.points[k]));
      }
      const double rb = range(b.points[i]);
      EXPECT_GE(rb, lo - 1e-5);
      EXPECT_LE(rb, hi + 1e-5);
      if (hi - lo > 0.05) {
        ++mixed;
      } else {
        EXPECT_NEAR(rb, r, 1e-5);  // away from edges nothing changes
      }
    }
  }
  EXPECT_GT(mixed, 20);  // the tee opening's rim is a depth edge
}

TEST(Noise, RopeOccluderIsNearAndBright) {
  StraightRig rig;
  rig.scenario.physics.rope = true;
  const Simulator sim(rig.scenario, testing::SmallCamera(), 4);
  Frame f;
  FrameTruth truth;
  sim.Render(3.0, 0, f, truth);
  int rope = 0;
  double wall_max = 0.0;
  double rope_sum = 0.0;
  for (std::uint32_t row = 0; row < f.height; ++row) {
    for (std::uint32_t col = 0; col < f.width; ++col) {
      const PointXYZI& q = f.at(row, col);
      const Expected e = ExactPixel(sim, 3.0, row, col);
      const double r = Eigen::Vector3d(q.x, q.y, q.z).norm();
      if (r < e.range - 1e-4) {
        ++rope;
        rope_sum += q.intensity;
      } else if (e.range > 1.0) {
        wall_max = std::max(wall_max, static_cast<double>(q.intensity));
      }
    }
  }
  EXPECT_GT(rope, 20);
  EXPECT_GT(rope_sum / rope, wall_max);  // the paper's Fig. 27: very high intensity outliers
}

}  // namespace
}  // namespace etde::sim
