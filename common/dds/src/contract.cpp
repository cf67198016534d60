#include "sunfleet/dds/contract.hpp"

#include <stdexcept>

namespace sunfleet::dds_io {

using fleet::CommandKind;
using fleet::FlightState;

msg::MissionPlan to_msg(const std::string& vehicle_id, const fleet::Plan& plan, double stamp_s) {
  msg::MissionPlan m;
  m.vehicle_id(vehicle_id);
  m.plan_id(plan.plan_id);
  m.stamp_s(stamp_s);
  m.capture_spacing_m(plan.capture_spacing_m);
  for (const fleet::Waypoint& w : plan.waypoints) {
    msg::Waypoint mw;
    mw.position_m({w.position_m.x(), w.position_m.y(), w.position_m.z()});
    mw.yaw_rad(w.yaw_rad);
    mw.speed_mps(w.speed_mps);
    mw.capture(w.capture);
    mw.hold_s(w.hold_s);
    m.waypoints().push_back(mw);
  }
  return m;
}

fleet::Plan from_msg(const msg::MissionPlan& m) {
  fleet::Plan plan{.plan_id = m.plan_id(), .waypoints = {}, .capture_spacing_m = m.capture_spacing_m()};
  for (const msg::Waypoint& w : m.waypoints()) {
    const auto& p = w.position_m();
    plan.waypoints.push_back({.position_m = {p[0], p[1], p[2]},
                              .yaw_rad = w.yaw_rad(),
                              .speed_mps = w.speed_mps(),
                              .capture = w.capture(),
                              .hold_s = w.hold_s()});
  }
  return plan;
}

msg::FlightState to_msg(FlightState state) {
  switch (state) {
    case FlightState::idle: return msg::FLIGHT_STATE_IDLE;
    case FlightState::taking_off: return msg::FLIGHT_STATE_TAKING_OFF;
    case FlightState::flying_plan: return msg::FLIGHT_STATE_FLYING_PLAN;
    case FlightState::holding: return msg::FLIGHT_STATE_HOLDING;
    case FlightState::returning_home: return msg::FLIGHT_STATE_RETURNING_HOME;
    case FlightState::landing: return msg::FLIGHT_STATE_LANDING;
    case FlightState::landed: return msg::FLIGHT_STATE_LANDED;
    case FlightState::failsafe: return msg::FLIGHT_STATE_FAILSAFE;
  }
  throw std::logic_error("unknown flight state " + std::to_string(static_cast<int>(state)));
}

std::optional<FlightState> from_msg(msg::FlightState state) {
  switch (state) {
    case msg::FLIGHT_STATE_IDLE: return FlightState::idle;
    case msg::FLIGHT_STATE_TAKING_OFF: return FlightState::taking_off;
    case msg::FLIGHT_STATE_FLYING_PLAN: return FlightState::flying_plan;
    case msg::FLIGHT_STATE_HOLDING: return FlightState::holding;
    case msg::FLIGHT_STATE_RETURNING_HOME: return FlightState::returning_home;
    case msg::FLIGHT_STATE_LANDING: return FlightState::landing;
    case msg::FLIGHT_STATE_LANDED: return FlightState::landed;
    case msg::FLIGHT_STATE_FAILSAFE: return FlightState::failsafe;
  }
  return std::nullopt;
}

msg::CommandKind to_msg(CommandKind kind) {
  switch (kind) {
    case CommandKind::takeoff: return msg::COMMAND_KIND_TAKEOFF;
    case CommandKind::land: return msg::COMMAND_KIND_LAND;
    case CommandKind::return_home: return msg::COMMAND_KIND_RETURN_HOME;
    case CommandKind::pause: return msg::COMMAND_KIND_PAUSE;
    case CommandKind::resume: return msg::COMMAND_KIND_RESUME;
    case CommandKind::abort: return msg::COMMAND_KIND_ABORT;
  }
  throw std::invalid_argument("command: unknown kind " + std::to_string(static_cast<int>(kind)));
}

std::optional<CommandKind> from_msg(msg::CommandKind kind) {
  switch (kind) {
    case msg::COMMAND_KIND_TAKEOFF: return CommandKind::takeoff;
    case msg::COMMAND_KIND_LAND: return CommandKind::land;
    case msg::COMMAND_KIND_RETURN_HOME: return CommandKind::return_home;
    case msg::COMMAND_KIND_PAUSE: return CommandKind::pause;
    case msg::COMMAND_KIND_RESUME: return CommandKind::resume;
    case msg::COMMAND_KIND_ABORT: return CommandKind::abort;
  }
  return std::nullopt;
}

}  // namespace sunfleet::dds_io
