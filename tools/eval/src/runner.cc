#include "etde/eval/runner.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <mutex>
#include <numeric>
#include <thread>

#include "etde/elbow_estimator.h"
#include "etde/frame.h"
#include "etde/io/config.h"
#include "etde/io/errors.h"
#include "etde/partition.h"
#include "etde/pipeline.h"
#include "etde/pose_estimator.h"
#include "etde/sim/scenario.h"
#include "etde/sim/simulator.h"
#include "etde/tee_estimator.h"

namespace etde::eval {
namespace {

using Clock = std::chrono::steady_clock;

double Ms(Clock::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

// The pipeline's stages one by one, fed the same frames as the EtdePipeline, only to time each
// stage (Fig. 4: pose → partition → EDE, TDE).
class StageClock {
 public:
  explicit StageClock(const Params& params)
      : pose_(params), partitioner_(params), elbow_(params), tee_(params) {
    partitioner_.ReserveWorkItems(elbow_item_, tee_item_);
  }

  // `decision`: the EtdePipeline's pose range for this frame, so the pose stage fits the same
  // range (a held pose costs no fit: the pose time is then 0).
  void Time(const Frame& frame, const PoseRangeDecision& decision, const PoseResult& report_pose,
            StageTimes& times) {
    const auto t0 = Clock::now();
    const PoseResult& pose = decision.hold() ? report_pose : pose_.Estimate(frame, decision.range);
    const auto t1 = Clock::now();
    times.pose_ms = Ms(t1 - t0);
    // Like EtdePipeline::Process, every stage runs on every frame (an untrusted pose gives
    // empty work items).
    partitioner_.Partition(frame, pose, decision.etde_near_m, elbow_item_, tee_item_);
    const auto t2 = Clock::now();
    elbow_.Process(elbow_item_);
    const auto t3 = Clock::now();
    tee_.Process(tee_item_);
    const auto t4 = Clock::now();
    times.partition_ms = Ms(t2 - t1);
    times.ede_ms = Ms(t3 - t2);
    times.tde_ms = Ms(t4 - t3);
  }

 private:
  PipePoseEstimator pose_;
  EtdePartitioner partitioner_;
  ElbowEstimator elbow_;
  TeeEstimator tee_;
  ElbowWorkItem elbow_item_;
  TeeWorkItem tee_item_;
};

FeatureKind KindOf(sim::FeatureKind kind) {
  return kind == sim::FeatureKind::kElbow ? FeatureKind::kElbow : FeatureKind::kTee;
}

template <typename Estimate>
EstimateRecord EstimateOf(const std::optional<Estimate>& e) {
  EstimateRecord r;
  if (!e) return r;
  r.theta = e->theta;
  r.radius = e->radius;
  r.distance = e->distance;
  r.length = e->length;
  return r;
}

std::optional<TrackedRecord> MatchTrack(const TruthFeature& next, const FeatureTracks& tracks) {
  const TrackKind kind = next.kind == FeatureKind::kElbow ? TrackKind::kElbow : TrackKind::kTee;
  const FeatureTrack* best = nullptr;
  int of_kind = 0;
  for (int i = 0; i < tracks.count; ++i) {
    const FeatureTrack& t = tracks.tracks[static_cast<std::size_t>(i)];
    if (t.kind != kind || t.status == TrackStatus::kClosed) continue;
    ++of_kind;
    if (!t.distance.known) continue;
    const double e = std::abs(t.distance.value - next.distance_m);
    if (e < kTrackMatchM && (!best || e < std::abs(best->distance.value - next.distance_m)))
      best = &t;
  }
  if (!best && of_kind == 1) {
    for (int i = 0; i < tracks.count; ++i) {
      const FeatureTrack& t = tracks.tracks[static_cast<std::size_t>(i)];
      if (t.kind == kind && t.status != TrackStatus::kClosed && !t.distance.known) best = &t;
    }
  }
  if (!best) return std::nullopt;
  TrackedRecord r;
  r.id = best->id;
  r.confirmed = best->status == TrackStatus::kConfirmed;
  auto put = [](const TrackedValue& v, std::optional<double>& value, std::optional<double>& sigma) {
    if (!v.known) return;
    value = v.value;
    sigma = v.sigma;
  };
  put(best->theta, r.theta, r.theta_sigma);
  put(best->radius, r.radius, r.radius_sigma);
  put(best->distance, r.distance, r.distance_sigma);
  put(best->length, r.length, r.length_sigma);
  return r;
}

// Confirmed tracks and whether each ever matched a true feature (for false tracks).
struct TrackTally {
  std::map<std::uint32_t, bool> matched;  // confirmed track id -> matched a true feature

  void Add(const sim::FrameTruth& truth, const FeatureTracks& tracks) {
    for (int i = 0; i < tracks.count; ++i) {
      const FeatureTrack& t = tracks.tracks[static_cast<std::size_t>(i)];
      if (t.status == TrackStatus::kTentative) continue;
      bool& m = matched[t.id];
      for (const sim::FeatureTruth& f : truth.features) {
        const bool same = (f.kind == sim::FeatureKind::kElbow) == (t.kind == TrackKind::kElbow);
        if (!same) continue;
        if (!t.distance.known || std::abs(t.distance.value - f.distance_m) < kTrackMatchM) m = true;
      }
    }
  }
  int confirmed() const { return static_cast<int>(matched.size()); }
  int false_tracks() const {
    int n = 0;
    for (const auto& [id, m] : matched) n += !m;
    return n;
  }
};

FrameRecord MakeRecord(const sim::FrameTruth& truth, const FrameReport& report) {
  FrameRecord r;
  r.frame = truth.frame_index;
  r.station_m = truth.station_m;
  r.odometer_m = truth.odometer_m;
  r.in_straight = truth.in_straight;
  for (const sim::FeatureTruth& f : truth.features) {  // nearest first
    if (f.distance_m <= 0.0) continue;
    r.next = TruthFeature{KindOf(f.kind), f.segment_index, f.distance_m,     f.theta,
                          f.radius_m,     f.length_m,      f.start_station_m};
    break;
  }
  for (const sim::FeatureTruth& f : truth.features) {  // the elbow the camera is in
    if (truth.in_straight || f.kind != sim::FeatureKind::kElbow || f.distance_m > 0.0) continue;
    if (f.segment_index != truth.segment_index) continue;
    r.inside = TruthFeature{FeatureKind::kElbow, f.segment_index, f.distance_m,     f.theta,
                            f.radius_m,          f.length_m,      f.start_station_m};
    break;
  }
  r.pipe_type = report.pipe_type;
  r.pose_ok = report.pose.ok();
  if (r.pose_ok) {
    r.pose_rms_m = report.pose.rms_residual_m;
    r.pose_radius_m = 0.25 * (report.pose.pose.d_max + report.pose.pose.d_min);
  }
  r.pose_held = report.pose_held;
  r.bend_state = report.bend.state;
  if (report.pipe_type == PipeType::kElbow) r.estimate = EstimateOf(report.elbow);
  if (report.pipe_type == PipeType::kTee) r.estimate = EstimateOf(report.tee);
  return r;
}

}  // namespace

Params CaseParams(const EvalCase& eval_case, const Params& base) {
  Params params = base;
  if (eval_case.params_set.empty()) return params;
  try {
    io::ApplyOverrides(params, eval_case.params_set);
  } catch (const io::ConfigError& e) {
    throw io::ConfigError("case '" + eval_case.name + "' params: " + e.what());
  }
  if (const std::string problem = CheckParamsConsistency(params); !problem.empty())
    throw io::ConfigError("case '" + eval_case.name + "' params: " + problem);
  return params;
}

namespace {

// The frames of a case's run: rate, start station and count (after --frames-limit).
struct FrameRange {
  double rate_hz = 0;
  double from_m = 0;
  std::uint64_t count = 0;
};

FrameRange RangeOf(const EvalCase& eval_case, const Params& params, const sim::Simulator& simulator,
                   const RunOptions& options) {
  FrameRange range;
  range.rate_hz = eval_case.rate_hz.value_or(params.camera.rate_hz);
  range.from_m = eval_case.from_m.value_or(0.0);
  const double to =
      std::min(eval_case.to_m.value_or(simulator.run_length_m()), simulator.run_length_m());
  if (!(to > range.from_m)) {
    throw io::ConfigError("case '" + eval_case.name + "': from_m " + std::to_string(range.from_m) +
                          " is not before the end of the run (" + std::to_string(to) + " m)");
  }
  range.count = simulator.FrameCount(range.rate_hz, range.from_m, to);
  if (options.frames_limit) range.count = std::min(range.count, *options.frames_limit);
  return range;
}

}  // namespace

std::uint64_t CaseFrameCount(const EvalCase& eval_case, const Params& base,
                             const RunOptions& options) {
  const Params params = CaseParams(eval_case, base);
  const sim::Scenario scenario = sim::LoadScenario(eval_case.scenario, eval_case.scenario_set);
  const sim::Simulator simulator(scenario, params.camera, 1);
  return RangeOf(eval_case, params, simulator, options).count;
}

RunRecord RunCase(const EvalCase& eval_case, std::uint64_t seed, const Params& base,
                  const RunOptions& options) {
  const Params params = CaseParams(eval_case, base);
  const sim::Scenario scenario = sim::LoadScenario(eval_case.scenario, eval_case.scenario_set);
  const sim::Simulator simulator(scenario, params.camera, seed);
  const FrameRange range = RangeOf(eval_case, params, simulator, options);
  const double rate = range.rate_hz;
  const double from = range.from_m;
  const std::uint64_t count = range.count;

  RunRecord run;
  run.case_name = eval_case.name;
  run.group = eval_case.group;
  run.seed = seed;
  run.frames.reserve(count);

  EtdePipeline pipeline(params);
  StageClock stages(params);
  TrackTally tally;
  Frame frame;
  sim::FrameTruth truth;
  auto last_progress = Clock::now();
  for (std::uint64_t k = 0; k < count; ++k) {
    simulator.Render(simulator.StationOfFrame(k, rate, from), k, frame, truth);
    const auto t0 = Clock::now();
    const FrameReport& report = pipeline.Process(frame);
    const auto t1 = Clock::now();
    FrameRecord record = MakeRecord(truth, report);
    if (record.next) record.tracked = MatchTrack(*record.next, pipeline.tracks());
    tally.Add(truth, pipeline.tracks());
    record.pipe_ends_in_pose_range =
        truth.station_m + params.bands.pose_far_m + 0.5 * params.pose.band_thickness_m >
        simulator.run_length_m();
    record.times.total_ms = Ms(t1 - t0);
    stages.Time(frame, pipeline.pose_range(), report.pose, record.times);
    run.frames.push_back(record);
    if (options.on_progress && (t1 - last_progress > std::chrono::milliseconds(250))) {
      last_progress = t1;
      options.on_progress(k + 1, count, eval_case.name);
    }
  }
  run.confirmed_tracks = tally.confirmed();
  run.false_tracks = tally.false_tracks();
  return run;
}

std::vector<RunRecord> RunSuite(const Suite& suite, const Params& base, const RunOptions& options) {
  struct Task {
    const EvalCase* eval_case;
    std::uint64_t seed;
  };
  std::vector<Task> tasks;
  for (const EvalCase& c : suite.cases)
    for (std::uint64_t seed : c.seeds) tasks.push_back({&c, seed});

  // Longest runs first, so that --jobs N does not end with one thread alone on a long run.
  std::vector<std::uint64_t> frames(tasks.size());
  for (std::size_t i = 0; i < tasks.size(); ++i)
    frames[i] = CaseFrameCount(*tasks[i].eval_case, base, options);
  std::vector<std::size_t> order(tasks.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return frames[a] > frames[b]; });

  std::vector<RunRecord> results(tasks.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::size_t done = 0;
  std::exception_ptr first_error;
  std::mutex mutex;

  RunOptions per_run = options;
  if (options.on_progress) {
    per_run.on_progress = [&](std::uint64_t a, std::uint64_t b, const std::string& name) {
      std::lock_guard<std::mutex> lock(mutex);
      options.on_progress(a, b, name);
    };
  }

  auto worker = [&]() {
    for (;;) {
      const std::size_t n = next.fetch_add(1);
      if (n >= tasks.size() || failed) return;
      const std::size_t i = order[n];
      try {
        results[i] = RunCase(*tasks[i].eval_case, tasks[i].seed, base, per_run);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!first_error) first_error = std::current_exception();
        failed = true;
        return;
      }
      std::lock_guard<std::mutex> lock(mutex);
      ++done;
      if (options.on_run_done) options.on_run_done(done, tasks.size(), results[i]);
    }
  };

  const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(tasks.size())));
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  if (first_error) std::rethrow_exception(first_error);
  return results;
}

}  // namespace etde::eval
