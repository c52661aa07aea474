// etde/health samples as JSON: every field of the wire type, with the state and the last
// incompatible QoS policy also by name. The monitor's event log writes it; the interop tests
// compare what two DDS vendors decoded with it.
#pragma once

#include <nlohmann/json.hpp>
#include <string_view>

#include "etde_msgs.h"

namespace etde::dds {

// "starting", "running", "DEGRADED" (upper case: it is what an operator must notice), "stopping".
std::string_view StateName(etde_msg_ComponentState state);

nlohmann::ordered_json HealthToJson(const etde_msg_Health& health);

}  // namespace etde::dds
