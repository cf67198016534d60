#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <sunfleet/fleet/contract.hpp>

namespace sunfleet::station {

using fleet::Plan;
using fleet::Waypoint;

/// Parses a waypoint file's text:
/// `{"plan_id": "p1", "capture_spacing": 4, "waypoints": [{"position": [x, y, z], "yaw": 0, "speed": 2,
///   "capture": false, "hold": 0}, ...]}` (metres, radians, m/s, seconds; yaw, speed, capture and
/// hold are optional with the defaults of Waypoint, capture_spacing (m) defaults to 0). Checks what an operator gets wrong: valid
/// JSON (which has no NaN, and numbers too large for a double are refused), a non-empty plan_id,
/// at least one waypoint, numbers where numbers belong, a positive speed, a hold that is not
/// negative, no unknown keys. Whether the vehicle can fly it (limits, geofence) is for the
/// vehicle to say. Throws std::invalid_argument naming `source`, the waypoint and the key.
Plan parse_plan(std::string_view text, const std::string& source);

/// parse_plan() of a file; also throws std::invalid_argument naming a file that cannot be read.
Plan load_plan(const std::filesystem::path& file);

}  // namespace sunfleet::station
