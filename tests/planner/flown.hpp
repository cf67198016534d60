#pragma once
// What a sortie's plan shows when flown as the vehicle flies it: flight::WaypointPath with the
// vehicle's limits from above home, the camera firing every capture_spacing_m metres on legs to
// capture waypoints and on arrival, the fixed camera tilted with the attitude the reference
// acceleration asks for.

#include <Eigen/Core>
#include <cmath>
#include <set>
#include <vector>

#include <sunfleet/camera/view.hpp>
#include <sunfleet/flight/trajectory.hpp>
#include <sunfleet/planner/fleet.hpp>

namespace sunfleet::planner::test {

/// Body attitude (roll, pitch, yaw) whose thrust axis gives the reference acceleration.
inline Eigen::Vector3d attitude_for(const flight::Reference& r) {
  const Eigen::Vector3d thrust = r.acceleration + Eigen::Vector3d(0.0, 0.0, 9.81);
  const double c = std::cos(r.yaw), s = std::sin(r.yaw);
  const double forward = c * thrust.x() + s * thrust.y(), left = -s * thrust.x() + c * thrust.y();
  const Eigen::Vector3d t = Eigen::Vector3d(forward, left, thrust.z()).normalized();
  return {std::asin(-t.y()), std::atan2(t.x(), t.z()), r.yaw};
}

/// The poses of every frame the sortie takes.
inline std::vector<camera::Pose> capture_poses(const Sortie& sortie, const Eigen::Vector3d& start,
                                               const flight::MotionLimits& limits, camera::MountKind mount) {
  std::vector<flight::Waypoint> path{{.position = start, .yaw = sortie.waypoints.front().yaw}};
  for (const Waypoint& w : sortie.waypoints) {
    path.push_back({.position = w.position, .yaw = w.yaw, .max_speed = w.speed_mps});
  }
  const flight::WaypointPath flown(path, limits);
  std::vector<camera::Pose> poses;
  const auto shoot = [&](double t) {
    const flight::Reference r = flown.at(t);
    poses.push_back(camera::mount_pose(mount, r.position, attitude_for(r)));
  };
  for (std::size_t k = 1; k < path.size(); ++k) {
    if (!sortie.waypoints[k - 1].capture) continue;
    const double t0 = flown.arrival_time(k - 1), t1 = flown.arrival_time(k);
    const double length = (path[k].position - path[k - 1].position).norm();
    for (double d = sortie.capture_spacing_m; sortie.capture_spacing_m > 0.0 && d < length;
         d += sortie.capture_spacing_m) {
      double lo = t0, hi = t1;  // the distance flown grows monotonically along a quintic leg
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        ((flown.at(mid).position - path[k - 1].position).norm() < d ? lo : hi) = mid;
      }
      shoot(hi);
    }
    shoot(t1);
  }
  return poses;
}

}  // namespace sunfleet::planner::test
