#pragma once
// The downward camera's geometry, shared by the renderer (vehicle), the geolocation
// (station) and the planner: a pinhole with intrinsics in pixels, mounted on the drone.
//
// Frames:
//   - world: the field's ENU frame, m (field.hpp);
//   - mount: a forward-left-up frame the camera is fixed in. With a fixed mount it is the
//     drone's body frame, so roll and pitch tilt the view; with a gimbal it keeps the body's
//     yaw and stays level. Its attitude is Z-Y-X Euler angles (roll, pitch, yaw), rad, the
//     convention of the flight model and of CameraFrame.attitude_rad;
//   - optical: OpenCV's, x right and y down in the image, z along the view. The camera looks
//     straight down the mount's −z with the top of the image towards the mount's +x.
// Pixel (u, v) has its origin at the top-left corner of the top-left pixel: the centre of
// pixel (0, 0) is (0.5, 0.5).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>

#include "sunfleet/field/field.hpp"

namespace sunfleet::camera {

struct Intrinsics {
  double fx = 0.0;  ///< focal length, px
  double fy = 0.0;  ///< px
  double cx = 0.0;  ///< principal point, px
  double cy = 0.0;  ///< px
  int width = 0;    ///< px
  int height = 0;   ///< px
};

/// Square pixels, principal point at the image centre, `horizontal_fov` (rad) across the width.
/// Throws std::invalid_argument for a size or field of view that cannot be a camera.
Intrinsics from_fov(int width, int height, double horizontal_fov);

/// Why the intrinsics cannot be used, naming the value; empty when they can.
std::optional<std::string> problem(const Intrinsics& intrinsics);

enum class MountKind { fixed, gimbal };

/// Where the camera looks from: the mount frame's origin (m) and attitude (rad) in the world.
struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d attitude = Eigen::Vector3d::Zero();  ///< roll, pitch, yaw
};

/// The pose of a camera on a drone at `position` (m) with body attitude `body_attitude`
/// (roll, pitch, yaw; rad): the body's own for a fixed mount, its yaw alone for a gimbal.
Pose mount_pose(MountKind kind, const Eigen::Vector3d& position, const Eigen::Vector3d& body_attitude);

/// Rotation from a frame with Z-Y-X Euler angles `attitude` (rad) to the world.
Eigen::Matrix3d world_from_frame(const Eigen::Vector3d& attitude);
/// Rotation from the optical frame to the world.
Eigen::Matrix3d world_from_optical(const Pose& pose);

/// Unit direction in the world of the ray through `pixel` (px).
Eigen::Vector3d ray(const Intrinsics& intrinsics, const Pose& pose, const Eigen::Vector2d& pixel);

/// Where the world point `p` (m) appears, px; nullopt when it is not in front of the camera.
/// The pixel may lie outside the image.
std::optional<Eigen::Vector2d> project(const Intrinsics& intrinsics, const Pose& pose,
                                       const Eigen::Vector3d& p);

/// Where the ray through `pixel` meets `plane`, m; nullopt when it runs parallel to it or
/// meets it behind the camera.
std::optional<Eigen::Vector3d> intersect(const Intrinsics& intrinsics, const Pose& pose,
                                         const Eigen::Vector2d& pixel, const field::Plane& plane);

/// The image's outline on `plane`: where the rays through the four image corners (top-left,
/// top-right, bottom-right, bottom-left) meet it, m; nullopt when a corner ray misses it
/// (the horizon is in view).
std::optional<std::array<Eigen::Vector3d, 4>> footprint(const Intrinsics& intrinsics, const Pose& pose,
                                                        const field::Plane& plane);

/// Ground sampling distance at the point `p` (m) of a surface with unit normal `normal`: the
/// length on the surface of one pixel in its longer direction, m/px. A surface seen at an
/// angle stretches the pixel by 1 / cos(incidence). Infinite when the surface is seen edge-on
/// or from behind.
double gsd(const Intrinsics& intrinsics, const Pose& pose, const Eigen::Vector3d& p,
           const Eigen::Vector3d& normal);

/// Height above a surface facing `normal` at which the image centre reaches `gsd` (m/px), m,
/// for a level camera: the altitude a planner flies for a wanted resolution.
double range_for_gsd(const Intrinsics& intrinsics, double gsd, const Eigen::Vector3d& normal);

}  // namespace sunfleet::camera
