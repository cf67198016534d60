#pragma once
// The synthetic camera: what a downward camera on a drone sees of the solar field, drawn with
// OpenCV from the drone's true pose. A visible BGR image (textured ground with the panels'
// shadows; panels with their frame and cell grid; the ground-truth anomalies as they look) and a
// co-registered thermal image (one grey level a pixel, linear in °C), both degraded as a real
// sensor degrades them: motion blur from the camera's motion during the exposure, exposure
// variation from frame to frame and sensor noise.
//
// Rendering fills projected polygons (camera::project of panel corners, anomaly outlines, ...),
// it does not cast a ray per pixel. Everything is seeded: the same settings, pose, motion and
// frame index always give the same images.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <map>
#include <opencv2/core.hpp>
#include <vector>

#include "sunfleet/camera/camera.hpp"
#include "sunfleet/field/field.hpp"
#include "sunfleet/field/truth.hpp"

namespace sunfleet::renderer {

struct Settings {
  camera::Intrinsics intrinsics = camera::from_fov(640, 480, 1.0471975511965976);  // 60° across
  double exposure_s = 0.004;        ///< exposure time, s: the motion blur's length
  double exposure_variation = 0.06;  ///< standard deviation of the frame-to-frame gain, relative
  double noise_sigma = 2.0;          ///< sensor noise of the visible image, grey levels
  bool thermal = true;               ///< render the thermal channel
  double thermal_min_c = 0.0;        ///< temperature of thermal grey level 0, °C
  double thermal_max_c = 100.0;      ///< temperature of thermal grey level 255, °C
  double thermal_noise_c = 0.3;      ///< noise of the thermal image, °C
  std::uint64_t seed = 1;
};

/// Throws std::invalid_argument naming the setting that cannot be rendered.
void validate(const Settings& settings);

/// How the camera moves during the exposure.
struct Motion {
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();  ///< of the camera, world ENU, m/s
  /// Angular rate of the mount frame in the mount frame (the body rates p, q, r for a fixed
  /// mount), rad/s.
  Eigen::Vector3d angular_rate_radps = Eigen::Vector3d::Zero();
};

struct Frame {
  cv::Mat visible;  ///< CV_8UC3, BGR
  cv::Mat thermal;  ///< CV_8UC1, same size; empty when the thermal channel is off
  double thermal_min_c = 0.0;  ///< °C of grey level 0
  double thermal_max_c = 0.0;  ///< °C of grey level 255
};

/// Temperatures of the scene, °C.
struct Temperatures {
  double ground = 32.0;
  double shadow = 26.0;  ///< ground in a panel's shadow
  double frame = 40.0;   ///< the panels' aluminium frame
  double panel = 46.0;   ///< a healthy panel's glass
  /// A hot spot of severity s is panel + hot_spot_min + s × (hot_spot_max − hot_spot_min).
  double hot_spot_min = 10.0;
  double hot_spot_max = 30.0;
};

class Renderer {
 public:
  /// The field as it is (`truth`: its anomalies; an empty truth renders a clean field).
  /// Throws std::invalid_argument for bad settings or a truth that does not fit the field.
  Renderer(field::Field field, field::Truth truth, Settings settings);

  /// The frame taken from `pose` (the mount frame's true pose, camera::mount_pose) moving with
  /// `motion`; `frame_index` seeds the frame's noise and exposure.
  Frame render(const camera::Pose& pose, const Motion& motion, std::uint64_t frame_index) const;

  /// How far the scene at the image centre moves in the image during the exposure, px: the
  /// motion blur's length and direction.
  Eigen::Vector2d blur_px(const camera::Pose& pose, const Motion& motion) const;

  const Settings& settings() const { return settings_; }
  const Temperatures& temperatures() const { return temperatures_; }
  const field::Field& field() const { return field_; }

 private:
  /// The panels whose image may meet the frame from `pose`, farthest first.
  std::vector<field::Panel> panels_near(const camera::Pose& pose) const;

  field::Field field_;
  field::Truth truth_;
  Settings settings_;
  Temperatures temperatures_;
  /// The anomalies on each panel, positioned in its coordinates (crossing ones on every panel).
  std::map<field::PanelId, std::vector<field::Anomaly>> anomalies_on_;
  /// Zero-mean noise patterns (biased by 128) somewhat larger than the image; each frame takes a
  /// window at a seeded offset, which costs one addition instead of drawing every pixel's noise.
  cv::Mat noise_visible_, noise_thermal_;
};

}  // namespace sunfleet::renderer
