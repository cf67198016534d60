#include "sunfleet/vehicle/geofence.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "sunfleet/field/polygon.hpp"

namespace sunfleet::vehicle {

namespace {

/// Distance within which a point counts as on an edge, m: a vehicle flown exactly along the
/// fence must not be refused for rounding.
constexpr double kEdgeTolerance = 1e-3;

std::string str(const Eigen::Vector2d& v) {
  std::ostringstream out;
  out << '[' << v.x() << ", " << v.y() << ']';
  return out.str();
}

void check_polygon(const std::vector<Eigen::Vector2d>& vertices, const std::string& name) {
  if (vertices.size() < 3) {
    throw std::invalid_argument(name + " needs at least 3 vertices, got " + std::to_string(vertices.size()));
  }
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    if (!vertices[i].allFinite()) {
      throw std::invalid_argument(name + " vertex " + std::to_string(i) + " is not finite: " + str(vertices[i]));
    }
  }
  if (std::abs(field::signed_area(vertices)) < 0.5e-9) {
    throw std::invalid_argument(name + " encloses no area (its vertices are collinear)");
  }
}

}  // namespace

Geofence::Geofence(std::vector<Eigen::Vector2d> vertices, AltitudeLimits altitude,
                   std::vector<std::vector<Eigen::Vector2d>> no_fly_zones)
    : vertices_(std::move(vertices)), no_fly_zones_(std::move(no_fly_zones)), altitude_(altitude) {
  check_polygon(vertices_, "geofence");
  for (std::size_t i = 0; i < no_fly_zones_.size(); ++i) check_polygon(no_fly_zones_[i], "no-fly zone " + std::to_string(i));
  if (!std::isfinite(altitude_.min_m) || !std::isfinite(altitude_.max_m) || altitude_.min_m < 0.0 ||
      altitude_.min_m >= altitude_.max_m) {
    throw std::invalid_argument("altitude limits must be finite with 0 <= min < max, got [" +
                                std::to_string(altitude_.min_m) + ", " +
                                std::to_string(altitude_.max_m) + "] m");
  }
}

bool Geofence::contains(const Eigen::Vector2d& xy) const {
  return vertices_.empty() || field::contains(vertices_, xy, kEdgeTolerance);
}

std::optional<std::size_t> Geofence::no_fly_zone_at(const Eigen::Vector2d& xy) const {
  for (std::size_t i = 0; i < no_fly_zones_.size(); ++i) {
    if (field::contains_strictly(no_fly_zones_[i], xy)) return i;
  }
  return std::nullopt;
}

FieldLimits field_limits(const field::Field& field) {
  return {.geofence = Geofence(field.geofence, {.min_m = field.altitude_limits.min, .max_m = field.altitude_limits.max},
                               field.no_fly_zones),
          .home = field.home.head<2>()};
}

}  // namespace sunfleet::vehicle
