#pragma once
// Where a vehicle may fly: a horizontal polygon of the field without its no-fly zones, and
// altitude limits.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <vector>

#include "sunfleet/field/field.hpp"

namespace sunfleet::vehicle {

/// Heights above the ground (world z = 0) a vehicle may fly at, m.
struct AltitudeLimits {
  double min_m = 0.5;
  double max_m = 60.0;
};

/// A polygon in the field's ENU x–y plane (m), no-fly zones inside it and altitude limits. A
/// default-constructed geofence has no polygon: every horizontal position is inside, only the
/// altitude limits apply (a vehicle started without a field).
class Geofence {
 public:
  Geofence() = default;
  /// `vertices` in order (either winding, convex or concave, not self-intersecting): at
  /// least 3, finite, enclosing a non-zero area; each no-fly zone likewise. Throws
  /// std::invalid_argument otherwise, and for altitude limits that are not finite with
  /// 0 ≤ min < max.
  explicit Geofence(std::vector<Eigen::Vector2d> vertices, AltitudeLimits altitude = {},
                    std::vector<std::vector<Eigen::Vector2d>> no_fly_zones = {});

  /// Whether the horizontal position (m) is inside the polygon (even–odd rule). Points
  /// within 1 mm of an edge count as inside, so a waypoint placed on the fence is allowed.
  bool contains(const Eigen::Vector2d& xy) const;
  /// Index of the no-fly zone the horizontal position (m) is inside, off its edges (a path
  /// along a zone's edge is allowed); empty when it is in none.
  std::optional<std::size_t> no_fly_zone_at(const Eigen::Vector2d& xy) const;
  /// Whether the altitude z (m above ground) is within the limits, ends included.
  bool altitude_ok(double z) const { return z >= altitude_.min_m && z <= altitude_.max_m; }

  bool bounded() const { return !vertices_.empty(); }
  const std::vector<Eigen::Vector2d>& vertices() const { return vertices_; }
  const std::vector<std::vector<Eigen::Vector2d>>& no_fly_zones() const { return no_fly_zones_; }
  const AltitudeLimits& altitude() const { return altitude_; }

 private:
  std::vector<Eigen::Vector2d> vertices_;
  std::vector<std::vector<Eigen::Vector2d>> no_fly_zones_;
  AltitudeLimits altitude_;
};

/// What a vehicle takes from a field (common/field).
struct FieldLimits {
  Geofence geofence;  ///< the field's geofence, no-fly zones and altitude limits
  /// Where the vehicle starts and returns to, m (x, y).
  Eigen::Vector2d home = Eigen::Vector2d::Zero();
};

/// The limits of a field that field::validate() accepts.
FieldLimits field_limits(const field::Field& field);

}  // namespace sunfleet::vehicle
