// Conversions between core structs (core/include/etde) and wire types (idl/etde_msgs.idl), and
// the validation of incoming samples. Point payloads are never copied on the way out: the wire
// sequence borrows the core buffer (_release = false), so the buffer must outlive the write.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "etde/estimates.h"
#include "etde/feature_tracker.h"
#include "etde/frame.h"
#include "etde/pipe_pose.h"
#include "etde/preview_sampler.h"
#include "etde/work_items.h"
#include "etde_msgs.h"

namespace etde::dds {

// Largest frame accepted: 4096 × 4096 points (a Helios2 frame is 640 × 480).
inline constexpr std::uint64_t kMaxFramePoints = 4096ull * 4096ull;
// Largest work item accepted (a work item is a subset of one frame).
inline constexpr std::uint64_t kMaxWorkItemPoints = kMaxFramePoints;

enum class SampleCheck {
  kOk = 0,
  kEmpty,          // no points at all
  kCountMismatch,  // xyzi length ≠ 4 × width × height
  kTooLarge,       // width × height beyond kMaxFramePoints (or overflowing)
  kBadMetadata,    // NaN/inf odometer or gravity, zero gravity, negative stamp
};
std::string_view ToString(SampleCheck check);

// A frame sample's fields, whichever wire type carried it: etde/frame's PointCloudFrame (a
// sequence) or etde/frame/shm's PointCloudFrameShm (a fixed array, read in place in its shared
// memory chunk). CheckFrame and WireToFrame work on this, so both types are validated and turned
// into core input by the same code. `xyzi` points into the sample; `xyzi_length` floats.
struct FrameSampleView {
  std::uint64_t frame_index = 0;
  std::int64_t stamp_ns = 0;
  bool has_stamp = false;
  std::int64_t publish_ns = 0;
  double odometer_m = 0;
  etde_msg_Vector3 gravity{};
  std::uint32_t width = 0, height = 0;
  const float* xyzi = nullptr;
  std::uint64_t xyzi_length = 0;
};
FrameSampleView ViewOf(const etde_msg_PointCloudFrame& msg);
// xyzi_length is 4 × width × height when that fits the array (etde_msg_SHM_FRAME_MAX_POINTS), else
// the array's length (CheckFrame then finds the count mismatch).
FrameSampleView ViewOf(const etde_msg_PointCloudFrameShm& msg);

SampleCheck CheckFrame(const FrameSampleView& frame);
inline SampleCheck CheckFrame(const etde_msg_PointCloudFrame& msg) {
  return CheckFrame(ViewOf(msg));
}

// Borrows frame.points for msg.xyzi. `sensor_id` is truncated to the IDL bound.
void FrameToWire(const Frame& frame, std::string_view sensor_id, std::int64_t publish_ns,
                 etde_msg_PointCloudFrame& msg);
// Whether a frame fits a PointCloudFrameShm (at most 640 × 480 points).
bool FitsShmFrame(const Frame& frame);
// Fills `msg` (a loaned chunk) with the frame: the header fields and the frame's points, the
// only copy on the way to ETDE. Requires FitsShmFrame(frame).
void FrameToShmWire(const Frame& frame, std::string_view sensor_id, std::int64_t publish_ns,
                    etde_msg_PointCloudFrameShm& msg);
// Copies a CheckFrame-valid sample into `frame`, reusing its capacity.
void WireToFrame(const FrameSampleView& sample, Frame& frame);
inline void WireToFrame(const etde_msg_PointCloudFrame& msg, Frame& frame) {
  WireToFrame(ViewOf(msg), frame);
}

void PoseToWire(const PoseResult& pose, etde_msg_PoseResult& msg);
PoseResult PoseFromWire(const etde_msg_PoseResult& msg);

SampleCheck CheckWorkItem(const etde_msg_WorkItemHeader& header, const dds_sequence_float& xyzi);
// Borrows the cloud's points for msg.xyzi.
void WorkItemToWire(const WorkItemHeader& header, const ScsCloud& points, std::int64_t publish_ns,
                    etde_msg_WorkItemHeader& msg_header, dds_sequence_float& msg_xyzi);
// Fills header and points (points' capacity grows to the largest item seen, once).
void WorkItemFromWire(const etde_msg_WorkItemHeader& msg_header, const dds_sequence_float& xyzi,
                      WorkItemHeader& header, ScsCloud& points);

void ElbowToWire(const ElbowEstimate& e, etde_msg_ElbowEstimate& msg);
ElbowEstimate ElbowFromWire(const etde_msg_ElbowEstimate& msg);
void TeeToWire(const TeeEstimate& e, etde_msg_TeeEstimate& msg);
TeeEstimate TeeFromWire(const etde_msg_TeeEstimate& msg);

void BendToWire(const BendReport& bend, etde_msg_BendReport& msg);
BendReport BendFromWire(const etde_msg_BendReport& msg);

void ReportToWire(const FrameReport& report, etde_msg_FrameReport& msg);
FrameReport ReportFromWire(const etde_msg_FrameReport& msg);

// msg.tracks borrows `storage` (no allocation per sample); stamp_ns and report_ns are the
// caller's.
using WireTrackStorage = std::array<etde_msg_FeatureTrack, kMaxTracks>;
void TracksToWire(const FeatureTracks& tracks, WireTrackStorage& storage,
                  etde_msg_FeatureTracks& msg);
// At most kMaxTracks tracks are taken (the IDL bound).
FeatureTracks TracksFromWire(const etde_msg_FeatureTracks& msg);
// Largest preview accepted: the IDL bound of PreviewCloud.xyzi, 3000 points.
inline constexpr std::uint32_t kMaxPreviewPoints = 3000;
// Borrows preview.points for msg.xyzi (at most kMaxPreviewPoints: the IDL bound).
void PreviewToWire(const PreviewCloud& preview, std::int64_t publish_ns,
                   etde_msg_PreviewCloud& msg);
// Copies msg into `preview`; the points' length must be a multiple of 4 (the serializer has
// already enforced the bound).
PreviewCloud PreviewFromWire(const etde_msg_PreviewCloud& msg);

}  // namespace etde::dds
