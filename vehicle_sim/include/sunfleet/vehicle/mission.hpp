#pragma once
// The mission executor: which reference the vehicle tracks, from its plan, the operator's
// commands, the battery and the link to the station.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "sunfleet/flight/trajectory.hpp"
#include "sunfleet/route/route.hpp"
#include "sunfleet/vehicle/battery.hpp"
#include "sunfleet/vehicle/plan.hpp"

namespace sunfleet::vehicle {

using fleet::CommandKind;
using fleet::FlightState;

struct MissionConfig {
  Eigen::Vector2d home = Eigen::Vector2d::Zero();  ///< where return home goes, m (x, y)
  double cruise_altitude_m = 5.0;  ///< takeoff climbs to it, return home flies at least at it
  double climb_speed_mps = 1.0;    ///< peak vertical speed of the takeoff climb
  double descent_speed_mps = 0.5;  ///< peak vertical speed of the landing descent
  double return_speed_mps = 3.0;   ///< peak speed of the flight home
  /// Plan legs fly at their waypoint's speed_mps, capped by max_speed (m/s); max_acceleration
  /// (m/s²) bounds every leg and every stop, max_yaw_rate (rad/s) every turn.
  flight::MotionLimits limits{.max_speed = 5.0, .max_acceleration = 1.5, .max_yaw_rate = 1.0};
  double link_timeout_s = 5.0;       ///< airborne without a station heard this long: failsafe hold
  double failsafe_hold_s = 10.0;     ///< failsafe hold this long: return home and land
  double touchdown_height_m = 0.05;  ///< landing ends this close above the ground
  /// The flight home (commanded, aborted, low battery, failsafe) goes around the field's no-fly
  /// zones inside its geofence; null: straight home.
  std::shared_ptr<const route::Router> router{};
};

/// Throws std::invalid_argument naming the field unless every value is finite and positive.
void validate(const MissionConfig& c);

/// The state machine idle → taking off → flying plan → holding → returning home → landing →
/// landed, driven by accepted plans, commands, the battery and the station link. Time t is
/// sim time in seconds and never decreases between calls.
///
/// The reference is always continuous: a change of plan or state while it moves first
/// brings it to rest (flight::Brake), and every motion starts from where it is at rest
/// (takeoff: flight::TakeoffHover; plan legs and the way home: flight::WaypointPath; landing:
/// a TakeoffHover down to the ground). Rules:
/// - A plan loaded on the ground waits for takeoff; after the climb the loaded plan is flown,
///   else the vehicle holds. A plan accepted in flight replaces the current one at once.
///   At the end of a plan the vehicle holds at its last waypoint.
/// - takeoff: on the ground only, straight up from where the vehicle is. land: descend where
///   it is. return_home: fly home at max(altitude, cruise altitude), around the no-fly zones
///   when the config has a router (straight when it finds no way), then land. pause: hold
///   where it is; resume continues the interrupted climb, plan leg (an interrupted waypoint
///   hold is flown again in full), flight home or descent. abort: drop the plan, return home
///   and land (a landing goes on).
/// - Battery low: return home and land; critical: land where it is. While the battery is low
///   only land and return_home are accepted, and no plan.
/// - Link: airborne while taking off, flying or holding with no station heard for
///   link_timeout_s: hold (failsafe); heard again during that hold: holding, and resume works;
///   not heard for failsafe_hold_s more: return home and land.
class MissionExecutor {
 public:
  /// Idle on the ground at `ground` (m; its z is the ground level) heading `yaw` (rad), at
  /// time 0 with the station heard. Throws std::invalid_argument for a bad config or a
  /// cruise altitude not above the ground.
  MissionExecutor(MissionConfig config, const Eigen::Vector3d& ground, double yaw = 0.0);

  /// Takes a plan that already passed PlanValidator; refused only for a low battery.
  Verdict accept_plan(const Plan& plan, double t);
  /// Applies an operator command, or says why it does not apply now.
  Verdict command(CommandKind kind, double t);
  /// A station was heard at t (plans and commands count by themselves).
  void heard_station(double t);

  /// Advances the state machine to t with the vehicle at `position` (m) and its battery at
  /// `battery`; returns the reference to track at t.
  const flight::Reference& update(double t, const Eigen::Vector3d& position, BatteryLevel battery);

  FlightState state() const { return state_; }
  bool airborne() const { return state_ != FlightState::idle && state_ != FlightState::landed; }
  /// Why the state last changed ("plan complete", "battery low", "command pause", ...).
  const std::string& reason() const { return reason_; }
  const std::optional<Plan>& plan() const { return plan_; }
  /// Index of the plan's waypoint being flown to (or held at); its size once the plan is
  /// complete; -1 without a plan.
  long waypoint_index() const;
  /// The reference of the last update().
  const flight::Reference& reference() const { return reference_; }
  /// Where the flight to a plan accepted now would start, m: the point where the reference
  /// comes to rest, or above the vehicle at the cruise altitude when it is on the ground.
  Eigen::Vector3d plan_start() const;

 private:
  flight::Reference reference_at(double t) const;
  /// Switches to `next`, braking first when the reference moves.
  void go(FlightState next, double t, std::string reason);
  /// Starts the motion of state_ at time t from `from`, at rest.
  void begin(double t, const flight::Reference& from);
  void check_safety(double t);
  void check_progress(double t, const Eigen::Vector3d& position);
  bool link_lost(double t) const { return t - last_heard_ > config_.link_timeout_s; }
  std::shared_ptr<const flight::Trajectory> hover(const Eigen::Vector3d& at, double yaw) const;

  MissionConfig config_;
  double ground_z_;
  Eigen::Vector3d position_;  ///< of the vehicle at the last update(), m
  FlightState state_ = FlightState::idle;
  std::string reason_ = "started";
  /// What a pause or a failsafe hold interrupted, for resume.
  std::optional<FlightState> resume_;
  std::optional<Plan> plan_;
  std::size_t next_waypoint_ = 0;  ///< plan index flown to; the plan's size once complete

  std::shared_ptr<const flight::Trajectory> segment_;
  /// segment_ while it flies the plan, with the plan index of its waypoint 1.
  std::shared_ptr<const flight::WaypointPath> plan_path_;
  std::size_t plan_path_first_ = 0;
  double segment_start_ = 0.0;  ///< s
  bool braking_ = false;        ///< segment_ is the Brake before state_'s motion

  double last_heard_ = 0.0;      ///< s
  double failsafe_since_ = 0.0;  ///< s
  BatteryLevel battery_ = BatteryLevel::normal;
  flight::Reference reference_;
};

}  // namespace sunfleet::vehicle
