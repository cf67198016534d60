#include "sunfleet/field/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "text.hpp"

namespace sunfleet::field {

namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

/// Side of c relative to the line a→b: +1 left, −1 right, 0 within the tolerance of it.
int side(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const double length = (b - a).norm();
  const double d = cross(b - a, c - a);
  if (std::abs(d) <= kBoundaryTolerance * length) return 0;
  return d > 0.0 ? 1 : -1;
}

/// Whether the segments cross at a point interior to both.
bool cross_properly(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2, const Eigen::Vector2d& q1,
                    const Eigen::Vector2d& q2) {
  return side(q1, q2, p1) * side(q1, q2, p2) < 0 && side(p1, p2, q1) * side(p1, p2, q2) < 0;
}

/// Whether the closed segments share any point.
bool touch(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2, const Eigen::Vector2d& q1,
           const Eigen::Vector2d& q2) {
  if (cross_properly(p1, p2, q1, q2)) return true;
  return distance_to_segment(p1, q1, q2) <= kBoundaryTolerance ||
         distance_to_segment(p2, q1, q2) <= kBoundaryTolerance ||
         distance_to_segment(q1, p1, p2) <= kBoundaryTolerance ||
         distance_to_segment(q2, p1, p2) <= kBoundaryTolerance;
}

bool on_boundary(const Polygon& polygon, const Eigen::Vector2d& p, double tolerance = kBoundaryTolerance) {
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    if (distance_to_segment(p, polygon[j], polygon[i]) <= tolerance) return true;
  }
  return false;
}

bool even_odd(const Polygon& polygon, const Eigen::Vector2d& p) {
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y())) {
      inside = !inside;
    }
  }
  return inside;
}

bool any_edges_cross(const Polygon& a, const Polygon& b) {
  for (std::size_t i = 0, j = a.size() - 1; i < a.size(); j = i++) {
    for (std::size_t k = 0, l = b.size() - 1; k < b.size(); l = k++) {
      if (cross_properly(a[j], a[i], b[l], b[k])) return true;
    }
  }
  return false;
}

Polygon counter_clockwise(Polygon p) {
  if (signed_area(p) < 0.0) std::reverse(p.begin(), p.end());
  return p;
}

}  // namespace

double signed_area(const Polygon& polygon) {
  double twice = 0.0;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    twice += cross(polygon[j], polygon[i]);
  }
  return 0.5 * twice;
}

Eigen::Vector2d centroid(const Polygon& polygon) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double twice_area = 0.0;
  // Relative to the first vertex, so far-away fields lose no precision.
  const Eigen::Vector2d o = polygon.front();
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Eigen::Vector2d a = polygon[j] - o;
    const Eigen::Vector2d b = polygon[i] - o;
    const double w = cross(a, b);
    twice_area += w;
    sum += w * (a + b);
  }
  return o + sum / (3.0 * twice_area);
}

bool contains(const Polygon& polygon, const Eigen::Vector2d& p, double tolerance) {
  if (polygon.empty()) return false;
  return on_boundary(polygon, p, tolerance) || even_odd(polygon, p);
}

bool contains_strictly(const Polygon& polygon, const Eigen::Vector2d& p) {
  if (polygon.empty()) return false;
  return !on_boundary(polygon, p) && even_odd(polygon, p);
}

bool lies_within(const Polygon& inner, const Polygon& outer) {
  const auto in_outer = [&](const Eigen::Vector2d& p) { return contains(outer, p); };
  if (!std::all_of(inner.begin(), inner.end(), in_outer)) return false;
  // Corners inside are not enough for a concave outer polygon: a notch may cut in.
  for (std::size_t i = 0, j = inner.size() - 1; i < inner.size(); j = i++) {
    if (!in_outer(0.5 * (inner[i] + inner[j]))) return false;
  }
  const auto in_inner = [&](const Eigen::Vector2d& p) { return contains_strictly(inner, p); };
  return std::none_of(outer.begin(), outer.end(), in_inner) && !any_edges_cross(inner, outer);
}

bool interiors_meet(const Polygon& a, const Polygon& b) {
  const auto strictly_in = [](const Polygon& poly) {
    return [&poly](const Eigen::Vector2d& p) { return contains_strictly(poly, p); };
  };
  // The centroid tests catch congruent polygons, whose vertices all lie on the other's boundary.
  return std::any_of(a.begin(), a.end(), strictly_in(b)) ||
         std::any_of(b.begin(), b.end(), strictly_in(a)) || any_edges_cross(a, b) ||
         contains_strictly(b, centroid(a)) || contains_strictly(a, centroid(b));
}

Polygon intersect_convex(const Polygon& a, const Polygon& b) {
  // Sutherland–Hodgman: clip a by each edge of b in turn.
  Polygon result = counter_clockwise(a);
  const Polygon clip = counter_clockwise(b);
  for (std::size_t i = 0, j = clip.size() - 1; i < clip.size() && !result.empty(); j = i++) {
    const Eigen::Vector2d& e0 = clip[j];
    const Eigen::Vector2d& e1 = clip[i];
    const auto inside = [&](const Eigen::Vector2d& p) { return cross(e1 - e0, p - e0) >= 0.0; };
    Polygon next;
    for (std::size_t k = 0, l = result.size() - 1; k < result.size(); l = k++) {
      const Eigen::Vector2d& p = result[l];
      const Eigen::Vector2d& q = result[k];
      if (inside(p) != inside(q)) {
        const double dp = cross(e1 - e0, p - e0);
        const double dq = cross(e1 - e0, q - e0);
        next.push_back(p + (q - p) * (dp / (dp - dq)));
      }
      if (inside(q)) next.push_back(q);
    }
    result = std::move(next);
  }
  if (result.size() < 3) result.clear();
  return result;
}

std::vector<std::string> shape_problems(const Polygon& polygon, const std::string& name) {
  std::vector<std::string> problems;
  if (polygon.size() < 3) {
    problems.push_back(name + " has " + std::to_string(polygon.size()) +
                       " vertices, needs at least 3");
    return problems;
  }
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    if (!polygon[i].allFinite()) {
      problems.push_back(name + "[" + std::to_string(i) + "] is not finite: [" +
                         text::num(polygon[i].x()) + ", " + text::num(polygon[i].y()) + "]");
    }
  }
  if (!problems.empty()) return problems;
  const std::size_t n = polygon.size();
  if (n > kMaxVertices) {
    problems.push_back(name + " has " + std::to_string(n) + " vertices, more than the limit of " +
                       std::to_string(kMaxVertices) + ": simplify it");
    return problems;
  }
  for (std::size_t i = 0; i < n; ++i) {
    // Edge i runs from vertex i to vertex i + 1; neighbouring edges share a vertex by design.
    for (std::size_t k = i + 2; k < n; ++k) {
      if (i == 0 && k == n - 1) continue;
      if (touch(polygon[i], polygon[(i + 1) % n], polygon[k], polygon[(k + 1) % n])) {
        problems.push_back(name + " is not simple: its edges from vertex " + std::to_string(i) +
                           " and from vertex " + std::to_string(k) + " meet");
      }
    }
  }
  // Only for a simple polygon: a symmetric bow tie also has zero signed area.
  if (problems.empty() && std::abs(signed_area(polygon)) < kBoundaryTolerance) {
    problems.push_back(name + " encloses no area");
  }
  return problems;
}

}  // namespace sunfleet::field
