#include "sunfleet/vehicle/vehicle_sim.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include <sunfleet/bounded_json/message.hpp>

#include "sunfleet/install/paths.hpp"

namespace sunfleet::vehicle {

namespace {

using bounded_json::num;
using flight::idx::dphi;
using flight::idx::dpsi;
using flight::idx::dtheta;
using flight::idx::phi;
using flight::idx::psi;
using flight::idx::theta;

/// Checks what the parts cannot check alone, before any of them is built.
const VehicleConfig& checked(const VehicleConfig& c) {
  if (!std::isfinite(c.dt_s) || c.dt_s <= 0.0) {
    throw std::invalid_argument("vehicle config: dt_s must be positive, got " + num(c.dt_s));
  }
  flight::validate(c.controller, "vehicle config controller");
  const Eigen::Vector2d& home = c.mission.home;
  if (!c.geofence.contains(home)) {
    throw std::invalid_argument("vehicle config: home (" + num(home.x()) + ", " + num(home.y()) +
                                ") is outside the geofence");
  }
  if (!c.geofence.altitude_ok(c.mission.cruise_altitude_m)) {
    throw std::invalid_argument(
        "vehicle config: cruise altitude " + num(c.mission.cruise_altitude_m) +
        " m is outside the altitude limits [" + num(c.geofence.altitude().min_m) + ", " +
        num(c.geofence.altitude().max_m) + "] m");
  }
  if (!(c.battery_swap_s >= 0.0) || !std::isfinite(c.battery_swap_s)) {
    throw std::invalid_argument("vehicle config: battery_swap_s must be 0 s or more, got " + num(c.battery_swap_s));
  }
  if (!(c.swap_radius_m > 0.0) || !std::isfinite(c.swap_radius_m)) {
    throw std::invalid_argument("vehicle config: swap_radius_m must be positive, got " + num(c.swap_radius_m));
  }
  if (c.plan_limits.max_speed_mps > c.mission.limits.max_speed) {
    throw std::invalid_argument("vehicle config: plans may ask for " +
                                num(c.plan_limits.max_speed_mps) + " m/s but legs are capped at " +
                                num(c.mission.limits.max_speed) + " m/s");
  }
  return c;
}

}  // namespace

VehicleConfig shipped_config() {
  VehicleConfig c;
  c.params = flight::load_params(install::share_file("default_params.json"));
  c.controller = flight::load_controller_config(install::share_file("gains_ntsmc.json"));
  return c;
}

Eigen::Vector3d body_rates(const flight::State& x) {
  const double sp = std::sin(x[phi]), cp = std::cos(x[phi]);
  const double st = std::sin(x[theta]), ct = std::cos(x[theta]);
  return {x[dphi] - x[dpsi] * st, x[dtheta] * cp + x[dpsi] * ct * sp,
          -x[dtheta] * sp + x[dpsi] * ct * cp};
}

VehicleSim::VehicleSim(VehicleConfig config)
    : dt_(checked(config).dt_s),
      controller_(flight::make_controller(config.controller, config.params)),
      loop_(config.params, *controller_),
      battery_(config.battery, config.params.drag_factor, config.battery_percent),
      mission_(config.mission, {config.mission.home.x(), config.mission.home.y(), 0.0}),
      validator_(std::move(config.geofence), config.plan_limits),
      home_(config.mission.home),
      battery_swap_s_(config.battery_swap_s),
      swap_radius_m_(config.swap_radius_m) {
  x_[flight::idx::x] = config.mission.home.x();
  x_[flight::idx::y] = config.mission.home.y();
}

Verdict VehicleSim::submit_plan(const Plan& plan) {
  if (const auto& current = mission_.plan(); current && current->plan_id == plan.plan_id) {
    mission_.heard_station(time());
    if (*current == plan) return Verdict::accept();
    return Verdict::reject("plan id \"" + plan.plan_id + "\" is already in use for other waypoints");
  }
  if (Verdict v = validator_.check(plan, mission_.plan_start()); !v) return v;
  return mission_.accept_plan(plan, time());
}

Verdict VehicleSim::command(CommandKind kind) { return mission_.command(kind, time()); }

void VehicleSim::heard_station() { mission_.heard_station(time()); }

void VehicleSim::step() {
  const double t = time();
  const Eigen::Vector3d p(x_[flight::idx::x], x_[flight::idx::y], x_[flight::idx::z]);
  const flight::Reference& r = mission_.update(t, p, battery_.level());
  if (mission_.airborne()) {
    // The loop starts from where the vehicle rests. A takeoff command makes the executor
    // airborne before this step, so its state cannot tell that the loop has not started.
    if (!loop_running_) loop_.reset(x_);
    loop_running_ = true;
    tracking_error_ = (p - r.position).norm();
    loop_.step(t, r, dt_);
    battery_.draw(loop_.rotor_speeds(), dt_);
    x_ = loop_.state();
    if (!x_.allFinite()) {
      throw std::runtime_error("vehicle state diverged at t = " + num(t) + " s");
    }
  } else if (loop_running_) {
    loop_running_ = false;
    // Touchdown: the ground takes the vehicle's weight and stops it; the heading stays.
    const double yaw = x_[psi];
    x_.setZero();
    x_[flight::idx::x] = p.x();
    x_[flight::idx::y] = p.y();
    x_[psi] = yaw;
    tracking_error_ = 0.0;
  }
  swap_battery_on_the_pad(t, p);
  ++steps_;
}

void VehicleSim::swap_battery_on_the_pad(double t, const Eigen::Vector3d& p) {
  const bool on_pad = mission_.state() == FlightState::landed && (p.head<2>() - home_).norm() <= swap_radius_m_;
  if (!on_pad) {
    landed_at_home_since_ = -1.0;
    return;
  }
  if (landed_at_home_since_ < 0.0) landed_at_home_since_ = t;
  if (t - landed_at_home_since_ >= battery_swap_s_ && battery_.percent() < 100.0) {
    battery_.swap();
    ++battery_swaps_;
  }
}

void VehicleSim::advance(double seconds) {
  const long n = std::lround(seconds / dt_);
  for (long k = 0; k < n; ++k) step();
}

VehicleStatus VehicleSim::status() const {
  VehicleStatus s;
  s.stamp_s = time();
  s.state = mission_.state();
  s.position_m = {x_[flight::idx::x], x_[flight::idx::y], x_[flight::idx::z]};
  s.velocity_mps = {x_[flight::idx::vx], x_[flight::idx::vy], x_[flight::idx::vz]};
  s.attitude_rad = {x_[phi], x_[theta], x_[psi]};
  s.body_rates_radps = body_rates(x_);
  s.battery_percent = battery_.percent();
  s.battery_voltage_v = battery_.voltage_v();
  s.battery_energy_wh = battery_.energy_wh();
  if (const auto& plan = mission_.plan()) s.plan_id = plan->plan_id;
  s.waypoint_index = mission_.waypoint_index();
  s.tracking_error_m = tracking_error_;
  s.reference_m = loop_running_ ? mission_.reference().position : s.position_m;
  if (loop_running_) s.inputs = loop_.inputs();
  return s;
}

}  // namespace sunfleet::vehicle
