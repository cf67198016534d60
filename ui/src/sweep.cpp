#include "sunfleet/gui/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace sunfleet::gui {
namespace {

void check(double value, double lo, double hi, const char* name) {
  if (!(value >= lo && value <= hi)) {
    throw std::invalid_argument(std::string("mission settings: ") + name + " must be in [" + std::to_string(lo) +
                                ", " + std::to_string(hi) + "], got " + std::to_string(value));
  }
}

/// Extent of the camera's footprint along and across a pass, m, flown level `range` above the
/// row's plane with the image's top along the row axis.
Eigen::Vector2d footprint_extent(const camera::Intrinsics& intrinsics, const field::Row& row, double range) {
  const field::Plane plane = field::row_plane(row);
  const Eigen::Vector3d centre = plane.point + range * Eigen::Vector3d::UnitZ();
  const camera::Pose pose{.position = centre, .attitude = {0.0, 0.0, row.direction}};
  const auto corners = camera::footprint(intrinsics, pose, plane);
  if (!corners) throw std::invalid_argument("mission settings: the camera sees the horizon over the panels");
  const Eigen::Vector3d along = field::row_axis(row);
  const Eigen::Vector3d across = field::slope_axis(row);
  double a_lo = 1e300, a_hi = -1e300, c_lo = 1e300, c_hi = -1e300;
  for (const Eigen::Vector3d& c : *corners) {
    a_lo = std::min(a_lo, c.dot(along));
    a_hi = std::max(a_hi, c.dot(along));
    c_lo = std::min(c_lo, c.dot(across));
    c_hi = std::max(c_hi, c.dot(across));
  }
  return {a_hi - a_lo, c_hi - c_lo};
}

struct Pass {
  Eigen::Vector2d start, end;  ///< ground, m
  double z = 0.0;              ///< flight height, m
};

/// The passes over one row: its panels' slope covered with the side overlap asked for.
std::vector<Pass> row_passes(const field::Row& row, const MissionSettings& s, const Eigen::Vector2d& extent,
                             double range) {
  const Eigen::Vector3d axis = field::row_axis(row);
  const Eigen::Vector3d slope = field::slope_axis(row);
  const double slope_len = row.panel_length;
  const double step = extent.y() * (1.0 - s.side_overlap);
  const int passes = std::max(1, static_cast<int>(std::ceil((slope_len - extent.y()) / step - 1e-9)) + 1);
  const double first = passes == 1 ? slope_len / 2.0 : extent.y() / 2.0;
  const double spacing = passes == 1 ? 0.0 : (slope_len - extent.y()) / (passes - 1);
  const field::Plane plane = field::row_plane(row);
  // Margin so the first and last panels are inside the footprint when the camera fires on arrival.
  const double margin = 0.5;
  std::vector<Pass> out;
  for (int k = 0; k < passes; ++k) {
    const double v = first + spacing * k;
    const Eigen::Vector3d on_slope = plane.point + v * slope;
    const Eigen::Vector3d above = on_slope + range * Eigen::Vector3d::UnitZ();
    const Eigen::Vector2d a = above.head<2>() - margin * axis.head<2>();
    const Eigen::Vector2d b = above.head<2>() + (field::row_length(row) + margin) * axis.head<2>();
    out.push_back({a, b, above.z()});
  }
  return out;
}

}  // namespace

std::vector<station::Plan> plan_mission(const field::Field& field, const MissionSettings& s) {
  check(s.gsd_m_per_px, 1e-3, 0.5, "gsd_m_per_px");
  check(s.altitude_m, 0.5, 200.0, "altitude_m");
  check(s.forward_overlap, 0.0, 0.95, "forward_overlap");
  check(s.side_overlap, 0.0, 0.95, "side_overlap");
  check(s.speed_mps, 0.1, 20.0, "speed_mps");
  check(s.drones, 1, 100, "drones");
  if (const auto problem = camera::problem(s.camera)) throw std::invalid_argument("mission settings: " + *problem);
  if (field.rows.empty()) throw std::invalid_argument("mission settings: the field '" + field.name + "' has no rows");

  // Each row's passes, boustrophedon within the row, and its length for the split.
  std::vector<std::vector<Pass>> rows;
  std::vector<double> row_cost;
  double max_z = 0.0, capture_spacing = 1e300;
  for (const field::Row& row : field.rows) {
    const Eigen::Vector3d normal = field::row_plane(row).normal;
    const double range = s.by_altitude ? s.altitude_m : camera::range_for_gsd(s.camera, s.gsd_m_per_px, normal);
    const Eigen::Vector2d extent = footprint_extent(s.camera, row, range);
    capture_spacing = std::min(capture_spacing, extent.x() * (1.0 - s.forward_overlap));
    rows.push_back(row_passes(row, s, extent, range));
    double len = 0.0;
    for (const Pass& p : rows.back()) len += (p.end - p.start).norm();
    row_cost.push_back(len);
    for (const Pass& p : rows.back()) max_z = std::max(max_z, p.z);
  }
  if (max_z > field.altitude_limits.max) {
    throw std::invalid_argument("mission settings: the sweep flies at " + std::to_string(max_z) +
                                " m, above the field's altitude limit of " + std::to_string(field.altitude_limits.max) +
                                " m: ask for a finer ground resolution or a lower altitude");
  }

  // Contiguous blocks of rows of about equal sweep length.
  const int drones = std::min<int>(s.drones, static_cast<int>(rows.size()));
  const double total = std::accumulate(row_cost.begin(), row_cost.end(), 0.0);
  std::vector<station::Plan> plans;
  std::size_t next = 0;
  double done = 0.0;
  const Eigen::Vector3d& home = field.home;
  for (int d = 0; d < drones; ++d) {
    const double target = total * (d + 1) / drones;
    station::Plan plan{.plan_id = s.plan_prefix + "-" + std::to_string(d + 1),
                       .waypoints = {},
                       .capture_spacing_m = capture_spacing};
    const std::size_t rows_left_for_others = static_cast<std::size_t>(drones - d - 1);
    bool forward = true;
    Eigen::Vector2d at = home.head<2>();
    while (next < rows.size() - rows_left_for_others &&
           (plan.waypoints.empty() || done + row_cost[next] / 2.0 <= target || d == drones - 1)) {
      for (const Pass& p : rows[next]) {
        const Eigen::Vector2d a = forward ? p.start : p.end;
        const Eigen::Vector2d b = forward ? p.end : p.start;
        const auto yaw = [](const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
          return std::atan2(to.y() - from.y(), to.x() - from.x());
        };
        plan.waypoints.push_back({.position_m = {a.x(), a.y(), p.z}, .yaw_rad = yaw(at, a), .speed_mps = s.speed_mps});
        plan.waypoints.push_back(
            {.position_m = {b.x(), b.y(), p.z}, .yaw_rad = yaw(a, b), .speed_mps = s.speed_mps, .capture = true});
        at = b;
        forward = !forward;
      }
      done += row_cost[next];
      ++next;
    }
    const double z = plan.waypoints.back().position_m.z();
    plan.waypoints.push_back({.position_m = {home.x(), home.y(), z},
                              .yaw_rad = std::atan2(home.y() - at.y(), home.x() - at.x()),
                              .speed_mps = s.speed_mps});
    plans.push_back(std::move(plan));
  }
  return plans;
}

PlanCost cost(const station::Plan& plan, const Eigen::Vector3d& home) {
  PlanCost c;
  Eigen::Vector3d at = home;
  for (const station::Waypoint& w : plan.waypoints) {
    const double leg = (w.position_m - at).norm();
    c.length_m += leg;
    c.flight_time_s += leg / w.speed_mps + w.hold_s;
    if (w.capture) {
      c.captures += 1 + (plan.capture_spacing_m > 0.0 ? static_cast<int>(leg / plan.capture_spacing_m) : 0);
    }
    c.flight_height_m = std::max(c.flight_height_m, w.position_m.z());
    at = w.position_m;
  }
  c.length_m += (home - at).norm();
  return c;
}

}  // namespace sunfleet::gui
