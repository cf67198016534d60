// Arbitrary MissionPlan and Command samples, as a vehicle hears them, through the IDL conversion
// and the vehicle's plan validator (the gate in front of its 1 kHz loop): NaN, infinities, speeds
// and holds far out of range, thousands of waypoints, long ids, enum values the IDL lacks. A plan
// the validator accepts must hold only values the loop can fly.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>

#include <sunfleet/dds/contract.hpp>
#include <sunfleet/vehicle/plan_validator.hpp>

namespace sd = sunfleet::dds_io;
namespace vh = sunfleet::vehicle;
namespace msg = sunfleet::msg;

namespace {

/// The shipped default field's fence (m) and no-fly zone, altitude 0.5..60 m.
const vh::PlanValidator& validator() {
  static const vh::PlanValidator v(vh::Geofence({{-15, -15}, {28, -15}, {28, 32}, {-15, 32}}, {.min_m = 0.5, .max_m = 60.0},
                                                {{{17, 5}, {23, 5}, {23, 11}, {17, 11}}}));
  return v;
}

double number(FuzzedDataProvider& data, double lo, double hi) {
  return data.ConsumeBool() ? data.ConsumeFloatingPointInRange(lo, hi) : data.ConsumeFloatingPoint<double>();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  FuzzedDataProvider data(bytes, size);
  msg::MissionPlan m;
  m.vehicle_id(data.ConsumeRandomLengthString(300));
  m.plan_id(data.ConsumeRandomLengthString(300));
  m.stamp_s(number(data, 0.0, 1e4));
  m.capture_spacing_m(number(data, 0.0, 20.0));
  const std::size_t n = data.ConsumeIntegralInRange<std::size_t>(0, 1500);
  for (std::size_t i = 0; i < n && data.remaining_bytes() > 0; ++i) {
    msg::Waypoint w;
    w.position_m({number(data, -20.0, 35.0), number(data, -20.0, 35.0), number(data, -1.0, 70.0)});
    w.yaw_rad(number(data, -7.0, 7.0));
    w.speed_mps(number(data, -1.0, 8.0));
    w.capture(data.ConsumeBool());
    w.hold_s(number(data, -1.0, 100.0));
    m.waypoints().push_back(w);
  }
  std::optional<Eigen::Vector3d> from;
  if (data.ConsumeBool()) from = Eigen::Vector3d(number(data, -20, 35), number(data, -20, 35), number(data, 0, 70));
  const sunfleet::fleet::Plan plan = sd::from_msg(m);
  if (validator().check(plan, from).accepted) {
    if (plan.waypoints.size() > validator().limits().max_waypoints) __builtin_trap();
    if (!std::isfinite(plan.capture_spacing_m) || plan.capture_spacing_m < 0.0) __builtin_trap();
    for (const auto& w : plan.waypoints) {
      if (!w.position_m.allFinite() || !std::isfinite(w.yaw_rad) || !std::isfinite(w.hold_s) || w.hold_s < 0.0) {
        __builtin_trap();
      }
      if (!(w.speed_mps > 0.0 && w.speed_mps <= validator().limits().max_speed_mps)) __builtin_trap();
      if (!validator().geofence().altitude_ok(w.position_m.z())) __builtin_trap();
    }
  }
  (void)sd::from_msg(static_cast<msg::CommandKind>(data.ConsumeIntegral<std::int32_t>()));
  return 0;
}
