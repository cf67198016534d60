#include "sunfleet/route/route.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <sstream>
#include <stdexcept>

#include "sunfleet/field/polygon.hpp"

namespace sunfleet::route {

namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Parameters t ∈ [0, 1] of the segment a + t (b − a) where it meets the polygon's edges, with
/// both ends: between consecutive ones the segment is wholly inside or wholly outside.
std::vector<double> crossings(const field::Polygon& poly, const Eigen::Vector2d& a,
                              const Eigen::Vector2d& b) {
  std::vector<double> ts{0.0, 1.0};
  const Eigen::Vector2d d = b - a;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& p = poly[i];
    const Eigen::Vector2d e = poly[(i + 1) % poly.size()] - p;
    const double den = cross(d, e);
    if (std::abs(den) < 1e-15) continue;  // parallel: its ends are vertices, met by the other edges
    const double t = cross(p - a, e) / den;
    const double u = cross(p - a, d) / den;
    if (t >= 0.0 && t <= 1.0 && u >= -1e-12 && u <= 1.0 + 1e-12) ts.push_back(t);
  }
  std::sort(ts.begin(), ts.end());
  return ts;
}

std::string str(const Eigen::Vector2d& v) {
  std::ostringstream out;
  out << '(' << v.x() << ", " << v.y() << ')';
  return out.str();
}

/// Convex hull, counter-clockwise (Andrew's monotone chain).
field::Polygon hull(field::Polygon pts) {
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
    return p.x() < q.x() || (p.x() == q.x() && p.y() < q.y());
  });
  field::Polygon h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 1] - h[k - 2], pts[i] - h[k - 2]) <= 0.0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 1] - h[k - 2], pts[i] - h[k - 2]) <= 0.0) --k;
    h[k++] = pts[i];
  }
  h.resize(k > 1 ? k - 1 : k);
  return h;
}

/// The hull's corners moved out so that its edges move `by` metres outwards, parallel.
field::Polygon grown(const field::Polygon& ccw, double by) {
  field::Polygon out;
  const std::size_t n = ccw.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& prev = ccw[(i + n - 1) % n];
    const Eigen::Vector2d& p = ccw[i];
    const Eigen::Vector2d& next = ccw[(i + 1) % n];
    const Eigen::Vector2d e1 = (p - prev).normalized(), e2 = (next - p).normalized();
    const Eigen::Vector2d n1(e1.y(), -e1.x()), n2(e2.y(), -e2.x());  // outward for CCW
    out.push_back(p + by * (n1 + n2) / (1.0 + n1.dot(n2)));
  }
  return out;
}

}  // namespace

bool segment_within(const field::Polygon& poly, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const std::vector<double> ts = crossings(poly, a, b);
  for (std::size_t i = 0; i < ts.size(); ++i) {
    if (!field::contains(poly, a + ts[i] * (b - a))) return false;
    if (i + 1 < ts.size() && !field::contains(poly, a + 0.5 * (ts[i] + ts[i + 1]) * (b - a))) return false;
  }
  return true;
}

bool segment_enters(const field::Polygon& poly, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const std::vector<double> ts = crossings(poly, a, b);
  for (std::size_t i = 0; i < ts.size(); ++i) {
    if (field::contains_strictly(poly, a + ts[i] * (b - a))) return true;
    if (i + 1 < ts.size() && field::contains_strictly(poly, a + 0.5 * (ts[i] + ts[i + 1]) * (b - a)))
      return true;
  }
  return false;
}

Router::Router(const field::Field& f, double clearance_m) : geofence_(f.geofence), zones_(f.no_fly_zones) {
  if (!(clearance_m > 0.0) || !std::isfinite(clearance_m)) {
    throw std::invalid_argument("router: clearance must be positive, got " + std::to_string(clearance_m));
  }
  for (const field::Polygon& zone : zones_) {
    if (zone.size() < 3) continue;
    for (const Eigen::Vector2d& p : grown(hull(zone), clearance_m)) {
      const bool in_zone = std::any_of(zones_.begin(), zones_.end(),
                                       [&](const field::Polygon& z) { return field::contains(z, p); });
      if (!in_zone && (geofence_.empty() || field::contains_strictly(geofence_, p))) nodes_.push_back(p);
    }
  }
  visible_.resize(nodes_.size());
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    for (std::size_t j = i + 1; j < nodes_.size(); ++j) {
      if (clear(nodes_[i], nodes_[j])) {
        visible_[i].push_back(static_cast<int>(j));
        visible_[j].push_back(static_cast<int>(i));
      }
    }
  }
}

bool Router::clear(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  if (!geofence_.empty() && !segment_within(geofence_, a, b)) return false;
  return std::none_of(zones_.begin(), zones_.end(),
                      [&](const field::Polygon& z) { return segment_enters(z, a, b); });
}

std::vector<Eigen::Vector2d> Router::route(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  if (clear(a, b)) return {b};
  // Dijkstra over a (index n), the detour corners (0..n-1) and b (index n + 1).
  const std::size_t n = nodes_.size();
  const auto point = [&](std::size_t i) -> const Eigen::Vector2d& {
    return i == n ? a : i == n + 1 ? b : nodes_[i];
  };
  std::vector<double> dist(n + 2, std::numeric_limits<double>::infinity());
  std::vector<std::size_t> from(n + 2, n + 2);
  std::vector<bool> to_b(n);
  for (std::size_t i = 0; i < n; ++i) to_b[i] = clear(nodes_[i], b);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[n] = 0.0;
  queue.emplace(0.0, n);
  while (!queue.empty()) {
    // Plain variables: clang 14 lambdas (the fuzz build) cannot capture structured bindings.
    const double d = queue.top().first;
    const std::size_t i = queue.top().second;
    queue.pop();
    if (d > dist[i]) continue;
    if (i == n + 1) break;
    const auto relax = [&](std::size_t j) {
      const double nd = d + (point(j) - point(i)).norm();
      if (nd < dist[j]) {
        dist[j] = nd;
        from[j] = i;
        queue.emplace(nd, j);
      }
    };
    if (i == n) {
      for (std::size_t j = 0; j < n; ++j) {
        if (clear(a, nodes_[j])) relax(j);
      }
    } else {
      for (const int j : visible_[i]) relax(static_cast<std::size_t>(j));
      if (to_b[i]) relax(n + 1);
    }
  }
  if (!std::isfinite(dist[n + 1])) {
    throw std::runtime_error("no path from " + str(a) + " to " + str(b) +
                             " stays inside the geofence and out of the no-fly zones");
  }
  std::vector<Eigen::Vector2d> path;
  for (std::size_t i = n + 1; i != n; i = from[i]) path.push_back(point(i));
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace sunfleet::route
