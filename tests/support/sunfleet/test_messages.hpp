#pragma once
// Topic samples with every field set, for tests and benchmarks that send them.

#include <string>

#include <sunfleet/msg/sunfleet.h>

namespace sunfleet::test {

/// A Telemetry sample of vehicle `id` in flight, every field non-zero.
inline msg::Telemetry sample_telemetry(const std::string& id) {
  msg::Telemetry t;
  t.vehicle_id(id);
  t.stamp_s(12.5);
  t.state(msg::FLIGHT_STATE_FLYING_PLAN);
  t.position_m({10.0, -4.25, 12.0});
  t.velocity_mps({1.5, 0.0, -0.25});
  t.attitude_rad({0.01, -0.02, 1.5707963267948966});
  t.body_rates_radps({0.1, 0.2, -0.3});
  t.battery_percent(87.5);
  t.battery_voltage_v(15.8);
  t.battery_energy_wh(61.25);
  t.plan_id("row-3-sweep");
  t.waypoint_index(4);
  t.tracking_error_m(0.042);
  t.reference_m({10.02, -4.25, 12.03});
  t.inputs({16.2, 0.01, -0.02, 0.003});
  return t;
}

}  // namespace sunfleet::test
