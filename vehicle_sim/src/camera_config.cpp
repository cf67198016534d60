#include "sunfleet/vehicle/camera_config.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <sunfleet/bounded_json/keys.hpp>
#include <sunfleet/bounded_json/parse.hpp>

namespace sunfleet::vehicle {

namespace {

constexpr double kDeg = M_PI / 180.0;

}  // namespace

CameraConfig camera_config_from_json(const nlohmann::json& j, const std::string& source) {
  CameraConfig c;
  // The spec reader refuses unknown keys at the top; the simulation's objects check their own.
  c.spec = camera::camera_spec_from_json(j, source);
  const bounded_json::Keys top(j, source, "", "the camera file");
  renderer::Settings& r = c.render;
  r.intrinsics = c.spec.intrinsics;
  r.exposure_s = top.number("exposure_time_s", r.exposure_s, 0.0, 0.1);
  r.exposure_variation = top.number("exposure_variation", r.exposure_variation, 0.0, 0.5);
  r.noise_sigma = top.number("noise_sigma", r.noise_sigma, 0.0, 50.0);
  c.jpeg_quality = top.integer("jpeg_quality", c.jpeg_quality, 1, 100);
  r.seed = static_cast<std::uint64_t>(top.integer("seed", static_cast<int>(r.seed), 0, 2147483647));

  const bounded_json::Keys thermal = top.object("thermal", {"enabled", "encoding", "min_c", "max_c", "noise_c"});
  r.thermal = thermal.boolean("enabled", r.thermal);
  c.thermal_encoding = thermal.choice("encoding", c.thermal_encoding, {"mono8", "jpeg"});
  r.thermal_min_c = thermal.number("min_c", r.thermal_min_c, -100.0, 500.0);
  r.thermal_max_c = thermal.number("max_c", r.thermal_max_c, -100.0, 500.0);
  if (!(r.thermal_min_c < r.thermal_max_c)) thermal.fail("min_c", "must be below thermal.max_c");
  r.thermal_noise_c = thermal.number("noise_c", r.thermal_noise_c, 0.0, 10.0);

  const bounded_json::Keys nav = top.object("navigation_error", {"position_noise_m", "position_drift_m", "drift_time_s",
                                                   "vertical_factor", "attitude_noise_deg"});
  NavigationErrorConfig& n = c.navigation;
  n.position_noise_m = nav.number("position_noise_m", n.position_noise_m, 0.0, 10.0);
  n.position_drift_m = nav.number("position_drift_m", n.position_drift_m, 0.0, 10.0);
  n.drift_time_s = nav.number("drift_time_s", n.drift_time_s, 0.01, 1e6);
  n.vertical_factor = nav.number("vertical_factor", n.vertical_factor, 0.0, 100.0);
  n.attitude_noise_rad = nav.number("attitude_noise_deg", n.attitude_noise_rad / kDeg, 0.0, 10.0) * kDeg;
  return c;
}

CameraConfig load_camera_config(const std::filesystem::path& file) {
  return camera_config_from_json(bounded_json::read_file(file), file.string());
}

}  // namespace sunfleet::vehicle
