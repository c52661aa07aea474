#include "etde/sim/ground_truth_json.h"

#include <nlohmann/json.hpp>

#include "etde/params.h"

namespace etde::sim {

namespace {

nlohmann::json FeatureJson(const FeatureTruth& f) {
  return {{"kind", f.kind == FeatureKind::kElbow ? "elbow" : "tee"},
          {"segment", f.segment_index},
          {"distance_m", f.distance_m},
          {"theta_deg", RadToDeg(f.theta)},
          {"radius_m", f.radius_m},
          {"length_m", f.length_m},
          {"start_station_m", f.start_station_m}};
}

}  // namespace

std::string GroundTruthJson(const FrameTruth& t) {
  nlohmann::json j;
  j["frame"] = t.frame_index;
  j["time_s"] = t.time_s;
  j["station_m"] = t.station_m;
  j["odometer_m"] = t.odometer_m;
  j["segment"] = t.segment_index;
  j["in_straight"] = t.in_straight;
  const PipePose& p = t.pose;
  j["pose"] = {{"d_max_m", p.d_max},
               {"d_min_m", p.d_min},
               {"roll_deg", RadToDeg(p.roll)},
               {"pitch_deg", RadToDeg(p.pitch)},
               {"yaw_deg", RadToDeg(p.yaw)},
               {"dy_m", p.dy},
               {"dz_m", p.dz},
               {"ovality_angle_deg", RadToDeg(p.ovality_angle)}};
  nlohmann::json features = nlohmann::json::array();
  nlohmann::json elbow = nullptr;
  nlohmann::json tee = nullptr;
  for (const FeatureTruth& f : t.features) {
    features.push_back(FeatureJson(f));
    // The nearest feature of each kind not yet passed, in the offline output's shape.
    nlohmann::json& slot = f.kind == FeatureKind::kElbow ? elbow : tee;
    if (slot.is_null()) {
      slot = {{"theta_deg", RadToDeg(f.theta)},
              {"radius_m", f.radius_m},
              {"distance_m", f.distance_m},
              {"length_m", f.length_m}};
    }
  }
  j["features"] = std::move(features);
  j["elbow"] = std::move(elbow);
  j["tee"] = std::move(tee);
  return j.dump();
}

}  // namespace etde::sim
