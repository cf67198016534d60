#pragma once
// Where a vehicle may fly: a horizontal polygon of the field and altitude limits.

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

namespace sunfleet::vehicle {

/// Heights above the ground (world z = 0) a vehicle may fly at, m.
struct AltitudeLimits {
  double min_m = 0.5;
  double max_m = 60.0;
};

/// A polygon in the field's ENU x–y plane (m) and altitude limits. A default-constructed
/// geofence has no polygon: every horizontal position is inside, only the altitude limits
/// apply (a vehicle started without a field).
class Geofence {
 public:
  Geofence() = default;
  /// `vertices` in order (either winding, convex or concave, not self-intersecting): at
  /// least 3, finite, enclosing a non-zero area. Throws std::invalid_argument otherwise, and
  /// for altitude limits that are not finite with 0 ≤ min < max.
  explicit Geofence(std::vector<Eigen::Vector2d> vertices, AltitudeLimits altitude = {});

  /// Whether the horizontal position (m) is inside the polygon (even–odd rule). Points
  /// within 1 mm of an edge count as inside, so a waypoint placed on the fence is allowed.
  bool contains(const Eigen::Vector2d& xy) const;
  /// Whether the altitude z (m above ground) is within the limits, ends included.
  bool altitude_ok(double z) const { return z >= altitude_.min_m && z <= altitude_.max_m; }

  bool bounded() const { return !vertices_.empty(); }
  const std::vector<Eigen::Vector2d>& vertices() const { return vertices_; }
  const AltitudeLimits& altitude() const { return altitude_; }

 private:
  std::vector<Eigen::Vector2d> vertices_;
  AltitudeLimits altitude_;
};

/// What a vehicle takes from a field file.
struct FieldLimits {
  Geofence geofence;
  /// Where the vehicle starts and returns to, m (x, y); empty when the file has none.
  std::optional<Eigen::Vector2d> home;
};

/// Reads the keys of a field object a vehicle needs and ignores all others (the field
/// format belongs to the field):
///   "geofence": [[x, y], ...]            required, m
///   "home": [x, y]                       optional, m; must be inside the geofence
///   "altitude_limits": [min, max]        optional, m above ground (default 0.5–60)
/// Throws std::invalid_argument naming `source` and the key for a missing or malformed one.
FieldLimits field_limits_from_json(const nlohmann::json& j, const std::string& source);
/// field_limits_from_json() of a file; errors name the file (and the parse error).
FieldLimits load_field_limits(const std::filesystem::path& file);

}  // namespace sunfleet::vehicle
