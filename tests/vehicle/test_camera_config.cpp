#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sunfleet/vehicle/camera_config.hpp"
#include "sunfleet/vehicle/navigation_error.hpp"

namespace sunfleet::vehicle {
namespace {

std::string error_of(const std::string& text) {
  try {
    camera_config_from_json(nlohmann::json::parse(text), "camera.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(CameraConfig, ShippedFileIsTheDefault) {
  const CameraConfig c = load_camera_config(std::filesystem::path(SUNFLEET_SHARE_DIR) / "default_camera.json");
  const CameraConfig d = camera_config_from_json(nlohmann::json::object(), "empty");
  EXPECT_EQ(c.render.intrinsics.width, 640);
  EXPECT_EQ(c.render.intrinsics.height, 480);
  EXPECT_NEAR(c.render.intrinsics.fx, 320.0 / std::tan(M_PI / 6.0), 1e-9);
  EXPECT_NEAR(c.render.intrinsics.fx, d.render.intrinsics.fx, 1e-9);
  EXPECT_EQ(c.spec.mount, camera::MountKind::fixed);
  EXPECT_EQ(c.jpeg_quality, d.jpeg_quality);
  EXPECT_EQ(c.thermal_encoding, "mono8");
  EXPECT_NEAR(c.navigation.attitude_noise_rad, d.navigation.attitude_noise_rad, 1e-12);
  const CameraConfig g = camera_config_from_json(
      nlohmann::json::parse(R"({"mount": "gimbal", "resolution": [320, 240], "thermal": {"enabled": false}})"), "g");
  EXPECT_EQ(g.spec.mount, camera::MountKind::gimbal);
  EXPECT_EQ(g.render.intrinsics.width, 320);
  EXPECT_FALSE(g.render.thermal);
}

TEST(CameraConfig, ErrorsNameTheFileAndTheKey) {
  EXPECT_EQ(error_of(R"({"fov": 60})").rfind("camera.json: key \"fov\" is not a known key", 0), 0U);
  EXPECT_EQ(error_of(R"({"mount": "wing"})"),
            "camera.json: key \"mount\" must be one of \"fixed\", \"gimbal\", got \"wing\"");
  EXPECT_EQ(error_of(R"({"jpeg_quality": 101})"), "camera.json: key \"jpeg_quality\" must be in [1, 100], got 101");
  EXPECT_EQ(error_of(R"({"exposure_time_s": "fast"})"),
            "camera.json: key \"exposure_time_s\" must be a number, got \"fast\"");
  EXPECT_EQ(error_of(R"({"resolution": [640]})").rfind("camera.json: key \"resolution\" must be [width, height]", 0), 0U);
  EXPECT_EQ(error_of(R"({"thermal": {"min_c": 50, "max_c": 20}})"),
            "camera.json: key \"thermal.min_c\" must be below thermal.max_c");
  EXPECT_EQ(error_of(R"({"navigation_error": {"attitude_noise_deg": -1}})"),
            "camera.json: key \"navigation_error.attitude_noise_deg\" must be in [0, 10], got -1");
  EXPECT_EQ(error_of(R"({"thermal": {"encoding": "png"}})"),
            "camera.json: key \"thermal.encoding\" must be one of \"mono8\", \"jpeg\", got \"png\"");
  const auto dir = std::filesystem::temp_directory_path() / "sunfleet_test_camera_config";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "broken.json") << "{\"mount\": ";
  try {
    load_camera_config(dir / "broken.json");
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind((dir / "broken.json").string() + ": not valid JSON", 0), 0U) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(NavigationError, CentimetreLevelPositionAndFractionOfADegree) {
  const NavigationErrorConfig config;
  NavigationError a(config, 7), b(config, 7);
  const Eigen::Vector3d p(10, 20, 5), att(0.1, -0.05, 1.0);
  std::vector<Eigen::Vector3d> dp, da;
  for (int k = 0; k < 2000; ++k) {
    const double t = 0.1 * k;
    const auto e = a.estimate(t, p, att);
    const auto f = b.estimate(t, p, att);
    EXPECT_EQ(e.position, f.position) << "seeded";
    dp.push_back(e.position - p);
    da.push_back(e.attitude - att);
  }
  Eigen::Vector3d rms_p = Eigen::Vector3d::Zero(), rms_a = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < dp.size(); ++i) {
    rms_p += dp[i].cwiseAbs2();
    rms_a += da[i].cwiseAbs2();
  }
  rms_p = (rms_p / static_cast<double>(dp.size())).cwiseSqrt();
  rms_a = (rms_a / static_cast<double>(da.size())).cwiseSqrt();
  std::printf("navigation error RMS: position %.4f %.4f %.4f m, attitude %.3f %.3f %.3f deg\n", rms_p.x(), rms_p.y(),
              rms_p.z(), rms_a.x() * 180 / M_PI, rms_a.y() * 180 / M_PI, rms_a.z() * 180 / M_PI);
  for (int k = 0; k < 2; ++k) {
    EXPECT_GT(rms_p[k], 0.004);
    EXPECT_LT(rms_p[k], 0.03);
    EXPECT_GT(rms_a[k] * 180 / M_PI, 0.08);
    EXPECT_LT(rms_a[k] * 180 / M_PI, 0.25);
  }
  EXPECT_GT(rms_p.z(), rms_p.x());
  // The Gauss–Markov part wanders slowly: errors 0.1 s apart are strongly correlated.
  double same = 0.0, total = 0.0;
  for (std::size_t i = 1; i < dp.size(); ++i) {
    same += dp[i].x() * dp[i - 1].x();
    total += dp[i].x() * dp[i].x();
  }
  EXPECT_GT(same / total, 0.5);
}

}  // namespace
}  // namespace sunfleet::vehicle
