#include "sunfleet/station/from_msg.hpp"

#include <stdexcept>
#include <string>

#include <sunfleet/dds/contract.hpp>

namespace sunfleet::station {
namespace {

FlightState state_of(msg::FlightState state) {
  if (const auto s = dds_io::from_msg(state)) return *s;
  throw std::runtime_error("telemetry: unknown flight state " + std::to_string(static_cast<int>(state)));
}

Eigen::Vector3d vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

}  // namespace

Telemetry from_msg(const msg::Telemetry& t) {
  return {.vehicle_id = t.vehicle_id().to_string(),
          .stamp_s = t.stamp_s(),
          .state = state_of(t.state()),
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

}  // namespace sunfleet::station
