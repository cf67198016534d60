#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <stdexcept>
#include <string>

#include "sunfleet/vehicle/battery.hpp"
#include "sunfleet/vehicle/vehicle_sim.hpp"

namespace sunfleet::vehicle {
namespace {

/// Hover rotor speed by hand: four rotors carry the weight, 4 b ω² = m g.
double hover_speed(const flight::Params& p) {
  return std::sqrt(p.mass * p.gravity / (4.0 * p.thrust_factor));
}

/// Electrical energy of a hover minute by hand: 4 d ω_h³ · 60 s / η, J.
double hover_minute_j(const flight::Params& p, const BatteryConfig& c) {
  return 4.0 * p.drag_factor * std::pow(hover_speed(p), 3) * 60.0 / c.efficiency;
}

double drawn_j(const Battery& b, double start_wh) { return (start_wh - b.energy_wh()) * 3600.0; }

TEST(Battery, HoverMinuteCostsTheHandComputedEnergy) {
  const flight::Params p;
  const BatteryConfig c;
  Battery battery(c, p.drag_factor);
  const flight::RotorSpeeds hover = flight::RotorSpeeds::Constant(hover_speed(p));
  for (int k = 0; k < 60000; ++k) battery.draw(hover, 1e-3);
  const double expected = hover_minute_j(p, c);
  EXPECT_NEAR(drawn_j(battery, c.capacity_wh), expected, 1e-9 * expected);
  std::cout << "hover: omega_h " << hover_speed(p) << " rad/s, electrical power " << expected / 60.0
            << " W, one minute " << expected / 3600.0 << " Wh ("
            << 100.0 * expected / (3600.0 * c.capacity_wh) << " % of " << c.capacity_wh << " Wh)\n";
}

TEST(Battery, ClosedLoopHoverMinuteMatchesTheHandComputation) {
  VehicleConfig config = shipped_config();
  config.mission.link_timeout_s = 1e6;  // no station here, and no failsafe wanted
  VehicleSim sim(config);
  ASSERT_TRUE(sim.command(CommandKind::takeoff));
  sim.advance(20.0);  // the climb and its settling
  ASSERT_EQ(sim.mission().state(), FlightState::holding);
  const double start_wh = sim.battery().energy_wh();
  sim.advance(60.0);
  const double expected = hover_minute_j(config.params, config.battery);
  const double drawn = drawn_j(sim.battery(), start_wh);
  // The controller holds the hover thrust m g; what it spends on corrections is tiny.
  EXPECT_NEAR(drawn, expected, 0.005 * expected);
  std::cout << "closed-loop hover minute: " << drawn << " J, by hand " << expected << " J ("
            << 100.0 * (drawn / expected - 1.0) << " %)\n";
  ::testing::Test::RecordProperty("hover_minute_j", std::to_string(drawn));
}

TEST(Battery, VoltageFollowsTheChargeLinearly) {
  const BatteryConfig c;
  EXPECT_DOUBLE_EQ(Battery(c, 1e-7, 100.0).voltage_v(), 12.6);
  EXPECT_DOUBLE_EQ(Battery(c, 1e-7, 0.0).voltage_v(), 10.5);
  EXPECT_NEAR(Battery(c, 1e-7, 50.0).voltage_v(), 11.55, 1e-12);
  EXPECT_NEAR(Battery(c, 1e-7, 50.0).energy_wh(), 12.0, 1e-12);
}

TEST(Battery, LevelsAndEmptyPack) {
  const BatteryConfig c;
  EXPECT_EQ(Battery(c, 1e-7, 25.0).level(), BatteryLevel::normal);
  EXPECT_EQ(Battery(c, 1e-7, 24.9).level(), BatteryLevel::low);
  EXPECT_EQ(Battery(c, 1e-7, 9.9).level(), BatteryLevel::critical);
  Battery nearly_empty(c, 1e-7, 0.001);
  nearly_empty.draw(flight::RotorSpeeds::Constant(1000.0), 10.0);
  EXPECT_EQ(nearly_empty.energy_wh(), 0.0);
  EXPECT_EQ(nearly_empty.percent(), 0.0);
}

TEST(Battery, RejectsBadConfigs) {
  EXPECT_THROW(Battery({.capacity_wh = 0.0}, 1e-7), std::invalid_argument);
  EXPECT_THROW(Battery({.efficiency = 1.2}, 1e-7), std::invalid_argument);
  EXPECT_THROW(Battery({.full_voltage_v = 10.0}, 1e-7), std::invalid_argument);
  EXPECT_THROW(Battery({.low_percent = 5.0}, 1e-7), std::invalid_argument);
  EXPECT_THROW(Battery(BatteryConfig{}, 0.0), std::invalid_argument);
  EXPECT_THROW(Battery(BatteryConfig{}, 1e-7, 101.0), std::invalid_argument);
}

/// Steps with a station heard until `state` or `timeout` s of sim time; true when reached.
bool fly_until(VehicleSim& sim, FlightState state, double timeout) {
  const double end = sim.time() + timeout;
  while (sim.mission().state() != state && sim.time() < end) {
    sim.heard_station();
    sim.step();
  }
  return sim.mission().state() == state;
}

Plan far_east() {
  return {
      .plan_id = "far-east",
      .waypoints = {
          {.position_m = {30, 0, 5}, .yaw_rad = 0, .speed_mps = 2, .capture = false, .hold_s = 0}}};
}

TEST(Battery, LowBatteryReturnsHomeAndLands) {
  VehicleConfig config = shipped_config();
  config.battery_percent = 29.0;  // low (25 %) comes halfway along the leg east
  VehicleSim sim(config);
  ASSERT_TRUE(sim.submit_plan(far_east()));
  ASSERT_TRUE(sim.command(CommandKind::takeoff));
  ASSERT_TRUE(fly_until(sim, FlightState::returning_home, 60.0));
  EXPECT_EQ(sim.mission().reason(), "battery low");
  EXPECT_LT(sim.battery().percent(), 25.0);
  EXPECT_GT(sim.battery().percent(), 24.9);
  const double turned_at_x = sim.status().position_m.x();
  EXPECT_GT(turned_at_x, 1.0);
  EXPECT_LT(turned_at_x, 29.0);

  EXPECT_FALSE(sim.submit_plan({.plan_id = "more", .waypoints = far_east().waypoints}));
  EXPECT_FALSE(sim.command(CommandKind::resume));
  ASSERT_TRUE(fly_until(sim, FlightState::landing, 60.0));
  ASSERT_TRUE(fly_until(sim, FlightState::landed, 60.0));
  const VehicleStatus s = sim.status();
  EXPECT_LT(s.position_m.head<2>().norm(), 0.2);
  EXPECT_EQ(s.position_m.z(), 0.0);
  EXPECT_LT(s.waypoint_index, 1);  // the plan was not finished
  EXPECT_GT(s.battery_percent, config.battery.critical_percent);
  EXPECT_FALSE(sim.command(CommandKind::takeoff));
  std::cout << "low battery: turned home at x = " << turned_at_x << " m, landed at "
            << s.battery_percent << " % after " << s.stamp_s << " s\n";

  // On the home pad the crew swaps the pack after the turnaround, and the vehicle may fly again.
  sim.advance(config.battery_swap_s - 1.0);
  EXPECT_EQ(sim.battery_swaps(), 0);
  sim.advance(1.5);
  EXPECT_EQ(sim.battery_swaps(), 1);
  EXPECT_DOUBLE_EQ(sim.battery().percent(), 100.0);
  sim.advance(config.battery_swap_s);
  EXPECT_EQ(sim.battery_swaps(), 1);  // a full pack is not swapped again
  EXPECT_TRUE(sim.command(CommandKind::takeoff));
}

TEST(Battery, CriticalBatteryLandsWhereItIs) {
  VehicleConfig config = shipped_config();
  config.battery_percent = 29.0;
  config.battery.critical_percent = 24.0;  // soon after the turn home
  VehicleSim sim(config);
  ASSERT_TRUE(sim.submit_plan(far_east()));
  ASSERT_TRUE(sim.command(CommandKind::takeoff));
  ASSERT_TRUE(fly_until(sim, FlightState::returning_home, 60.0));
  ASSERT_TRUE(fly_until(sim, FlightState::landing, 60.0));
  EXPECT_EQ(sim.mission().reason(), "battery critical");
  ASSERT_TRUE(fly_until(sim, FlightState::landed, 60.0));
  const double from_home = sim.status().position_m.head<2>().norm();
  EXPECT_GT(from_home, 1.0);
  std::cout << "critical battery: landed " << from_home << " m from home\n";
  // Out in the field nobody swaps the pack.
  sim.advance(2.0 * config.battery_swap_s);
  EXPECT_EQ(sim.battery_swaps(), 0);
  EXPECT_LT(sim.battery().percent(), 25.0);
}

}  // namespace
}  // namespace sunfleet::vehicle
