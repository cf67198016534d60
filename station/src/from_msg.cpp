#include "sunfleet/station/from_msg.hpp"

#include <stdexcept>
#include <string>

#include <sunfleet/msg/sunfleet.h>

namespace sunfleet::station {
namespace {

FlightState from_msg(msg::FlightState state) {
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
  throw std::runtime_error("telemetry: unknown flight state " + std::to_string(static_cast<int>(state)));
}

Eigen::Vector3d vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

}  // namespace

Telemetry from_msg(const msg::Telemetry& t) {
  return {.vehicle_id = t.vehicle_id(),
          .stamp_s = t.stamp_s(),
          .state = from_msg(t.state()),
          .position_m = vec(t.position_m()),
          .velocity_mps = vec(t.velocity_mps()),
          .attitude_rad = vec(t.attitude_rad()),
          .battery_percent = t.battery_percent(),
          .plan_id = t.plan_id(),
          .waypoint_index = t.waypoint_index(),
          .tracking_error_m = t.tracking_error_m(),
          .reference_m = vec(t.reference_m()),
          .inputs = {t.inputs()[0], t.inputs()[1], t.inputs()[2], t.inputs()[3]}};
}

Plan from_msg(const msg::MissionPlan& m) {
  Plan plan{.plan_id = m.plan_id(), .waypoints = {}, .capture_spacing_m = m.capture_spacing_m()};
  for (const msg::Waypoint& w : m.waypoints()) {
    plan.waypoints.push_back({.position_m = vec(w.position_m()),
                              .yaw_rad = w.yaw_rad(),
                              .speed_mps = w.speed_mps(),
                              .capture = w.capture(),
                              .hold_s = w.hold_s()});
  }
  return plan;
}

}  // namespace sunfleet::station
