#pragma once
// The physical camera of a drone, as its camera file gives it: resolution, field of view,
// mount and frame rate. The station plans sweeps with it and the vehicle flies with it; the
// file's other keys say how the simulation renders (exposure, noise, encoding, thermal channel,
// navigation error) and are read by the vehicle alone (vehicle/camera_config.hpp):
//   {"resolution": [640, 480],      px
//    "horizontal_fov_deg": 60,      deg, across the width (square pixels)
//    "mount": "fixed",              "fixed" (to the body) or "gimbal" (level, body yaw)
//    "max_frame_rate_hz": 10,       the camera never fires faster
//    ... simulation keys}
// Every key is optional (the defaults are those of the shipped default_camera.json); a key that
// is neither physical nor a simulation key is an error.

#include <filesystem>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "sunfleet/camera/camera.hpp"

namespace sunfleet::camera {

struct CameraSpec {
  Intrinsics intrinsics = from_fov(640, 480, 1.0471975511965976);  // 60° across
  MountKind mount = MountKind::fixed;
  double max_frame_rate_hz = 10.0;
};

/// Reads the physical keys of a camera object; throws std::invalid_argument naming `source` and
/// the key of the first problem ("camera.json: key \"mount\" must be one of ...").
CameraSpec camera_spec_from_json(const nlohmann::json& j, const std::string& source);
/// camera_spec_from_json() of a file; throws std::invalid_argument naming the file when it cannot
/// be read or is not JSON.
CameraSpec load_camera_spec(const std::filesystem::path& file);

}  // namespace sunfleet::camera
