#pragma once
// What the station refuses from the network before it reaches the fleet registry (and from there a
// mission's decisions): samples whose values no working vehicle sends.

#include <optional>
#include <string>

#include <sunfleet/station/fleet.hpp>

namespace sunfleet::station {

/// Why `t` cannot be a vehicle's telemetry ("position_m is not finite", "battery_percent 140 is
/// outside 0..100", ...); std::nullopt when every value is in range. Ids longer than 255
/// characters (the vehicle's own limit) are refused too.
std::optional<std::string> telemetry_problem(const Telemetry& t);

}  // namespace sunfleet::station
