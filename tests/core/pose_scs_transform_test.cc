// TransformToScs (§4.1 end, §5): the point-skipping lattice, the X_S window, capacity, invalid
// points.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "etde/point_skip.h"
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
  // N_p and the lattice it means on an organized frame: every a-th row × every b-th column.
  struct Lattice {
    int skip, a, b;
  };
  for (const Lattice& lattice : {Lattice{1, 1, 1}, Lattice{3, 3, 1}, Lattice{8, 4, 2}}) {
    const int skip = lattice.skip;
    ScsCloud out(f.size());
    TransformToScs(f, pose, skip, 1.0, 3.0, out);
    std::size_t expected = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      if ((i / f.width) % lattice.a != 0 || (i % f.width) % lattice.b != 0) continue;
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

TEST(PointSkip, OneInNpOnABalancedLattice) {
  for (int np = 1; np <= 64; ++np) {
    const PointSkipPattern p = MakePointSkipPattern(np, 640, 480);
    const int a = int(p.row_stride), b = int(p.col_stride);
    EXPECT_EQ(a * b, np) << "N_p " << np;  // uniform one-in-N_p
    EXPECT_GE(a, b) << "N_p " << np;
    // As balanced as possible: no factor pair of N_p has its smaller factor closer to √N_p.
    for (int d = b + 1; d * d <= np; ++d) EXPECT_NE(np % d, 0) << "N_p " << np << ", " << d;
  }
  EXPECT_EQ(MakePointSkipPattern(8, 640, 480).row_stride, 4u);
  EXPECT_EQ(MakePointSkipPattern(8, 640, 480).col_stride, 2u);
  EXPECT_EQ(MakePointSkipPattern(8, 640, 480).count(), 640u * 480u / 8u);
  // Edges that are not multiples of the strides round up: rows 0..60 by 4, columns 0..96 by 2.
  EXPECT_EQ(MakePointSkipPattern(8, 97, 61).count(), 16u * 49u);
  // Values below 1 mean no skipping; an unorganized cloud keeps the linear stride.
  EXPECT_EQ(MakePointSkipPattern(0, 640, 480).count(), 640u * 480u);
  const PointSkipPattern linear = MakePointSkipPattern(8, 50, 1);
  EXPECT_EQ(linear.row_stride, 1u);
  EXPECT_EQ(linear.col_stride, 8u);
  EXPECT_EQ(linear.count(), 7u);
}

TEST(PointSkip, ForEachVisitsTheLatticeInBufferOrder) {
  Frame f;
  f.width = 10;
  f.height = 7;
  for (int i = 0; i < 70; ++i) f.points.push_back({1.0f, 0.0f, 0.0f, float(i)});
  std::vector<int> seen;
  ForEachSkippedPoint(f, 6, [&](const PointXYZI& p) { seen.push_back(int(p.intensity)); });
  // N_p = 6 = 3 × 2: rows 0, 3, 6 × columns 0, 2, 4, 6, 8.
  std::vector<int> expected;
  for (int row : {0, 3, 6})
    for (int col : {0, 2, 4, 6, 8}) expected.push_back(10 * row + col);
  EXPECT_EQ(seen, expected);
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
