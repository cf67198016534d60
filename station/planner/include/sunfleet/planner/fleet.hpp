#pragma once
// The fleet's share of a sweep: which lines each drone flies, in sorties that fit its battery,
// as the waypoint lists the vehicles fly, and what that costs in time and energy.
//
// Time here is sim time, s, from the moment the plans are dispatched.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sunfleet/field/field.hpp"
#include "sunfleet/flight/params.hpp"
#include "sunfleet/flight/trajectory.hpp"
#include "sunfleet/route/route.hpp"
#include "sunfleet/planner/sweep.hpp"

namespace sunfleet::planner {

/// What the planner must know of the vehicles, with the defaults of sunfleet-vehicle
/// (vehicle::MissionConfig, BatteryConfig, PlanLimits).
struct VehicleModel {
  flight::Params params;
  double efficiency = 0.7;    ///< motors and ESCs: shaft / electrical power
  double capacity_wh = 24.0;  ///< a full pack
  /// Charge a sortie must leave, %: the vehicle returns home by itself below 25 %; 5 % more
  /// for what the estimate misses (wind, braking, tracking).
  double reserve_percent = 30.0;
  flight::MotionLimits limits{.max_speed = 5.0, .max_acceleration = 1.5, .max_yaw_rate = 1.0};
  double cruise_altitude_m = 5.0;  ///< the takeoff climbs to it; sorties end above home at it
  double climb_speed_mps = 1.0;
  double descent_speed_mps = 0.5;
  double transit_speed_mps = 5.0;  ///< between home and the lines
  /// On the ground between two sorties of a drone: landing checks and a battery swap, s.
  double turnaround_s = 120.0;
  std::size_t max_waypoints = 1000;  ///< of one plan
};

/// One drone of the fleet as the planner starts it.
struct DroneSpec {
  std::string id;
  Eigen::Vector2d home = Eigen::Vector2d::Zero();  ///< where it takes off and lands, m
  double charge_percent = 100.0;                   ///< of its pack now
  /// Airborne drones (a re-plan) start their first sortie from here, m, with no takeoff.
  std::optional<Eigen::Vector3d> airborne_at = std::nullopt;
};

/// One waypoint of a plan, as the MissionPlan topic has it, plus the sweep line it flies.
struct Waypoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< m
  double yaw = 0.0;                                    ///< rad
  double speed_mps = 1.0;                              ///< on the leg towards it
  bool capture = false;  ///< the camera fires on the leg towards it and on arrival
  /// Index into Sweep::lines of the line this waypoint ends or enters; -1 for transit.
  long line = -1;
};

/// One flight: takeoff at home (or from where the drone is), the lines, back above home.
struct Sortie {
  std::vector<std::size_t> lines;  ///< into Sweep::lines, in flying order
  std::vector<Waypoint> waypoints;
  double capture_spacing_m = 0.0;
  double start_s = 0.0;     ///< takeoff (or re-plan) time
  double duration_s = 0.0;  ///< takeoff to touchdown
  double energy_wh = 0.0;
  double distance_m = 0.0;   ///< along the waypoints
  std::size_t captures = 0;  ///< frames the camera takes
  std::size_t panels = 0;    ///< on its lines
};

struct DronePlan {
  DroneSpec drone;
  std::vector<Sortie> sorties;
  double end_s = 0.0;  ///< last touchdown; 0 without work
  /// Why a drone without sorties has none, for the operator ("2 lines for 3 drones: ...");
  /// empty when it has work.
  std::string idle_reason{};
};

struct FleetPlan {
  Sweep sweep;
  std::vector<DronePlan> drones;
  double end_s = 0.0;  ///< the mission's end: the last touchdown
  /// No split of the lines can end sooner: max((Σ over lines of its flight and its arrival
  /// from the nearest other line's end or home + N × (takeoff + landing + the shortest way
  /// home)) / N, the longest line with its round trip from the nearest home), every leg priced
  /// straight at the top speed. Turnarounds and the battery are left out.
  double lower_bound_s = 0.0;
  double hover_power_w = 0.0;  ///< the power every second of flight is priced at
  std::size_t panels = 0;
};

/// Splits `lines` (indices into sweep.lines, in the order they should be flown) among `drones`
/// so that the last one lands as early as possible, balancing flight time with transit from and
/// to each drone's home; a share longer than one battery becomes several sorties with a
/// turnaround in between. Drones take consecutive stretches of the order, the drone whose home
/// is nearest the start of the order first. Throws std::invalid_argument for no drone, a drone
/// home outside the fence, bad model values, or a line no full battery can fly.
std::vector<DronePlan> allocate(const Sweep& sweep, std::span<const std::size_t> lines,
                                std::span<const DroneSpec> drones, const VehicleModel& model,
                                const route::Router& router);

/// The sweep of `field` and its allocation over `drones`, with the lower bound. With more
/// drones than sweep lines the lines are also cut into shorter ones (split_lines) so that the
/// others get work, and the cut sweep is kept when its last drone lands sooner.
FleetPlan plan_fleet(const field::Field& field, const SweepRequest& request,
                     std::span<const DroneSpec> drones, const VehicleModel& model);

/// The lower bound of FleetPlan for these lines and drones, s.
double lower_bound_s(const Sweep& sweep, std::span<const std::size_t> lines,
                     std::span<const DroneSpec> drones, const VehicleModel& model);

/// Time of a rest-to-rest leg from a to b (m) at `speed` (m/s) as the vehicle flies it
/// (flight::WaypointPath with the model's limits), s.
double leg_time_s(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double speed,
                  const flight::MotionLimits& limits);

/// Home pads for `count` drones around `home` (m), nearest first, on a grid `spacing` m apart
/// whose first line runs across the direction to the field's centre; each pad is inside the
/// geofence, off the rows and out of the zones. Throws std::invalid_argument when the fence
/// has no room for them all.
std::vector<Eigen::Vector2d> spread_homes(const field::Field& field, std::size_t count,
                                          double spacing_m = 3.0);

}  // namespace sunfleet::planner
