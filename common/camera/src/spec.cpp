#include "sunfleet/camera/spec.hpp"

#include <cmath>

#include <sunfleet/bounded_json/keys.hpp>
#include <sunfleet/bounded_json/parse.hpp>

namespace sunfleet::camera {
namespace {

using nlohmann::json;

constexpr double kDeg = M_PI / 180.0;

}  // namespace

CameraSpec camera_spec_from_json(const json& j, const std::string& source) {
  const bounded_json::Keys top(j, source, "", "the camera file",
                               {"resolution", "horizontal_fov_deg", "mount", "max_frame_rate_hz",
                                // read by the vehicle's simulation
                                "exposure_time_s", "exposure_variation", "noise_sigma", "jpeg_quality", "seed",
                                "thermal", "navigation_error"});
  CameraSpec c;
  int width = c.intrinsics.width, height = c.intrinsics.height;
  if (const json* res = top.find("resolution")) {
    if (!res->is_array() || res->size() != 2 || !(*res)[0].is_number_integer() || !(*res)[1].is_number_integer() ||
        (*res)[0].get<long long>() < 16 || (*res)[1].get<long long>() < 16 || (*res)[0].get<long long>() > 8192 ||
        (*res)[1].get<long long>() > 8192) {
      top.fail("resolution", "must be [width, height] in whole pixels from 16 to 8192, got " + res->dump());
    }
    width = (*res)[0].get<int>();
    height = (*res)[1].get<int>();
  }
  const double default_fov = 2.0 * std::atan(0.5 * c.intrinsics.width / c.intrinsics.fx) / kDeg;
  c.intrinsics = from_fov(width, height, top.number("horizontal_fov_deg", default_fov, 5.0, 150.0) * kDeg);
  c.mount = top.choice("mount", "fixed", {"fixed", "gimbal"}) == "gimbal" ? MountKind::gimbal : MountKind::fixed;
  c.max_frame_rate_hz = top.number("max_frame_rate_hz", c.max_frame_rate_hz, 0.01, 120.0);
  return c;
}

CameraSpec load_camera_spec(const std::filesystem::path& file) {
  return camera_spec_from_json(bounded_json::read_file(file), file.string());
}

}  // namespace sunfleet::camera
