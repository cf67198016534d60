#pragma once
// Camera poses over a field for the renderer and detector tests (the detector evaluation's), and
// saving their images.

#include <Eigen/Core>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "sunfleet/detector/evaluation.hpp"

namespace sunfleet::test {

using detector::evaluation::over_panel;

/// Writes `image` to SUNFLEET_ARTIFACT_DIR/vision/`name`.png for a person to look at.
inline void save_artifact(const std::string& name, const cv::Mat& image) {
  const std::filesystem::path dir = std::filesystem::path(SUNFLEET_ARTIFACT_DIR) / "vision";
  std::filesystem::create_directories(dir);
  cv::imwrite((dir / (name + ".png")).string(), image);
}

}  // namespace sunfleet::test
