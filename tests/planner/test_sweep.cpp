// The sweep: every panel shown whole at the required resolution by the frames the vehicle
// actually takes, every leg inside the fence and out of the no-fly zones.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include <sunfleet/camera/view.hpp>
#include <sunfleet/field/generate.hpp>
#include <sunfleet/field/polygon.hpp>
#include <sunfleet/planner/fleet.hpp>
#include <sunfleet/planner/sweep.hpp>

#include "flown.hpp"

namespace sp = sunfleet::planner;
namespace sf = sunfleet::field;
namespace sc = sunfleet::camera;

namespace {

const sc::Intrinsics kCamera = sc::from_fov(640, 480, std::numbers::pi / 3.0);

sp::SweepRequest request(sc::MountKind mount = sc::MountKind::fixed) {
  sp::SweepRequest r;
  r.camera = kCamera;
  r.mount = mount;
  return r;
}

std::vector<sp::DroneSpec> drones(const sf::Field& f, std::size_t n) {
  std::vector<sp::DroneSpec> out;
  const auto homes = sp::spread_homes(f, n);
  for (std::size_t i = 0; i < n; ++i) out.push_back({.id = "uav" + std::to_string(i + 1), .home = homes[i]});
  return out;
}

/// Every panel some frame of the plan shows whole at `gsd` or finer, by camera::panels_in_view.
std::set<sf::PanelId> seen(const sf::Field& f, const sp::FleetPlan& plan, const sp::VehicleModel& model,
                           sc::MountKind mount, double gsd) {
  std::set<sf::PanelId> out;
  for (const sp::DronePlan& d : plan.drones) {
    for (const sp::Sortie& s : d.sorties) {
      const Eigen::Vector3d start(d.drone.home.x(), d.drone.home.y(), model.cruise_altitude_m);
      for (const sc::Pose& pose : sp::test::capture_poses(s, start, model.limits, mount)) {
        for (const sc::PanelView& v : sc::panels_in_view(f, kCamera, pose)) {
          if (v.whole && v.gsd <= gsd) out.insert(v.id);
        }
      }
    }
  }
  return out;
}

std::size_t missing(const sf::Field& f, const std::set<sf::PanelId>& seen) {
  std::size_t n = 0;
  for (std::size_t r = 0; r < f.rows.size(); ++r) {
    for (int i = 1; i <= f.rows[r].panels; ++i) n += seen.count({static_cast<int>(r) + 1, i}) == 0 ? 1 : 0;
  }
  return n;
}

/// Every leg sampled every 5 cm: inside the fence, outside every zone.
void expect_legal(const sf::Field& f, const sp::FleetPlan& plan, const sp::VehicleModel& model) {
  for (const sp::DronePlan& d : plan.drones) {
    for (const sp::Sortie& s : d.sorties) {
      Eigen::Vector3d at(d.drone.home.x(), d.drone.home.y(), model.cruise_altitude_m);
      for (const sp::Waypoint& w : s.waypoints) {
        const Eigen::Vector2d a = at.head<2>(), b = w.position.head<2>();
        const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.05)));
        for (int k = 0; k <= n; ++k) {
          const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / n);
          ASSERT_TRUE(sf::contains(f.geofence, p)) << d.drone.id << " leaves the fence at " << p.transpose();
          for (const sf::Polygon& z : f.no_fly_zones) {
            ASSERT_FALSE(sf::contains_strictly(z, p))
                << d.drone.id << " enters a no-fly zone at " << p.transpose();
          }
        }
        EXPECT_GE(w.position.z(), f.altitude_limits.min);
        EXPECT_LE(w.position.z(), f.altitude_limits.max);
        at = w.position;
      }
    }
  }
}

}  // namespace

TEST(Sweep, EveryPanelOfAGeneratedFieldIsSeenWholeAtTheRequiredResolution) {
  const sf::Field f = sf::generate(9, 14, 0, 3).field;
  const sp::VehicleModel model;
  for (const sc::MountKind mount : {sc::MountKind::fixed, sc::MountKind::gimbal}) {
    const sp::FleetPlan plan = sp::plan_fleet(f, request(mount), drones(f, 3), model);
    EXPECT_LE(plan.sweep.gsd_worst_m_per_px, 0.03);
    EXPECT_GT(plan.sweep.capture_spacing_m, 1.0);
    // Fewer lines than rows: one line takes in neighbouring rows.
    EXPECT_LT(plan.sweep.lines.size(), f.rows.size());
    EXPECT_EQ(missing(f, seen(f, plan, model, mount, 0.03)), 0u);
  }
  // The check can fail: frames four times as far apart leave panels unseen (the spacing keeps
  // half the room along the row for the offsets across, so twice still sees every panel).
  sp::FleetPlan sparse = sp::plan_fleet(f, request(), drones(f, 3), model);
  for (sp::DronePlan& d : sparse.drones) {
    for (sp::Sortie& s : d.sorties) s.capture_spacing_m *= 4.0;
  }
  EXPECT_GT(missing(f, seen(f, sparse, model, sc::MountKind::fixed, 0.03)), 0u);
}

TEST(Sweep, AFinerResolutionFliesLowerAndStillSeesEveryPanel) {
  const sf::Field f = sf::generate(4, 12, 0, 1).field;
  const sp::VehicleModel model;
  sp::SweepRequest fine = request();
  fine.gsd_m_per_px = 0.015;
  const sp::FleetPlan coarse_plan = sp::plan_fleet(f, request(), drones(f, 1), model);
  const sp::FleetPlan fine_plan = sp::plan_fleet(f, fine, drones(f, 1), model);
  EXPECT_LT(fine_plan.sweep.height_m, coarse_plan.sweep.height_m);
  EXPECT_GE(fine_plan.sweep.lines.size(), coarse_plan.sweep.lines.size());
  EXPECT_EQ(missing(f, seen(f, fine_plan, model, sc::MountKind::fixed, 0.015)), 0u);
}

TEST(Sweep, LinesFollowTheHeightOfThePanels) {
  sf::Field f = sf::generate(4, 8, 0, 1).field;
  for (sf::Row& r : f.rows) r.height = 2.0;
  const sp::Sweep low = sp::plan_sweep(sf::generate(4, 8, 0, 1).field, request());
  const sp::Sweep high = sp::plan_sweep(f, request());
  ASSERT_FALSE(low.lines.empty());
  EXPECT_NEAR(high.lines.front().start.z() - low.lines.front().start.z(), 2.0 - 0.6, 1e-9);
}

TEST(Sweep, NoLegLeavesTheFenceOrEntersANoFlyZoneAndTransitGoesAroundAZone) {
  sf::Field f = sf::generate(6, 10, 0, 2).field;
  // A zone right between home (south-west) and the rows: straight transits would cross it.
  f.no_fly_zones.push_back({{-6.0, -6.0}, {12.0, -6.0}, {12.0, -2.0}, {-6.0, -2.0}});
  ASSERT_TRUE(sf::validate(f).empty()) << sf::validate(f).front();
  const sp::VehicleModel model;
  const sp::FleetPlan plan = sp::plan_fleet(f, request(), drones(f, 3), model);
  expect_legal(f, plan, model);
  EXPECT_EQ(missing(f, seen(f, plan, model, sc::MountKind::fixed, 0.03)), 0u);
}

TEST(Sweep, NamesWhatCannotBePlanned) {
  const sf::Field f = sf::generate(2, 4, 0, 1).field;
  sp::SweepRequest r = request();
  r.height_m = 200.0;
  try {
    sp::plan_sweep(f, r);
    FAIL() << "a height of 200 m cannot reach 3 cm/px";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("row R01"), std::string::npos) << e.what();
  }
  r = request();
  r.forward_overlap = 1.0;
  EXPECT_THROW(sp::plan_sweep(f, r), std::invalid_argument);
  r = request();
  r.gsd_m_per_px = 0.5;  // so high that the altitude ceiling is broken
  try {
    sp::plan_sweep(f, r);
    FAIL() << "0.5 m/px needs more than 60 m";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("altitude limits"), std::string::npos) << e.what();
  }
}

namespace {

/// The panels a zone lies over.
std::set<sf::PanelId> under(const sf::Field& f, const sf::Polygon& zone) {
  std::set<sf::PanelId> out;
  for (std::size_t r = 0; r < f.rows.size(); ++r) {
    for (int i = 1; i <= f.rows[r].panels; ++i) {
      const sf::Panel p = sf::make_panel(f.rows[r], static_cast<int>(r) + 1, i);
      if (sf::interiors_meet(p.footprint(), zone)) out.insert(p.id);
    }
  }
  return out;
}

}  // namespace

TEST(Sweep, PanelsUnderANarrowZoneAreSeenFromOutsideIt) {
  // A power line's corridor crossing every row over panel 6 (x 5.10..6.10): no line may pass over
  // panels 4 to 8, and the camera sees them obliquely from beside the corridor.
  sf::Field f = sf::generate(4, 12, 0, 1).field;
  f.no_fly_zones.push_back({{5.3, -8.0}, {6.0, -8.0}, {6.0, 24.0}, {5.3, 24.0}});
  ASSERT_TRUE(sf::validate(f).empty()) << sf::validate(f).front();
  ASSERT_EQ(under(f, f.no_fly_zones[1]).size(), 4u);
  const sp::VehicleModel model;
  for (const sc::MountKind mount : {sc::MountKind::fixed, sc::MountKind::gimbal}) {
    const sp::FleetPlan plan = sp::plan_fleet(f, request(mount), drones(f, 2), model);
    EXPECT_TRUE(plan.sweep.unreachable.empty()) << sp::unreachable_summary(plan.sweep.unreachable);
    EXPECT_EQ(plan.panels, 48u);
    expect_legal(f, plan, model);
    EXPECT_EQ(missing(f, seen(f, plan, model, mount, 0.03)), 0u);
    // Every line keeps its clearance from the corridor.
    for (const sp::SweepLine& l : plan.sweep.lines) {
      EXPECT_FALSE(sunfleet::route::segment_enters(f.no_fly_zones[1], l.start.head<2>(), l.end.head<2>()));
      EXPECT_TRUE(l.start.x() <= 5.3 - sp::kZoneClearance + 1e-9 || l.start.x() >= 6.0 + sp::kZoneClearance - 1e-9)
          << l.start.transpose();
    }
  }
  // Cut for a fleet larger than its lines, a standoff stays whole: its three frames show its panels.
  const sp::Sweep sweep = sp::plan_sweep(f, request());
  std::size_t standoffs = 0, whole = 0;
  for (const sp::SweepLine& l : sweep.lines) standoffs += l.standoff ? 1 : 0;
  for (const sp::SweepLine& l : sp::split_lines(sweep, 1).lines) whole += l.standoff && l.start != l.end ? 1 : 0;
  EXPECT_GT(standoffs, 0u);
  EXPECT_EQ(whole, standoffs);
}

TEST(Sweep, PanelsUnderAWideZoneAreListedWithTheZoneAndTheRestSeen) {
  // A plant's neighbour (the second zone) over rows R02 to R04 (y 5 to 16.81) and well beyond:
  // the camera sees row R02 from south of it; rows R03 and R04 lie too deep under it, and are
  // listed, each with zone 1.
  sf::Field f = sf::generate(4, 12, 0, 1).field;
  f.no_fly_zones.push_back({{-9.0, 3.0}, {16.5, 3.0}, {16.5, 28.0}, {-9.0, 28.0}});
  ASSERT_TRUE(sf::validate(f).empty()) << sf::validate(f).front();
  const std::set<sf::PanelId> covered = under(f, f.no_fly_zones[1]);
  ASSERT_EQ(covered.size(), 36u);
  const sp::VehicleModel model;
  const sp::FleetPlan plan = sp::plan_fleet(f, request(), drones(f, 2), model);
  const auto& unreachable = plan.sweep.unreachable;
  ASSERT_FALSE(unreachable.empty());
  for (const sp::Unreachable& u : unreachable) EXPECT_NE(u.panel.row, 2) << "row R02 is seen from beside the zone";
  std::set<sf::PanelId> listed;
  for (const sp::Unreachable& u : unreachable) {
    EXPECT_TRUE(covered.contains(u.panel)) << sf::to_string(u.panel) << " is not under the zone";
    EXPECT_EQ(u.zone, 1u);
    EXPECT_TRUE(u.under);
    EXPECT_EQ(sp::reason(u), "under no-fly zone 1");
    listed.insert(u.panel);
  }
  EXPECT_EQ(listed.size(), unreachable.size()) << "a panel listed twice";
  EXPECT_EQ(sp::unreachable_summary(unreachable), std::to_string(unreachable.size()) + " unreachable: under no-fly zone 1");
  EXPECT_EQ(plan.panels + unreachable.size(), 48u);
  expect_legal(f, plan, model);
  // Every panel not listed is seen, at the resolution, by the frames the drones take.
  const std::set<sf::PanelId> shown = seen(f, plan, model, sc::MountKind::fixed, 0.03);
  for (std::size_t r = 0; r < f.rows.size(); ++r) {
    for (int i = 1; i <= f.rows[r].panels; ++i) {
      const sf::PanelId id{static_cast<int>(r) + 1, i};
      if (!listed.contains(id)) {
        EXPECT_TRUE(shown.contains(id)) << sf::to_string(id) << " is not seen";
      }
    }
  }
}

TEST(Sweep, PanelsBesideZonesTheCameraCannotSeePastAreListedAsBesideThem) {
  // Four panels (x 0..4.08, y 0..1.81) boxed in by zones 0.3 m from them on every side: a line
  // must keep 1 m from each, so only the middle two panels are flown over, and no place outside
  // the zones is long enough for the end panels' own line.
  sf::Field f = sf::generate(1, 4, 0, 1).field;
  f.geofence = {{-10.0, -10.0}, {15.0, -10.0}, {15.0, 12.0}, {-10.0, 12.0}};
  f.no_fly_zones = {{{-12.0, -12.0}, {17.0, -12.0}, {17.0, -0.3}, {-12.0, -0.3}},
                    {{-12.0, 2.11}, {17.0, 2.11}, {17.0, 14.0}, {-12.0, 14.0}},
                    {{-12.0, -12.0}, {-0.3, -12.0}, {-0.3, 14.0}, {-12.0, 14.0}},
                    {{4.38, -12.0}, {17.0, -12.0}, {17.0, 14.0}, {4.38, 14.0}}};
  f.home = {-0.15, -0.15, 0.0};
  ASSERT_TRUE(sf::validate(f).empty()) << sf::validate(f).front();
  const sp::Sweep sweep = sp::plan_sweep(f, request());
  ASSERT_EQ(sweep.lines.size(), 1u);
  ASSERT_EQ(sweep.lines[0].rows.size(), 1u);
  EXPECT_EQ(sweep.lines[0].rows[0].first, 2);
  EXPECT_EQ(sweep.lines[0].rows[0].last, 3);
  ASSERT_EQ(sweep.unreachable.size(), 2u);
  EXPECT_EQ(sf::to_string(sweep.unreachable[0].panel), "R01-P01");
  EXPECT_EQ(sp::reason(sweep.unreachable[0]), "beside no-fly zone 2");
  EXPECT_EQ(sf::to_string(sweep.unreachable[1].panel), "R01-P04");
  EXPECT_EQ(sp::reason(sweep.unreachable[1]), "beside no-fly zone 3");
  EXPECT_EQ(sp::unreachable_summary(sweep.unreachable),
            "2 unreachable: 1 beside no-fly zone 2, 1 beside no-fly zone 3");
}
