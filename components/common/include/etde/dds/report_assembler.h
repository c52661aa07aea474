// The ETDE process's coordination of Fig. 14: frame k's work goes to EDE and TDE while frame
// k-1's results come back; the fused report of a frame is published as soon as both results are
// in, and never waited for beyond a fixed point:
//   a result that has not arrived when the NEXT frame's work is about to be sent (or, when no
//   next frame comes, two frame periods after the frame's own work was sent) is declared
//   missing, and the report goes out marked degraded.
// So EDE and TDE have one frame period per item (the paper's budget, §5), and ETDE never blocks.
// Reports leave in frame order. A result for a frame already declared missing is "late".
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "etde/estimates.h"
#include "etde/frame.h"

namespace etde::dds {

class ReportAssembler {
 public:
  struct Ready {
    FrameReport report;
    std::int64_t publish_ns = 0;  // the camera's publish time of the frame
    bool has_stamp = false;
    bool elbow_missing = false;
    bool tee_missing = false;
  };

  // Opens frame `meta.index`'s report. `work_sent`: the work items went out (the pose was
  // trusted); otherwise the report needs no results (EtdePipeline does not run EDE/TDE either).
  // `pose_held`: the pose is the held one (FeatureAwarePoseEstimator::held()).
  // `bend`: the navigator's state for this frame (FeatureAwarePoseEstimator::bend()), applied to
  // the fused report with ApplyBend when it is popped (as EtdePipeline does).
  void Open(const FrameMeta& meta, const PoseResult& pose, bool pose_held, const BendReport& bend,
            bool work_sent, std::int64_t publish_ns, std::int64_t now_mono_ns);
  // Returns false when no open report waits for it (late or unknown frame).
  bool AddElbow(const ElbowEstimate& e);
  bool AddTee(const TeeEstimate& e);
  // Declares missing every result of frames before `frame_index`.
  void ExpireBefore(std::uint64_t frame_index);
  // Declares missing every result of reports opened before `mono_ns`.
  void ExpireOpenedBefore(std::int64_t mono_ns);
  // The oldest report if it is complete or expired (frame order), else nothing.
  std::optional<Ready> Pop();
  std::size_t open_count() const { return count_; }

 private:
  struct Slot {
    Ready ready;
    bool need_results = false;
    bool expired = false;
    std::int64_t opened_mono_ns = 0;
  };
  static constexpr std::size_t kSlots = 8;  // frames in flight; older ones are force-expired
  Slot& At(std::size_t i) { return slots_[(head_ + i) % kSlots]; }
  Slot* Find(std::uint64_t frame_index);

  std::array<Slot, kSlots> slots_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
};

}  // namespace etde::dds
