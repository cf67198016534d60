#pragma once
// Where a drone may fly between two points of the field: straight when the leg stays inside the
// geofence and out of every no-fly zone, else around the zones.

#include <Eigen/Core>
#include <vector>

#include "sunfleet/field/field.hpp"

namespace sunfleet::route {

/// Whether the straight segment a–b (m) lies within `polygon`, its boundary included.
bool segment_within(const field::Polygon& polygon, const Eigen::Vector2d& a, const Eigen::Vector2d& b);
/// Whether the straight segment a–b (m) passes through the interior of `polygon` (touching its
/// boundary does not count).
bool segment_enters(const field::Polygon& polygon, const Eigen::Vector2d& a, const Eigen::Vector2d& b);

/// Shortest paths in the field's plane around the no-fly zones: a visibility graph over the
/// corners of each zone's convex hull pushed `clearance` metres out, so a detour never grazes a
/// zone. Built once per field; queries are const and thread-safe.
class Router {
 public:
  /// Throws std::invalid_argument for a clearance that is not positive.
  explicit Router(const field::Field& field, double clearance_m = 1.0);

  /// Whether the straight leg a–b (m) stays inside the geofence and out of every no-fly zone.
  bool clear(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  /// The points to fly through from a to b (m), b included, a not: {b} when the straight leg is
  /// clear. Throws std::runtime_error naming both points when no path exists (a zone blocks the
  /// way to the fence, or a or b lies in a zone or outside the fence).
  std::vector<Eigen::Vector2d> route(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;

 private:
  field::Polygon geofence_;
  std::vector<field::Polygon> zones_;
  std::vector<Eigen::Vector2d> nodes_;     ///< detour corners inside the fence, m
  std::vector<std::vector<int>> visible_;  ///< node → nodes reachable by a clear leg
};

}  // namespace sunfleet::route
