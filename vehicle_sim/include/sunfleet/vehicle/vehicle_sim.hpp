#pragma once
// One simulated vehicle without any I/O: model, controller, battery and mission executor
// stepped together in sim time.

#include <Eigen/Core>
#include <memory>
#include <string>

#include "sunfleet/flight/controller.hpp"
#include "sunfleet/flight/gains.hpp"
#include "sunfleet/flight/params.hpp"
#include "sunfleet/flight/simulation.hpp"
#include "sunfleet/vehicle/battery.hpp"
#include "sunfleet/vehicle/geofence.hpp"
#include "sunfleet/vehicle/mission.hpp"
#include "sunfleet/vehicle/plan_validator.hpp"

namespace sunfleet::vehicle {

struct VehicleConfig {
  flight::Params params;  ///< the plant, which the controller believes too
  flight::ControllerConfig controller;
  BatteryConfig battery;
  double battery_percent = 100.0;  ///< initial charge, %
  /// mission.home is where the vehicle starts, on the ground, and returns to.
  MissionConfig mission;
  Geofence geofence;  ///< plans must stay inside; unbounded by default
  PlanLimits plan_limits;
  double dt_s = 1e-3;  ///< control and integration step, s
  /// Landed within swap_radius_m of home, the pack is swapped for a full one after this long on
  /// the ground (the crew's turnaround between sorties), s. Landed elsewhere, it is not.
  double battery_swap_s = 120.0;
  double swap_radius_m = 1.0;  ///< m
};

/// The shipped defaults: default_params.json and gains_ntsmc.json from the share folder
/// (sunfleet::install::share_file), default battery, mission and plan limits, no geofence.
VehicleConfig shipped_config();

/// What a vehicle reports, with the units of the Telemetry topic.
struct VehicleStatus {
  double stamp_s = 0.0;  ///< sim time
  FlightState state = FlightState::idle;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();        ///< world ENU
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();      ///< world ENU
  Eigen::Vector3d attitude_rad = Eigen::Vector3d::Zero();      ///< roll, pitch, yaw
  Eigen::Vector3d body_rates_radps = Eigen::Vector3d::Zero();  ///< p, q, r
  double battery_percent = 0.0;
  double battery_voltage_v = 0.0;
  double battery_energy_wh = 0.0;
  std::string plan_id;            ///< empty without a plan
  long waypoint_index = -1;       ///< see MissionExecutor::waypoint_index()
  double tracking_error_m = 0.0;  ///< |p − p_ref| at the last step; 0 on the ground
  Eigen::Vector3d reference_m = Eigen::Vector3d::Zero();  ///< tracked position; the position on the ground
  /// Achieved u1 (N), u2..u4 (N m) of the last step (flight::Inputs); zero on the ground.
  Eigen::Vector4d inputs = Eigen::Vector4d::Zero();
};

/// Body angular rates p, q, r (rad/s) from the Z-Y-X Euler angles and their rates in `x`:
/// p = φ̇ − ψ̇ sin θ, q = θ̇ cos φ + ψ̇ cos θ sin φ, r = −θ̇ sin φ + ψ̇ cos θ cos φ.
Eigen::Vector3d body_rates(const flight::State& x);

/// The vehicle: the flight library's ClosedLoop (plant and controller) tracking the
/// MissionExecutor's reference, draining the Battery while airborne. On the ground the
/// model is not stepped: the motors are off and the vehicle rests at z = 0. Move-only; one
/// thread at a time.
class VehicleSim {
 public:
  /// Starts idle on the ground at mission.home, heading 0, at sim time 0. Throws
  /// std::invalid_argument for invalid parts of the config, a home outside the geofence, a
  /// cruise altitude outside its altitude limits, or plan speeds above what the mission's
  /// motion limits allow.
  explicit VehicleSim(VehicleConfig config);

  /// Validates a plan (PlanValidator, from MissionExecutor::plan_start()) and hands it to
  /// the executor. A plan with the id of the current one is a repeat (a station resending
  /// it): accepted again without being flown anew when its waypoints are the same, refused
  /// when they differ. A refused plan changes nothing.
  Verdict submit_plan(const Plan& plan);
  Verdict command(CommandKind kind);
  /// A station was heard now.
  void heard_station();

  /// One step of dt_s. Throws std::runtime_error if the state stops being finite.
  void step();
  /// Steps for `seconds` of sim time, rounded to whole steps.
  void advance(double seconds);

  double time() const { return static_cast<double>(steps_) * dt_; }
  double dt() const { return dt_; }
  VehicleStatus status() const;
  const flight::State& state() const { return x_; }
  const MissionExecutor& mission() const { return mission_; }
  const Battery& battery() const { return battery_; }
  const PlanValidator& validator() const { return validator_; }
  /// Packs swapped on the home pad so far.
  int battery_swaps() const { return battery_swaps_; }

 private:
  double dt_;
  std::unique_ptr<flight::Controller> controller_;
  flight::ClosedLoop loop_;
  Battery battery_;
  MissionExecutor mission_;
  PlanValidator validator_;
  /// Swaps the pack once the vehicle has stood landed on its home pad for battery_swap_s.
  void swap_battery_on_the_pad(double t, const Eigen::Vector3d& p);

  flight::State x_ = flight::State::Zero();
  long steps_ = 0;
  double tracking_error_ = 0.0;
  bool loop_running_ = false;  ///< the closed loop is being stepped: airborne since its reset
  Eigen::Vector2d home_;
  double battery_swap_s_;
  double swap_radius_m_;
  double landed_at_home_since_ = -1.0;  ///< s; negative while not landed at home
  int battery_swaps_ = 0;
};

}  // namespace sunfleet::vehicle
