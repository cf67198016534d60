#pragma once
// What flying costs the battery, by the vehicle's own model (vehicle_sim's Battery): the rotors'
// shaft power (flight::shaft_power) delivered over the motors' efficiency.

#include "sunfleet/flight/params.hpp"

namespace sunfleet::planner {

/// Electrical power of a hover, W: each rotor at ω = √(m g / (4 b)), shaft power 4 d ω³, over
/// `efficiency` (shaft / electrical, 0..1]. Forward flight at the planner's speeds costs the
/// same within a percent (the airframe drag is tiny), so it prices every second of flight.
/// Throws std::invalid_argument for an efficiency outside (0, 1].
double hover_power_w(const flight::Params& params, double efficiency);

}  // namespace sunfleet::planner
