// The numbers etde-inspect reports about a recording: enough to tell at a glance whether a
// recording is usable (resolution, how many points are valid, plausible ranges, an odometer
// that only moves forward, a gravity vector that is a unit vector and stays put).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "etde/frame.h"
#include "etde/io/recording.h"

namespace etde::inspect {

struct RecordingSummary {
  std::size_t frames = 0;

  // Resolution of the first frame; `uniform` is false when some frame differs.
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  bool uniform_resolution = true;

  // Valid points / (width × height), per frame: the mean over frames and the worst frame.
  std::optional<double> valid_ratio_mean;
  std::optional<double> valid_ratio_min;
  std::optional<std::uint64_t> valid_ratio_min_frame;  // its FrameMeta::index

  // Range = |p| (metres, camera frame) over valid points. min and max are over every point of
  // every frame; median is the median over frames of each frame's median (an exact median of
  // all points would need them all in memory). Empty when no frame has a valid point.
  std::optional<double> range_min_m;
  std::optional<double> range_median_m;
  std::optional<double> range_max_m;
  std::size_t frames_without_valid_points = 0;

  // Odometer in file order: monotonic means it never decreases from one frame to the next.
  std::optional<double> odometer_first_m;
  std::optional<double> odometer_last_m;
  bool odometer_monotonic = true;
  std::size_t odometer_decreases = 0;

  // Gravity: the lengths frames.csv gives (should be 1), the normalised mean direction (camera
  // frame), the largest angle of any frame's direction from that mean, and the mean's angle to
  // the camera's +Z (down for a level camera).
  std::optional<double> gravity_norm_min;
  std::optional<double> gravity_norm_max;
  std::optional<Eigen::Vector3d> gravity_mean_direction;
  std::optional<double> gravity_max_deviation_deg;
  std::optional<double> gravity_angle_to_camera_down_deg;

  // Capture stamps: how many frames have one, and the mean interval between the first and last.
  std::size_t frames_with_stamp = 0;
  std::optional<double> mean_frame_interval_s;
};

// Accumulates the summary frame by frame. Keeps one range buffer, grown to the largest frame,
// and only per-frame figures, so memory does not grow with the recording's length.
class SummaryBuilder {
 public:
  // `gravity_norm`: the gravity vector's length as recorded (frame.meta.gravity is unit).
  void Add(const Frame& frame, double gravity_norm);
  RecordingSummary Finish() const;

 private:
  RecordingSummary summary_;
  std::vector<float> ranges_;             // reused for each frame's nth_element
  std::vector<float> frame_medians_;      // one per frame with valid points
  std::vector<Eigen::Vector3d> gravity_;  // unit directions, one per frame
  double valid_ratio_sum_ = 0;
  std::int64_t first_stamp_ns_ = 0;
  std::int64_t last_stamp_ns_ = 0;
};

// Median of `values` (reordered in place): the middle one, or the mean of the two middle ones.
// Linear time (std::nth_element). `values` must not be empty.
double MedianInPlace(std::span<float> values);

using ProgressCallback = std::function<void(std::size_t done, std::size_t total)>;

// Reads every frame of `reader` once. Throws io::IoError on a bad frame.
RecordingSummary SummarizeRecording(io::RecordingReader& reader,
                                    const ProgressCallback& progress = {});

// One JSON object; figures that do not exist (no frames, no valid points) are null.
nlohmann::json SummaryToJson(const RecordingSummary& summary);
// Human-readable lines.
std::string SummaryToText(const RecordingSummary& summary);

}  // namespace etde::inspect
