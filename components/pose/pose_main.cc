// etde-pose: the paper's ETDE process (§5, Fig. 14) — pose and straight-pipe estimation (§4.1),
// partition of the ETDE band into the elbow and tee work items (§4.2), and the coordination:
// on frame k it sends k's work to EDE and TDE and collects frame k-1's results, never blocking
// on them. Each frame's fused report goes out as soon as both results are in; a result still
// missing when the next frame's work is sent is declared missing and the report is marked
// degraded (report_assembler.h gives the exact rule). Every report also goes through the feature
// tracker (feature_tracker.h), whose tracks are published on etde/feature after the report.
#include <CLI/CLI.hpp>
#include <array>
#include <cstdio>
#include <string>

#include "etde/dds/arrival_deadline.h"
#include "etde/dds/clock.h"
#include "etde/dds/convert.h"
#include "etde/dds/frame_input.h"
#include "etde/dds/health.h"
#include "etde/dds/options.h"
#include "etde/dds/participant.h"
#include "etde/dds/qos.h"
#include "etde/dds/reader_waitset.h"
#include "etde/dds/report_assembler.h"
#include "etde/dds/scheduling.h"
#include "etde/dds/signals.h"
#include "etde/dds/writer_stats.h"
#include "etde/feature_aware_pose.h"
#include "etde/feature_tracker.h"
#include "etde/io/cli.h"
#include "etde/io/errors.h"
#include "etde/partition.h"
#include "etde/preview_sampler.h"

namespace {

using namespace etde::dds;

struct Writers {
  dds_entity_t pose, elbow_work, tee_work, report, feature, preview;
};

// The feature tracker and its wire sample (allocated once).
struct Tracking {
  explicit Tracking(const etde::Params& params) : tracker(params) {}
  etde::FeatureTracker tracker;
  WireTrackStorage storage{};
  etde_msg_FeatureTracks msg{};
};

// Where each frame's time went inside ETDE (--stage-log): CLOCK_REALTIME stamps, comparable
// with the camera's publish_ns and a monitor's received_ns on the same host. One slot per frame
// in flight (the assembler holds at most 8); a line per report, written after it went out.
class StageLog {
 public:
  struct Stages {
    std::uint64_t frame = 0;
    std::int64_t taken_ns = 0, work_ns = 0, elbow_ns = 0, tee_ns = 0;
  };
  explicit StageLog(const std::string& path) {
    if (path.empty()) return;
    file_ = std::fopen(path.c_str(), "w");
    if (file_ == nullptr) throw etde::io::IoError("cannot write --stage-log " + path);
  }
  ~StageLog() {
    if (file_ != nullptr) std::fclose(file_);
  }
  StageLog(const StageLog&) = delete;
  StageLog& operator=(const StageLog&) = delete;
  bool on() const { return file_ != nullptr; }
  Stages& At(std::uint64_t frame) {
    Stages& s = slots_[frame % slots_.size()];
    if (s.frame != frame) s = Stages{frame};
    return s;
  }
  void Write(std::uint64_t frame, std::int64_t publish_ns, std::int64_t report_ns, bool degraded) {
    if (file_ == nullptr) return;
    const Stages& s = At(frame);
    std::fprintf(file_,
                 "{\"frame\":%llu,\"publish_ns\":%lld,\"taken_ns\":%lld,\"work_ns\":%lld,"
                 "\"elbow_ns\":%lld,\"tee_ns\":%lld,\"report_ns\":%lld,\"degraded\":%s}\n",
                 static_cast<unsigned long long>(frame), static_cast<long long>(publish_ns),
                 static_cast<long long>(s.taken_ns), static_cast<long long>(s.work_ns),
                 static_cast<long long>(s.elbow_ns), static_cast<long long>(s.tee_ns),
                 static_cast<long long>(report_ns), degraded ? "true" : "false");
  }

 private:
  std::FILE* file_ = nullptr;
  std::array<Stages, 16> slots_{};
};

// Publishes every report that is complete or expired, in frame order, and feeds each to the
// pose step's range policy (which needs every fused report, in frame order, like EtdePipeline)
// and to the feature tracker, whose tracks go out on etde/feature right after the report.
void PublishReady(ReportAssembler& assembler, const Writers& writers, HealthReporter& health,
                  etde::FeatureAwarePoseEstimator& pose_estimator, Tracking& tracking,
                  etde_msg_FrameReport& msg, StageLog& stages) {
  while (auto ready = assembler.Pop()) {
    pose_estimator.Observe(ready->report);
    const etde::FeatureTracks& tracks = tracking.tracker.Update(ready->report);
    ReportToWire(ready->report, msg);
    msg.has_stamp = ready->has_stamp;
    msg.publish_ns = ready->publish_ns;
    msg.report_ns = RealtimeNs();
    Check(dds_write(writers.report, &msg), "publishing a frame report");
    TracksToWire(tracks, tracking.storage, tracking.msg);
    tracking.msg.stamp_ns = ready->report.stamp_ns;
    tracking.msg.report_ns = msg.report_ns;
    Check(dds_write(writers.feature, &tracking.msg), "publishing the feature tracks");
    stages.Write(ready->report.frame_index, ready->publish_ns, msg.report_ns,
                 ready->report.degraded);
    if (ready->report.degraded) {
      health.CountDegradedReport();
      std::string missing = ready->elbow_missing && ready->tee_missing ? "EDE and TDE"
                            : ready->elbow_missing                     ? "EDE"
                                                                       : "TDE";
      health.ReportProblem(missing + " result for frame " +
                           std::to_string(ready->report.frame_index) + " missing");
    }
  }
}

// Takes every result that has arrived into the assembler; a result for a frame already declared
// missing is counted late.
void CollectResults(dds_entity_t elbow_reader, dds_entity_t tee_reader, ReportAssembler& assembler,
                    HealthReporter& health, etde_msg_ElbowEstimate& elbow,
                    etde_msg_TeeEstimate& tee, StageLog& stages) {
  dds_sample_info_t info;
  while (TakeNext(elbow_reader, &elbow, info)) {
    if (stages.on() && info.valid_data) stages.At(elbow.frame_index).elbow_ns = RealtimeNs();
    if (info.valid_data && !assembler.AddElbow(ElbowFromWire(elbow))) health.CountLate();
  }
  while (TakeNext(tee_reader, &tee, info)) {
    if (stages.on() && info.valid_data) stages.At(tee.frame_index).tee_ns = RealtimeNs();
    if (info.valid_data && !assembler.AddTee(TeeFromWire(tee))) health.CountLate();
  }
}

int RunPose(const CommonOptions& options, const std::string& stage_log) {
  const etde::Params params = options.LoadParams();
  if (options.print_qos) {
    PrintQosTable(FramePeriod(params));
    return 0;
  }
  InstallStopHandlers();
  const double period_s = FramePeriod(params);

  // Frames arrive as Cyclone's reassembled samples, our wire copy and the Frame: ~6 frame-sized
  // buffers, touched before the first (scheduling.h). Over etde/frame/shm only the Frame.
  RetainFreedMemory();
  PrefaultHeap(64u * 1024 * 1024);
  Participant participant(options.Domain(), period_s);
  FrameInput frames(participant);
  const dds_entity_t elbow_reader = participant.CreateReader(Topic::kElbowEstimate);
  const dds_entity_t tee_reader = participant.CreateReader(Topic::kTeeEstimate);
  const Writers writers{
      participant.CreateWriter(Topic::kPose),    participant.CreateWriter(Topic::kElbowWork),
      participant.CreateWriter(Topic::kTeeWork), participant.CreateWriter(Topic::kReport),
      participant.CreateWriter(Topic::kFeature), participant.CreateWriter(Topic::kPreview)};
  HealthReporter health(participant, "pose");
  health.Watch(frames.frame_reader(), true, "frames");
  if (frames.shm_reader() != 0) health.Watch(frames.shm_reader(), true, "shared-memory frames");
  health.Watch(elbow_reader, true, "EDE estimates");
  health.Watch(tee_reader, true, "TDE estimates");
  health.Watch(writers.report, false, "reports");
  health.Watch(writers.feature, false, "feature tracks");
  ReaderWaitSet waitset(participant.handle(),
                        {frames.frame_reader(), frames.shm_reader(), elbow_reader, tee_reader});
  // Above Cyclone's threads: a frame is taken as soon as it is delivered (scheduling.h).
  if (const std::string err = PrioritiseConsumerThread(); !err.empty())
    std::fprintf(stderr, "etde-pose: warning: consumer thread priority: %s\n", err.c_str());

  // Everything the loop touches is allocated here (core: no allocation per frame).
  etde::FeatureAwarePoseEstimator pose_estimator(params);
  Tracking tracking(params);
  etde::EtdePartitioner partitioner(params);
  etde::ElbowWorkItem elbow_item;
  etde::TeeWorkItem tee_item;
  partitioner.ReserveWorkItems(elbow_item, tee_item);
  etde::Frame frame;
  ReportAssembler assembler;
  StageLog stages(stage_log);
  FrameInput::Sample frame_sample{};
  etde_msg_ElbowEstimate elbow_msg{};
  etde_msg_TeeEstimate tee_msg{};
  etde_msg_PoseEstimate pose_msg{};
  etde_msg_ElbowWorkItem elbow_work_msg{};
  etde_msg_TeeWorkItem tee_work_msg{};
  etde_msg_FrameReport report_msg{};
  // The surface's preview (<= 1 Hz, <= 3000 band points): sent after the work items, so it
  // never delays EDE/TDE; its writer is keep-last 1 and never blocks (qos.h).
  etde::PreviewSampler preview_sampler(params);
  etde::PreviewCloud preview;
  etde_msg_PreviewCloud preview_msg{};
  bool have_last = false;
  bool last_shared_memory = false;
  std::uint64_t last_index = 0;
  // How far a frame of the other transport may lag and still be one the camera sent before it
  // switched (at most the frame topic's history, 2, plus one in flight).
  constexpr std::uint64_t kOvertakenFrames = 3;
  const auto give_up_ns = static_cast<std::int64_t>(2.0 * period_s * 1e9);
  // The frame topic has no DDS deadline (Cyclone's shared memory needs none): its 2.5 T is
  // checked here, on every frame that arrives, valid or not (qos.h).
  ArrivalDeadline frame_deadline(SupervisedDeadlineSeconds(Topic::kFrame, period_s));
  std::fprintf(stderr, "etde-pose: running (domain %d, frame period %.0f ms)\n", options.Domain(),
               period_s * 1e3);

  while (!StopRequested()) {
    waitset.Wait(DDS_MSECS(20));
    CollectResults(elbow_reader, tee_reader, assembler, health, elbow_msg, tee_msg, stages);
    PublishReady(assembler, writers, health, pose_estimator, tracking, report_msg, stages);

    while (frames.Take(frame_sample)) {
      if (!frame_sample.info.valid_data) continue;
      const FrameSampleView& frame_msg = frame_sample.view;
      frame_deadline.Arrived(MonotonicNs());
      if (stages.on()) stages.At(frame_msg.frame_index).taken_ns = RealtimeNs();
      const SampleCheck check = CheckFrame(frame_msg);
      if (check != SampleCheck::kOk) {
        health.CountRejected();
        health.ReportProblem("rejected frame " + std::to_string(frame_msg.frame_index) + ": " +
                             std::string(ToString(check)));
        continue;
      }
      if (have_last && frame_msg.frame_index > last_index + 1) {
        health.CountDropped(frame_msg.frame_index - last_index - 1);  // keep-last overwrote them
      }
      // The camera moved between etde/frame/shm and etde/frame (its shared-memory pool ran out,
      // or came back): a frame of the slower path overtaken by the next one is counted above as
      // dropped, and left out here, not taken for a restarted stream.
      const bool switched = have_last && frame_sample.shared_memory != last_shared_memory;
      if (switched && frame_msg.frame_index <= last_index &&
          last_index - frame_msg.frame_index < kOvertakenFrames) {
        continue;
      }
      last_shared_memory = frame_sample.shared_memory;
      if (have_last && frame_msg.frame_index <= last_index) {
        pose_estimator.Reset();  // the stream restarted (camera looped or was restarted)
        tracking.tracker.Reset();
        preview_sampler.Reset();
      }
      have_last = true;
      last_index = frame_msg.frame_index;

      const std::int64_t t0 = MonotonicNs();
      WireToFrame(frame_msg, frame);
      frames.Release();  // the shared-memory chunk goes back to RouDi's pool
      // Fig. 14: frame k-1's results are due now; whatever has not arrived is missing. They are
      // fused and published before frame k's pose, whose range depends on the reports so far.
      CollectResults(elbow_reader, tee_reader, assembler, health, elbow_msg, tee_msg, stages);
      assembler.ExpireBefore(frame.meta.index);
      PublishReady(assembler, writers, health, pose_estimator, tracking, report_msg, stages);

      const etde::PoseResult& pose = pose_estimator.Estimate(frame);  // §4.1, feature-aware
      pose_msg.frame_index = frame.meta.index;
      pose_msg.stamp_ns = frame.meta.stamp_ns;
      pose_msg.odometer_m = frame.meta.odometer_m;
      PoseToWire(pose, pose_msg.result);
      Check(dds_write(writers.pose, &pose_msg), "publishing the pose");
      // Always partitioned and sent, as in EtdePipeline: under an untrusted pose the items are
      // empty and EDE/TDE answer "not detected", so both paths stay in lock-step.
      partitioner.Partition(frame, pose, pose_estimator.decision().etde_near_m, elbow_item,
                            tee_item);  // §4.2, §5

      WorkItemToWire(elbow_item.header, elbow_item.points, frame_msg.publish_ns,
                     elbow_work_msg.header, elbow_work_msg.xyzi);
      WorkItemToWire(tee_item.header, tee_item.points, frame_msg.publish_ns, tee_work_msg.header,
                     tee_work_msg.xyzi);
      const std::int64_t t1 = MonotonicNs();
      assembler.Open(frame.meta, pose, pose_estimator.held(), pose_estimator.bend(),
                     /*work_sent=*/true, frame_msg.publish_ns, t1);
      Check(dds_write(writers.elbow_work, &elbow_work_msg), "sending the elbow work item");
      Check(dds_write(writers.tee_work, &tee_work_msg), "sending the tee work item");
      if (stages.on()) stages.At(frame.meta.index).work_ns = RealtimeNs();
      health.RecordProcessing(static_cast<double>(t1 - t0) * 1e-9);
      if (preview_sampler.Sample(frame, pose, pose_estimator.decision().etde_near_m, preview)) {
        PreviewToWire(preview, frame_msg.publish_ns, preview_msg);
        Check(dds_write(writers.preview, &preview_msg), "publishing the preview");
      }
    }

    // No next frame (camera stopped or stalled): give results two frame periods at most.
    assembler.ExpireOpenedBefore(MonotonicNs() - give_up_ns);
    PublishReady(assembler, writers, health, pose_estimator, tracking, report_msg, stages);
    dds_subscription_matched_status_t cameras;
    dds_subscription_matched_status_t shm_cameras{};
    if (dds_get_subscription_matched_status(frames.frame_reader(), &cameras) == 0 &&
        cameras.current_count == 0 &&
        (frames.shm_reader() == 0 ||
         (dds_get_subscription_matched_status(frames.shm_reader(), &shm_cameras) == 0 &&
          shm_cameras.current_count == 0))) {
      frame_deadline.Stop();
    }
    health.CountDeadlineMissed(frame_deadline.Missed(MonotonicNs()), "frames");
    health.Poll();
  }

  health.PublishStopping();
  // Whether a reader (the tether relay, a monitor) ever throttled the report path.
  std::fprintf(stderr, "etde-pose: stopped; report writer: %s; feature writer: %s\n",
               FormatWriterStats(ReadWriterStats(writers.report)).c_str(),
               FormatWriterStats(ReadWriterStats(writers.feature)).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "etde-pose: the ETDE process (§5, Fig. 14) over DDS: pose and pipe estimation (§4.1),\n"
      "partition into elbow/tee work items, and fusion of EDE/TDE results into reports.\n"
      "Reads etde/frame, etde/estimate/{elbow,tee}; publishes etde/pose, etde/work/{elbow,tee},\n"
      "etde/report, etde/feature (tracked features), etde/preview (<= 1 Hz decimated band points\n"
      "for the surface) and etde/health."};
  CommonOptions options;
  AddCommonOptions(app, options);
  std::string stage_log;
  app.add_option("--stage-log", stage_log,
                 "write, per report, a JSON line of where the frame's time went in ETDE "
                 "(CLOCK_REALTIME ns: camera publish, frame taken, work items sent, EDE and TDE "
                 "results taken, report published), to find what a latency tail is made of");
  if (const auto rc = etde::io::ParseCommandLine(app, argc, argv)) return *rc;
  return etde::io::RunReportingErrors("etde-pose", [&] { return RunPose(options, stage_log); });
}
