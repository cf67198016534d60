#pragma once
// What a fleet plan will cost, for the operator to judge before dispatch: what a survey
// planner shows (captures, flight time, ground resolution) plus the fleet split.

#include <nlohmann/json.hpp>
#include <string>

#include "sunfleet/planner/fleet.hpp"

namespace sunfleet::planner {

/// {"panels", "unreachable": [{"panel_id", "zone", "reason"}], "lines", "blocks", "height_m", "capture_spacing_m", "speed_mps",
///  "gsd_centre_m_per_px", "gsd_worst_m_per_px", "hover_power_w", "captures", "flight_time_s",
///  "energy_wh", "end_s", "lower_bound_s", "drones": [{"id", "home", "end_s", "captures",
///  "flight_time_s", "energy_wh", "panels", "sorties": [{"start_s", "duration_s", "energy_wh",
///  "captures", "distance_m", "lines", "panels", "waypoints"}], and for a drone without
///  sorties "idle_reason"}]}; seconds of sim time.
nlohmann::json estimate_json(const FleetPlan& plan);

/// The same as a text table: the sweep's figures (with the unreachable panels and why), then one line per drone and sortie (a drone
/// without sorties: "-" and why it is idle).
std::string estimate_table(const FleetPlan& plan);

}  // namespace sunfleet::planner
