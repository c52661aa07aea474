#include "etde/dds/health_json.h"

#include <string>

#include "etde/dds/qos.h"

namespace etde::dds {

std::string_view StateName(etde_msg_ComponentState state) {
  switch (state) {
    case etde_msg_STATE_STARTING:
      return "starting";
    case etde_msg_STATE_RUNNING:
      return "running";
    case etde_msg_STATE_DEGRADED:
      return "DEGRADED";
    case etde_msg_STATE_STOPPING:
      return "stopping";
  }
  return "?";
}

nlohmann::ordered_json HealthToJson(const etde_msg_Health& h) {
  return {
      {"component", std::string(h.component)},
      {"stamp_ns", h.stamp_ns},
      {"state", std::string(StateName(h.state))},
      {"detail", std::string(h.detail)},
      {"frame_rate_hz", h.frame_rate_hz},
      {"processing_p50_s", h.processing_p50_s},
      {"processing_p99_s", h.processing_p99_s},
      {"processing_max_s", h.processing_max_s},
      {"processed", h.processed},
      {"deadline_missed", h.deadline_missed},
      {"liveliness_lost", h.liveliness_lost},
      {"dropped", h.dropped},
      {"rejected", h.rejected},
      {"late", h.late},
      {"degraded_reports", h.degraded_reports},
      {"requested_incompatible_qos", h.requested_incompatible_qos},
      {"offered_incompatible_qos", h.offered_incompatible_qos},
      {"last_incompatible_policy", h.last_incompatible_policy},
      {"last_incompatible_policy_name",
       std::string(QosPolicyName(static_cast<int>(h.last_incompatible_policy)))},
  };
}

}  // namespace etde::dds
