#pragma once
// The one conversion between the topic samples and the fleet contract (sunfleet/fleet):
// station and vehicle both convert here, so the two sides read a sample the same way.

#include <optional>
#include <string>

#include <sunfleet/fleet/contract.hpp>
#include <sunfleet/msg/sunfleet.h>

namespace sunfleet::dds_io {

msg::MissionPlan to_msg(const std::string& vehicle_id, const fleet::Plan& plan, double stamp_s);
fleet::Plan from_msg(const msg::MissionPlan& sample);

msg::FlightState to_msg(fleet::FlightState state);
/// Empty for a value the IDL does not have (a sample from a newer or broken peer).
std::optional<fleet::FlightState> from_msg(msg::FlightState state);

msg::CommandKind to_msg(fleet::CommandKind kind);
/// Empty for a value the IDL does not have.
std::optional<fleet::CommandKind> from_msg(msg::CommandKind kind);

}  // namespace sunfleet::dds_io
