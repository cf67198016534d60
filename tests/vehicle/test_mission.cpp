// The mission executor flying the real closed loop (VehicleSim with the shipped NTSMC gains),
// and the trajectory pieces it is built from.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "sunfleet/field/polygon.hpp"
#include "sunfleet/flight/trajectory.hpp"
#include "sunfleet/vehicle/vehicle_sim.hpp"

namespace sunfleet::vehicle {
namespace {

using Eigen::Vector3d;

Waypoint wp(double x, double y, double z, double speed, double hold = 0.0) {
  return {
      .position_m = {x, y, z}, .yaw_rad = 0.0, .speed_mps = speed, .capture = true, .hold_s = hold};
}

/// A square at 5–6 m with holds, back over home.
Plan square() {
  return {.plan_id = "square",
          .waypoints = {wp(10, 0, 5, 2.0), wp(10, 10, 6, 2.0, 1.0), wp(0, 10, 6, 1.5),
                        wp(0, 0, 5, 2.0, 2.0)}};
}

/// Steps a vehicle and watches every step. While airborne, the reference must never jump:
/// position moves at most max_speed·dt and velocity at most max_acceleration·dt a step. A
/// station is heard at every step unless `silent`.
class Flight {
 public:
  bool silent = false;

  Flight(VehicleSim& sim, double max_speed, double max_acceleration)
      : sim_(sim), max_speed_(max_speed), max_acceleration_(max_acceleration) {
    visited.push_back(sim.mission().state());
  }

  template <class Done>
  bool until(Done done, double timeout) {
    const double end = sim_.time() + timeout;
    while (!done() && sim_.time() < end) step();
    return done();
  }
  bool until(FlightState state, double timeout) {
    return until([&] { return sim_.mission().state() == state; }, timeout);
  }
  void run(double seconds) {
    const double end = sim_.time() + seconds;
    while (sim_.time() < end) step();
  }

  void step() {
    const long index = sim_.mission().waypoint_index();
    if (!silent) sim_.heard_station();
    const auto start = std::chrono::steady_clock::now();
    sim_.step();
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++steps;
    const MissionExecutor& m = sim_.mission();
    const flight::Reference& r = m.reference();
    if (m.state() != visited.back()) visited.push_back(m.state());
    if (m.airborne() && was_airborne_) {
      const double dt = sim_.dt();
      max_position_step = std::max(max_position_step, (r.position - last_.position).norm());
      max_velocity_step = std::max(max_velocity_step, (r.velocity - last_.velocity).norm());
      EXPECT_LE((r.position - last_.position).norm(), max_speed_ * dt * 1.01)
          << "reference position jumps at t = " << sim_.time();
      EXPECT_LE((r.velocity - last_.velocity).norm(), max_acceleration_ * dt * 1.01)
          << "reference velocity jumps at t = " << sim_.time();
    }
    if (m.state() == FlightState::flying_plan) {
      max_tracking_error = std::max(max_tracking_error, sim_.status().tracking_error_m);
    }
    if (m.plan() && m.waypoint_index() > index && index >= 0) {
      const Vector3d target = m.plan()->waypoints[static_cast<std::size_t>(index)].position_m;
      arrivals.push_back((sim_.status().position_m - target).norm());
    }
    was_airborne_ = m.airborne();
    last_ = r;
  }

  std::vector<FlightState> visited;
  /// Distance from each waypoint when the executor moved past it, m.
  std::vector<double> arrivals;
  double max_position_step = 0.0, max_velocity_step = 0.0, max_tracking_error = 0.0;
  double wall_s = 0.0;
  long steps = 0;

 private:
  VehicleSim& sim_;
  double max_speed_, max_acceleration_;
  bool was_airborne_ = false;
  flight::Reference last_;
};

VehicleSim make_sim(double link_timeout = 5.0, double failsafe_hold = 10.0) {
  VehicleConfig c = shipped_config();
  c.mission.link_timeout_s = link_timeout;
  c.mission.failsafe_hold_s = failsafe_hold;
  return VehicleSim(c);
}

Vector3d position(const VehicleSim& sim) { return sim.status().position_m; }

TEST(Mission, FliesAFourWaypointPlanAndLands) {
  VehicleSim sim = make_sim();
  const double max_accel = MissionConfig{}.limits.max_acceleration;
  Flight flight(sim, 2.0, max_accel);
  ASSERT_TRUE(sim.submit_plan(square()));
  EXPECT_EQ(sim.mission().state(), FlightState::idle);
  EXPECT_EQ(sim.status().plan_id, "square");
  EXPECT_EQ(sim.status().waypoint_index, 0);

  ASSERT_TRUE(sim.command(CommandKind::takeoff));
  ASSERT_TRUE(flight.until(FlightState::holding, 120.0));
  EXPECT_EQ(sim.mission().reason(), "plan complete");
  EXPECT_EQ(sim.status().waypoint_index, 4);
  ASSERT_EQ(flight.arrivals.size(), 4U);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_LT(flight.arrivals[i], 0.2) << "waypoint " << i;
  const double plan_done_at = sim.time();

  flight.run(3.0);
  EXPECT_EQ(sim.mission().state(), FlightState::holding);
  EXPECT_LT((position(sim) - square().waypoints[3].position_m).norm(), 0.05);

  ASSERT_TRUE(sim.command(CommandKind::land));
  ASSERT_TRUE(flight.until(FlightState::landed, 60.0));
  EXPECT_EQ(flight.visited,
            (std::vector<FlightState>{FlightState::idle, FlightState::taking_off,
                                      FlightState::flying_plan, FlightState::holding,
                                      FlightState::landing, FlightState::landed}));
  EXPECT_LT(position(sim).head<2>().norm(), 0.2);
  EXPECT_EQ(position(sim).z(), 0.0);
  EXPECT_EQ(sim.status().velocity_mps.norm(), 0.0);

  const double us_per_step = 1e6 * flight.wall_s / static_cast<double>(flight.steps);
  std::cout << "square: plan done at t = " << plan_done_at << " s, landed at " << sim.time()
            << " s; arrivals (m):";
  for (const double a : flight.arrivals) std::cout << ' ' << a;
  std::cout << "\n  max tracking error " << flight.max_tracking_error << " m, max |dp_ref| "
            << flight.max_position_step << " m/step, max |dv_ref| " << flight.max_velocity_step
            << " m/s/step, battery " << sim.status().battery_percent << " %\n  " << us_per_step
            << " us per 1 kHz VehicleSim step (x" << 1e-3 / (us_per_step * 1e-6) << " real time)\n";
  ::testing::Test::RecordProperty("us_per_step", std::to_string(us_per_step));
  ::testing::Test::RecordProperty("max_tracking_error_m",
                                  std::to_string(flight.max_tracking_error));
}

TEST(Mission, TakeoffAwayFromTheOriginClimbsStraightUp) {
  VehicleConfig c = shipped_config();
  c.mission.home = {3.0, -7.5};
  VehicleSim sim(c);
  ASSERT_TRUE(sim.command(CommandKind::takeoff));
  Flight flight(sim, 5.0, 1.5);
  double worst = 0.0;
  ASSERT_TRUE(flight.until(
      [&] {
        worst = std::max(worst, (position(sim).head<2>() - c.mission.home).norm());
        return sim.mission().state() == FlightState::holding;
      },
      30.0));
  EXPECT_LT(worst, 0.05) << "drifted from above home during the climb";
  EXPECT_NEAR(position(sim).z(), c.mission.cruise_altitude_m, 0.05);
  // Hovering: the reference is where it holds and the rotors carry the weight.
  flight.run(2.0);
  const VehicleStatus s = sim.status();
  EXPECT_LT((s.reference_m - s.position_m).norm(), 0.01);
  const double weight = c.params.mass * c.params.gravity;
  EXPECT_NEAR(s.inputs[0], weight, 0.01 * weight);
  EXPECT_LT(s.inputs.tail<3>().norm(), 0.01);
}

TEST(Mission, PauseHoldsWhereItIsAndResumeContinues) {
  VehicleSim sim = make_sim();
  const flight::MotionLimits limits = MissionConfig{}.limits;
  Flight flight(sim, 2.0, limits.max_acceleration);
  const Plan east{.plan_id = "east", .waypoints = {wp(20, 0, 5, 2.0)}};
  ASSERT_TRUE(sim.command(CommandKind::takeoff));
  ASSERT_TRUE(flight.until(FlightState::holding, 30.0));
  EXPECT_FALSE(sim.command(CommandKind::resume)) << "nothing was paused";
  ASSERT_TRUE(sim.submit_plan(east));
  ASSERT_TRUE(flight.until([&] { return sim.mission().reference().position.x() > 8.0; }, 30.0));

  // Braking from v0 at the acceleration limit takes T = 15/8 v0 / a and covers v0 T / 2. It
  // starts at the command's time, one step after the reference of the last step.
  const flight::Reference at_pause = sim.mission().reference();
  const double v0 = at_pause.velocity.norm();
  const double stop_x = at_pause.position.x() + v0 * sim.dt() +
                        v0 * (15.0 / 8.0 * v0 / limits.max_acceleration) / 2.0;
  ASSERT_TRUE(sim.command(CommandKind::pause));
  EXPECT_EQ(sim.mission().state(), FlightState::holding);
  flight.run(4.0);
  EXPECT_NEAR(sim.mission().reference().position.x(), stop_x, 1e-3);
  EXPECT_EQ(sim.mission().reference().velocity.norm(), 0.0);
  double drift = 0.0;
  const Vector3d stop(stop_x, 0, 5);
  for (int k = 0; k < 5000; ++k) {
    flight.step();
    drift = std::max(drift, (position(sim) - stop).norm());
  }
  EXPECT_EQ(sim.mission().state(), FlightState::holding);
  EXPECT_LT(drift, 0.05);
  EXPECT_EQ(sim.status().waypoint_index, 0);

  ASSERT_TRUE(sim.command(CommandKind::resume));
  EXPECT_EQ(sim.mission().state(), FlightState::flying_plan);
  ASSERT_TRUE(flight.until(FlightState::holding, 30.0));
  EXPECT_EQ(sim.status().waypoint_index, 1);
  EXPECT_LT((position(sim) - east.waypoints[0].position_m).norm(), 0.2);
  std::cout << "pause at x_ref = " << at_pause.position.x() << " m, v = " << v0
            << " m/s: stopped at " << stop_x << " m, drift in the hold " << drift << " m\n";
}

TEST(Mission, FailsafeHoldsThenReturnsHomeAndLands) {
  VehicleSim sim = make_sim(2.0, 3.0);
  Flight flight(sim, 3.0, MissionConfig{}.limits.max_acceleration);
  ASSERT_TRUE(sim.submit_plan({.plan_id = "east", .waypoints = {wp(20, 0, 5, 2.0)}}));
  ASSERT_TRUE(sim.command(CommandKind::takeoff));
  // A station heard all along, until the vehicle is out east.
  ASSERT_TRUE(flight.until([&] { return position(sim).x() > 10.0; }, 60.0));
  flight.silent = true;
  const double silent_from = sim.time();
  ASSERT_TRUE(flight.until(FlightState::failsafe, 5.0));
  EXPECT_NEAR(sim.time() - silent_from, 2.0, 0.01);
  EXPECT_EQ(sim.mission().reason(), "no station heard for 2 s");
  ASSERT_TRUE(flight.until(FlightState::returning_home, 5.0));
  const double hold_x = position(sim).x();
  EXPECT_NEAR(sim.time() - silent_from, 5.0, 0.01);
  ASSERT_TRUE(flight.until(FlightState::landing, 60.0));
  ASSERT_TRUE(flight.until(FlightState::landed, 60.0));
  EXPECT_LT(position(sim).head<2>().norm(), 0.2);
  EXPECT_EQ(flight.visited.back(), FlightState::landed);
  EXPECT_EQ(std::count(flight.visited.begin(), flight.visited.end(), FlightState::failsafe), 1);
  std::cout << "failsafe: held at x = " << hold_x << " m, landed home at t = " << sim.time()
            << " s\n";
}

TEST(Mission, TheWayHomeGoesAroundANoFlyZone) {
  // A zone between the plan's end (20, 0) and home (0, 0): the straight way home crosses it.
  field::Field f;
  f.geofence = {{-30.0, -30.0}, {50.0, -30.0}, {50.0, 30.0}, {-30.0, 30.0}};
  f.no_fly_zones = {{{8.0, -3.0}, {12.0, -3.0}, {12.0, 3.0}, {8.0, 3.0}}};
  const auto fly = [&](bool routed, CommandKind how) {
    VehicleConfig c = shipped_config();
    c.mission.link_timeout_s = 2.0;
    c.mission.failsafe_hold_s = 1.0;
    if (routed) c.mission.router = std::make_shared<const route::Router>(f);
    VehicleSim sim(c);
    Flight flight(sim, 3.0, c.mission.limits.max_acceleration);
    EXPECT_TRUE(sim.submit_plan({.plan_id = "around", .waypoints = {wp(10, 8, 5, 2.0), wp(20, 0, 5, 2.0)}}));
    EXPECT_TRUE(sim.command(CommandKind::takeoff));
    EXPECT_TRUE(flight.until(FlightState::holding, 90.0));
    if (how == CommandKind::abort) {
      EXPECT_TRUE(sim.command(CommandKind::abort));
    } else {
      flight.silent = true;  // the station goes: failsafe hold, then home
    }
    int inside = 0;
    EXPECT_TRUE(flight.until(
        [&] {
          inside += field::contains(f.no_fly_zones[0], position(sim).head<2>(), 0.0);
          return sim.mission().state() == FlightState::landed;
        },
        120.0));
    EXPECT_LT(position(sim).head<2>().norm(), 0.2);
    return inside;
  };
  EXPECT_GT(fly(false, CommandKind::return_home), 0) << "without a router the way home crosses the zone";
  EXPECT_EQ(fly(true, CommandKind::return_home), 0) << "failsafe return entered the no-fly zone";
  EXPECT_EQ(fly(true, CommandKind::abort), 0) << "abort entered the no-fly zone";
}

TEST(Mission, StationHeardAgainEndsTheFailsafeAndResumeContinues) {
  VehicleSim sim = make_sim(1.0, 30.0);
  Flight flight(sim, 2.0, MissionConfig{}.limits.max_acceleration);
  const Plan east{.plan_id = "east", .waypoints = {wp(20, 0, 5, 2.0)}};
  ASSERT_TRUE(sim.submit_plan(east));
  ASSERT_TRUE(sim.command(CommandKind::takeoff));
  flight.silent = true;
  ASSERT_TRUE(flight.until(FlightState::failsafe, 5.0));  // still climbing
  flight.run(2.0);
  flight.silent = false;
  flight.step();
  EXPECT_EQ(sim.mission().state(), FlightState::holding);
  EXPECT_EQ(sim.mission().reason(), "station heard again");
  ASSERT_TRUE(sim.command(CommandKind::resume));
  EXPECT_EQ(sim.mission().state(), FlightState::taking_off);
  ASSERT_TRUE(flight.until(FlightState::holding, 60.0));
  EXPECT_EQ(sim.status().waypoint_index, 1);
  EXPECT_LT((position(sim) - east.waypoints[0].position_m).norm(), 0.2);
}

TEST(Mission, AbortDropsThePlanAndComesHome) {
  VehicleSim sim = make_sim();
  Flight flight(sim, 3.0, MissionConfig{}.limits.max_acceleration);
  ASSERT_TRUE(sim.submit_plan(square()));
  ASSERT_TRUE(sim.command(CommandKind::takeoff));
  ASSERT_TRUE(flight.until([&] { return sim.status().waypoint_index == 1; }, 60.0));
  ASSERT_TRUE(sim.command(CommandKind::abort));
  EXPECT_EQ(sim.mission().state(), FlightState::returning_home);
  EXPECT_EQ(sim.status().plan_id, "");
  EXPECT_EQ(sim.status().waypoint_index, -1);
  ASSERT_TRUE(flight.until(FlightState::landed, 60.0));
  EXPECT_LT(position(sim).head<2>().norm(), 0.2);
}

TEST(Mission, RejectedAndRepeatedPlansChangeNothing) {
  VehicleSim sim = make_sim();
  Flight flight(sim, 2.0, MissionConfig{}.limits.max_acceleration);
  ASSERT_TRUE(sim.submit_plan(square()));
  ASSERT_TRUE(sim.command(CommandKind::takeoff));
  ASSERT_TRUE(flight.until([&] { return sim.status().waypoint_index == 1; }, 60.0));
  flight.run(1.0);
  const flight::Reference before = sim.mission().reference();

  Plan bad = square();
  bad.plan_id = "bad";
  bad.waypoints[1].position_m.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(sim.submit_plan(bad).reason, "waypoint 1: position_m[0] is NaN");
  // The station resends the plan it is flying (its ack was lost): not restarted.
  EXPECT_TRUE(sim.submit_plan(square()));
  Plan changed = square();
  changed.waypoints[2].hold_s = 5.0;
  EXPECT_FALSE(sim.submit_plan(changed));

  EXPECT_EQ(sim.status().plan_id, "square");
  EXPECT_EQ(sim.status().waypoint_index, 1);
  EXPECT_EQ(sim.mission().state(), FlightState::flying_plan);
  flight.run(0.01);
  EXPECT_LT((sim.mission().reference().position - before.position).norm(), 0.011 * 2.0 * 1.01);
}

TEST(Mission, ANewPlanInFlightBrakesAndTakesOver) {
  VehicleSim sim = make_sim();
  Flight flight(sim, 2.0, MissionConfig{}.limits.max_acceleration);
  ASSERT_TRUE(sim.submit_plan(square()));
  ASSERT_TRUE(sim.command(CommandKind::takeoff));
  ASSERT_TRUE(flight.until([&] { return position(sim).x() > 5.0; }, 60.0));
  const Plan north{.plan_id = "north", .waypoints = {wp(5, 15, 5, 2.0)}};
  ASSERT_TRUE(sim.submit_plan(north));
  EXPECT_EQ(sim.status().plan_id, "north");
  EXPECT_EQ(sim.status().waypoint_index, 0);
  ASSERT_TRUE(flight.until(FlightState::holding, 60.0));
  EXPECT_LT((position(sim) - north.waypoints[0].position_m).norm(), 0.2);
  EXPECT_EQ(sim.status().waypoint_index, 1);
}

TEST(Mission, CommandsThatDoNotApplyAreRefused) {
  VehicleSim sim = make_sim();
  for (const CommandKind k :
       {CommandKind::land, CommandKind::return_home, CommandKind::pause, CommandKind::resume}) {
    const Verdict v = sim.command(k);
    EXPECT_FALSE(v.accepted) << to_string(k);
    EXPECT_EQ(v.reason, words(k) + ": the vehicle is idle");
  }
  ASSERT_TRUE(sim.command(CommandKind::takeoff));
  EXPECT_EQ(sim.command(CommandKind::takeoff).reason, "takeoff: the vehicle is taking off");
}

TEST(Mission, ConfigErrorsAreNamed) {
  VehicleConfig c = shipped_config();
  c.geofence = Geofence({{0, 0}, {10, 0}, {10, 10}, {0, 10}});
  c.mission.home = {20, 20};
  EXPECT_THROW(VehicleSim{c}, std::invalid_argument);
  c.mission.home = {5, 5};
  c.mission.cruise_altitude_m = 80.0;
  EXPECT_THROW(VehicleSim{c}, std::invalid_argument);
  c.mission.cruise_altitude_m = 5.0;
  c.mission.link_timeout_s = 0.0;
  try {
    VehicleSim{c};
    ADD_FAILURE() << "a zero link timeout was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("link_timeout_s"), std::string::npos) << e.what();
  }
}

TEST(Brake, StopsWithinTheAccelerationLimitWithoutAJump) {
  flight::Reference from;
  from.position = {1, 2, 3};
  from.velocity = {2, 0, -1};
  from.yaw = 0.5;
  from.yaw_rate = 0.4;
  const flight::MotionLimits limits{.max_speed = 5.0, .max_acceleration = 1.5, .max_yaw_rate = 1.0};
  const flight::Brake brake(from, limits);
  const double v0 = from.velocity.norm();
  EXPECT_NEAR(brake.duration(), 15.0 / 8.0 * v0 / 1.5, 1e-12);
  const flight::Reference start = brake.at(0.0);
  EXPECT_EQ(start.position, from.position);
  EXPECT_EQ(start.velocity, from.velocity);
  const flight::Reference end = brake.at(brake.duration() + 1.0);
  EXPECT_NEAR((end.position - (from.position + from.velocity * brake.duration() / 2.0)).norm(), 0.0,
              1e-12);
  EXPECT_EQ(end.velocity.norm(), 0.0);
  EXPECT_NEAR(end.yaw, 0.5 + 0.4 * brake.duration() / 2.0, 1e-12);
  double peak = 0.0;
  const double h = 1e-4;
  for (double t = h; t < brake.duration(); t += 0.01) {
    const flight::Reference r = brake.at(t);
    peak = std::max(peak, r.acceleration.norm());
    // Velocity is the derivative of position, acceleration that of velocity.
    const Vector3d dp = (brake.at(t + h).position - brake.at(t - h).position) / (2 * h);
    const Vector3d dv = (brake.at(t + h).velocity - brake.at(t - h).velocity) / (2 * h);
    EXPECT_LT((dp - r.velocity).norm(), 1e-6) << t;
    EXPECT_LT((dv - r.acceleration).norm(), 1e-5) << t;
  }
  EXPECT_LE(peak, 1.5 * (1 + 1e-9));
  EXPECT_GT(peak, 1.5 * 0.999);
}

TEST(WaypointPath, PerWaypointSpeedCapsItsSegment) {
  const flight::MotionLimits limits{
      .max_speed = 2.0, .max_acceleration = 10.0, .max_yaw_rate = 1.0};
  const auto peak_speed = [&](double cap) {
    const flight::WaypointPath path(
        {{.position = Vector3d::Zero()}, {.position = {10, 0, 0}, .max_speed = cap}}, limits);
    double peak = 0.0;
    for (double t = 0.0; t <= path.duration(); t += 1e-3) {
      peak = std::max(peak, path.at(t).velocity.norm());
    }
    return peak;
  };
  EXPECT_NEAR(peak_speed(1.0), 1.0, 1e-6);
  EXPECT_NEAR(peak_speed(0.0), 2.0, 1e-6);  // 0: the limits decide
  EXPECT_NEAR(peak_speed(3.0), 2.0, 1e-6);  // never above the limits
  EXPECT_THROW(flight::WaypointPath({{.position = Vector3d::Zero(), .max_speed = -1.0}}, limits),
               std::invalid_argument);
}

TEST(BodyRates, MatchTheRotationOfTheEulerAngles) {
  // ω_body from the rotation itself: [ω]× = Rᵀ Ṙ with R = Rz(ψ) Ry(θ) Rx(φ), Ṙ by central
  // differences; independent of the closed-form Euler-rate map.
  const auto rotation = [](const Vector3d& e) {
    return (Eigen::AngleAxisd(e[2], Vector3d::UnitZ()) *
            Eigen::AngleAxisd(e[1], Vector3d::UnitY()) * Eigen::AngleAxisd(e[0], Vector3d::UnitX()))
        .toRotationMatrix();
  };
  const Vector3d angles(0.3, -0.2, 1.1), rates(0.5, -0.7, 0.9);
  flight::State x = flight::State::Zero();
  x[flight::idx::phi] = angles[0];
  x[flight::idx::theta] = angles[1];
  x[flight::idx::psi] = angles[2];
  x[flight::idx::dphi] = rates[0];
  x[flight::idx::dtheta] = rates[1];
  x[flight::idx::dpsi] = rates[2];
  const double h = 1e-6;
  const Eigen::Matrix3d dR =
      (rotation(angles + h * rates) - rotation(angles - h * rates)) / (2 * h);
  const Eigen::Matrix3d skew = rotation(angles).transpose() * dR;
  const Vector3d expected(skew(2, 1), skew(0, 2), skew(1, 0));
  EXPECT_LT((body_rates(x) - expected).norm(), 1e-8) << body_rates(x).transpose();
}

}  // namespace
}  // namespace sunfleet::vehicle
