#pragma once
// Plane polygons of the field frame (geofence, no-fly zones, panel footprints) and the
// predicates the field checks need.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

namespace sunfleet::field {

/// A polygon in the field's x–y plane, m: vertices in order, either winding, convex or
/// concave; the last vertex connects back to the first (it is not repeated).
using Polygon = std::vector<Eigen::Vector2d>;

/// Distance from an edge within which a point counts as on it, m.
inline constexpr double kBoundaryTolerance = 1e-6;

/// Most vertices a geofence or no-fly zone may have. Autopilots take a few hundred at most
/// (PX4 stores fence vertices in a fixed table), and every check against a polygon (each planned
/// leg, each row) costs time in proportion to its vertices.
inline constexpr std::size_t kMaxVertices = 1000;

/// Signed area, m²: positive for counter-clockwise vertices.
double signed_area(const Polygon& polygon);

/// Area centroid, m. The polygon must enclose a non-zero area.
Eigen::Vector2d centroid(const Polygon& polygon);

/// Whether `p` is inside `polygon` or within `tolerance` (m) of its boundary (even–odd rule).
bool contains(const Polygon& polygon, const Eigen::Vector2d& p, double tolerance = kBoundaryTolerance);

/// Whether `p` is inside `polygon` and farther than kBoundaryTolerance from its boundary.
bool contains_strictly(const Polygon& polygon, const Eigen::Vector2d& p);

/// Whether `inner` lies within `outer`; shared boundaries are allowed. Both must be simple.
bool lies_within(const Polygon& inner, const Polygon& outer);

/// Whether the interiors of two simple polygons meet (touching boundaries do not count).
bool interiors_meet(const Polygon& a, const Polygon& b);

/// The intersection of two convex polygons, counter-clockwise; empty when they do not
/// overlap.
Polygon intersect_convex(const Polygon& a, const Polygon& b);

/// What is wrong with the polygon as a region: fewer than 3 or more than kMaxVertices
/// vertices, a non-finite vertex, no enclosed area, edges that cross or touch. Each message starts with `name`
/// ("geofence has 2 vertices, needs at least 3"); empty when the polygon is simple.
std::vector<std::string> shape_problems(const Polygon& polygon, const std::string& name);

}  // namespace sunfleet::field
