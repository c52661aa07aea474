// TransformToScs (§4.1 end, §5): every N_p-th point, the X_S window, capacity, invalid points.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "etde/scs_transform.h"

namespace etde {
namespace {

TEST(ScsTransform, MatchesTheDoublePrecisionPoseTransform) {
  Frame f;
  f.width = 37;
  f.height = 23;
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < std::size_t(f.width) * f.height; ++i) {
    f.points.push_back(i % 7 == 3 ? PointXYZI{nan, nan, nan, 0.0f}
                                  : PointXYZI{2.0f + 2.0f * u(rng), u(rng), u(rng), float(i)});
  }
  PipePose pose;
  pose.roll = 0.7;
  pose.pitch = -0.04;
  pose.yaw = 0.05;
  pose.dy = 0.01;
  pose.dz = -0.02;
  for (int skip : {1, 3, 8}) {
    ScsCloud out(f.size());
    TransformToScs(f, pose, skip, 1.0, 3.0, out);
    std::size_t expected = 0;
    for (std::size_t i = 0; i < f.size(); i += skip) {
      const PointXYZI& p = f.points[i];
      if (!p.valid()) continue;
      const Eigen::Vector3d s =
          pose.Rotation() * Eigen::Vector3d(p.x, p.y, p.z) + pose.Translation();
      if (!(s.x() >= 1.0 && s.x() < 3.0)) continue;
      ASSERT_LT(expected, out.size());
      const ScsPoint& q = out[expected++];
      EXPECT_NEAR(q.x, s.x(), 1e-5);
      EXPECT_NEAR(q.y, s.y(), 1e-5);
      EXPECT_NEAR(q.z, s.z(), 1e-5);
      EXPECT_EQ(q.intensity, p.intensity);  // the order and identity of points are kept
    }
    EXPECT_EQ(out.size(), expected) << "skip " << skip;
    EXPECT_EQ(out.dropped(), 0u);
  }
}

TEST(ScsTransform, KeepsEveryNthIndex) {
  Frame f;
  f.width = 50;
  f.height = 1;
  for (int i = 0; i < 50; ++i) f.points.push_back({1.5f, 0.0f, 0.0f, float(i)});
  ScsCloud out(50);
  TransformToScs(f, PipePose{}, 8, 1.0, 2.0, out);
  ASSERT_EQ(out.size(), 7u);  // 0, 8, ..., 48
  for (std::size_t k = 0; k < out.size(); ++k) EXPECT_EQ(out[k].intensity, float(8 * k));
}

TEST(ScsTransform, CountsWhatDoesNotFitAndNeverGrows) {
  Frame f;
  f.width = 100;
  f.height = 1;
  for (int i = 0; i < 100; ++i) f.points.push_back({1.5f, 0.0f, 0.0f, 0.0f});
  ScsCloud out(10);
  TransformToScs(f, PipePose{}, 2, 1.0, 2.0, out);
  EXPECT_EQ(out.size(), 10u);
  EXPECT_EQ(out.capacity(), 10u);
  EXPECT_EQ(out.dropped(), 40u);  // 50 selected, 10 kept
}

}  // namespace
}  // namespace etde
