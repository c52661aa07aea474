#include "etde/inspect/summary.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "etde/params.h"

namespace etde::inspect {

double MedianInPlace(std::span<float> values) {
  const std::size_t n = values.size();
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(values.begin(), middle, values.end());
  const double upper = *middle;
  if (n % 2 == 1) return upper;
  // Even count: the lower middle is the largest of the part nth_element put before `middle`.
  const double lower = *std::max_element(values.begin(), middle);
  return 0.5 * (lower + upper);
}

void SummaryBuilder::Add(const Frame& frame, double gravity_norm) {
  RecordingSummary& s = summary_;
  if (s.frames == 0) {
    s.width = frame.width;
    s.height = frame.height;
  } else if (frame.width != s.width || frame.height != s.height) {
    s.uniform_resolution = false;
  }

  // Ranges of the valid points into the reused buffer.
  if (ranges_.size() < frame.points.size()) ranges_.resize(frame.points.size());
  std::size_t valid = 0;
  float range_min = 0;
  float range_max = 0;
  for (const PointXYZI& p : frame.points) {
    if (!p.valid()) continue;
    const float r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    if (valid == 0 || r < range_min) range_min = r;
    if (valid == 0 || r > range_max) range_max = r;
    ranges_[valid++] = r;
  }
  const double ratio = frame.points.empty()
                           ? 0.0
                           : static_cast<double>(valid) / static_cast<double>(frame.points.size());
  valid_ratio_sum_ += ratio;
  if (!s.valid_ratio_min || ratio < *s.valid_ratio_min) {
    s.valid_ratio_min = ratio;
    s.valid_ratio_min_frame = frame.meta.index;
  }
  if (valid == 0) {
    ++s.frames_without_valid_points;
  } else {
    frame_medians_.push_back(static_cast<float>(MedianInPlace({ranges_.data(), valid})));
    if (!s.range_min_m || range_min < *s.range_min_m) s.range_min_m = range_min;
    if (!s.range_max_m || range_max > *s.range_max_m) s.range_max_m = range_max;
  }

  const double odometer = frame.meta.odometer_m;
  if (s.odometer_last_m && odometer < *s.odometer_last_m) {
    s.odometer_monotonic = false;
    ++s.odometer_decreases;
  }
  if (!s.odometer_first_m) s.odometer_first_m = odometer;
  s.odometer_last_m = odometer;

  if (!s.gravity_norm_min || gravity_norm < *s.gravity_norm_min) s.gravity_norm_min = gravity_norm;
  if (!s.gravity_norm_max || gravity_norm > *s.gravity_norm_max) s.gravity_norm_max = gravity_norm;
  gravity_.push_back(frame.meta.gravity.normalized());

  if (frame.meta.has_stamp) {
    if (s.frames_with_stamp == 0) first_stamp_ns_ = frame.meta.stamp_ns;
    last_stamp_ns_ = frame.meta.stamp_ns;
    ++s.frames_with_stamp;
  }
  ++s.frames;
}

RecordingSummary SummaryBuilder::Finish() const {
  RecordingSummary s = summary_;
  if (s.frames > 0) s.valid_ratio_mean = valid_ratio_sum_ / static_cast<double>(s.frames);
  if (!frame_medians_.empty()) {
    std::vector<float> medians = frame_medians_;
    s.range_median_m = MedianInPlace(medians);
  }
  if (!gravity_.empty()) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& g : gravity_) sum += g;
    if (sum.norm() > 1e-12) {
      const Eigen::Vector3d mean = sum.normalized();
      double max_angle = 0;
      for (const Eigen::Vector3d& g : gravity_)
        max_angle = std::max(max_angle, std::atan2(g.cross(mean).norm(), g.dot(mean)));
      s.gravity_mean_direction = mean;
      s.gravity_max_deviation_deg = RadToDeg(max_angle);
      const Eigen::Vector3d down(0, 0, 1);
      s.gravity_angle_to_camera_down_deg =
          RadToDeg(std::atan2(mean.cross(down).norm(), mean.dot(down)));
    }
  }
  if (s.frames_with_stamp >= 2) {
    s.mean_frame_interval_s = static_cast<double>(last_stamp_ns_ - first_stamp_ns_) * 1e-9 /
                              static_cast<double>(s.frames_with_stamp - 1);
  }
  return s;
}

RecordingSummary SummarizeRecording(io::RecordingReader& reader, const ProgressCallback& progress) {
  SummaryBuilder builder;
  Frame frame;
  for (std::size_t i = 0; i < reader.size(); ++i) {
    reader.Read(i, frame);
    builder.Add(frame, reader.gravity_norm(i));
    if (progress) progress(i + 1, reader.size());
  }
  return builder.Finish();
}

namespace {

template <typename T>
nlohmann::json OrNull(const std::optional<T>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

std::string Fixed(const std::optional<double>& value, int decimals, const char* unit = "") {
  if (!value) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f%s", decimals, *value, unit);
  return buffer;
}

}  // namespace

nlohmann::json SummaryToJson(const RecordingSummary& s) {
  nlohmann::json j;
  j["frames"] = s.frames;
  j["resolution"] = {
      {"width", s.frames ? nlohmann::json(s.width) : nlohmann::json(nullptr)},
      {"height", s.frames ? nlohmann::json(s.height) : nlohmann::json(nullptr)},
      {"organized", s.frames ? nlohmann::json(s.height > 1) : nlohmann::json(nullptr)},
      {"uniform", s.uniform_resolution}};
  j["valid_ratio"] = {{"mean", OrNull(s.valid_ratio_mean)},
                      {"min", OrNull(s.valid_ratio_min)},
                      {"min_frame", OrNull(s.valid_ratio_min_frame)}};
  j["range_m"] = {{"min", OrNull(s.range_min_m)},
                  {"median", OrNull(s.range_median_m)},
                  {"max", OrNull(s.range_max_m)},
                  {"frames_without_valid_points", s.frames_without_valid_points}};
  nlohmann::json span = nullptr;
  if (s.odometer_first_m && s.odometer_last_m) span = *s.odometer_last_m - *s.odometer_first_m;
  j["odometer_m"] = {{"first", OrNull(s.odometer_first_m)},
                     {"last", OrNull(s.odometer_last_m)},
                     {"span", span},
                     {"monotonic", s.odometer_monotonic},
                     {"decreases", s.odometer_decreases}};
  nlohmann::json mean = nullptr;
  if (s.gravity_mean_direction) {
    const Eigen::Vector3d& g = *s.gravity_mean_direction;
    mean = nlohmann::json::array({g.x(), g.y(), g.z()});
  }
  j["gravity"] = {{"norm_min", OrNull(s.gravity_norm_min)},
                  {"norm_max", OrNull(s.gravity_norm_max)},
                  {"mean_direction", mean},
                  {"max_deviation_deg", OrNull(s.gravity_max_deviation_deg)},
                  {"angle_to_camera_down_deg", OrNull(s.gravity_angle_to_camera_down_deg)}};
  j["stamps"] = {{"frames_with_stamp", s.frames_with_stamp},
                 {"mean_interval_s", OrNull(s.mean_frame_interval_s)}};
  return j;
}

std::string SummaryToText(const RecordingSummary& s) {
  std::ostringstream out;
  out << "frames:        " << s.frames << "\n";
  if (s.frames == 0) return out.str();
  out << "resolution:    " << s.width << " x " << s.height
      << (s.height > 1 ? " (organized)" : " (unorganized)")
      << (s.uniform_resolution ? "" : ", NOT uniform: some frames differ") << "\n";
  out << "valid points:  mean "
      << Fixed(s.valid_ratio_mean ? *s.valid_ratio_mean * 100 : s.valid_ratio_mean, 1, " %")
      << ", min "
      << Fixed(s.valid_ratio_min ? *s.valid_ratio_min * 100 : s.valid_ratio_min, 1, " %");
  if (s.valid_ratio_min_frame) out << " (frame " << *s.valid_ratio_min_frame << ")";
  out << "\n";
  out << "range |p|:     min " << Fixed(s.range_min_m, 3, " m") << ", median "
      << Fixed(s.range_median_m, 3, " m") << " (median of frame medians), max "
      << Fixed(s.range_max_m, 3, " m");
  if (s.frames_without_valid_points > 0)
    out << "; " << s.frames_without_valid_points << " frame(s) without valid points";
  out << "\n";
  out << "odometer:      first " << Fixed(s.odometer_first_m, 3, " m") << ", last "
      << Fixed(s.odometer_last_m, 3, " m") << ", span "
      << Fixed(*s.odometer_last_m - *s.odometer_first_m, 3, " m") << ", "
      << (s.odometer_monotonic
              ? "monotonic"
              : "NOT monotonic (" + std::to_string(s.odometer_decreases) + " decrease(s))")
      << "\n";
  out << "gravity:       |g| in csv " << Fixed(s.gravity_norm_min, 4) << ".."
      << Fixed(s.gravity_norm_max, 4);
  if (s.gravity_mean_direction) {
    const Eigen::Vector3d& g = *s.gravity_mean_direction;
    char buffer[96];
    std::snprintf(buffer, sizeof buffer, ", mean direction (%.4f, %.4f, %.4f)", g.x(), g.y(),
                  g.z());
    out << buffer << ", max deviation " << Fixed(s.gravity_max_deviation_deg, 2, " deg") << ", "
        << Fixed(s.gravity_angle_to_camera_down_deg, 2, " deg") << " from camera +Z";
  }
  out << "\n";
  out << "stamps:        " << s.frames_with_stamp << " of " << s.frames << " frames";
  if (s.mean_frame_interval_s)
    out << ", mean interval " << Fixed(*s.mean_frame_interval_s * 1000.0, 1, " ms");
  out << "\n";
  return out.str();
}

}  // namespace etde::inspect
