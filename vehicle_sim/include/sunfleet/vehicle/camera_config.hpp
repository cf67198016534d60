#pragma once
// The vehicle's camera: the physical camera (camera::CameraSpec, read by common/camera) and how
// the simulation renders it: image quality, the thermal channel and the error of the navigation
// estimate frames are stamped with. The simulation's keys of the camera file (JSON; every key
// optional, the defaults are the shipped default_camera.json; unknown keys are errors):
//   {
//     ... the physical keys of camera/spec.hpp,
//     "exposure_time_s": 0.004,            motion blur
//     "exposure_variation": 0.06,          relative std. deviation of the gain frame to frame
//     "noise_sigma": 2.0,                  grey levels
//     "jpeg_quality": 90,                  1..100
//     "seed": 1,                           noise, exposure and navigation error
//     "thermal": {"enabled": true, "encoding": "mono8", "min_c": 0, "max_c": 100, "noise_c": 0.3},
//     "navigation_error": {"position_noise_m": 0.008, "position_drift_m": 0.012,
//                          "drift_time_s": 60, "vertical_factor": 1.5, "attitude_noise_deg": 0.15}
//   }
// thermal.encoding is "mono8" (lossless) or "jpeg"; min_c and max_c are the temperatures of grey
// levels 0 and 255.

#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "sunfleet/camera/spec.hpp"
#include "sunfleet/renderer/renderer.hpp"
#include "sunfleet/vehicle/navigation_error.hpp"

namespace sunfleet::vehicle {

struct CameraConfig {
  camera::CameraSpec spec;    ///< resolution, field of view, mount, frame rate
  renderer::Settings render;  ///< spec's intrinsics, exposure, noise, thermal range, seed
  int jpeg_quality = 90;
  std::string thermal_encoding = "mono8";  ///< "mono8" or "jpeg"
  NavigationErrorConfig navigation;
};

/// Reads a camera object; throws std::invalid_argument naming `source` and the key of the first
/// problem ("camera.json: key \"thermal.min_c\" must be below thermal.max_c").
CameraConfig camera_config_from_json(const nlohmann::json& j, const std::string& source);
/// camera_config_from_json() of a file; throws std::invalid_argument naming the file when it
/// cannot be read or is not JSON.
CameraConfig load_camera_config(const std::filesystem::path& file);

}  // namespace sunfleet::vehicle
