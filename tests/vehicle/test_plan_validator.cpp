#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "sunfleet/vehicle/plan_validator.hpp"

namespace sunfleet::vehicle {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The U of test_geofence: a notch between x = 10 and 20 m from y = 8 m north.
PlanValidator u_field(PlanLimits limits = {}) {
  return PlanValidator(
      Geofence({{0, 0}, {30, 0}, {30, 20}, {20, 20}, {20, 8}, {10, 8}, {10, 20}, {0, 20}},
               {.min_m = 1.0, .max_m = 40.0}),
      limits);
}

Waypoint at(double x, double y, double z) {
  return {
      .position_m = {x, y, z}, .yaw_rad = 0.0, .speed_mps = 2.0, .capture = false, .hold_s = 0.0};
}

/// Around the notch through the base: every leg inside.
Plan good_plan() {
  return {.plan_id = "sweep", .waypoints = {at(5, 15, 4), at(5, 4, 4), at(25, 4, 4), at(25, 15, 4)}};
}

TEST(PlanValidator, AcceptsAGoodPlan) {
  const Verdict v = u_field().check(good_plan(), Eigen::Vector3d(2, 2, 0));
  EXPECT_TRUE(v.accepted) << v.reason;
  EXPECT_TRUE(v.reason.empty());
}

TEST(PlanValidator, AStartFarOffOrNotFiniteIsRefusedWithoutWalkingTheLeg) {
  // Found by fuzz_mission_plan: an infinite start made the sample count undefined behaviour.
  EXPECT_EQ(u_field().check(good_plan(), Eigen::Vector3d(kNaN, 2, 0)).reason,
            "the vehicle's own position is not finite: no leg can start there");
  const Verdict far = u_field().check(good_plan(), Eigen::Vector3d(1e300, 2, 0));
  EXPECT_FALSE(far.accepted);
  EXPECT_NE(far.reason.find("the leg from the vehicle's position to waypoint 0 leaves the geofence"), std::string::npos)
      << far.reason;
}

TEST(PlanValidator, NamesTheNonFiniteField) {
  Plan p = good_plan();
  p.waypoints[3].position_m[1] = kNaN;
  EXPECT_EQ(u_field().check(p).reason, "waypoint 3: position_m[1] is NaN");
  p = good_plan();
  p.waypoints[1].hold_s = std::numeric_limits<double>::infinity();
  EXPECT_EQ(u_field().check(p).reason, "waypoint 1: hold_s is +infinity");
  p = good_plan();
  p.waypoints[0].yaw_rad = kNaN;
  EXPECT_EQ(u_field().check(p).reason, "waypoint 0: yaw_rad is NaN");
}

TEST(PlanValidator, LimitsTheNumberOfWaypoints) {
  Plan p = good_plan();
  EXPECT_TRUE(u_field({.max_waypoints = 4}).check(p).accepted);
  p.waypoints.push_back(at(25, 10, 4));
  EXPECT_EQ(u_field({.max_waypoints = 4}).check(p).reason,
            "the plan has 5 waypoints, at most 4 are allowed");
  EXPECT_EQ(u_field().check({.plan_id = "empty", .waypoints = {}}).reason, "the plan has no waypoints");
  EXPECT_EQ(u_field().check({.plan_id = "", .waypoints = {at(5, 5, 4)}}).reason, "the plan id is empty");
}

TEST(PlanValidator, ChecksAltitudeSpeedAndHold) {
  Plan p = good_plan();
  p.waypoints[2].position_m.z() = 40.5;
  EXPECT_EQ(u_field().check(p).reason,
            "waypoint 2: altitude position_m[2] = 40.5 m is outside the limits [1, 40] m");
  p.waypoints[2].position_m.z() = 0.9;
  EXPECT_FALSE(u_field().check(p).accepted);
  p.waypoints[2].position_m.z() = 40.0;  // the limits themselves are allowed
  EXPECT_TRUE(u_field().check(p).accepted);

  p = good_plan();
  p.waypoints[1].speed_mps = 0.0;
  EXPECT_EQ(u_field().check(p).reason, "waypoint 1: speed_mps = 0 is outside (0, 5] m/s");
  p.waypoints[1].speed_mps = 5.01;
  EXPECT_FALSE(u_field().check(p).accepted);
  p.waypoints[1].speed_mps = 5.0;
  EXPECT_TRUE(u_field().check(p).accepted);

  p.waypoints[1].hold_s = -1.0;
  EXPECT_EQ(u_field().check(p).reason, "waypoint 1: hold_s = -1 is negative");
}

TEST(PlanValidator, NamesTheWaypointOutsideTheGeofence) {
  Plan p = good_plan();
  p.waypoints[2].position_m = {15, 15, 4};  // in the notch
  EXPECT_EQ(u_field().check(p).reason, "waypoint 2 is outside the geofence");
  p.waypoints[2].position_m = {31, 4, 4};
  EXPECT_EQ(u_field().check(p).reason, "waypoint 2 is outside the geofence");
}

TEST(PlanValidator, RejectsALegAcrossTheNotch) {
  // Both ends are inside, the straight line between them crosses the notch.
  const Plan p{.plan_id = "shortcut", .waypoints = {at(5, 15, 4), at(25, 15, 4)}};
  const std::string reason = u_field().check(p).reason;
  EXPECT_EQ(reason.rfind("the leg from waypoint 0 to waypoint 1 leaves the geofence at (", 0), 0U)
      << reason;
  // The same leg is fine without a fence.
  EXPECT_TRUE(PlanValidator(Geofence{}).check(p).accepted);
}

TEST(PlanValidator, ChecksTheLegFromTheVehicle) {
  const Plan p{.plan_id = "east", .waypoints = {at(25, 15, 4)}};
  EXPECT_TRUE(u_field().check(p, Eigen::Vector3d(25, 2, 4)).accepted);
  const std::string reason = u_field().check(p, Eigen::Vector3d(5, 15, 4)).reason;
  EXPECT_EQ(
      reason.rfind("the leg from the vehicle's position to waypoint 0 leaves the geofence", 0), 0U)
      << reason;
}

/// A 40 m square with a 4 m no-fly zone (an inverter station) in its middle.
PlanValidator with_zone() {
  return PlanValidator(Geofence({{0, 0}, {40, 0}, {40, 40}, {0, 40}}, {.min_m = 1.0, .max_m = 40.0},
                                {{{18, 18}, {22, 18}, {22, 22}, {18, 22}}}));
}

TEST(PlanValidator, KeepsOutOfNoFlyZones) {
  const Plan around{.plan_id = "around", .waypoints = {at(10, 10, 5), at(30, 10, 5), at(30, 30, 5), at(22, 30, 5)}};
  const Verdict ok = with_zone().check(around, Eigen::Vector3d(10, 5, 0));
  EXPECT_TRUE(ok.accepted) << ok.reason;
  const Plan inside{.plan_id = "inside", .waypoints = {at(10, 10, 5), at(20, 21, 5)}};
  EXPECT_EQ(with_zone().check(inside).reason, "waypoint 1 (20, 21) is inside no-fly zone 0");
  const Plan across{.plan_id = "across", .waypoints = {at(10, 20, 5), at(30, 20, 5)}};
  const std::string reason = with_zone().check(across).reason;
  EXPECT_EQ(reason.rfind("the leg from waypoint 0 to waypoint 1 enters no-fly zone 0 at (18.", 0), 0U) << reason;
  const std::string from = with_zone().check({.plan_id = "in", .waypoints = {at(30, 20, 5)}}, Eigen::Vector3d(10, 20, 5)).reason;
  EXPECT_EQ(from.rfind("the leg from the vehicle's position to waypoint 0 enters no-fly zone 0", 0), 0U) << from;
  // Along the zone's edge is allowed.
  const Plan edge{.plan_id = "edge", .waypoints = {at(18, 10, 5), at(18, 30, 5)}};
  EXPECT_TRUE(with_zone().check(edge).accepted) << with_zone().check(edge).reason;
}

TEST(PlanValidator, RejectsBadLimits) {
  EXPECT_THROW(PlanValidator(Geofence{}, {.max_waypoints = 0}), std::invalid_argument);
  EXPECT_THROW(PlanValidator(Geofence{}, {.max_speed_mps = -1.0}), std::invalid_argument);
  EXPECT_THROW(PlanValidator(Geofence{}, {.leg_sample_m = 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace sunfleet::vehicle
