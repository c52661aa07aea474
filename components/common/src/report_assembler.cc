#include "etde/dds/report_assembler.h"

#include "etde/bend_navigator.h"

namespace etde::dds {

void ReportAssembler::Open(const FrameMeta& meta, const PoseResult& pose, bool pose_held,
                           const BendReport& bend, bool work_sent, std::int64_t publish_ns,
                           std::int64_t now_mono_ns) {
  // ExpireBefore and Pop run before every Open, so few reports are ever open; a full ring means
  // Pop is not being called: drop the oldest rather than overwrite a newer one.
  if (count_ == kSlots) {
    head_ = (head_ + 1) % kSlots;
    --count_;
  }
  Slot& s = At(count_++);
  s = Slot{};
  FrameReport& r = s.ready.report;
  r.frame_index = meta.index;
  r.stamp_ns = meta.stamp_ns;
  r.odometer_m = meta.odometer_m;
  r.pose = pose;
  r.pose_held = pose_held;
  r.bend = bend;
  s.ready.publish_ns = publish_ns;
  s.ready.has_stamp = meta.has_stamp;
  s.need_results = work_sent;
  s.opened_mono_ns = now_mono_ns;
}

ReportAssembler::Slot* ReportAssembler::Find(std::uint64_t frame_index) {
  for (std::size_t i = 0; i < count_; ++i) {
    Slot& s = At(i);
    if (s.ready.report.frame_index == frame_index && s.need_results && !s.expired) return &s;
  }
  return nullptr;
}

bool ReportAssembler::AddElbow(const ElbowEstimate& e) {
  Slot* s = Find(e.frame_index);
  if (s == nullptr || s->ready.report.elbow) return false;
  s->ready.report.elbow = e;
  return true;
}

bool ReportAssembler::AddTee(const TeeEstimate& e) {
  Slot* s = Find(e.frame_index);
  if (s == nullptr || s->ready.report.tee) return false;
  s->ready.report.tee = e;
  return true;
}

void ReportAssembler::ExpireBefore(std::uint64_t frame_index) {
  for (std::size_t i = 0; i < count_; ++i) {
    if (At(i).ready.report.frame_index < frame_index) At(i).expired = true;
  }
}

void ReportAssembler::ExpireOpenedBefore(std::int64_t mono_ns) {
  for (std::size_t i = 0; i < count_; ++i) {
    if (At(i).opened_mono_ns < mono_ns) At(i).expired = true;
  }
}

std::optional<ReportAssembler::Ready> ReportAssembler::Pop() {
  if (count_ == 0) return std::nullopt;
  Slot& s = At(0);
  FrameReport& r = s.ready.report;
  const bool complete = !s.need_results || (r.elbow && r.tee);
  if (!complete && !s.expired) return std::nullopt;
  if (s.need_results) {
    s.ready.elbow_missing = !r.elbow;
    s.ready.tee_missing = !r.tee;
    r.degraded = s.ready.elbow_missing || s.ready.tee_missing;
  }
  r.pipe_type = Classify(r.elbow ? &*r.elbow : nullptr, r.tee ? &*r.tee : nullptr);
  ApplyBend(r.bend, r);  // inside the bend: the navigator's values (EtdePipeline does the same)
  Ready out = s.ready;
  head_ = (head_ + 1) % kSlots;
  --count_;
  return out;
}

}  // namespace etde::dds
