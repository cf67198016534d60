#include "sunfleet/inspection/geolocate.hpp"

namespace sunfleet::inspection {

std::optional<field::PanelHit> geolocate(const field::FieldIndex& index, const camera::Intrinsics& intrinsics,
                                         const camera::Pose& pose, const Eigen::Vector2d& pixel) {
  const auto hit = index.cast(pose.position, camera::ray(intrinsics, pose, pixel));
  if (!hit) return std::nullopt;
  return hit->panel;
}

std::optional<Eigen::Vector2d> on_panel_plane(const field::Panel& panel, const camera::Intrinsics& intrinsics,
                                              const camera::Pose& pose, const Eigen::Vector2d& pixel) {
  const auto p = camera::intersect(intrinsics, pose, pixel, panel.plane());
  if (!p) return std::nullopt;
  return panel.uv(*p);
}

}  // namespace sunfleet::inspection
