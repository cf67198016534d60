#pragma once
// The checks a plan passes before a vehicle accepts it.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>

#include "sunfleet/vehicle/geofence.hpp"
#include "sunfleet/vehicle/plan.hpp"

namespace sunfleet::vehicle {

struct PlanLimits {
  std::size_t max_waypoints = 1000;
  double max_speed_mps = 5.0;  ///< highest cruise speed a waypoint may ask for, m/s
  /// Spacing of the points checked along each straight leg, m: a bulge of the outside
  /// narrower than this between two samples may go unnoticed.
  double leg_sample_m = 0.1;
};

/// Checks a plan against the limits and the geofence (whose altitude limits apply to
/// every waypoint, and whose no-fly zones no waypoint or leg may enter). The legs between
/// waypoints are straight lines, which is what the vehicle flies: their altitude lies between
/// their ends', their horizontal track is sampled against the polygons.
class PlanValidator {
 public:
  /// Throws std::invalid_argument for limits that are not positive.
  explicit PlanValidator(Geofence geofence, PlanLimits limits = {});

  /// Accepted, or the first problem found, naming the waypoint and the field, e.g.
  /// "waypoint 3: position_m[1] is NaN", "waypoint 2 is outside the geofence", "the leg from
  /// waypoint 1 to waypoint 2 enters no-fly zone 0 at (31.5, 12)". `from` is
  /// where the vehicle will start towards waypoint 0 (m); its leg is checked as well.
  Verdict check(const Plan& plan, const std::optional<Eigen::Vector3d>& from = std::nullopt) const;

  const Geofence& geofence() const { return geofence_; }
  const PlanLimits& limits() const { return limits_; }

 private:
  /// The first sampled point of a leg outside the geofence or inside a no-fly zone (`zone`: its
  /// index; empty: outside the fence).
  struct OffLimits {
    Eigen::Vector2d point;
    std::optional<std::size_t> zone;
  };
  /// Empty when the leg stays inside the fence and out of the no-fly zones.
  std::optional<OffLimits> off_limits(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;

  Geofence geofence_;
  PlanLimits limits_;
};

}  // namespace sunfleet::vehicle
