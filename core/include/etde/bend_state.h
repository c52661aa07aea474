// Where the camera is relative to the elbow it last detected (BendNavigator, bend_navigator.h):
// the bend state a report carries (docs/conventions.md "Offline results", key `bend`).
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace etde {

enum class BendState : std::uint8_t {
  kNone = 0,         // no elbow known ahead or around the camera
  kApproaching = 1,  // an elbow is known ahead: the odometer has not reached its S_E yet
  kInside = 2,       // the odometer has passed S_E and not yet the estimated elbow end E_E
  kLeaving = 3,      // past E_E (estimated), the straight-pipe pose not yet re-acquired
};
std::string_view ToString(BendState state);  // "none" | "approaching" | "inside" | "leaving"

// The navigator's view of the current elbow. Values it cannot support are nullopt.
struct BendReport {
  BendState state = BendState::kNone;
  std::optional<double> start_distance_m;  // approaching: predicted Δx_E to S_E (odometer)
  std::optional<double> arc_m;             // inside, leaving: centreline arc travelled since S_E
  std::optional<double> remaining_m;       // inside: l_E − arc, when l_E is known
  std::optional<double> theta;             // θ_E, radians, in the SCS of the entry straight
  std::optional<double> radius;            // R_E, metres
  std::optional<double> length;            // l_E, metres
};

}  // namespace etde
