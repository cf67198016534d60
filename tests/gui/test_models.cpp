// The GUI's pure parts: the bounded fleet history and the mission panel's preview of the station
// planner's fleet plan.
#include <gtest/gtest.h>

#include <sunfleet/field/generate.hpp>
#include <sunfleet/field/polygon.hpp>
#include <sunfleet/gui/fleet_history.hpp>
#include <chrono>
#include <filesystem>
#include <thread>

#include <sunfleet/gui/mission_panel.hpp>
#include <sunfleet/launcher/launcher.hpp>
#include <sunfleet/process/child.hpp>
#include <sunfleet/test_support.hpp>
#include <sunfleet/install/paths.hpp>
#include <sunfleet/planner/sweep.hpp>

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

TEST(FleetHistory, KeepsTheReferenceAndTheInputsForThePlots) {
  FleetHistory h;
  station::VehicleStatus v = status("a", 1.0, 2.0);
  v.telemetry.reference_m = {2.5, 0.5, 1.5};
  v.telemetry.inputs = {9.81, 0.01, -0.02, 0.003};
  h.update({v});
  ASSERT_EQ(h.samples("a").size(), 1u);
  EXPECT_EQ(h.samples("a").front().reference_m, v.telemetry.reference_m);
  EXPECT_EQ(h.samples("a").front().inputs, v.telemetry.inputs);
}

TEST(MissionPreview, EverySortieOfTheStationPlanIsDrawnInsideTheGeofence) {
  const field::Field f = field::generate(6, 10, 0, 1).field;
  MissionSettings s;
  s.drones = 3;
  const auto request = sweep_request(s, install::share_file("default_camera.json"));
  EXPECT_EQ(request.camera.width, 640);
  std::vector<planner::DroneSpec> drones;
  const auto homes = planner::spread_homes(f, 3);
  for (std::size_t i = 0; i < 3; ++i) drones.push_back({.id = "uav" + std::to_string(i + 1), .home = homes[i]});
  const planner::FleetPlan plan = planner::plan_fleet(f, request, drones, mission::MissionConfig{}.model);
  const auto plans = sortie_plans(plan);
  std::size_t sorties = 0, waypoints = 0;
  for (const auto& d : plan.drones) {
    sorties += d.sorties.size();
    for (const auto& so : d.sorties) waypoints += so.waypoints.size();
  }
  ASSERT_EQ(plans.size(), sorties);
  std::size_t drawn = 0;
  for (const auto& p : plans) {
    drawn += p.waypoints.size();
    EXPECT_GT(p.capture_spacing_m, 0.0) << p.plan_id;
    for (const auto& w : p.waypoints) EXPECT_TRUE(field::contains(f.geofence, w.position_m.head<2>(), 0.01)) << p.plan_id;
  }
  EXPECT_EQ(drawn, waypoints);
  // Finer resolution: the planner flies lower.
  MissionSettings fine = s;
  fine.gsd_m_per_px = 0.015;
  EXPECT_LT(planner::plan_sweep(f, sweep_request(fine, install::share_file("default_camera.json"))).height_m,
            plan.sweep.height_m);
}

TEST(Launcher, AFleetAddedLaterNumbersOnTakesTheNextHomesAndStopsOneVehicle) {
  // What the GUI's Spawn button does twice, with the real sunfleet-vehicle.
  const field::Field f = field::generate(2, 4, 0, 1).field;
  const auto logs = std::filesystem::path(SUNFLEET_ARTIFACT_DIR) / "gui" / "Launcher";
  std::filesystem::remove_all(logs);
  launcher::FleetSpec spec{.drones = 1,
                           .domain = sunfleet::test::random_domain(),
                           .field_file = {},
                           .speed = 2.0,
                           .id_prefix = "uav",
                           .first_index = 1,
                           .home_spacing_m = 3.0,
                           .log_dir = logs,
                           .program = process::sibling_program("sunfleet-vehicle"),
                           .extra_args = {},
                           .secure = {}};
  launcher::Fleet first(spec, f);
  spec.drones = 2;
  spec.first_index = 2;
  launcher::Fleet second(spec, f);
  const auto homes = planner::spread_homes(f, 3);
  ASSERT_EQ(second.vehicles().size(), 2u);
  EXPECT_EQ(first.vehicles()[0].id, "uav1");
  EXPECT_EQ(second.vehicles()[0].id, "uav2");
  EXPECT_EQ(second.vehicles()[1].id, "uav3");
  EXPECT_EQ(first.vehicles()[0].home, homes[0]);
  EXPECT_EQ(second.vehicles()[0].home, homes[1]);
  EXPECT_EQ(second.vehicles()[1].home, homes[2]);
  EXPECT_EQ(second.vehicles()[1].log_file, logs / "uav3.log");

  second.request_stop("uav2");
  std::vector<launcher::Exit> exits;
  for (int i = 0; i < 100 && exits.empty(); ++i) {
    exits = second.poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(exits.size(), 1u) << "uav2 did not end on SIGTERM";
  EXPECT_EQ(exits[0].id, "uav2");
  EXPECT_EQ(second.running(), 1u);
  EXPECT_EQ(first.running(), 1u);
  EXPECT_THROW(second.request_stop("uav2"), std::invalid_argument);
  spec.first_index = 0;
  EXPECT_THROW(launcher::Fleet(spec, f), std::invalid_argument);
  // uav100000000 has 12 characters, more than the key holds: refused before any vehicle starts.
  spec.first_index = 100000000;
  try {
    launcher::Fleet too_long(spec, f);
    ADD_FAILURE() << "a fleet with a 12-character id started";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "fleet: vehicle id 'uav100000001' has 12 characters, at most 11 fit the key");
  }
}

}  // namespace
}  // namespace sunfleet::gui
