// The physical camera as the station reads it from the camera file, without the vehicle.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "sunfleet/camera/spec.hpp"

namespace sc = sunfleet::camera;

namespace {

std::string error_of(const std::string& text) {
  try {
    sc::camera_spec_from_json(nlohmann::json::parse(text), "camera.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(CameraSpec, ShippedFileIsTheDefault) {
  const sc::CameraSpec c = sc::load_camera_spec(std::filesystem::path(SUNFLEET_SHARE_DIR) / "default_camera.json");
  const sc::CameraSpec d;
  EXPECT_EQ(c.intrinsics.width, 640);
  EXPECT_EQ(c.intrinsics.height, 480);
  EXPECT_NEAR(c.intrinsics.fx, 320.0 / std::tan(M_PI / 6.0), 1e-9);
  EXPECT_NEAR(c.intrinsics.fx, d.intrinsics.fx, 1e-9);
  EXPECT_EQ(c.mount, sc::MountKind::fixed);
  EXPECT_EQ(c.max_frame_rate_hz, d.max_frame_rate_hz);
  const sc::CameraSpec g = sc::camera_spec_from_json(
      nlohmann::json::parse(R"({"mount": "gimbal", "resolution": [320, 240], "thermal": {"enabled": false}})"), "g");
  EXPECT_EQ(g.mount, sc::MountKind::gimbal);
  EXPECT_EQ(g.intrinsics.width, 320);
}

TEST(CameraSpec, RefusesWhatTheVehicleRefusesAtTheTop) {
  EXPECT_EQ(error_of(R"({"fov": 60})").rfind("camera.json: key \"fov\" is not a known key", 0), 0U);
  EXPECT_EQ(error_of(R"({"mount": "wing"})"),
            "camera.json: key \"mount\" must be one of \"fixed\", \"gimbal\", got \"wing\"");
  EXPECT_EQ(error_of(R"({"max_frame_rate_hz": 0})"),
            "camera.json: key \"max_frame_rate_hz\" must be in [0.01, 120], got 0");
  EXPECT_EQ(error_of(R"({"resolution": [640]})").rfind("camera.json: key \"resolution\" must be [width, height]", 0), 0U);
  EXPECT_EQ(error_of("[]"), "camera.json: the camera file must be an object");
  EXPECT_EQ(error_of(R"({"jpeg_quality": 90, "noise_sigma": 2})"), "") << "simulation keys are the vehicle's";
}

}  // namespace
