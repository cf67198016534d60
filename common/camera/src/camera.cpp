#include "sunfleet/camera/camera.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace sunfleet::camera {

namespace {

/// Columns: the optical axes x (image right), y (image down), z (view) in the mount frame.
const Eigen::Matrix3d& mount_from_optical() {
  static const Eigen::Matrix3d r = (Eigen::Matrix3d() << 0, -1, 0,  //
                                    -1, 0, 0,                       //
                                    0, 0, -1)
                                       .finished();
  return r;
}

}  // namespace

Intrinsics from_fov(int width, int height, double horizontal_fov) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("camera size must be positive, got " + std::to_string(width) + "x" +
                                std::to_string(height) + " px");
  }
  if (!(horizontal_fov > 0.0 && horizontal_fov < M_PI)) {
    throw std::invalid_argument("camera horizontal field of view must be in (0, pi) rad, got " +
                                std::to_string(horizontal_fov));
  }
  const double f = 0.5 * width / std::tan(0.5 * horizontal_fov);
  return {.fx = f, .fy = f, .cx = 0.5 * width, .cy = 0.5 * height, .width = width, .height = height};
}

std::optional<std::string> problem(const Intrinsics& in) {
  if (in.width <= 0 || in.height <= 0) {
    return "size must be positive, got " + std::to_string(in.width) + "x" + std::to_string(in.height) +
           " px";
  }
  if (!(std::isfinite(in.fx) && in.fx > 0.0)) return "fx must be positive, got " + std::to_string(in.fx);
  if (!(std::isfinite(in.fy) && in.fy > 0.0)) return "fy must be positive, got " + std::to_string(in.fy);
  if (!(std::isfinite(in.cx) && in.cx >= 0.0 && in.cx <= in.width)) {
    return "cx must lie in the image, got " + std::to_string(in.cx);
  }
  if (!(std::isfinite(in.cy) && in.cy >= 0.0 && in.cy <= in.height)) {
    return "cy must lie in the image, got " + std::to_string(in.cy);
  }
  return std::nullopt;
}

Pose mount_pose(MountKind kind, const Eigen::Vector3d& position, const Eigen::Vector3d& body_attitude) {
  if (kind == MountKind::gimbal) return {.position = position, .attitude = {0.0, 0.0, body_attitude.z()}};
  return {.position = position, .attitude = body_attitude};
}

Eigen::Matrix3d world_from_frame(const Eigen::Vector3d& a) {
  return (Eigen::AngleAxisd(a.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(a.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(a.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Matrix3d world_from_optical(const Pose& pose) {
  return world_from_frame(pose.attitude) * mount_from_optical();
}

Eigen::Vector3d ray(const Intrinsics& in, const Pose& pose, const Eigen::Vector2d& pixel) {
  const Eigen::Vector3d optical((pixel.x() - in.cx) / in.fx, (pixel.y() - in.cy) / in.fy, 1.0);
  return (world_from_optical(pose) * optical).normalized();
}

std::optional<Eigen::Vector2d> project(const Intrinsics& in, const Pose& pose, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = world_from_optical(pose).transpose() * (p - pose.position);
  if (q.z() <= 0.0) return std::nullopt;
  return Eigen::Vector2d(in.fx * q.x() / q.z() + in.cx, in.fy * q.y() / q.z() + in.cy);
}

std::optional<Eigen::Vector3d> intersect(const Intrinsics& in, const Pose& pose, const Eigen::Vector2d& pixel,
                                         const field::Plane& plane) {
  const Eigen::Vector3d d = ray(in, pose, pixel);
  const double along = d.dot(plane.normal);
  if (std::abs(along) < 1e-12) return std::nullopt;
  const double t = (plane.point - pose.position).dot(plane.normal) / along;
  if (!(t > 0.0)) return std::nullopt;
  return pose.position + t * d;
}

std::optional<std::array<Eigen::Vector3d, 4>> footprint(const Intrinsics& in, const Pose& pose,
                                                        const field::Plane& plane) {
  const std::array<Eigen::Vector2d, 4> corners{Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(in.width, 0.0),
                                               Eigen::Vector2d(in.width, in.height),
                                               Eigen::Vector2d(0.0, in.height)};
  std::array<Eigen::Vector3d, 4> out;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const auto hit = intersect(in, pose, corners[i], plane);
    if (!hit) return std::nullopt;
    out[i] = *hit;
  }
  return out;
}

double gsd(const Intrinsics& in, const Pose& pose, const Eigen::Vector3d& p, const Eigen::Vector3d& normal) {
  constexpr double kInfinite = std::numeric_limits<double>::infinity();
  if ((pose.position - p).dot(normal) <= 0.0) return kInfinite;
  const auto pixel = project(in, pose, p);
  if (!pixel) return kInfinite;
  // The pixel's own outline on the surface: the rays through its neighbours half a pixel away.
  const field::Plane plane{.point = p, .normal = normal};
  double longest = 0.0;
  for (const Eigen::Vector2d& step : {Eigen::Vector2d(0.5, 0.0), Eigen::Vector2d(0.0, 0.5)}) {
    const auto a = intersect(in, pose, *pixel - step, plane);
    const auto b = intersect(in, pose, *pixel + step, plane);
    if (!a || !b) return kInfinite;
    longest = std::max(longest, (*b - *a).norm());
  }
  return longest;
}

double range_for_gsd(const Intrinsics& in, double wanted, const Eigen::Vector3d& normal) {
  // Level camera: the central ray runs straight down, meeting the surface at cos(incidence) =
  // n_z; the pixel's side up the slope is stretched by 1 / n_z.
  const double cos_incidence = std::abs(normal.normalized().z());
  return wanted * std::min(in.fx, in.fy) * cos_incidence;
}

}  // namespace sunfleet::camera
