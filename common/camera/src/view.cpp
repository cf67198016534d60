#include "sunfleet/camera/view.hpp"

#include <algorithm>
#include <cmath>

#include "sunfleet/field/polygon.hpp"

namespace sunfleet::camera {

namespace {

/// The image rectangle shrunk by `margin` on every side, px.
field::Polygon image_outline(const Intrinsics& in, double margin) {
  return {{margin, margin}, {margin, in.height - margin}, {in.width - margin, in.height - margin},
          {in.width - margin, margin}};
}

/// Indices (1-based, inclusive; empty when first > last) of the row's panels that the image
/// can reach: those the image outline on the row's plane spans, since the outline is convex;
/// the whole row when the horizon is in view.
std::pair<int, int> candidate_panels(const field::Row& row, const Intrinsics& in, const Pose& pose) {
  const auto outline = footprint(in, pose, field::row_plane(row));
  if (!outline) return {1, row.panels};
  const field::Panel first = field::make_panel(row, 1, 1);
  double lo = INFINITY, hi = -INFINITY, v_lo = INFINITY, v_hi = -INFINITY;
  for (const Eigen::Vector3d& p : *outline) {
    const double s = (p - first.origin).dot(first.u_axis);
    const double v = (p - first.origin).dot(first.v_axis);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
    v_lo = std::min(v_lo, v);
    v_hi = std::max(v_hi, v);
  }
  if (v_hi < 0.0 || v_lo > row.panel_length) return {1, 0};
  const double pitch = field::panel_pitch(row);
  const double first_index = std::floor(lo / pitch) + 1.0;
  const double last_index = std::floor(hi / pitch) + 1.0;
  if (last_index < 1.0 || first_index > row.panels) return {1, 0};
  return {static_cast<int>(std::max(first_index, 1.0)), static_cast<int>(std::min<double>(last_index, row.panels))};
}

/// Whether the panel's row plane can be in view at all: the camera must be on the side the
/// panels face.
bool facing(const field::Row& row, const Pose& pose) {
  const field::Plane plane = field::row_plane(row);
  return (pose.position - plane.point).dot(plane.normal) > 0.0;
}

}  // namespace

std::vector<PanelView> panels_in_view(const field::Field& f, const Intrinsics& in, const Pose& pose,
                                      double margin_px) {
  std::vector<PanelView> out;
  const field::Polygon image = image_outline(in, 0.0);
  const field::Polygon inner = image_outline(in, margin_px);
  for (std::size_t r = 0; r < f.rows.size(); ++r) {
    const field::Row& row = f.rows[r];
    if (!facing(row, pose)) continue;
    const auto [first, last] = candidate_panels(row, in, pose);
    for (int i = first; i <= last; ++i) {
      const field::Panel panel = field::make_panel(row, static_cast<int>(r) + 1, i);
      const auto corners = panel.corners();
      field::Polygon projected;
      bool in_front = true;
      for (const Eigen::Vector3d& c : corners) {
        const auto px = project(in, pose, c);
        if (!px) {
          in_front = false;
          break;
        }
        projected.push_back(*px);
      }
      if (!in_front) continue;
      if (field::intersect_convex(projected, image).empty()) continue;
      PanelView view{.id = panel.id, .whole = true, .gsd = 0.0};
      for (std::size_t k = 0; k < corners.size(); ++k) {
        view.whole = view.whole && field::contains(inner, projected[k], 0.0);
        view.gsd = std::max(view.gsd, gsd(in, pose, corners[k], panel.plane().normal));
      }
      out.push_back(view);
    }
  }
  return out;
}

}  // namespace sunfleet::camera
