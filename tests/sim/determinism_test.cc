// Deterministic for a given seed: the same seed gives identical frames, different seeds give
// different noise, and frame k rendered alone equals frame k of a sequence.
#include <gtest/gtest.h>

#include <cstring>

#include "etde/sim/simulator.h"
#include "sim_test_util.h"

namespace etde::sim {
namespace {

bool SameBits(const Frame& a, const Frame& b) {
  return a.points.size() == b.points.size() &&
         std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(PointXYZI)) == 0 &&
         a.meta.odometer_m == b.meta.odometer_m && a.meta.gravity == b.meta.gravity;
}

Scenario AllEffects() {
  Scenario s = testing::Prototype();
  s.physics.multipath = true;
  s.physics.rope = true;
  return s;
}

TEST(Determinism, SameSeedSameFrames) {
  const Scenario s = AllEffects();
  const Simulator a(s, testing::SmallCamera(), 42);
  const Simulator b(s, testing::SmallCamera(), 42);
  Frame fa;
  Frame fb;
  FrameTruth ta;
  FrameTruth tb;
  for (std::uint64_t k : {0u, 5u, 120u}) {
    const double station = a.StationOfFrame(k, 10.0, 0.0);
    a.Render(station, k, fa, ta);
    b.Render(station, k, fb, tb);
    EXPECT_TRUE(SameBits(fa, fb)) << k;
    EXPECT_EQ(ta.odometer_m, tb.odometer_m);
  }
}

TEST(Determinism, DifferentSeedsDiffer) {
  const Scenario s = AllEffects();
  const Simulator a(s, testing::SmallCamera(), 1);
  const Simulator b(s, testing::SmallCamera(), 2);
  Frame fa;
  Frame fb;
  FrameTruth t;
  a.Render(4.7, 3, fa, t);
  b.Render(4.7, 3, fb, t);
  EXPECT_FALSE(SameBits(fa, fb));
  // Noise only: the geometry is the same, so most pixels agree to a few centimetres.
  int close = 0;
  int valid = 0;
  for (std::size_t i = 0; i < fa.points.size(); ++i) {
    if (!fa.points[i].valid() || !fb.points[i].valid()) continue;
    ++valid;
    close += std::abs(fa.points[i].x - fb.points[i].x) < 0.05f ? 1 : 0;
  }
  EXPECT_GT(close, valid * 9 / 10);
}

TEST(Determinism, FrameAloneEqualsFrameInSequence) {
  const Scenario s = AllEffects();
  const Simulator seq(s, testing::SmallCamera(), 9);
  Frame f;
  FrameTruth t;
  Frame third;
  for (std::uint64_t k = 0; k < 4; ++k) {
    seq.Render(seq.StationOfFrame(k, 10.0, 4.0), k, f, t);
    if (k == 2) third = f;
  }
  const Simulator alone(s, testing::SmallCamera(), 9);
  Frame g;
  alone.Render(alone.StationOfFrame(2, 10.0, 4.0), 2, g, t);
  EXPECT_TRUE(SameBits(third, g));
}

}  // namespace
}  // namespace etde::sim
