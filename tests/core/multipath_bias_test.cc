// The pose fit's one-bounce multipath correction (etde/multipath_bias.h) against a brute-force
// integral of the shared kernel (etde/tof_multipath.h; the kernel itself is checked against
// closed forms in tests/sim/multipath_test.cc): the table's predicted range bias, and the fit
// of a straight pipe whose band pixels carry that integral's bias recovering the true radius.
#include "etde/multipath_bias.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <vector>

#include "etde/pose_estimator.h"
#include "etde/scs_transform.h"
#include "etde/tof_multipath.h"
#include "support/pipe_raycast.h"

namespace etde {
namespace {

constexpr double kRadius = 0.24210;  // r_E, Table 4
constexpr double kAlbedo = 0.5;      // the simulator's default wall
constexpr std::array<double, 2> kFrequency{108.3586e6, 90.2989e6};

// The lit wall as one patch per pixel of `camera` (its wall point through the pixel centre,
// the pixel's solid angle): a discretisation unlike the table's (log-spaced rings on the unit
// cylinder), for the camera on the axis of the circular pipe of radius kRadius.
std::vector<WallPatch> PixelPatches(const CameraParams& camera, double max_range_m) {
  const double fx = 0.5 * camera.width / std::tan(0.5 * camera.hfov);
  const double fy = 0.5 * camera.height / std::tan(0.5 * camera.vfov);
  std::vector<WallPatch> out;
  for (int row = 0; row < camera.height; ++row) {
    for (int col = 0; col < camera.width; ++col) {
      const Eigen::Vector3d d = Eigen::Vector3d(1.0, (col + 0.5 - 0.5 * camera.width) / fx,
                                                (row + 0.5 - 0.5 * camera.height) / fy)
                                    .normalized();
      const double lateral = std::hypot(d.y(), d.z());
      if (!(lateral > 0.0)) continue;
      const double t = kRadius / lateral;
      if (t > max_range_m) continue;
      const Eigen::Vector3d p = t * d;
      const Eigen::Vector3d n(0.0, -p.y() / kRadius, -p.z() / kRadius);
      out.push_back({p, n, kAlbedo, std::pow(d.x(), 3) / (fx * fy)});
    }
  }
  return out;
}

// The measured range's error for the wall point along unit ray `d`: direct plus one-bounce
// phasor at both frequencies, each phase wrapped, the pair unwrapped (the camera's ranging).
double BruteForceBias(std::span<const WallPatch> patches, const Eigen::Vector3d& d) {
  const double t = kRadius / std::hypot(d.y(), d.z());
  const Eigen::Vector3d x = t * d;
  const Eigen::Vector3d n(0.0, -x.y() / kRadius, -x.z() / kRadius);
  const std::array<double, 2> kappa{2.0 * std::numbers::pi * kFrequency[0] / kSpeedOfLight,
                                    2.0 * std::numbers::pi * kFrequency[1] / kSpeedOfLight};
  std::array<std::complex<double>, 2> sum{};
  IndirectSum(patches, x, n, kappa, sum);
  const double direct = kAlbedo * (kRadius / t) / (t * t);  // ρ cos ι / t²
  std::array<double, 2> phase{};
  for (int k = 0; k < 2; ++k) {
    const std::complex<double> z =
        std::polar(direct, 2.0 * kappa[k] * t) + kAlbedo * sum[k] * std::polar(1.0, kappa[k] * t);
    const double phi = std::arg(z);
    phase[k] = phi - 2.0 * std::numbers::pi * std::floor(phi / (2.0 * std::numbers::pi));
  }
  return UnwrapRange(kFrequency, phase, 8.3) - t;
}

TEST(MultipathBias, TableAgreesWithBruteForceIntegral) {
  const CameraParams camera;  // 640 × 480, 69° × 51°
  const std::vector<WallPatch> patches = PixelPatches(camera, 40.0 * kRadius);
  StraightPipeMultipathBias table(camera, kAlbedo, kFrequency[0], kFrequency[1]);
  EXPECT_EQ(table.Bias(Eigen::Vector3d(1.0, 0.3, 0.1)), 0.0);  // no radius yet
  table.SetRadius(kRadius);
  // The pose bands' rays (X_C 0.5 and 1.2 m) and a near and a far one, at several azimuths.
  for (double x : {0.42, 0.5, 0.55, 0.75, 1.2, 1.25, 1.9}) {
    for (double azimuth_deg : {0.0, 30.0, 60.0, 90.0, 150.0, 250.0}) {
      const double a = DegToRad(azimuth_deg);
      const Eigen::Vector3d d =
          Eigen::Vector3d(x, kRadius * std::cos(a), kRadius * std::sin(a)).normalized();
      // Only rays inside the 69° × 51° frustum are seen.
      if (std::abs(d.y() / d.x()) > std::tan(DegToRad(34.5)) ||
          std::abs(d.z() / d.x()) > std::tan(DegToRad(25.5)))
        continue;
      const double expected = BruteForceBias(patches, d);
      std::printf("x %.2f m, azimuth %3.0f deg: brute force %.2f mm, table %.2f mm\n", x,
                  azimuth_deg, 1e3 * expected, 1e3 * table.Bias(d));
      EXPECT_GT(expected, 0.005) << x << " m, " << azimuth_deg << "°";  // the effect is real
      EXPECT_NEAR(table.Bias(3.0 * d), expected, 0.25e-3) << x << " m, " << azimuth_deg << "°";
    }
  }
}

// A straight circular pipe, camera on its axis: every pixel at its exact range, those near
// the pose bands (X_C 0.45–0.6 m) and from 1.1 m to the ETDE band's end (2.0 m) lengthened by
// the brute-force bias. 160 × 120 pixels with the default fields of view keep the integral short.
Frame RenderBiasedFrame(const CameraParams& camera) {
  PipePose truth;
  truth.d_max = truth.d_min = 2.0 * kRadius;
  Frame frame;
  test::RenderStraightPipe(camera, truth, {}, 1, frame);
  const std::vector<WallPatch> patches = PixelPatches(camera, 40.0 * kRadius);
  for (PointXYZI& p : frame.points) {
    if (!p.valid()) continue;
    const bool in_band = (p.x > 0.45f && p.x < 0.6f) || (p.x > 1.1f && p.x < 2.05f);
    if (!in_band) continue;
    const Eigen::Vector3d v(p.x, p.y, p.z);
    const double t = v.norm();
    const double scale = (t + BruteForceBias(patches, v / t)) / t;
    p = {static_cast<float>(p.x * scale), static_cast<float>(p.y * scale),
         static_cast<float>(p.z * scale), p.intensity};
  }
  return frame;
}

CameraParams SmallCamera() {
  CameraParams camera;
  camera.width = 160;
  camera.height = 120;
  return camera;
}

// Rendered once for the tests below (the integral is most of their time).
const Frame& BiasedFrame() {
  static const Frame frame = RenderBiasedFrame(SmallCamera());
  return frame;
}

TEST(MultipathBias, CorrectedFitRecoversTheRadius) {
  Params params;
  params.camera = SmallCamera();
  params.point_skip = 1;
  const Frame& frame = BiasedFrame();

  PipePoseEstimator plain(params);
  const PoseResult& biased = plain.Estimate(frame);
  ASSERT_TRUE(biased.ok()) << ToString(biased.status);
  const double biased_error = 0.5 * (biased.pose.d_max + biased.pose.d_min) - 2.0 * kRadius;
  EXPECT_GT(biased_error, 0.010);  // uncorrected: the diameter is centimetres too large
  std::printf("diameter error uncorrected %+.2f mm\n", 1e3 * biased_error);

  params.pose.multipath_albedo = kAlbedo;
  PipePoseEstimator corrected(params);
  for (int k = 0; k < 3; ++k) {  // the cold start, then the warm steady state
    const PoseResult& r = corrected.Estimate(frame);
    ASSERT_TRUE(r.ok()) << ToString(r.status);
    const double error = 0.5 * (r.pose.d_max + r.pose.d_min) - 2.0 * kRadius;
    std::printf("diameter error corrected, frame %d: %+.3f mm\n", k, 1e3 * error);
    EXPECT_NEAR(error, 0.0, 1e-3) << "frame " << k;
    EXPECT_NEAR(r.pose.dy, 0.0, 1e-3);
    EXPECT_NEAR(r.pose.dz, 0.0, 1e-3);
  }
}

// The ETDE band's points (TransformToScs) with the same correction lie on the true wall.
TEST(MultipathBias, CorrectedScsPointsLieOnTheWall) {
  Params params;
  params.camera = SmallCamera();
  const Frame& frame = BiasedFrame();
  PipePose pose;
  pose.d_max = pose.d_min = 2.0 * kRadius;
  StraightPipeMultipathBias table(params.camera, kAlbedo, kFrequency[0], kFrequency[1]);
  table.FollowRadius(kRadius);
  ScsCloud cloud(frame.size());
  const auto median_offset = [&](const StraightPipeMultipathBias* multipath) {
    TransformToScs(frame, pose, 1, 1.2, 2.0, cloud, multipath);
    std::vector<double> offset;
    for (const ScsPoint& p : cloud) offset.push_back(std::hypot(p.y, p.z) - kRadius);
    std::nth_element(offset.begin(), offset.begin() + offset.size() / 2, offset.end());
    return offset[offset.size() / 2];
  };
  const double plain = median_offset(nullptr);
  const double corrected = median_offset(&table);
  std::printf("ETDE band radial offset: uncorrected %+.2f mm, corrected %+.3f mm\n", 1e3 * plain,
              1e3 * corrected);
  EXPECT_GT(plain, 0.005);
  EXPECT_NEAR(corrected, 0.0, 0.5e-3);
}

}  // namespace
}  // namespace etde
