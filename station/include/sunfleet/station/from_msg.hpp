#pragma once
// The station's view of the Telemetry and MissionPlan topics' samples: what StationNode makes of
// them as they arrive, and what a recording's samples become when read back (the GUI's replay).
// Callers include <sunfleet/msg/sunfleet.h> for the message types.

#include <sunfleet/station/fleet.hpp>
#include <sunfleet/station/plan.hpp>

namespace sunfleet::msg {
class Telemetry;
class MissionPlan;
}  // namespace sunfleet::msg

namespace sunfleet::station {

/// Throws std::runtime_error for a flight state the IDL does not have.
Telemetry from_msg(const msg::Telemetry& sample);
Plan from_msg(const msg::MissionPlan& sample);

}  // namespace sunfleet::station
