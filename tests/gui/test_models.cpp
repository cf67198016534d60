// The GUI's pure parts: the bounded fleet history and the mission panel's row sweep.
#include <gtest/gtest.h>

#include <sunfleet/field/generate.hpp>
#include <sunfleet/field/polygon.hpp>
#include <sunfleet/gui/fleet_history.hpp>
#include <sunfleet/gui/launcher.hpp>
#include <sunfleet/gui/sweep.hpp>

namespace sunfleet::gui {
namespace {

station::VehicleStatus status(const std::string& id, double stamp, double x) {
  station::VehicleStatus v;
  v.telemetry.vehicle_id = id;
  v.telemetry.stamp_s = stamp;
  v.telemetry.position_m = {x, 0.0, 1.0};
  return v;
}

TEST(FleetHistory, KeepsABoundedHistoryAndStartsAfreshWhenAVehicleRestarts) {
  FleetHistory h({.max_samples = 5, .trail_samples = 3});
  for (int i = 0; i < 8; ++i) h.update({status("a", i, i), status("b", i / 2, i)});
  EXPECT_EQ(h.samples("a").size(), 5u);
  EXPECT_DOUBLE_EQ(h.samples("a").front().stamp_s, 3.0);
  EXPECT_EQ(h.samples("b").size(), 4u) << "a repeated sample counted twice";
  EXPECT_EQ(h.trail_start("a"), 2u);
  h.update({status("a", 0.5, 9)});
  EXPECT_EQ(h.samples("a").size(), 1u);
  EXPECT_EQ(h.vehicles().size(), 1u);
  EXPECT_EQ(h.find("b"), nullptr);
  EXPECT_TRUE(h.samples("nobody").empty());
  EXPECT_THROW(FleetHistory({.max_samples = 2, .trail_samples = 3}), std::invalid_argument);
}

TEST(Sweep, EveryRowIsFlownInsideTheGeofenceSplitOverTheDrones) {
  const field::Field f = field::generate(6, 10, 0, 1).field;
  MissionSettings s;
  s.drones = 3;
  const auto plans = plan_mission(f, s);
  ASSERT_EQ(plans.size(), 3u);
  std::vector<int> rows_flown(f.rows.size(), 0);
  std::vector<double> times;
  for (const auto& p : plans) {
    EXPECT_GT(p.capture_spacing_m, 0.0);
    for (const auto& w : p.waypoints) {
      EXPECT_TRUE(field::contains(f.geofence, w.position_m.head<2>())) << p.plan_id;
      EXPECT_LE(w.position_m.z(), f.altitude_limits.max);
      EXPECT_GT(w.position_m.z(), 2.0);
    }
    // A capture leg runs along a row: both its ends are over the row's line.
    for (std::size_t i = 1; i < p.waypoints.size(); ++i) {
      if (!p.waypoints[i].capture) continue;
      for (std::size_t r = 0; r < f.rows.size(); ++r) {
        const Eigen::Vector2d mid = (p.waypoints[i].position_m + p.waypoints[i - 1].position_m).head<2>() / 2.0;
        if (field::contains(field::row_footprint(f.rows[r]), mid, 1.0)) ++rows_flown[r];
      }
    }
    times.push_back(cost(p, f.home).flight_time_s);
  }
  for (std::size_t r = 0; r < rows_flown.size(); ++r) EXPECT_GE(rows_flown[r], 1) << "row " << r + 1 << " not flown";
  // Rows are split by sweep length; transit from home is not balanced (the station's planner does).
  EXPECT_LT(*std::max_element(times.begin(), times.end()) / *std::min_element(times.begin(), times.end()), 1.8);
  // Finer resolution: lower flight.
  s.gsd_m_per_px = 0.01;
  EXPECT_LT(plan_mission(f, s).front().waypoints.front().position_m.z(), plans.front().waypoints.front().position_m.z());
}

TEST(Sweep, SettingsOutOfRangeAreNamed) {
  const field::Field f = field::generate(2, 4, 0, 1).field;
  MissionSettings s;
  s.forward_overlap = 1.2;
  try {
    plan_mission(f, s);
    FAIL() << "accepted a forward overlap of 1.2";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("forward_overlap"), std::string::npos) << e.what();
  }
  s = {};
  s.by_altitude = true;
  s.altitude_m = 150.0;
  EXPECT_THROW(plan_mission(f, s), std::invalid_argument);
}

TEST(Launcher, HomesOutsideTheGeofenceAreRefusedNamingTheDrone) {
  const field::Field f = field::generate(2, 4, 0, 1).field;
  const auto homes = fleet_homes(f, 3, 3.0, f.home.head<2>());
  ASSERT_EQ(homes.size(), 3u);
  EXPECT_DOUBLE_EQ(homes[2].x() - homes[0].x(), 6.0);
  try {
    fleet_homes(f, 50, 10.0, f.home.head<2>());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("geofence"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sunfleet::gui
