#pragma once
// When the camera fires during a plan: on the legs towards waypoints whose capture flag is set,
// every plan.capture_spacing_m metres flown (0: no shots along the leg), and once on arrival at
// each capture waypoint; never faster than the camera's frame rate. A shot the rate holds back
// is taken as soon as the rate allows.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <vector>

#include "sunfleet/vehicle/plan.hpp"

namespace sunfleet::vehicle {

class CaptureTrigger {
 public:
  /// `max_rate_hz`: the camera's highest frame rate. `arrival_radius_m`: how close to a capture
  /// waypoint counts as arrived (a waypoint flown past without coming that close fires when the
  /// vehicle turns to the next one). Throws std::invalid_argument unless both are positive.
  explicit CaptureTrigger(double max_rate_hz, double arrival_radius_m = 0.05);

  /// Call at every step. `plan` is the plan being flown (nullptr: none), `waypoint` the index of
  /// its waypoint flown to (MissionExecutor::waypoint_index()), `flying` whether the vehicle is
  /// flying it now; `position` (m) is the vehicle's at time t (s, never decreasing). True when
  /// the camera fires at t. A plan with another id or other waypoints starts afresh.
  bool update(double t, const Eigen::Vector3d& position, const Plan* plan, long waypoint, bool flying);

  /// Shots the frame rate held back so far.
  long delayed() const { return delayed_; }

 private:
  void start(const Plan& plan);
  bool capture_leg(long i) const;

  double min_interval_s_;
  double arrival_radius_m_;
  std::optional<Plan> plan_;
  long leg_ = -1;              ///< the waypoint flown to
  double flown_m_ = 0.0;       ///< along the current capture leg since its start or last shot
  std::vector<bool> arrived_;  ///< per waypoint: its arrival shot is taken or pending
  bool pending_ = false;       ///< an arrival shot waits for the frame rate
  bool held_ = false;          ///< the current wanted shot was counted as delayed
  std::optional<Eigen::Vector3d> last_position_;
  std::optional<double> last_shot_;
  long delayed_ = 0;
};

}  // namespace sunfleet::vehicle
