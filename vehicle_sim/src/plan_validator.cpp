#include "sunfleet/vehicle/plan_validator.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <sunfleet/bounded_json/message.hpp>

namespace sunfleet::vehicle {

namespace {

std::string str(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "+infinity" : "-infinity";
  return bounded_json::num(v);
}

std::string str(const Eigen::Vector2d& v) {
  std::ostringstream out;
  out << '(' << v.x() << ", " << v.y() << ')';
  return out.str();
}

/// The first non-finite field of a waypoint, by its name in the MissionPlan topic.
std::optional<std::string> non_finite_field(const Waypoint& w) {
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(w.position_m[k])) {
      return "position_m[" + std::to_string(k) + "] is " + str(w.position_m[k]);
    }
  }
  const std::pair<const char*, double> scalars[] = {
      {"yaw_rad", w.yaw_rad}, {"speed_mps", w.speed_mps}, {"hold_s", w.hold_s}};
  for (const auto& [name, value] : scalars) {
    if (!std::isfinite(value)) return std::string(name) + " is " + str(value);
  }
  return std::nullopt;
}

}  // namespace

PlanValidator::PlanValidator(Geofence geofence, PlanLimits limits)
    : geofence_(std::move(geofence)), limits_(limits) {
  if (limits_.max_waypoints == 0) {
    throw std::invalid_argument("plan limits: max_waypoints must be positive");
  }
  if (!(limits_.max_speed_mps > 0.0) || !std::isfinite(limits_.max_speed_mps)) {
    throw std::invalid_argument("plan limits: max_speed_mps must be positive and finite, got " +
                                str(limits_.max_speed_mps));
  }
  if (!(limits_.leg_sample_m > 0.0) || !std::isfinite(limits_.leg_sample_m)) {
    throw std::invalid_argument("plan limits: leg_sample_m must be positive and finite, got " +
                                str(limits_.leg_sample_m));
  }
}

Verdict PlanValidator::check(const Plan& plan, const std::optional<Eigen::Vector3d>& from) const {
  if (plan.plan_id.empty()) return Verdict::reject("the plan id is empty");
  const std::size_t n = plan.waypoints.size();
  if (n == 0) return Verdict::reject("the plan has no waypoints");
  if (n > limits_.max_waypoints) {
    return Verdict::reject("the plan has " + std::to_string(n) + " waypoints, at most " +
                           std::to_string(limits_.max_waypoints) + " are allowed");
  }
  if (!(std::isfinite(plan.capture_spacing_m) && plan.capture_spacing_m >= 0.0)) {
    return Verdict::reject("capture_spacing_m = " + str(plan.capture_spacing_m) +
                           " must be a distance of 0 m or more");
  }
  const AltitudeLimits& altitude = geofence_.altitude();
  for (std::size_t i = 0; i < n; ++i) {
    const Waypoint& w = plan.waypoints[i];
    const std::string name = "waypoint " + std::to_string(i);
    if (const auto bad = non_finite_field(w)) return Verdict::reject(name + ": " + *bad);
    if (!geofence_.altitude_ok(w.position_m.z())) {
      return Verdict::reject(name + ": altitude position_m[2] = " + str(w.position_m.z()) +
                             " m is outside the limits [" + str(altitude.min_m) + ", " +
                             str(altitude.max_m) + "] m");
    }
    if (!(w.speed_mps > 0.0) || w.speed_mps > limits_.max_speed_mps) {
      return Verdict::reject(name + ": speed_mps = " + str(w.speed_mps) + " is outside (0, " +
                             str(limits_.max_speed_mps) + "] m/s");
    }
    if (w.hold_s < 0.0) {
      return Verdict::reject(name + ": hold_s = " + str(w.hold_s) + " is negative");
    }
    if (!geofence_.contains(w.position_m.head<2>())) {
      return Verdict::reject(name + " is outside the geofence");
    }
    if (const auto zone = geofence_.no_fly_zone_at(w.position_m.head<2>())) {
      return Verdict::reject(name + " " + str(w.position_m.head<2>()) + " is inside no-fly zone " +
                             std::to_string(*zone));
    }
  }
  const auto check_leg = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const std::string& leg) {
    const auto bad = off_limits(a, b);
    if (!bad) return Verdict::accept();
    if (!bad->zone) return Verdict::reject(leg + " leaves the geofence at " + str(bad->point));
    return Verdict::reject(leg + " enters no-fly zone " + std::to_string(*bad->zone) + " at " + str(bad->point));
  };
  if (from) {
    if (!from->allFinite()) return Verdict::reject("the vehicle's own position is not finite: no leg can start there");
    const Verdict v = check_leg(from->head<2>(), plan.waypoints[0].position_m.head<2>(),
                                "the leg from the vehicle's position to waypoint 0");
    if (!v) return v;
  }
  for (std::size_t i = 1; i < n; ++i) {
    const Verdict v = check_leg(plan.waypoints[i - 1].position_m.head<2>(), plan.waypoints[i].position_m.head<2>(),
                                "the leg from waypoint " + std::to_string(i - 1) + " to waypoint " + std::to_string(i));
    if (!v) return v;
  }
  return Verdict::accept();
}

std::optional<PlanValidator::OffLimits> PlanValidator::off_limits(const Eigen::Vector2d& a,
                                                                  const Eigen::Vector2d& b) const {
  if (!geofence_.bounded()) return std::nullopt;
  // A leg beyond 10^8 m (10^9 samples) is sampled more coarsely: its first samples already lie
  // far outside any fence, and a count past the range of long would be undefined behaviour.
  const double count = std::ceil((b - a).norm() / limits_.leg_sample_m);
  const long samples = count < 1e9 ? static_cast<long>(count) : 1'000'000'000L;
  for (long k = 1; k < samples; ++k) {
    const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / static_cast<double>(samples));
    if (!geofence_.contains(p)) return OffLimits{.point = p, .zone = std::nullopt};
    if (const auto zone = geofence_.no_fly_zone_at(p)) return OffLimits{.point = p, .zone = zone};
  }
  return std::nullopt;
}

}  // namespace sunfleet::vehicle
