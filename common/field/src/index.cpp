#include "sunfleet/field/index.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "checks.hpp"

namespace sunfleet::field {

namespace {

/// Row boxes in the grid are this much larger than the rows (m), so that locate() finds a row
/// from a point up to kMaxTolerance off its surface.
constexpr double kBoxMargin = FieldIndex::kMaxTolerance;

}  // namespace

FieldIndex::FieldIndex(const Field& field) {
  std::vector<Eigen::AlignedBox2d> boxes;
  rows_.reserve(field.rows.size());
  boxes.reserve(field.rows.size());
  for (std::size_t i = 0; i < field.rows.size(); ++i) {
    const Row& row = field.rows[i];
    if (const auto problems = checks::row_numbers(row, i); !problems.empty()) {
      throw std::invalid_argument("field index: " + problems.front());
    }
    IndexedRow r;
    r.row = row;
    const Plane plane = row_plane(row);
    r.corner = plane.point;
    r.normal = plane.normal;
    r.axis = row_axis(row);
    r.slope = slope_axis(row);
    r.axis_xy = r.axis.head<2>();
    r.across_xy = {-r.axis_xy.y(), r.axis_xy.x()};
    r.pitch = panel_pitch(row);
    r.cos_tilt = std::cos(row.tilt);
    const Eigen::AlignedBox3d box = row_bounds(row);
    bounds_.extend(box);
    boxes.emplace_back(box.min().head<2>() - Eigen::Vector2d::Constant(kBoxMargin),
                       box.max().head<2>() + Eigen::Vector2d::Constant(kBoxMargin));
    rows_.push_back(r);
  }
  grid_ = BoxGrid(std::move(boxes));
}

std::optional<PanelHit> FieldIndex::on_row(std::size_t i, double s, double v) const {
  const IndexedRow& r = rows_[i];
  if (s < 0.0 || v < 0.0 || v > r.row.panel_length) return std::nullopt;
  // The last panel's end edge sits at s = row length, one pitch minus a gap past its start.
  const int k = std::min(static_cast<int>(s / r.pitch), r.row.panels - 1);
  const double u = s - k * r.pitch;
  if (u > r.row.panel_width) return std::nullopt;
  return PanelHit{.id = {static_cast<int>(i) + 1, k + 1},
                  .uv = {u, v},
                  .point = r.corner + s * r.axis + v * r.slope};
}

std::optional<PanelHit> FieldIndex::at(const Eigen::Vector2d& xy) const {
  for (const std::uint32_t i : grid_.near(xy)) {
    const IndexedRow& r = rows_[i];
    const Eigen::Vector2d d = xy - r.corner.head<2>();
    if (auto hit = on_row(i, d.dot(r.axis_xy), d.dot(r.across_xy) / r.cos_tilt)) return hit;
  }
  return std::nullopt;
}

std::optional<PanelHit> FieldIndex::locate(const Eigen::Vector3d& p, double tolerance) const {
  if (!(tolerance >= 0.0 && tolerance <= kMaxTolerance)) {
    throw std::invalid_argument("FieldIndex::locate: tolerance must be in [0, " +
                                std::to_string(kMaxTolerance) + "] m, got " +
                                std::to_string(tolerance));
  }
  for (const std::uint32_t i : grid_.near(p.head<2>())) {
    const IndexedRow& r = rows_[i];
    const double off = (p - r.corner).dot(r.normal);
    if (std::abs(off) > tolerance) continue;
    const Eigen::Vector3d d = p - off * r.normal - r.corner;
    if (auto hit = on_row(i, d.dot(r.axis), d.dot(r.slope))) return hit;
  }
  return std::nullopt;
}

std::optional<RayHit> FieldIndex::cast(const Eigen::Vector3d& origin,
                                       const Eigen::Vector3d& direction) const {
  const double length = direction.norm();
  if (!origin.allFinite() || !direction.allFinite() || !(length > 0.0)) {
    throw std::invalid_argument(
        "FieldIndex::cast: the ray needs a finite origin and a finite "
        "non-zero direction");
  }
  if (rows_.empty()) return std::nullopt;
  const Eigen::Vector3d d = direction / length;
  // Only the stretch of the ray inside the box around all panels can hit one (slab method).
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis) {
    if (d[axis] == 0.0) {
      if (origin[axis] < bounds_.min()[axis] || origin[axis] > bounds_.max()[axis]) {
        return std::nullopt;
      }
      continue;
    }
    double lo = (bounds_.min()[axis] - origin[axis]) / d[axis];
    double hi = (bounds_.max()[axis] - origin[axis]) / d[axis];
    if (lo > hi) std::swap(lo, hi);
    t0 = std::max(t0, lo);
    t1 = std::min(t1, hi);
  }
  if (t0 > t1) return std::nullopt;

  std::optional<RayHit> nearest;
  for (const std::uint32_t i :
       grid_.along((origin + t0 * d).head<2>(), (origin + t1 * d).head<2>())) {
    const IndexedRow& r = rows_[i];
    const double facing = d.dot(r.normal);
    if (std::abs(facing) < 1e-12) continue;
    const double t = (r.corner - origin).dot(r.normal) / facing;
    if (t < 0.0 || (nearest && t >= nearest->distance)) continue;
    const Eigen::Vector3d rel = origin + t * d - r.corner;
    if (auto hit = on_row(i, rel.dot(r.axis), rel.dot(r.slope))) nearest = RayHit{*hit, t};
  }
  return nearest;
}

}  // namespace sunfleet::field
