#pragma once
// Camera poses over a field for the renderer and detector tests, and saving their images.

#include <Eigen/Core>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "sunfleet/camera/camera.hpp"
#include "sunfleet/field/field.hpp"

namespace sunfleet::test {

/// A camera above panel `id`'s centre (moved by `offset`, m, on the ground) at the height that
/// gives `gsd` (m/px) there for a level camera, turned to `attitude` (roll, pitch, yaw; rad).
inline camera::Pose over_panel(const field::Field& field, field::PanelId id, const camera::Intrinsics& intrinsics,
                               double gsd, const Eigen::Vector3d& attitude,
                               const Eigen::Vector2d& offset = Eigen::Vector2d::Zero()) {
  const field::Panel panel = field::panel(field, id);
  const Eigen::Vector3d centre = panel.point({0.5 * panel.width, 0.5 * panel.length});
  const double height = camera::range_for_gsd(intrinsics, gsd, panel.plane().normal);
  return {.position = centre + Eigen::Vector3d(offset.x(), offset.y(), height), .attitude = attitude};
}

/// Writes `image` to SUNFLEET_ARTIFACT_DIR/vision/`name`.png for a person to look at.
inline void save_artifact(const std::string& name, const cv::Mat& image) {
  const std::filesystem::path dir = std::filesystem::path(SUNFLEET_ARTIFACT_DIR) / "vision";
  std::filesystem::create_directories(dir);
  cv::imwrite((dir / (name + ".png")).string(), image);
}

}  // namespace sunfleet::test
