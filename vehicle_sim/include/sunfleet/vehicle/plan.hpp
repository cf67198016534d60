#pragma once
// A mission plan as the vehicle's algorithms see it: plain values, no DDS type.

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

namespace sunfleet::vehicle {

/// One waypoint of a plan; field names and units as in the MissionPlan topic.
struct PlanWaypoint {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< world ENU, m
  double yaw_rad = 0.0;                                  ///< heading at the waypoint, rad
  double speed_mps = 1.0;  ///< cruise speed on the leg towards this waypoint, m/s
  bool capture = false;    ///< the camera fires on the leg towards it and on arrival
  double hold_s = 0.0;     ///< time to hover on arrival, s

  bool operator==(const PlanWaypoint&) const = default;
};

struct Plan {
  std::string id;
  std::vector<PlanWaypoint> waypoints;
  /// On legs to capture waypoints the camera fires every this many metres flown, m; 0: on
  /// arrival only.
  double capture_spacing_m = 0.0;

  bool operator==(const Plan&) const = default;
};

/// The answer to a plan or a command: accepted, or rejected with a reason a person reads.
struct Verdict {
  bool accepted = true;
  std::string reason{};

  static Verdict accept() { return {}; }
  static Verdict reject(std::string reason) { return {false, std::move(reason)}; }
  explicit operator bool() const { return accepted; }
};

}  // namespace sunfleet::vehicle
