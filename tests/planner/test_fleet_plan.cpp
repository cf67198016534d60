// The fleet split: balanced within 15 % of a lower bound, sorties when a share outlasts a
// battery, the energy priced by the vehicle's own battery model, and the estimate.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <map>
#include <numbers>
#include <numeric>

#include <sunfleet/field/generate.hpp>
#include <sunfleet/planner/energy.hpp>
#include <sunfleet/planner/estimate.hpp>
#include <sunfleet/planner/fleet.hpp>
#include <sunfleet/vehicle/battery.hpp>

namespace sp = sunfleet::planner;
namespace sf = sunfleet::field;
namespace sc = sunfleet::camera;

namespace {

sp::SweepRequest request() {
  sp::SweepRequest r;
  r.camera = sc::from_fov(640, 480, std::numbers::pi / 3.0);
  return r;
}

std::vector<sp::DroneSpec> drones(const sf::Field& f, std::size_t n) {
  std::vector<sp::DroneSpec> out;
  const auto homes = sp::spread_homes(f, n);
  for (std::size_t i = 0; i < n; ++i) out.push_back({.id = "uav" + std::to_string(i + 1), .home = homes[i]});
  return out;
}

/// Every line of the sweep flown exactly once over all drones and sorties.
void expect_each_line_once(const sp::FleetPlan& plan) {
  std::map<std::size_t, int> flown;
  for (const sp::DronePlan& d : plan.drones) {
    for (const sp::Sortie& s : d.sorties) {
      for (const std::size_t l : s.lines) ++flown[l];
    }
  }
  ASSERT_EQ(flown.size(), plan.sweep.lines.size());
  for (const auto& [line, times] : flown) EXPECT_EQ(times, 1) << "line " << line;
}

}  // namespace

TEST(FleetPlan, HoverPowerIsTheVehicleBatterysDrawAtHover) {
  const sp::VehicleModel model;
  const double omega =
      std::sqrt(model.params.mass * model.params.gravity / (4.0 * model.params.thrust_factor));
  const sunfleet::vehicle::Battery battery({}, model.params.drag_factor);
  EXPECT_NEAR(sp::hover_power_w(model.params, battery.config().efficiency),
              battery.power_w(sunfleet::flight::RotorSpeeds::Constant(omega)), 1e-9);
  EXPECT_THROW(sp::hover_power_w(model.params, 0.0), std::invalid_argument);
}

TEST(FleetPlan, ThreeDronesEndWithinFifteenPercentOfAnEvenSplit) {
  const sf::Field f = sf::generate(60, 30, 0, 1).field;
  const sp::VehicleModel model;
  const sp::FleetPlan plan = sp::plan_fleet(f, request(), drones(f, 3), model);
  expect_each_line_once(plan);
  double flying = 0.0;
  for (const sp::DronePlan& d : plan.drones) {
    EXPECT_EQ(d.sorties.size(), 1u) << d.drone.id;
    flying += d.end_s;
  }
  // The strict bound holds (no split of these lines ends sooner) ...
  ASSERT_GT(plan.lower_bound_s, 0.0);
  EXPECT_GE(plan.end_s, plan.lower_bound_s);
  // ... the split is even: the last drone lands within 15 % of the fleet's total flying shared
  // out evenly ...
  EXPECT_LE(plan.end_s, 1.15 * flying / 3.0) << sp::estimate_table(plan);
  // ... and within 25 % of the strict bound, which counts no transit beyond the nearest one
  // (a boustrophedon ends its block far from where it started).
  EXPECT_LE(plan.end_s, 1.25 * plan.lower_bound_s) << sp::estimate_table(plan);
  std::cout << "3 drones: mission " << plan.end_s << " s, even split " << flying / 3.0 << " s, strict bound "
            << plan.lower_bound_s << " s\n";
  // Three drones end well before one.
  const sp::FleetPlan alone = sp::plan_fleet(f, request(), drones(f, 1), model);
  EXPECT_LT(plan.end_s, 0.5 * alone.end_s);
}

TEST(FleetPlan, AShareLongerThanOneBatteryBecomesSortiesWithATurnaround) {
  const sf::Field f = sf::generate(100, 50, 0, 1).field;
  sp::VehicleModel model;
  model.turnaround_s = 90.0;
  const sp::FleetPlan plan = sp::plan_fleet(f, request(), drones(f, 2), model);
  expect_each_line_once(plan);
  const double usable_wh = model.capacity_wh * (100.0 - model.reserve_percent) / 100.0;
  for (const sp::DronePlan& d : plan.drones) {
    ASSERT_GE(d.sorties.size(), 2u) << sp::estimate_table(plan);
    for (std::size_t k = 0; k < d.sorties.size(); ++k) {
      const sp::Sortie& s = d.sorties[k];
      EXPECT_LE(s.energy_wh, usable_wh);
      EXPECT_NEAR(s.energy_wh, plan.hover_power_w * s.duration_s / 3600.0, 1e-9);
      EXPECT_LE(s.waypoints.size(), model.max_waypoints);
      // Each sortie ends above its home at the cruise altitude, for the vehicle to land.
      EXPECT_TRUE(s.waypoints.back().position.isApprox(
          Eigen::Vector3d(d.drone.home.x(), d.drone.home.y(), model.cruise_altitude_m)));
      if (k > 0) {
        const sp::Sortie& before = d.sorties[k - 1];
        EXPECT_NEAR(s.start_s, before.start_s + before.duration_s + model.turnaround_s, 1e-9);
      }
    }
    EXPECT_NEAR(d.end_s, d.sorties.back().start_s + d.sorties.back().duration_s, 1e-9);
  }
}

TEST(FleetPlan, ADroneLowOnChargeSwapsItsPackBeforeFlying) {
  const sf::Field f = sf::generate(6, 10, 0, 1).field;
  const sp::VehicleModel model;
  std::vector<sp::DroneSpec> fleet = drones(f, 1);
  fleet[0].charge_percent = model.reserve_percent + 0.5;
  const sp::FleetPlan plan = sp::plan_fleet(f, request(), fleet, model);
  ASSERT_EQ(plan.drones[0].sorties.size(), 1u);
  EXPECT_NEAR(plan.drones[0].sorties[0].start_s, model.turnaround_s, 1e-9);
}

TEST(FleetPlan, AReplanStartsAirborneDronesWhereTheyAre) {
  const sf::Field f = sf::generate(12, 10, 0, 1).field;
  const sp::VehicleModel model;
  const sp::Sweep sweep = sp::plan_sweep(f, request());
  const sunfleet::route::Router router(f);
  std::vector<sp::DroneSpec> fleet = drones(f, 2);
  fleet[1].airborne_at = sweep.lines.back().end;
  fleet[1].charge_percent = 80.0;
  std::vector<std::size_t> lines(sweep.lines.size());
  std::iota(lines.begin(), lines.end(), 0);
  const auto plans = sp::allocate(sweep, lines, fleet, model, router);
  ASSERT_EQ(plans.size(), 2u);
  ASSERT_FALSE(plans[1].sorties.empty());
  // Nearest the end of the sweep, it takes the last lines; its first leg starts in the air.
  EXPECT_EQ(plans[1].sorties.front().lines.back(), sweep.lines.size() - 1);
  double flown = 0.0;
  Eigen::Vector3d at = *fleet[1].airborne_at;
  for (const sp::Waypoint& w : plans[1].sorties.front().waypoints) {
    flown += sp::leg_time_s(at, w.position, w.speed_mps, model.limits);
    at = w.position;
  }
  const double descent = 15.0 / 8.0 * model.cruise_altitude_m / model.descent_speed_mps;
  EXPECT_NEAR(plans[1].sorties.front().duration_s, flown + descent, 1e-6);
}

TEST(FleetPlan, EstimateAddsUpAndPrints) {
  const sf::Field f = sf::generate(4, 12, 0, 1).field;
  const sp::FleetPlan plan = sp::plan_fleet(f, request(), drones(f, 3), {});
  const nlohmann::json j = sp::estimate_json(plan);
  EXPECT_EQ(j["panels"], 48);
  std::size_t captures = 0;
  double end = 0.0;
  for (const auto& d : j["drones"]) {
    captures += d["captures"].get<std::size_t>();
    end = std::max(end, d["end_s"].get<double>());
  }
  EXPECT_EQ(j["captures"].get<std::size_t>(), captures);
  EXPECT_GT(captures, 0u);
  EXPECT_DOUBLE_EQ(j["end_s"].get<double>(), end);
  EXPECT_LE(j["gsd_worst_m_per_px"].get<double>(), 0.03);
  const std::string table = sp::estimate_table(plan);
  EXPECT_NE(table.find("uav1"), std::string::npos);
  EXPECT_NE(table.find("48 panels"), std::string::npos);
}

TEST(FleetPlan, RejectsADroneOutsideTheFence) {
  const sf::Field f = sf::generate(2, 4, 0, 1).field;
  std::vector<sp::DroneSpec> fleet{{.id = "far", .home = {1000.0, 1000.0}}};
  EXPECT_THROW(sp::plan_fleet(f, request(), fleet, {}), std::invalid_argument);
  EXPECT_THROW(sp::plan_fleet(f, request(), {}, {}), std::invalid_argument);
}

TEST(FleetPlan, HomePadsForALargeFleetFillTheGroundAroundTheHome) {
  for (const auto& [f, n] : {std::pair{sf::generate(4, 12, 0, 1).field, std::size_t{30}},
                             std::pair{sf::generate(100, 100, 0, 1).field, std::size_t{50}}}) {
    const auto homes = sp::spread_homes(f, n, 3.0);
    ASSERT_EQ(homes.size(), n) << f.name;
    for (std::size_t a = 0; a < n; ++a) {
      EXPECT_TRUE(sf::contains_strictly(f.geofence, homes[a])) << f.name << " pad " << a;
      for (std::size_t b = a + 1; b < n; ++b) EXPECT_GE((homes[a] - homes[b]).norm(), 3.0 - 1e-9);
    }
    // Nearest first: the first three pads are the home and its two neighbours on the line across.
    EXPECT_LT((homes[0] - f.home.head<2>()).norm(), 1e-9);
    EXPECT_NEAR((homes[1] - f.home.head<2>()).norm(), 3.0, 1e-9);
    EXPECT_NEAR((homes[2] - f.home.head<2>()).norm(), 3.0, 1e-9);
  }
}

TEST(FleetPlan, HomePadsSayWhenTheFenceHasNoRoom) {
  sf::Field f = sf::generate(2, 4, 0, 1).field;
  const Eigen::Vector2d h = f.home.head<2>();
  f.geofence = {h + Eigen::Vector2d(-4, -4), h + Eigen::Vector2d(4, -4), h + Eigen::Vector2d(4, 4),
                h + Eigen::Vector2d(-4, 4)};
  try {
    sp::spread_homes(f, 30, 3.0);
    FAIL() << "30 pads fitted in an 8 m fence";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("of 30 home pads"), std::string::npos) << e.what();
  }
}

TEST(FleetPlan, ASweepWithNoOtherLineEndIsBoundedAtOnce) {
  // A field this small is one sweep line: the search for the nearest other line end used to walk
  // a million rings of empty grid cells before giving up. (One drone: two would get the line cut
  // in two.)
  const sf::Field f = sf::generate(2, 4, 0, 1).field;
  const auto plan = sp::plan_fleet(f, request(), drones(f, 1), {});
  ASSERT_EQ(plan.sweep.lines.size(), 1u);
  EXPECT_GT(plan.lower_bound_s, 0.0);
  EXPECT_GE(plan.end_s, plan.lower_bound_s);
}

namespace {

/// Every panel of `sweep` with the number of lines that show it.
std::map<std::pair<std::size_t, int>, int> panels_of(const sp::Sweep& sweep) {
  std::map<std::pair<std::size_t, int>, int> shown;
  for (const sp::SweepLine& l : sweep.lines) {
    for (const sp::RowSpan& r : l.rows) {
      for (int p = r.first; p <= r.last; ++p) ++shown[{r.row, p}];
    }
  }
  return shown;
}

}  // namespace

TEST(SplitLines, EveryPanelStaysOnExactlyOneLineAndThePiecesRunAlongTheirLine) {
  const sf::Field f = sf::generate(4, 40, 0, 1).field;
  const sp::Sweep sweep = sp::plan_sweep(f, request());
  const sp::Sweep cut = sp::split_lines(sweep, 7);
  // 40 panels along in pieces of at most 7: 6 pieces a line.
  ASSERT_EQ(cut.lines.size(), 6 * sweep.lines.size());
  EXPECT_EQ(panels_of(cut), panels_of(sweep));
  for (const auto& [panel, lines] : panels_of(cut)) EXPECT_EQ(lines, 1) << "row " << panel.first << " panel " << panel.second;
  const double pitch = sf::panel_pitch(f.rows.front());
  for (std::size_t l = 0; l < sweep.lines.size(); ++l) {
    const sp::SweepLine& line = sweep.lines[l];
    const Eigen::Vector3d dir = (line.end - line.start).normalized();
    for (std::size_t k = 0; k < 6; ++k) {
      const sp::SweepLine& piece = cut.lines[6 * l + k];
      EXPECT_EQ(piece.block, line.block);
      EXPECT_EQ(piece.yaw, line.yaw);
      EXPECT_LE(piece.panels() / piece.rows.size(), 7u);
      // On the line, in its direction, each piece over its first and last panel's centres.
      EXPECT_NEAR((piece.start - line.start).cross(dir).norm(), 0.0, 1e-9);
      EXPECT_NEAR((piece.end - piece.start).norm(),
                  pitch * static_cast<double>(piece.rows.front().last - piece.rows.front().first), 1e-9);
      if (k + 1 < 6) {
        EXPECT_NEAR((cut.lines[6 * l + k + 1].start - piece.end).dot(dir), pitch, 1e-9);
      }
    }
    EXPECT_NEAR((cut.lines[6 * l].start - line.start).norm(), 0.0, 1e-9);
    EXPECT_NEAR((cut.lines[6 * l + 5].end - line.end).norm(), 0.0, 1e-9);
  }
  // Pieces as long as the lines leave the sweep as it was; a piece holds at least one panel.
  EXPECT_EQ(sp::split_lines(sweep, 40).lines.size(), sweep.lines.size());
  EXPECT_THROW(sp::split_lines(sweep, 0), std::invalid_argument);
}

TEST(FleetPlan, MoreDronesThanLinesCutTheLinesWhenThatEndsSooner) {
  const sf::Field f = sf::generate(4, 40, 0, 1).field;
  const sp::Sweep sweep = sp::plan_sweep(f, request());
  ASSERT_EQ(sweep.lines.size(), 2u) << "the case of the issue: a fleet of 3 and a sweep of 2 lines";
  const std::vector<sp::DroneSpec> fleet = drones(f, 3);
  const sp::VehicleModel model;
  // Whole lines leave the third drone on its pad.
  std::vector<std::size_t> order{0, 1};
  const auto whole = sp::allocate(sweep, order, fleet, model, sunfleet::route::Router(f));
  double whole_end = 0.0;
  for (const sp::DronePlan& d : whole) whole_end = std::max(whole_end, d.end_s);
  EXPECT_EQ(std::count_if(whole.begin(), whole.end(), [](const sp::DronePlan& d) { return d.sorties.empty(); }), 1);

  const sp::FleetPlan plan = sp::plan_fleet(f, request(), fleet, model);
  EXPECT_GT(plan.sweep.lines.size(), 2u);
  EXPECT_LT(plan.end_s, whole_end) << sp::estimate_table(plan);
  for (const sp::DronePlan& d : plan.drones) {
    EXPECT_FALSE(d.sorties.empty()) << d.drone.id;
    EXPECT_TRUE(d.idle_reason.empty()) << d.drone.id;
  }
  expect_each_line_once(plan);
  // Every panel of the uncut sweep on exactly one of the lines flown.
  EXPECT_EQ(panels_of(plan.sweep), panels_of(sweep));
  for (const auto& [panel, lines] : panels_of(plan.sweep)) EXPECT_EQ(lines, 1);
  EXPECT_EQ(plan.panels, 160u);
  std::cout << "3 drones over 2 lines: whole lines end at " << whole_end << " s, " << plan.sweep.lines.size()
            << " cut lines at " << plan.end_s << " s\n";
}

TEST(FleetPlan, ADroneLeftWithoutLinesIsToldWhy) {
  // One panel along each row: no line can be cut, and 3 drones share 1 line.
  const sf::Field f = sf::generate(2, 1, 0, 1).field;
  const sp::FleetPlan plan = sp::plan_fleet(f, request(), drones(f, 3), {});
  ASSERT_EQ(plan.sweep.lines.size(), 1u);
  std::size_t idle = 0;
  for (const sp::DronePlan& d : plan.drones) {
    if (!d.sorties.empty()) continue;
    ++idle;
    EXPECT_EQ(d.idle_reason, "1 line for 3 drones: no line left for it, and cut shorter they end no sooner");
  }
  EXPECT_EQ(idle, 2u);
  const std::string table = sp::estimate_table(plan);
  EXPECT_NE(table.find("idle: 1 line for 3 drones"), std::string::npos) << table;
  const nlohmann::json estimate = sp::estimate_json(plan);
  std::size_t told = 0;
  for (const auto& d : estimate["drones"]) told += d.contains("idle_reason") ? 1 : 0;
  EXPECT_EQ(told, 2u);
}
