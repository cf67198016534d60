#pragma once
// Reference trajectories with position, velocity and acceleration.

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "sunfleet/flight/state.hpp"

namespace sunfleet::flight {

/// The rest-to-rest quintic s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ all trajectories here are built on,
/// evaluated with τ clamped to [0, 1]: it holds 0 before and 1 after. Its peak ds/dτ is
/// 15/8 at τ = 1/2 and its peak |d²s/dτ²| 10/√3 at τ = 1/2 ± √3/6.
struct Quintic {
  double s;         ///< s(τ)
  double ds;        ///< ds/dτ
  double dds;       ///< d²s/dτ²
  double integral;  ///< ∫₀^τ s of the clamped profile: 1/2 at τ = 1, then growing at slope 1
};
Quintic quintic(double tau);

/// An angle wrapped to (−π, π], rad.
inline double wrap_angle(double a) {
  return a - 2.0 * std::numbers::pi * std::ceil((a - std::numbers::pi) / (2.0 * std::numbers::pi));
}

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  /// Reference at time t (s); before 0 it is the start, after duration() the end.
  virtual Reference at(double t) const = 0;
  /// Time after which the reference stays constant, s.
  virtual double duration() const = 0;
};

/// Climb time (s) of a TakeoffHover over `height` (m) whose vertical speed peaks at
/// `peak_speed` (m/s): a quintic of height h flown in T seconds peaks at 15/8 h / T. The vehicle
/// flies its climbs and descents with it and the station prices them with it.
constexpr double vertical_time(double height, double peak_speed) { return 15.0 / 8.0 * height / peak_speed; }

/// Climbs from `start` to `altitude` (m, world z) along a quintic (zero velocity and
/// acceleration at both ends) in `climb_time` seconds, then hovers there.
class TakeoffHover final : public Trajectory {
 public:
  TakeoffHover(const Eigen::Vector3d& start, double altitude, double climb_time, double yaw = 0.0);
  Reference at(double t) const override;
  double duration() const override { return climb_time_; }

 private:
  Eigen::Vector3d start_;
  double altitude_, climb_time_, yaw_;
};

/// A helix about `center` (m) of `radius` (m) turning at `angular_rate` (rad/s) and
/// climbing at `climb_rate` (m/s), starting at angle 0 at z = center.z(). The angular
/// rate is ramped up smoothly over `ramp_time` seconds so the reference starts at rest.
/// The climb rate is ramped the same way. A helix just ends: after `duration` the
/// reference is its end point with zero velocity and acceleration.
class Helix final : public Trajectory {
 public:
  Helix(const Eigen::Vector3d& center, double radius, double angular_rate, double climb_rate,
        double duration, double ramp_time = 2.0);
  Reference at(double t) const override;
  double duration() const override { return duration_; }

 private:
  Eigen::Vector3d center_;
  double radius_, rate_, climb_, duration_, ramp_;
};

struct Waypoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< m
  double yaw = 0.0;                                     ///< rad
  double hold = 0.0;  ///< time to hover at the waypoint once reached, s
  /// Cap on the speed of the segment towards this waypoint, m/s; 0 leaves it to
  /// MotionLimits::max_speed, a larger value than that is capped by it.
  double max_speed = 0.0;
};

struct MotionLimits {
  double max_speed = 2.0;         ///< m/s along a segment
  double max_acceleration = 1.5;  ///< m/s² along a segment
  double max_yaw_rate = 1.0;      ///< rad/s
};

/// Smooth waypoint follower: rest-to-rest minimum-jerk (quintic) segments between
/// consecutive waypoints, each as short as the speed, acceleration and yaw-rate limits
/// allow. The first waypoint is where the trajectory starts; each waypoint's hold (the
/// first one's too) is flown before leaving it. Yaw turns the short way round and is
/// continuous, so the reference yaw at a waypoint may differ from its `yaw` by 2πk.
class WaypointPath final : public Trajectory {
 public:
  WaypointPath(std::vector<Waypoint> waypoints, const MotionLimits& limits);
  Reference at(double t) const override;
  double duration() const override;
  /// Index of the segment being flown at time t (the waypoint it is heading to, or
  /// holding at), or waypoints().size() once the path is done.
  std::size_t target_index(double t) const;
  /// Time at which waypoint i is reached, s.
  double arrival_time(std::size_t i) const;
  const std::vector<Waypoint>& waypoints() const { return waypoints_; }

 private:
  std::vector<Waypoint> waypoints_;
  std::vector<double> start_;     ///< start time of segment i (to waypoint i+1), s
  std::vector<double> duration_;  ///< motion time of segment i, s (hold comes after)
  std::vector<double> yaw_;       ///< continuous yaw at waypoint i, rad
};

/// Brings a moving reference to rest without a jump: from `from` (position, velocity, yaw,
/// yaw rate) the velocity and yaw rate fall to zero along the quintic, in the shortest time
/// for which the deceleration stays within `limits.max_acceleration` and the yaw-rate decay
/// within `limits.max_yaw_rate` per second. It stops `velocity · duration() / 2` further on.
/// `from`'s acceleration is not carried over: the reference acceleration may step, its
/// velocity and position never do.
class Brake final : public Trajectory {
 public:
  Brake(const Reference& from, const MotionLimits& limits);
  Reference at(double t) const override;
  double duration() const override { return duration_; }

 private:
  Reference from_;
  double duration_;
};

/// Another trajectory tabulated at t = k·dt, k = 0 … until/dt: a run at that step reads its
/// reference instead of evaluating it, bit for bit the same. The tuning cost and the
/// Monte-Carlo study fly one scenario thousands of times, and evaluating a WaypointPath
/// costs as much as a tenth of the closed-loop step. Any other t goes to the original.
class SampledTrajectory final : public Trajectory {
 public:
  SampledTrajectory(std::shared_ptr<const Trajectory> original, double dt, double until);
  Reference at(double t) const override;
  double duration() const override { return original_->duration(); }
  double step() const { return dt_; }
  /// at(k·step()) where the table holds it, else null: a run at the table's own step
  /// reads its reference in place, without turning t back into k or copying it.
  const Reference* at_step(long k) const {
    return k >= 0 && static_cast<std::size_t>(k) < table_.size() ? &table_[static_cast<std::size_t>(k)] : nullptr;
  }

 private:
  std::shared_ptr<const Trajectory> original_;
  double dt_, inv_dt_;
  std::vector<Reference> table_;
};

/// The inspection sweep that `sunfleet-tune compare` and the tuning cost fly by default:
/// from hover at (0, 0, 2) m a boustrophedon over three panel rows, the last one 0.5 m
/// higher, then a short hover at its end; about 20 s in all.
std::shared_ptr<const WaypointPath> inspection_sweep();

}  // namespace sunfleet::flight
