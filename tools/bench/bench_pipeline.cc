// The whole per-frame RT-ETDE pipeline (pose + partition + detection + estimation, §4–§5) on
// 640×480 frames, single thread, at N_p = 8 and N_p = 1 (targets: median ≤ 0.3 ms and ≤ 5 ms),
// with per-stage times and a baseline measured in the same run (one read pass over the frame).
// Frames: closed-form ray-cast scenes (tests/support/feature_clouds.h) — a straight pipe, two
// elbows and two tees — seen from a rolled, tilted, off-axis camera, 5 mm range noise — and a
// run into a 90° elbow whose frames inside the bend BM_PipelineInsideBend processes (there the
// pose is carried along the torus and the bend navigator measures l_E from inside).
//
//   bench_pipeline [--benchmark_filter=...]       Google Benchmark run (--help: its flags)
//   bench_pipeline --callgrind_frames=N [--callgrind_point_skip=K] [--callgrind_scene=S]
//       processes N frames at N_p = K (default 8) with callgrind instrumentation on only
//       around those frames, S = straight (default: BM_Pipeline's frames) or bend (the frames
//       inside a bend of BM_PipelineInsideBend); run it as
//         valgrind --tool=callgrind --instr-atstart=no bench_pipeline --callgrind_frames=50
//       and divide the reported "Collected" Ir by N for instructions per frame.
//   bench_pipeline --write_frames=DIR      writes the frames as a recording (PCD binary)
//   bench_pipeline --frames_dir=DIR ...    reads them from DIR instead of rendering them: under an
//       emulator (tools/bench/count-instructions) rendering would cost far more than the frames
//       measured, and every architecture then processes the very same frames.
#include <benchmark/benchmark.h>
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#else  // a target without Valgrind's headers: there is no callgrind to tell (count-instructions)
#define CALLGRIND_ZERO_STATS
#define CALLGRIND_START_INSTRUMENTATION
#define CALLGRIND_STOP_INSTRUMENTATION
#endif

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "etde/bend_navigator.h"
#include "etde/elbow_estimator.h"
#include "etde/feature_tracker.h"
#include "etde/io/recording.h"
#include "etde/partition.h"
#include "etde/pipeline.h"
#include "etde/pose_estimator.h"
#include "etde/tee_estimator.h"
#include "support/feature_clouds.h"

namespace etde {
namespace {

std::string g_frames_dir;  // --frames_dir: read the frames from this recording

// The benchmark's camera: rolled, tilted and off the axis.
PipePose BenchPose() {
  PipePose pose = test::AxisPose(0.2421);
  pose.roll = DegToRad(30.0);
  pose.pitch = DegToRad(1.0);
  pose.yaw = DegToRad(-1.0);
  pose.dy = 0.01;
  pose.dz = -0.01;
  return pose;
}

std::vector<Frame> RenderFrames() {
  const Params params;
  const PipePose pose = BenchPose();
  std::vector<test::TubeScene> scenes;
  test::ElbowGeometry straight;
  straight.start_x = 40.0;
  scenes.push_back(test::MakeElbowScene(straight));
  test::ElbowGeometry elbow;
  elbow.start_x = 1.25;
  elbow.theta = DegToRad(30.0);
  scenes.push_back(test::MakeElbowScene(elbow));
  elbow.start_x = 1.4;
  elbow.bend_angle = DegToRad(45.0);
  elbow.theta = DegToRad(-100.0);
  scenes.push_back(test::MakeElbowScene(elbow));
  test::TeeGeometry tee;
  tee.start_x = 1.35;
  scenes.push_back(test::MakeTeeScene(tee));
  tee.theta = DegToRad(135.0);
  tee.branch_radius = 0.15;
  scenes.push_back(test::MakeTeeScene(tee));
  std::vector<Frame> out(scenes.size());
  for (std::size_t k = 0; k < scenes.size(); ++k) {
    test::RenderScene(scenes[k], params.camera, pose, out[k], 0.005, 100 + k);
    out[k].meta.index = k;
    out[k].meta.gravity = pose.Rotation().transpose() * Eigen::Vector3d::UnitZ();
  }
  return out;
}

const std::vector<Frame>& Frames() {
  static const std::vector<Frame> frames = [] {
    if (g_frames_dir.empty()) return RenderFrames();
    io::RecordingReader reader(g_frames_dir);
    std::vector<Frame> out(reader.size());
    for (std::size_t k = 0; k < out.size(); ++k) reader.Read(k, out[k]);
    return out;
  }();
  return frames;
}

int WriteFrames(const std::string& dir) {
  io::RecordingWriter writer(dir);
  const std::vector<Frame> frames = RenderFrames();
  for (const Frame& f : frames) writer.Write(f);
  std::printf("wrote %zu frames to %s\n", frames.size(), dir.c_str());
  return 0;
}

Params WithSkip(int point_skip) {
  Params p;
  p.point_skip = point_skip;
  return p;
}

// A run into a 90° 1.5D elbow (θ_E = 30°) seen from the benchmark's rolled, tilted, off-axis
// camera: approach frames from Δx_E = 1.9 m to 1.0 m (0.1 m per frame; the pipeline measures
// S_E from them), then frames inside the bend at arcs 0.2, 0.3, 0.4, 0.5 m, the camera on the
// centreline with the same attitude relative to the local tangent (the scene of what remains of
// the bend, S_E at the camera). The odometer is the centreline arc (wheel path correction off):
// S_E at odometer 6.0 m.
struct BendRun {
  std::vector<Frame> approach, inside;
};

Params BendRunParams(int point_skip) {
  Params p = WithSkip(point_skip);
  p.bend.wheel_path = false;  // the odometer below runs on the centreline
  return p;
}

const BendRun& BendFrames() {
  static const BendRun run = [] {
    const Params params;
    const PipePose pose = BenchPose();
    test::ElbowGeometry g;
    g.theta = DegToRad(30.0);
    const double start = 6.0, angle = g.bend_angle;
    BendRun out;
    std::uint64_t index = 0;
    auto render = [&](double odometer, std::uint64_t seed) {
      Frame f;
      test::RenderScene(test::MakeElbowScene(g), params.camera, pose, f, 0.005, seed);
      f.meta.index = index++;
      f.meta.odometer_m = odometer;
      f.meta.gravity = pose.Rotation().transpose() * Eigen::Vector3d::UnitZ();
      return f;
    };
    for (int k = 0; k < 10; ++k) {
      g.start_x = 1.9 - 0.1 * k;
      out.approach.push_back(render(start - g.start_x, 200 + k));
    }
    for (int k = 0; k < 4; ++k) {
      const double arc = 0.2 + 0.1 * k;
      g.start_x = 0.0;
      g.bend_angle = angle - arc / g.bend_radius;
      out.inside.push_back(render(start + arc, 300 + k));
    }
    return out;
  }();
  return run;
}

void BM_Pipeline(benchmark::State& state) {
  const std::vector<Frame>& frames = Frames();
  EtdePipeline pipeline(WithSkip(static_cast<int>(state.range(0))));
  for (const Frame& f : frames) pipeline.Process(f);  // warm start, steady state
  std::size_t k = 0, elbows = 0, tees = 0;
  for (auto _ : state) {
    const FrameReport& r = pipeline.Process(frames[k++ % frames.size()]);
    elbows += r.pipe_type == PipeType::kElbow;
    tees += r.pipe_type == PipeType::kTee;
    benchmark::DoNotOptimize(&r);
  }
  state.counters["elbow_frac"] = double(elbows) / double(k);
  state.counters["tee_frac"] = double(tees) / double(k);
}
BENCHMARK(BM_Pipeline)
    ->ArgName("Np")
    ->Arg(8)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(7)
    ->ReportAggregatesOnly(true);

// The same frames with the pose fit's one-bounce multipath correction on (pose.multipath_albedo
// 0.5, etde/multipath_bias.h): its per-frame cost against BM_Pipeline in the same run.
void BM_PipelineMultipathCorrection(benchmark::State& state) {
  const std::vector<Frame>& frames = Frames();
  Params params = WithSkip(static_cast<int>(state.range(0)));
  params.pose.multipath_albedo = 0.5;
  EtdePipeline pipeline(params);
  for (const Frame& f : frames) pipeline.Process(f);  // warm start, steady state
  std::size_t k = 0;
  for (auto _ : state) {
    const FrameReport& r = pipeline.Process(frames[k++ % frames.size()]);
    benchmark::DoNotOptimize(&r);
  }
}
BENCHMARK(BM_PipelineMultipathCorrection)
    ->ArgName("Np")
    ->Arg(8)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(7)
    ->ReportAggregatesOnly(true);

// The whole per-frame pipeline on frames inside a bend (BendFrames): the pose carried along the
// torus instead of a fit, the navigator's §4.3.4 test from inside, partition, EDE, TDE, the
// tracker. The four inside frames are processed in turn (frame indices keep increasing); the
// navigator stays inside (the arc never reaches l_E − δ_xE).
void BM_PipelineInsideBend(benchmark::State& state) {
  const BendRun& run = BendFrames();
  EtdePipeline pipeline(BendRunParams(static_cast<int>(state.range(0))));
  for (const Frame& f : run.approach) pipeline.Process(f);
  std::vector<Frame> inside = run.inside;
  std::uint64_t index = run.approach.size();
  std::size_t k = 0, in_bend = 0, known = 0;
  for (auto _ : state) {
    Frame& f = inside[k++ % inside.size()];
    f.meta.index = index++;
    const FrameReport& r = pipeline.Process(f);
    in_bend += r.bend.state == BendState::kInside;
    known += r.bend.length.has_value();
    benchmark::DoNotOptimize(&r);
  }
  state.counters["inside_frac"] = double(in_bend) / double(k);
  state.counters["length_known_frac"] = double(known) / double(k);
}
BENCHMARK(BM_PipelineInsideBend)
    ->ArgName("Np")
    ->Arg(8)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(7)
    ->ReportAggregatesOnly(true);

// The stages alone, on the same frames.
void BM_StagePose(benchmark::State& state) {
  const std::vector<Frame>& frames = Frames();
  PipePoseEstimator pose(WithSkip(static_cast<int>(state.range(0))));
  for (const Frame& f : frames) pose.Estimate(f);
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(&pose.Estimate(frames[k++ % frames.size()]));
}
BENCHMARK(BM_StagePose)
    ->ArgName("Np")
    ->Arg(8)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(7)
    ->ReportAggregatesOnly(true);

struct Prepared {
  std::vector<PoseResult> poses;
  std::vector<ElbowWorkItem> elbow;
  std::vector<TeeWorkItem> tee;
};

Prepared Prepare(const Params& params) {
  const std::vector<Frame>& frames = Frames();
  PipePoseEstimator pose(params);
  EtdePartitioner partitioner(params);
  Prepared p;
  p.elbow.resize(frames.size());
  p.tee.resize(frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    p.poses.push_back(pose.Estimate(frames[k]));
    partitioner.ReserveWorkItems(p.elbow[k], p.tee[k]);
    partitioner.Partition(frames[k], p.poses[k], p.elbow[k], p.tee[k]);
  }
  return p;
}

void BM_StagePartition(benchmark::State& state) {
  const Params params = WithSkip(static_cast<int>(state.range(0)));
  const std::vector<Frame>& frames = Frames();
  const Prepared prepared = Prepare(params);
  EtdePartitioner partitioner(params);
  ElbowWorkItem elbow;
  TeeWorkItem tee;
  partitioner.ReserveWorkItems(elbow, tee);
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = k++ % frames.size();
    partitioner.Partition(frames[i], prepared.poses[i], elbow, tee);
    benchmark::DoNotOptimize(elbow.points.data());
  }
}
BENCHMARK(BM_StagePartition)
    ->ArgName("Np")
    ->Arg(8)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(7)
    ->ReportAggregatesOnly(true);

void BM_StageElbow(benchmark::State& state) {
  const Params params = WithSkip(static_cast<int>(state.range(0)));
  const Prepared prepared = Prepare(params);
  ElbowEstimator ede(params);
  std::size_t k = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(&ede.Process(prepared.elbow[k++ % prepared.elbow.size()]));
}
BENCHMARK(BM_StageElbow)
    ->ArgName("Np")
    ->Arg(8)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(7)
    ->ReportAggregatesOnly(true);

void BM_StageTee(benchmark::State& state) {
  const Params params = WithSkip(static_cast<int>(state.range(0)));
  const Prepared prepared = Prepare(params);
  TeeEstimator tde(params);
  std::size_t k = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(&tde.Process(prepared.tee[k++ % prepared.tee.size()]));
}
BENCHMARK(BM_StageTee)
    ->ArgName("Np")
    ->Arg(8)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(7)
    ->ReportAggregatesOnly(true);

// The feature tracker alone (FeatureTracker::Update), fed the pipeline's reports of the same
// frames with the odometer advancing 0.1 m per frame (part of BM_Pipeline's time).
void BM_StageTracker(benchmark::State& state) {
  const Params params = WithSkip(8);
  EtdePipeline pipeline(params);
  std::vector<FrameReport> reports;
  for (const Frame& f : Frames()) reports.push_back(pipeline.Process(f));
  FeatureTracker tracker(params);
  std::size_t k = 0;
  for (auto _ : state) {
    FrameReport& r = reports[k % reports.size()];
    r.odometer_m = 0.1 * static_cast<double>(k++);
    benchmark::DoNotOptimize(&tracker.Update(r));
  }
}
BENCHMARK(BM_StageTracker)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(7)
    ->ReportAggregatesOnly(true);

// The BendNavigator's work on a frame inside a bend (the camera 0.3 m into a 90° 1.5D elbow):
// the carried pose's transform of the skipped points, the elbow-plane slab and the §4.3.4
// deviation test from inside. Added to the pipeline's time on the frames inside a bend (there
// the pose fit does not run).
void BM_StageBendInside(benchmark::State& state) {
  const Params params = WithSkip(static_cast<int>(state.range(0)));
  test::ElbowGeometry g;
  g.start_x = 0.0;
  g.bend_angle = DegToRad(90.0) - 0.3 / g.bend_radius;
  Frame frame;
  test::RenderScene(test::MakeElbowScene(g), params.camera, test::AxisPose(0.2421), frame, 0.005,
                    7);
  BendNavigator nav(params);
  for (std::uint64_t k = 0; k < 6; ++k) {  // an approach: S_E at odometer 6.0
    FrameReport r;
    r.frame_index = k;
    r.odometer_m = 5.0 + 0.05 * static_cast<double>(k);
    r.pose.status = PoseStatus::kOk;
    r.pipe_type = PipeType::kElbow;
    ElbowEstimate e;
    e.detected = true;
    e.theta = 0.0;
    e.radius = g.bend_radius;
    e.distance = 6.0 - r.odometer_m;
    r.elbow = e;
    nav.Update(FrameMeta{k, 0, false, r.odometer_m, Eigen::Vector3d::UnitZ()});
    nav.Observe(r);
  }
  frame.meta.odometer_m = 6.3;
  nav.Update(frame.meta);
  for (auto _ : state) {
    nav.MeasureInside(frame, test::AxisPose(0.2421));
    benchmark::DoNotOptimize(&nav.report());
  }
  state.counters["length_known"] = nav.report().length ? 1.0 : 0.0;
}
BENCHMARK(BM_StageBendInside)
    ->ArgName("Np")
    ->Arg(8)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(7)
    ->ReportAggregatesOnly(true);

// Baseline: one read pass over every point of the frame (4.9 MB), the memory floor of any
// per-frame work at N_p = 1.
void BM_FrameReadBaseline(benchmark::State& state) {
  const std::vector<Frame>& frames = Frames();
  std::size_t k = 0;
  for (auto _ : state) {
    const Frame& f = frames[k++ % frames.size()];
    float sum = 0.0f;
    for (const PointXYZI& p : f.points) sum += p.intensity;
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_FrameReadBaseline)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(7)
    ->ReportAggregatesOnly(true);

class MedianReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs)
      if (run.aggregate_name == "median")
        medians[run.run_name.function_name + "/" + run.run_name.args] =
            run.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(run.time_unit);
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> medians;  // seconds
};

// Scene "straight": the five frames of BM_Pipeline (seen from straight pipe) in turn; "bend": the
// inside frames of BM_PipelineInsideBend in turn, after its approach.
int RunForCallgrind(int frames_to_run, int point_skip, const std::string& scene) {
  const bool bend = scene == "bend";
  std::vector<Frame> frames = bend ? BendFrames().inside : Frames();
  EtdePipeline pipeline(bend ? BendRunParams(point_skip) : WithSkip(point_skip));
  std::uint64_t index = 0;
  if (bend) {
    for (const Frame& f : BendFrames().approach) pipeline.Process(f);
    index = BendFrames().approach.size();
  }
  auto process = [&](std::size_t k) -> const FrameReport& {
    Frame& f = frames[k % frames.size()];
    if (bend) f.meta.index = index++;
    return pipeline.Process(f);
  };
  for (std::size_t k = 0; k < frames.size(); ++k) process(k);  // warm start, steady state
  std::size_t elbows = 0, inside = 0;
  CALLGRIND_ZERO_STATS;
  CALLGRIND_START_INSTRUMENTATION;
  for (int k = 0; k < frames_to_run; ++k) {
    const FrameReport& r = process(static_cast<std::size_t>(k));
    elbows += r.pipe_type == PipeType::kElbow;
    inside += r.bend.state == BendState::kInside;
  }
  CALLGRIND_STOP_INSTRUMENTATION;
  std::printf(
      "processed %d %s frames at N_p = %d (%zu elbow reports, %zu inside a bend); divide "
      "callgrind's Ir by %d\n",
      frames_to_run, scene.c_str(), point_skip, elbows, inside, frames_to_run);
  return 0;
}

}  // namespace
}  // namespace etde

int main(int argc, char** argv) {
  int callgrind_frames = 0, callgrind_skip = 8;
  std::string write_frames, callgrind_scene = "straight";
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--frames_dir=", 13) == 0) {
      etde::g_frames_dir = argv[i] + 13;
    } else if (std::strncmp(argv[i], "--write_frames=", 15) == 0) {
      write_frames = argv[i] + 15;
    } else if (std::strncmp(argv[i], "--callgrind_frames=", 19) == 0) {
      callgrind_frames = std::atoi(argv[i] + 19);
      if (callgrind_frames <= 0) {
        std::fprintf(stderr, "bench_pipeline: --callgrind_frames needs a positive count\n");
        return 2;
      }
    } else if (std::strncmp(argv[i], "--callgrind_point_skip=", 23) == 0) {
      callgrind_skip = std::atoi(argv[i] + 23);
      if (callgrind_skip <= 0) {
        std::fprintf(stderr, "bench_pipeline: --callgrind_point_skip needs N_p >= 1\n");
        return 2;
      }
    } else if (std::strncmp(argv[i], "--callgrind_scene=", 18) == 0) {
      callgrind_scene = argv[i] + 18;
      if (callgrind_scene != "straight" && callgrind_scene != "bend") {
        std::fprintf(stderr, "bench_pipeline: --callgrind_scene is 'straight' or 'bend'\n");
        return 2;
      }
    } else {
      if (std::strcmp(argv[i], "--help") == 0)
        std::printf(
            "bench_pipeline: per-frame RT-ETDE pipeline benchmark.\n"
            "  --callgrind_frames=N [--callgrind_point_skip=K] [--callgrind_scene=straight|bend]\n"
            "    run N frames for callgrind (bend: frames inside a 90 deg elbow)\n"
            "    (valgrind --tool=callgrind --instr-atstart=no bench_pipeline ...)\n"
            "  --write_frames=DIR  write the benchmark's frames as a recording and exit\n"
            "  --frames_dir=DIR    read them from there instead of rendering them\n"
            "Google Benchmark flags follow.\n");
      rest.push_back(argv[i]);
    }
  }
  try {
    if (!write_frames.empty()) return etde::WriteFrames(write_frames);
    if (!etde::g_frames_dir.empty()) etde::Frames();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_pipeline: %s\n", e.what());
    return 1;
  }
  if (callgrind_frames > 0)
    return etde::RunForCallgrind(callgrind_frames, callgrind_skip, callgrind_scene);
  int rest_argc = static_cast<int>(rest.size());
  benchmark::Initialize(&rest_argc, rest.data());
  if (benchmark::ReportUnrecognizedArguments(rest_argc, rest.data())) return 2;
  etde::MedianReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const auto find = [&](const std::string& name) {
    const auto it = reporter.medians.find(name);
    return it == reporter.medians.end() ? -1.0 : it->second;
  };
  const double baseline = find("BM_FrameReadBaseline/");
  for (const char* name : {"BM_Pipeline", "BM_PipelineInsideBend"}) {
    for (const char* np : {"8", "1"}) {
      const double t = find(std::string(name) + "/Np:" + np);
      if (t > 0.0)
        std::printf(
            "%s N_p = %s: median %.3f ms (target %s ms)%s\n", name, np, t * 1e3,
            std::strcmp(np, "8") == 0 ? "0.3" : "5",
            baseline > 0.0
                ? (", " + std::to_string(t / baseline) + "x one read pass of the frame").c_str()
                : "");
    }
  }
  benchmark::Shutdown();
  return 0;
}
