// No heap allocation per frame in steady state (the core's contract), counted by the global
// allocation hook of tests/support/alloc_counter.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "etde/pose_estimator.h"
#include "etde/scs_transform.h"
#include "support/alloc_counter.h"
#include "support/pipe_raycast.h"

namespace etde {
namespace {

// Stores through a volatile pointer keep the compiler from eliding the allocations.
void* volatile g_sink = nullptr;

TEST(AllocCounter, SeesNewAndMalloc) {
  test::ScopedAllocationCount count;
  auto* v = new std::vector<int>(100);  // two: the vector and its buffer
  g_sink = v;
  delete v;
  g_sink = std::malloc(64);
  std::free(g_sink);
  g_sink = new double[8];
  delete[] static_cast<double*>(g_sink);
  EXPECT_EQ(count.count(), 4u);
}

TEST(PoseAllocations, NoneInSteadyState) {
  // Albedo 0.5: along_ray with the multipath correction (its table re-made on a radius change).
  for (double albedo : {0.0, 0.5}) {
    for (PoseResidual kind : {PoseResidual::kAlongRay, PoseResidual::kCanonical}) {
      for (int m : {64, 128, 256}) {
        Params params;
        params.pose.residual = kind;
        params.pose.num_points = m;
        params.pose.multipath_albedo = albedo;
        PipePoseEstimator estimator(params);
        ScsCloud cloud(params.camera.width * params.camera.height / params.point_skip);
        // Frames rendered up front: the renderer is not under test.
        std::vector<Frame> frames(4);
        PipePose truth;
        truth.d_max = 0.486;
        truth.d_min = 0.482;
        for (std::size_t k = 0; k < frames.size(); ++k) {
          truth.roll = 0.5 * k;
          truth.pitch = 0.01 * k;
          test::RenderStraightPipe(params.camera, truth, test::RaycastNoise::Default(), k,
                                   frames[k]);
        }
        Frame bad = frames[0];
        bad.meta.gravity = Eigen::Vector3d::UnitX();
        estimator.Estimate(frames[0]);  // first call: nothing is left to allocate after it
        test::ScopedAllocationCount count;
        int ok = 0;
        for (int round = 0; round < 5; ++round) {
          for (const Frame& f : frames) {
            const PoseResult& r = estimator.Estimate(f);
            ok += r.ok();
            TransformToScs(f, r.pose, params.point_skip, params.bands.etde_near_m,
                           params.bands.etde_far_m, cloud);
          }
          estimator.Reset();        // the cold-start path
          estimator.Estimate(bad);  // a failure path
        }
        EXPECT_EQ(count.count(), 0u) << "M " << m << ", albedo " << albedo;
        EXPECT_EQ(ok, 20);
        EXPECT_GT(cloud.size(), 0u);
      }
    }
  }
}

}  // namespace
}  // namespace etde
