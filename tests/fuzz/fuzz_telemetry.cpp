// Arbitrary Telemetry samples (NaN, infinities, huge values, long ids) through the station's
// checks into the fleet registry, the way StationNode hands them on.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstddef>
#include <cstdint>

#include <sunfleet/station/fleet.hpp>
#include <sunfleet/station/sample_checks.hpp>

namespace st = sunfleet::station;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  st::FleetRegistry fleet({.degraded_after = std::chrono::milliseconds(5), .lost_after = std::chrono::milliseconds(20)});
  st::TimePoint now{};
  while (in.remaining_bytes() > 0) {
    st::Telemetry t;
    t.vehicle_id = in.ConsumeRandomLengthString(300);
    t.stamp_s = in.ConsumeFloatingPoint<double>();
    t.state = static_cast<st::FlightState>(in.ConsumeIntegralInRange<int>(0, 7));
    for (int i = 0; i < 3; ++i) {
      t.position_m[i] = in.ConsumeFloatingPoint<double>();
      t.velocity_mps[i] = in.ConsumeFloatingPoint<double>();
      t.attitude_rad[i] = in.ConsumeFloatingPoint<double>();
      t.reference_m[i] = in.ConsumeFloatingPoint<double>();
    }
    t.battery_percent = in.ConsumeFloatingPoint<double>();
    t.plan_id = in.ConsumeRandomLengthString(64);
    t.waypoint_index = in.ConsumeIntegral<int>();
    t.tracking_error_m = in.ConsumeFloatingPoint<double>();
    now += std::chrono::milliseconds(in.ConsumeIntegralInRange<int>(0, 30));
    st::WriterKey writer{};
    writer[0] = in.ConsumeIntegral<std::uint8_t>();
    if (!st::telemetry_problem(t)) {
      fleet.ingest(t, now, writer, writer);
      fleet.set_plan(t.vehicle_id, t.plan_id, in.ConsumeIntegralInRange<std::size_t>(0, 2000));
    }
    fleet.expire(now);
    (void)fleet.drain_events();
  }
  (void)fleet.snapshot();
  return 0;
}
