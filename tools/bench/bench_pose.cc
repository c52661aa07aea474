// §4.1 + §5 timing: band sampling + cylinder fit + SCS transform of a 640×480 frame at N_p = 8,
// against PCL's RANSAC cylinder (NormalEstimation + SACSegmentationFromNormals) on the same
// frames, in the same run. Frames come from the simulator (straight pipe, default physics).
//   bench_pose [--benchmark_filter=...]   (prints the median ratio PCL / ours at the end)
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "etde/band_sampling.h"
#include "etde/bench/pcl_cylinder_baseline.h"
#include "etde/point_skip.h"
#include "etde/pose_estimator.h"
#include "etde/scs_transform.h"
#include "etde/sim/scenario.h"
#include "etde/sim/simulator.h"

namespace etde {
namespace {

constexpr int kFrames = 16;

struct BenchFrames {
  Params params;
  std::vector<Frame> frames;
};

// A 20 m straight 20-inch pipe, slight ovality, the PIG rolled 30° and wobbling as the
// simulator's defaults do; frames 0.25 m apart from 2 m on.
const BenchFrames& Frames() {
  static const BenchFrames data = [] {
    BenchFrames b;
    sim::Scenario scenario;
    scenario.name = "bench_pose_straight";
    scenario.pipe.d_max_m = 0.4862;
    scenario.pipe.d_min_m = 0.4822;
    scenario.pipe.ovality_angle = 0.4;
    scenario.segments = {sim::Segment::Straight(20.0)};
    scenario.trajectory.roll = DegToRad(30.0);
    scenario.trajectory.pitch_amplitude = DegToRad(2.0);
    scenario.trajectory.yaw_amplitude = DegToRad(2.0);
    scenario.trajectory.dy_offset_m = 0.01;
    scenario.trajectory.dz_offset_m = -0.01;
    scenario.camera = b.params.camera;
    const sim::Simulator simulator(scenario, b.params.camera, 2024);
    b.frames.resize(kFrames);
    sim::FrameTruth truth;
    for (int k = 0; k < kFrames; ++k) simulator.Render(2.0 + 0.25 * k, k, b.frames[k], truth);
    return b;
  }();
  return data;
}

// The whole §4.1 + §5 step the ETDE process runs per frame.
void BM_PoseSampleFitTransform(benchmark::State& state) {
  const BenchFrames& data = Frames();
  Params params = data.params;
  params.pose.residual = static_cast<PoseResidual>(state.range(0));
  PipePoseEstimator estimator(params);
  ScsCloud cloud(
      MakePointSkipPattern(params.point_skip, params.camera.width, params.camera.height).count());
  // range(1): distinct frames cycled through. 16 frames (78 MB) come from DRAM each call, as a
  // new camera frame would; 1 frame stays in cache as far as it fits.
  const std::size_t distinct = static_cast<std::size_t>(state.range(1));
  std::size_t k = 0, ok = 0, points = 0;
  for (auto _ : state) {
    const Frame& frame = data.frames[k++ % distinct];
    const PoseResult& r = estimator.Estimate(frame);
    TransformToScs(frame, r.pose, params.point_skip, params.bands.pose_near_m,
                   params.bands.etde_far_m, cloud);
    ok += r.ok();
    points += cloud.size();
    benchmark::DoNotOptimize(cloud.data());
  }
  state.counters["ok_fraction"] = double(ok) / double(k);
  state.counters["scs_points"] = double(points) / double(k);
  state.SetLabel(std::string(kPoseResidualNames[state.range(0)]) +
                 (distinct == 1 ? ", same frame" : ", 16 frames"));
}
BENCHMARK(BM_PoseSampleFitTransform)
    ->Args({0, kFrames})
    ->Args({1, kFrames})
    ->Args({0, 1})
    ->ArgNames({"residual", "frames"})
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(10)
    ->ReportAggregatesOnly(true);

void BM_BandSampling(benchmark::State& state) {
  const BenchFrames& data = Frames();
  SampleSet samples;
  std::size_t k = 0, visited = 0;
  for (auto _ : state) {
    SampleBandPoints(data.frames[k++ % data.frames.size()], data.params.pose, data.params.bands,
                     samples);
    visited += samples.visited;
    benchmark::DoNotOptimize(samples.count);
  }
  state.counters["visited_points"] = double(visited) / double(k);
}
BENCHMARK(BM_BandSampling)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(10)
    ->ReportAggregatesOnly(true);

void BM_TransformToScs(benchmark::State& state) {
  const BenchFrames& data = Frames();
  const Params& params = data.params;
  PipePoseEstimator estimator(params);
  const PipePose pose = estimator.Estimate(data.frames[0]).pose;
  ScsCloud cloud(
      MakePointSkipPattern(params.point_skip, params.camera.width, params.camera.height).count());
  std::size_t k = 0;
  for (auto _ : state) {
    TransformToScs(data.frames[k++ % data.frames.size()], pose, params.point_skip,
                   params.bands.pose_near_m, params.bands.etde_far_m, cloud);
    benchmark::DoNotOptimize(cloud.data());
  }
}
BENCHMARK(BM_TransformToScs)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(10)
    ->ReportAggregatesOnly(true);

void BM_PclRansacCylinder(benchmark::State& state) {
  const BenchFrames& data = Frames();
  bench::PclCylinderBaseline baseline(data.params, {});
  std::size_t k = 0, ok = 0;
  for (auto _ : state) {
    const PoseResult r = baseline.Estimate(data.frames[k++ % data.frames.size()]);
    ok += r.ok();
    benchmark::DoNotOptimize(r.pose.d_max);
  }
  state.counters["ok_fraction"] = double(ok) / double(k);
}
BENCHMARK(BM_PclRansacCylinder)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// Console output as usual, and the medians kept for the ratio line.
class MedianReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.aggregate_name == "median") {
        const std::string name = run.run_name.function_name + "/" + run.run_name.args;
        const double unit = benchmark::GetTimeUnitMultiplier(run.time_unit);
        medians[name] = run.GetAdjustedRealTime() / unit;
        cpu_medians[name] = run.GetAdjustedCPUTime() / unit;
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> medians;      // seconds, real time
  std::map<std::string, double> cpu_medians;  // seconds, CPU time of the benchmark thread
};

}  // namespace
}  // namespace etde

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  etde::Frames();  // render the frames before any timing
  etde::MedianReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const auto find = [](const std::map<std::string, double>& m, const std::string& name) {
    const auto it = m.find(name);
    return it == m.end() ? -1.0 : it->second;
  };
  const std::string pcl_name = "BM_PclRansacCylinder/";
  for (const char* name : {"BM_PoseSampleFitTransform/residual:0/frames:16",
                           "BM_PoseSampleFitTransform/residual:1/frames:16",
                           "BM_PoseSampleFitTransform/residual:0/frames:1"}) {
    const double ours = find(reporter.medians, name), pcl = find(reporter.medians, pcl_name);
    const double ours_cpu = find(reporter.cpu_medians, name);
    const double pcl_cpu = find(reporter.cpu_medians, pcl_name);
    if (ours > 0.0 && pcl > 0.0) {
      std::printf(
          "%s: median %.3f ms real (%.3f ms CPU); PCL RANSAC cylinder %.1f ms real "
          "(%.1f ms CPU); PCL / ours = %.0fx real, %.0fx CPU\n",
          name, ours * 1e3, ours_cpu * 1e3, pcl * 1e3, pcl_cpu * 1e3, pcl / ours,
          pcl_cpu / ours_cpu);
    }
  }
  benchmark::Shutdown();
  return 0;
}
