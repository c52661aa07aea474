#include "etde/offline/report_json.h"

#include <cmath>
#include <optional>
#include <sstream>

#include "etde/params.h"

namespace etde::offline {
namespace {

// A number, or null for an unknown (or non-finite: never print a made-up number).
Json Number(std::optional<double> value) {
  if (!value || !std::isfinite(*value)) return nullptr;
  return *value;
}

Json Degrees(std::optional<double> radians) {
  if (!radians) return nullptr;
  return Number(RadToDeg(*radians));
}

// Direction angles in (-180, 180] (docs/conventions.md).
Json DirectionDegrees(std::optional<double> radians) {
  if (!radians || !std::isfinite(*radians)) return nullptr;
  double deg = std::remainder(RadToDeg(*radians), 360.0);  // [-180, 180]
  if (deg <= -180.0) deg += 360.0;
  return deg;
}

Json PoseJson(const PoseResult& pose) {
  const bool ok = pose.ok();
  auto value = [ok](double v) -> std::optional<double> {
    if (!ok) return std::nullopt;
    return v;
  };
  const PipePose& p = pose.pose;
  Json j = Json::object();
  j["d_max"] = Number(value(p.d_max));
  j["d_min"] = Number(value(p.d_min));
  j["roll_deg"] = Degrees(value(p.roll));
  j["pitch_deg"] = Degrees(value(p.pitch));
  j["yaw_deg"] = Degrees(value(p.yaw));
  j["dy"] = Number(value(p.dy));
  j["dz"] = Number(value(p.dz));
  return j;
}

template <typename Estimate>
Json FeatureJson(const std::optional<Estimate>& estimate) {
  Json j = Json::object();
  if (!estimate) {
    // The class says this feature, but its path left no estimate: every parameter unknown.
    j["theta_deg"] = nullptr;
    j["radius_m"] = nullptr;
    j["distance_m"] = nullptr;
    j["length_m"] = nullptr;
    return j;
  }
  j["theta_deg"] = DirectionDegrees(estimate->theta);
  j["radius_m"] = Number(estimate->radius);
  j["distance_m"] = Number(estimate->distance);
  j["length_m"] = Number(estimate->length);
  return j;
}

// A tracked value and its σ as two keys: NAME and NAME_sigma (null when unknown).
void TrackedJson(Json& j, const char* name, const char* sigma_name, const TrackedValue& v,
                 bool angle) {
  if (!v.known) {
    j[name] = nullptr;
    j[sigma_name] = nullptr;
    return;
  }
  j[name] = angle ? DirectionDegrees(v.value) : Number(v.value);
  j[sigma_name] = angle ? Number(RadToDeg(v.sigma)) : Number(v.sigma);
}

Json BendJson(const BendReport& bend) {
  if (bend.state == BendState::kNone) return nullptr;
  Json j = Json::object();
  j["state"] = std::string(ToString(bend.state));
  j["start_distance_m"] = Number(bend.start_distance_m);
  j["arc_m"] = Number(bend.arc_m);
  j["remaining_m"] = Number(bend.remaining_m);
  j["theta_deg"] = DirectionDegrees(bend.theta);
  j["radius_m"] = Number(bend.radius);
  j["length_m"] = Number(bend.length);
  return j;
}

}  // namespace

Json TracksToJson(const FeatureTracks& tracks) {
  Json a = Json::array();
  for (int i = 0; i < tracks.count; ++i) {
    const FeatureTrack& t = tracks.tracks[static_cast<std::size_t>(i)];
    Json j = Json::object();
    j["id"] = t.id;
    j["kind"] = std::string(ToString(t.kind));
    j["status"] = std::string(ToString(t.status));
    j["first_seen_odometer_m"] = Number(t.first_seen_odometer_m);
    j["detections"] = t.detections;
    TrackedJson(j, "theta_deg", "theta_sigma_deg", t.theta, true);
    TrackedJson(j, "radius_m", "radius_sigma_m", t.radius, false);
    TrackedJson(j, "distance_m", "distance_sigma_m", t.distance, false);
    TrackedJson(j, "length_m", "length_sigma_m", t.length, false);
    a.push_back(std::move(j));
  }
  return a;
}

Json ReportToJson(const FrameReport& report, const FeatureTracks& tracks) {
  Json j = ReportToJson(report);
  j["tracks"] = TracksToJson(tracks);
  return j;
}

std::string ReportToJsonLine(const FrameReport& report, const FeatureTracks& tracks) {
  return ReportToJson(report, tracks).dump();
}

Json ReportToJson(const FrameReport& report) {
  Json j = Json::object();
  j["frame"] = report.frame_index;
  j["odometer_m"] = Number(report.odometer_m);
  j["pipe_type"] = std::string(ToString(report.pipe_type));
  j["pose"] = PoseJson(report.pose);
  j["elbow"] = report.pipe_type == PipeType::kElbow ? FeatureJson(report.elbow) : Json(nullptr);
  j["tee"] = report.pipe_type == PipeType::kTee ? FeatureJson(report.tee) : Json(nullptr);
  j["bend"] = BendJson(report.bend);
  return j;
}

std::string ReportToJsonLine(const FrameReport& report) {
  return ReportToJson(report).dump();
}

Json PreviewToJson(const PreviewCloud& preview) {
  Json j = Json::object();
  j["frame"] = preview.frame_index;
  j["stamp_ns"] = preview.has_stamp ? Json(preview.stamp_ns) : Json(nullptr);
  j["odometer_m"] = Number(preview.odometer_m);
  j["band_near_m"] = Number(preview.band_near_m);
  j["band_far_m"] = Number(preview.band_far_m);
  j["band_points"] = preview.band_points;
  j["stride"] = preview.stride;
  Json points = Json::array();
  for (const PointXYZI& p : preview.points) {
    points.push_back({static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(p.z),
                      static_cast<double>(p.intensity)});
  }
  j["points"] = std::move(points);
  return j;
}

std::string DescribeDiagnostics(const FrameReport& report) {
  std::ostringstream out;
  auto sep = [&out]() {
    if (out.tellp() > 0) out << "; ";
  };
  if (!report.pose.ok()) {
    sep();
    out << "pose fit failed: " << ToString(report.pose.status) << " (" << report.pose.num_sampled
        << " sampled, " << report.pose.num_inliers << " inliers)";
  }
  if (report.degraded) {
    sep();
    out << "degraded report";
    if (!report.elbow) out << ", elbow path result missing";
    if (!report.tee) out << ", tee path result missing";
  }
  if (report.pipe_type == PipeType::kElbow && report.tee && report.tee->detected) {
    sep();
    out << "tee path also detected (elbow takes precedence, §4.2)";
  }
  if (report.pipe_type != PipeType::kStraight && !report.pose.ok()) {
    sep();
    out << "feature reported without a trusted pose";
  }
  return out.str();
}

namespace {

std::string Text(const nlohmann::json& j) {
  return j.dump();
}

std::string Compare(const nlohmann::json& a, const nlohmann::json& b, double tolerance,
                    const std::string& path) {
  const std::string where = path.empty() ? "(root)" : path;
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>();
    const double y = b.get<double>();
    if (!(std::abs(x - y) <= tolerance)) return where + ": " + Text(a) + " vs " + Text(b);
    return {};
  }
  if (a.type() != b.type()) return where + ": " + Text(a) + " vs " + Text(b);
  if (a.is_object()) {
    for (const auto& [key, value] : a.items()) {
      const std::string sub = path.empty() ? key : path + "." + key;
      if (!b.contains(key)) return sub + ": present vs missing";
      std::string diff = Compare(value, b.at(key), tolerance, sub);
      if (!diff.empty()) return diff;
    }
    for (const auto& [key, value] : b.items()) {
      if (!a.contains(key)) return (path.empty() ? key : path + "." + key) + ": missing vs present";
    }
    return {};
  }
  if (a.is_array()) {
    if (a.size() != b.size())
      return where + ": array sizes " + std::to_string(a.size()) + " vs " +
             std::to_string(b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      std::string diff = Compare(a[i], b[i], tolerance, where + "[" + std::to_string(i) + "]");
      if (!diff.empty()) return diff;
    }
    return {};
  }
  if (a != b) return where + ": " + Text(a) + " vs " + Text(b);
  return {};
}

}  // namespace

std::string CompareReportJson(const nlohmann::json& a, const nlohmann::json& b, double tolerance) {
  return Compare(a, b, tolerance, "");
}

}  // namespace etde::offline
