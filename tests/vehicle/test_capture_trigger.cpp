#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sunfleet/vehicle/capture_trigger.hpp"
#include "sunfleet/vehicle/vehicle_sim.hpp"

namespace sunfleet::vehicle {
namespace {

Waypoint at(double x, double y, double z, bool capture, double hold = 0.0) {
  return {.position_m = {x, y, z}, .yaw_rad = 0.0, .speed_mps = 2.0, .capture = capture, .hold_s = hold};
}

struct Shot {
  double t;
  Eigen::Vector3d position;
};

/// Flies `plan` in the real VehicleSim (takeoff first) and records every shot of `trigger`.
std::vector<Shot> fly(const Plan& plan, CaptureTrigger& trigger, double seconds) {
  VehicleConfig config = shipped_config();
  VehicleSim sim(config);
  EXPECT_TRUE(sim.submit_plan(plan).accepted);
  EXPECT_TRUE(sim.command(CommandKind::takeoff).accepted);
  std::vector<Shot> shots;
  const long steps = std::lround(seconds / sim.dt());
  for (long k = 0; k < steps; ++k) {
    sim.heard_station();
    sim.step();
    const MissionExecutor& m = sim.mission();
    const Eigen::Vector3d p = sim.status().position_m;
    if (trigger.update(sim.time(), p, m.plan() ? &*m.plan() : nullptr, m.waypoint_index(),
                       m.state() == FlightState::flying_plan)) {
      shots.push_back({sim.time(), p});
    }
  }
  return shots;
}

TEST(CaptureTrigger, FiresEverySpacingOnCaptureLegsAndOnArrival) {
  // A 12 m capture leg east, then a 4 m leg north without capture, then 6 m west with capture.
  const Plan plan{.plan_id = "sweep",
                  .waypoints = {at(0, 0, 5, false), at(12, 0, 5, true), at(12, 4, 5, false), at(6, 4, 5, true, 1.0)},
                  .capture_spacing_m = 2.0};
  CaptureTrigger trigger(10.0);
  const auto shots = fly(plan, trigger, 40.0);
  int first_leg = 0, second = 0, third = 0;
  for (const Shot& s : shots) {
    if (std::abs(s.position.y()) < 0.2) ++first_leg;
    else if (std::abs(s.position.y() - 4.0) < 0.2 && s.position.x() < 11.8) ++third;
    else ++second;
  }
  // 12 m at 2 m: shots at 2, 4, ..., 12 m, the one at 12 m coinciding with the arrival shot or
  // just before it (the rate allows both 1/10 s apart).
  EXPECT_GE(first_leg, 6);
  EXPECT_LE(first_leg, 7);
  EXPECT_EQ(second, 0) << "the leg to a waypoint without capture takes no picture";
  EXPECT_GE(third, 3);
  EXPECT_LE(third, 4);
  // Arrival shots at both capture waypoints, within the arrival radius.
  const auto near = [&](double x, double y) {
    return std::any_of(shots.begin(), shots.end(), [&](const Shot& s) {
      return (s.position.head<2>() - Eigen::Vector2d(x, y)).norm() < 0.06;
    });
  };
  EXPECT_TRUE(near(12, 0));
  EXPECT_TRUE(near(6, 4));
  // Spacing along the first leg: about 2 m apart.
  for (std::size_t i = 1; i + 1 < shots.size() && std::abs(shots[i].position.y()) < 0.2; ++i) {
    if (std::abs(shots[i - 1].position.y()) < 0.2 && shots[i].position.x() < 11.5) {
      EXPECT_NEAR(shots[i].position.x() - shots[i - 1].position.x(), 2.0, 0.05);
    }
  }
}

TEST(CaptureTrigger, ZeroSpacingFiresOnArrivalOnly) {
  const Plan plan{.plan_id = "points", .waypoints = {at(0, 3, 5, true), at(4, 3, 5, true), at(4, 0, 5, false)}};
  CaptureTrigger trigger(10.0);
  const auto shots = fly(plan, trigger, 25.0);
  ASSERT_EQ(shots.size(), 2U);
  EXPECT_LT((shots[0].position - Eigen::Vector3d(0, 3, 5)).norm(), 0.06);
  EXPECT_LT((shots[1].position - Eigen::Vector3d(4, 3, 5)).norm(), 0.06);
}

TEST(CaptureTrigger, NeverFasterThanTheFrameRate) {
  // 0.1 m spacing at 2 m/s wants 20 shots a second; the camera does 2.
  const Plan plan{.plan_id = "dense", .waypoints = {at(0, 0, 5, false), at(10, 0, 5, true)}, .capture_spacing_m = 0.1};
  CaptureTrigger trigger(2.0);
  const auto shots = fly(plan, trigger, 20.0);
  ASSERT_GT(shots.size(), 5U);
  for (std::size_t i = 1; i < shots.size(); ++i) EXPECT_GE(shots[i].t - shots[i - 1].t, 0.5 - 1e-9);
  EXPECT_GT(trigger.delayed(), 0);
}

TEST(CaptureTrigger, PassingAWaypointFiresWhenTheNextLegStarts) {
  // Positions that never come within the arrival radius of waypoint 0.
  const Plan plan{.plan_id = "pass", .waypoints = {at(5, 0, 5, true), at(5, 5, 5, false)}};
  CaptureTrigger trigger(10.0);
  EXPECT_FALSE(trigger.update(0.0, {0, 0, 5}, &plan, 0, true));
  EXPECT_FALSE(trigger.update(1.0, {4.8, 0.3, 5}, &plan, 0, true));
  EXPECT_TRUE(trigger.update(1.1, {5.0, 0.4, 5}, &plan, 1, true));
  EXPECT_FALSE(trigger.update(1.2, {5.0, 0.6, 5}, &plan, 1, true));
  // Not flying: nothing; a new plan starts afresh.
  EXPECT_FALSE(trigger.update(2.0, {5, 0, 5}, &plan, 0, false));
  const Plan again{.plan_id = "again", .waypoints = plan.waypoints};
  EXPECT_TRUE(trigger.update(3.0, {5, 0, 5}, &again, 0, true));
  EXPECT_THROW(CaptureTrigger(0.0), std::invalid_argument);
}

}  // namespace
}  // namespace sunfleet::vehicle
