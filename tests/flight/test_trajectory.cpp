#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "sunfleet/flight/trajectory.hpp"

namespace sunfleet::flight {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(Quintic, IsRestToRestWithKnownPeaks) {
  EXPECT_DOUBLE_EQ(quintic(0.0).s, 0.0);
  EXPECT_DOUBLE_EQ(quintic(1.0).s, 1.0);
  for (const double tau : {0.0, 1.0}) {
    EXPECT_NEAR(quintic(tau).ds, 0.0, 1e-12) << tau;
    EXPECT_NEAR(quintic(tau).dds, 0.0, 1e-12) << tau;
  }
  EXPECT_DOUBLE_EQ(quintic(0.5).ds, 1.875);
  EXPECT_NEAR(quintic(0.5).dds, 0.0, 1e-12);
  double peak = 0.0;
  for (int k = 0; k <= 10000; ++k) peak = std::max(peak, quintic(k / 10000.0).ds);
  EXPECT_DOUBLE_EQ(peak, 1.875);
  // Clamped outside [0, 1]: at rest before and after.
  EXPECT_EQ(quintic(-0.3).s, 0.0);
  EXPECT_EQ(quintic(1.7).s, 1.0);
  EXPECT_EQ(quintic(1.7).ds, 0.0);
}

TEST(Quintic, IntegralMatchesQuadrature) {
  // Trapezoid rule with a fine step, independent of the closed form.
  const int n = 20000;
  const double h = 1.5 / n;
  double area = 0.0;
  for (int k = 0; k < n; ++k) {
    area += 0.5 * h * (quintic(k * h).s + quintic((k + 1) * h).s);
    if ((k + 1) % 4000 == 0) {
      EXPECT_NEAR(quintic((k + 1) * h).integral, area, 1e-8) << (k + 1) * h;
    }
  }
  EXPECT_DOUBLE_EQ(quintic(1.0).integral, 0.5);
  EXPECT_DOUBLE_EQ(quintic(-1.0).integral, 0.0);
}

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  const double pi = std::numbers::pi;
  EXPECT_DOUBLE_EQ(wrap_angle(pi), pi);
  EXPECT_DOUBLE_EQ(wrap_angle(-pi), pi);
  EXPECT_NEAR(wrap_angle(-3.0 - 3.0), 2.0 * pi - 6.0, 1e-12);
  EXPECT_NEAR(wrap_angle(7.0 * pi + 0.1), -pi + 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(wrap_angle(0.4), 0.4);
}

/// Velocity must be the derivative of position and acceleration that of velocity (and
/// the same for yaw), by central differences over (t0, t1).
void expect_consistent_derivatives(const Trajectory& traj, double t0, double t1) {
  const double h = 1e-6;
  const double tol = 1e-5;
  int checked = 0;
  for (double t = t0 + 2 * h; t < t1 - 2 * h; t += 0.00731) {
    const Reference before = traj.at(t - h);
    const Reference now = traj.at(t);
    const Reference after = traj.at(t + h);
    const Eigen::Vector3d dp = (after.position - before.position) / (2 * h);
    const Eigen::Vector3d dv = (after.velocity - before.velocity) / (2 * h);
    ASSERT_LT((dp - now.velocity).norm(), tol) << "t = " << t;
    ASSERT_LT((dv - now.acceleration).norm(), tol) << "t = " << t;
    ASSERT_NEAR((after.yaw - before.yaw) / (2 * h), now.yaw_rate, tol) << "t = " << t;
    ASSERT_NEAR((after.yaw_rate - before.yaw_rate) / (2 * h), now.yaw_acceleration, tol)
        << "t = " << t;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

void expect_at_rest(const Reference& r) {
  EXPECT_EQ(r.velocity.norm(), 0.0);
  EXPECT_EQ(r.acceleration.norm(), 0.0);
  EXPECT_EQ(r.yaw_rate, 0.0);
  EXPECT_EQ(r.yaw_acceleration, 0.0);
}

void expect_invalid(const std::function<void()>& make, const std::string& needle) {
  try {
    make();
    ADD_FAILURE() << "no exception, expected one naming '" << needle << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(TakeoffHover, ClimbsSmoothlyThenHovers) {
  const TakeoffHover takeoff({1.0, -2.0, 0.0}, 3.0, 4.0, 0.5);
  expect_consistent_derivatives(takeoff, -1.0, 6.0);
  expect_at_rest(takeoff.at(0.0));
  EXPECT_TRUE(takeoff.at(0.0).position.isApprox(Eigen::Vector3d(1.0, -2.0, 0.0)));
  EXPECT_TRUE(takeoff.at(-5.0).position.isApprox(Eigen::Vector3d(1.0, -2.0, 0.0)));
  // Midway the quintic is at half height with peak climb rate 1.875 · 3 m / 4 s.
  EXPECT_NEAR(takeoff.at(2.0).position.z(), 1.5, 1e-12);
  EXPECT_NEAR(takeoff.at(2.0).velocity.z(), 1.875 * 3.0 / 4.0, 1e-12);
  const Reference end = takeoff.at(takeoff.duration());
  expect_at_rest(end);
  EXPECT_TRUE(end.position.isApprox(Eigen::Vector3d(1.0, -2.0, 3.0)));
  EXPECT_TRUE(takeoff.at(100.0).position.isApprox(end.position));
  EXPECT_EQ(takeoff.at(1.0).yaw, 0.5);
}

TEST(TakeoffHover, RejectsBadArguments) {
  expect_invalid([] { TakeoffHover({0, 0, 0}, 2.0, 0.0); }, "climb_time");
  expect_invalid([] { TakeoffHover({0, 0, 0}, 2.0, -1.0); }, "climb_time");
  expect_invalid([] { TakeoffHover({0, kNaN, 0}, 2.0, 1.0); }, "start");
  expect_invalid([] { TakeoffHover({0, 0, 0}, kNaN, 1.0); }, "altitude");
  expect_invalid([] { TakeoffHover({0, 0, 0}, 2.0, 1.0, kNaN); }, "yaw");
}

TEST(Helix, StartsAtRestAndReachesCruise) {
  const Eigen::Vector3d center(1.0, 2.0, 3.0);
  const double radius = 1.5, rate = 0.8, climb = 0.2, duration = 12.0, ramp = 2.5;
  const Helix helix(center, radius, rate, climb, duration, ramp);
  expect_consistent_derivatives(helix, -0.5, duration);
  expect_at_rest(helix.at(0.0));
  EXPECT_TRUE(helix.at(0.0).position.isApprox(center + Eigen::Vector3d(radius, 0.0, 0.0)));

  for (double t = ramp + 0.1; t <= duration; t += 0.37) {
    const Reference r = helix.at(t);
    EXPECT_NEAR(r.velocity.head<2>().norm(), radius * rate, 1e-12) << t;
    EXPECT_NEAR(r.velocity.z(), climb, 1e-12) << t;
    EXPECT_NEAR((r.position - center).head<2>().norm(), radius, 1e-12) << t;
    // A symmetric ramp covers half its length at cruise rate: s(τ) + s(1 − τ) = 1.
    EXPECT_NEAR(r.position.z(), center.z() + climb * (t - 0.5 * ramp), 1e-12) << t;
    // Centripetal acceleration only, pointing at the axis.
    EXPECT_NEAR(r.acceleration.norm(), radius * rate * rate, 1e-12) << t;
    EXPECT_NEAR(r.acceleration.head<2>().dot((r.position - center).head<2>()),
                -radius * radius * rate * rate, 1e-12)
        << t;
    EXPECT_EQ(r.yaw, 0.0);
  }
  const Reference end = helix.at(duration + 3.0);
  expect_at_rest(end);
  EXPECT_TRUE(end.position.isApprox(helix.at(duration).position));
}

TEST(Helix, RejectsBadArguments) {
  expect_invalid([] { Helix({0, 0, 0}, 0.0, 1.0, 0.0, 10.0); }, "radius");
  expect_invalid([] { Helix({0, 0, 0}, 1.0, kNaN, 0.0, 10.0); }, "angular_rate");
  expect_invalid([] { Helix({0, 0, 0}, 1.0, 1.0, 0.0, 10.0, 0.0); }, "ramp_time");
  expect_invalid([] { Helix({0, 0, 0}, 1.0, 1.0, 0.0, -1.0); }, "duration");
}

std::vector<Waypoint> square_with_holds() {
  return {
      {.position = {0.0, 0.0, 1.0}, .yaw = 0.0, .hold = 0.5},
      {.position = {4.0, 0.0, 1.0}, .yaw = 0.0, .hold = 1.0},
      {.position = {4.0, 0.3, 1.2}, .yaw = 0.3, .hold = 0.0},
      {.position = {4.0, 0.3, 1.2}, .yaw = -2.0, .hold = 0.2},
      {.position = {-3.0, 5.0, 2.0}, .yaw = -2.0, .hold = 0.7},
  };
}

TEST(WaypointPath, PassesThroughEveryWaypointAtRest) {
  const MotionLimits limits{.max_speed = 1.5, .max_acceleration = 1.0, .max_yaw_rate = 0.8};
  const WaypointPath path(square_with_holds(), limits);
  expect_consistent_derivatives(path, -0.5, path.duration() + 0.5);
  const auto& wps = path.waypoints();
  for (std::size_t i = 0; i < wps.size(); ++i) {
    const double t = path.arrival_time(i);
    for (const double when : {t, t + wps[i].hold}) {
      const Reference r = path.at(when);
      EXPECT_LT((r.position - wps[i].position).norm(), 1e-12) << "waypoint " << i;
      EXPECT_NEAR(wrap_angle(r.yaw - wps[i].yaw), 0.0, 1e-12) << "waypoint " << i;
      EXPECT_LT(r.velocity.norm(), 1e-12) << "waypoint " << i;
      EXPECT_LT(r.acceleration.norm(), 1e-12) << "waypoint " << i;
    }
  }
  EXPECT_DOUBLE_EQ(path.arrival_time(0), 0.0);
  EXPECT_DOUBLE_EQ(path.duration(), path.arrival_time(wps.size() - 1) + wps.back().hold);
  EXPECT_TRUE(path.at(path.duration() + 10.0).position.isApprox(wps.back().position));
  EXPECT_THROW(path.arrival_time(wps.size()), std::invalid_argument);
}

TEST(WaypointPath, RespectsLimitsAndUsesThem) {
  const MotionLimits limits{.max_speed = 1.5, .max_acceleration = 1.0, .max_yaw_rate = 0.8};
  const WaypointPath path(square_with_holds(), limits);
  double peak_speed = 0.0, peak_accel = 0.0, peak_yaw_rate = 0.0;
  for (double t = 0.0; t <= path.duration(); t += 1e-3) {
    const Reference r = path.at(t);
    peak_speed = std::max(peak_speed, r.velocity.norm());
    peak_accel = std::max(peak_accel, r.acceleration.norm());
    peak_yaw_rate = std::max(peak_yaw_rate, std::abs(r.yaw_rate));
  }
  std::cout << "peak speed " << peak_speed << " m/s, acceleration " << peak_accel
            << " m/s², yaw rate " << peak_yaw_rate << " rad/s over " << path.duration()
            << " s\n";
  EXPECT_LE(peak_speed, 1.01 * limits.max_speed);
  EXPECT_LE(peak_accel, 1.01 * limits.max_acceleration);
  EXPECT_LE(peak_yaw_rate, 1.01 * limits.max_yaw_rate);
  // Segments are as short as the limits allow: the long legs reach the speed limit, the
  // short one the acceleration limit, the pure turn the yaw-rate limit.
  EXPECT_GE(peak_speed, 0.99 * limits.max_speed);
  EXPECT_GE(peak_accel, 0.99 * limits.max_acceleration);
  EXPECT_GE(peak_yaw_rate, 0.99 * limits.max_yaw_rate);
}

TEST(WaypointPath, YawTakesTheShortWayRound) {
  const WaypointPath path({{.position = {0.0, 0.0, 1.0}, .yaw = 3.0},
                           {.position = {1.0, 0.0, 1.0}, .yaw = -3.0}},
                          MotionLimits{});
  const double short_way = 2.0 * std::numbers::pi - 6.0;
  double furthest = 0.0;
  for (double t = 0.0; t <= path.duration(); t += 1e-3) {
    furthest = std::max(furthest, std::abs(path.at(t).yaw - 3.0));
  }
  const double end_yaw = path.at(path.duration()).yaw;
  std::cout << "yaw moved by " << end_yaw - 3.0 << " rad\n";
  EXPECT_NEAR(end_yaw - 3.0, short_way, 1e-12);
  EXPECT_NEAR(furthest, short_way, 1e-9);
  EXPECT_NEAR(wrap_angle(end_yaw), -3.0, 1e-12);
}

TEST(WaypointPath, TargetIndexFollowsTheSegments) {
  const WaypointPath path(square_with_holds(), MotionLimits{});
  const auto& wps = path.waypoints();
  EXPECT_EQ(path.target_index(-1.0), 0u);
  EXPECT_EQ(path.target_index(0.25), 0u);  // holding at the first waypoint
  for (std::size_t i = 1; i < wps.size(); ++i) {
    const double arrive = path.arrival_time(i);
    EXPECT_EQ(path.target_index(arrive - 0.05), i) << "flying to " << i;
    if (wps[i].hold > 0.0) {
      EXPECT_EQ(path.target_index(arrive + 0.5 * wps[i].hold), i) << "holding at " << i;
    } else if (i + 1 < wps.size()) {
      EXPECT_EQ(path.target_index(arrive), i + 1) << "no hold at " << i;
    }
  }
  EXPECT_EQ(path.target_index(path.duration()), wps.size());
  EXPECT_EQ(path.target_index(path.duration() + 5.0), wps.size());
}

TEST(WaypointPath, SingleWaypointHovers) {
  const WaypointPath path({{.position = {1.0, 2.0, 3.0}, .yaw = 0.3, .hold = 2.0}}, MotionLimits{});
  EXPECT_DOUBLE_EQ(path.duration(), 2.0);
  EXPECT_TRUE(path.at(1.0).position.isApprox(Eigen::Vector3d(1.0, 2.0, 3.0)));
  expect_at_rest(path.at(1.0));
  EXPECT_EQ(path.target_index(1.0), 0u);
  EXPECT_EQ(path.target_index(2.0), 1u);
}

TEST(WaypointPath, RejectsBadInput) {
  const std::vector<Waypoint> two = {{.position = {0, 0, 1}}, {.position = {1, 0, 1}}};
  expect_invalid([] { WaypointPath({}, MotionLimits{}); }, "empty");
  expect_invalid([] { WaypointPath({{.position = {0, 0, 1}}, {.position = {1, kNaN, 1}}}, {}); },
                 "waypoint 1 position");
  expect_invalid([] { WaypointPath({{.position = {0, 0, 1}, .yaw = kNaN}}, {}); },
                 "waypoint 0 yaw");
  expect_invalid([] { WaypointPath({{.position = {0, 0, 1}, .hold = -1.0}}, {}); },
                 "waypoint 0 hold");
  expect_invalid([&] { WaypointPath(two, {.max_speed = 0.0}); }, "max_speed");
  expect_invalid([&] { WaypointPath(two, {.max_acceleration = -1.0}); }, "max_acceleration");
  expect_invalid([&] { WaypointPath(two, {.max_yaw_rate = kNaN}); }, "max_yaw_rate");
}

TEST(InspectionSweep, IsASmoothTwentySecondSweepInAllAxes) {
  const auto sweep = inspection_sweep();
  std::cout << "inspection sweep: " << sweep->waypoints().size() << " waypoints, "
            << sweep->duration() << " s\n";
  ::testing::Test::RecordProperty("sweep_duration_s", std::to_string(sweep->duration()));
  EXPECT_NEAR(sweep->duration(), 20.0, 1.0);
  expect_consistent_derivatives(*sweep, 0.0, sweep->duration());

  const Reference start = sweep->at(0.0);
  EXPECT_TRUE(start.position.isApprox(Eigen::Vector3d(0.0, 0.0, 2.0)));
  expect_at_rest(start);

  Eigen::Vector3d low = start.position, high = start.position;
  double peak_speed = 0.0, peak_accel = 0.0;
  for (double t = 0.0; t <= sweep->duration(); t += 1e-3) {
    const Reference r = sweep->at(t);
    low = low.cwiseMin(r.position);
    high = high.cwiseMax(r.position);
    peak_speed = std::max(peak_speed, r.velocity.norm());
    peak_accel = std::max(peak_accel, r.acceleration.norm());
    EXPECT_EQ(r.yaw, 0.0);
  }
  const Eigen::Vector3d extent = high - low;
  std::cout << "extent " << extent.transpose() << " m, peak speed " << peak_speed
            << " m/s, acceleration " << peak_accel << " m/s²\n";
  EXPECT_GT(extent.x(), 1.0);
  EXPECT_GT(extent.y(), 1.0);
  EXPECT_GT(extent.z(), 0.2);
  EXPECT_LE(peak_speed, 2.0 * 1.01);
  EXPECT_LE(peak_accel, 1.5 * 1.01);
}

}  // namespace
}  // namespace sunfleet::flight
