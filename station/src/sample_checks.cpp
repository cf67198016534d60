#include "sunfleet/station/sample_checks.hpp"

#include <cmath>

#include <fmt/format.h>

#include "sunfleet/fleet/contract.hpp"

namespace sunfleet::station {

namespace {

/// Far beyond any field (a 100 MW plant is 1.5 km across) and any quadrotor's speed, m and m/s.
constexpr double kMaxDistanceM = 1e6;
constexpr double kMaxSpeedMps = 1e3;

}  // namespace

std::optional<std::string> telemetry_problem(const Telemetry& t) {
  if (std::string problem = fleet::vehicle_id_problem(t.vehicle_id); !problem.empty()) return problem;
  if (t.plan_id.size() > 1024) return fmt::format("plan_id of {} characters", t.plan_id.size());
  if (!std::isfinite(t.stamp_s) || t.stamp_s < 0.0) return fmt::format("stamp_s {} is not a sim time", t.stamp_s);
  const auto vector = [](const char* name, const auto& v, double bound) -> std::optional<std::string> {
    if (!v.allFinite()) return fmt::format("{} is not finite", name);
    if (v.cwiseAbs().maxCoeff() > bound) return fmt::format("{} is beyond {:g}", name, bound);
    return std::nullopt;
  };
  if (auto p = vector("position_m", t.position_m, kMaxDistanceM)) return p;
  if (auto p = vector("velocity_mps", t.velocity_mps, kMaxSpeedMps)) return p;
  if (auto p = vector("attitude_rad", t.attitude_rad, 100.0)) return p;
  if (auto p = vector("reference_m", t.reference_m, kMaxDistanceM)) return p;
  if (!t.inputs.allFinite()) return std::string("inputs are not finite");
  if (!(t.battery_percent >= 0.0 && t.battery_percent <= 100.0)) {
    return fmt::format("battery_percent {} is outside 0..100", t.battery_percent);
  }
  if (!std::isfinite(t.tracking_error_m) || t.tracking_error_m < 0.0) {
    return fmt::format("tracking_error_m {} is not a distance", t.tracking_error_m);
  }
  if (t.waypoint_index < -1) return fmt::format("waypoint_index {} is below -1", t.waypoint_index);
  return std::nullopt;
}

}  // namespace sunfleet::station
