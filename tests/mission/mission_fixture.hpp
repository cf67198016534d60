#pragma once
// A mission over a generated field, three drones at spread homes and the real planner, for the
// tests of Mission and of MissionRunner.

#include <numbers>
#include <string>
#include <vector>

#include <sunfleet/field/generate.hpp>
#include <sunfleet/mission/mission.hpp>
#include <sunfleet/planner/fleet.hpp>
#include <sunfleet/report_store/report_store.hpp>

namespace sunfleet::mission::test {

namespace sm = sunfleet::mission;
namespace sp = sunfleet::planner;
namespace sf = sunfleet::field;
namespace st = sunfleet::station;
namespace rs = sunfleet::report_store;

inline sp::SweepRequest request() {
  sp::SweepRequest r;
  r.camera = sunfleet::camera::from_fov(640, 480, std::numbers::pi / 3.0);
  return r;
}

/// A generated field with three drones at spread homes, planned, the mission started.
struct Fixture {
  sf::Field field = sf::generate(12, 6, 0, 3).field;
  std::vector<sp::DroneSpec> drones;
  sp::FleetPlan plan;
  sm::MissionConfig config{.mission_id = "m1"};
  st::TimePoint t0 = st::Clock::now();

  Fixture() {
    const auto homes = sp::spread_homes(field, 3);
    for (std::size_t i = 0; i < 3; ++i) drones.push_back({.id = "uav" + std::to_string(i + 1), .home = homes[i]});
    plan = sp::plan_fleet(field, request(), drones, config.model);
  }
  sm::Mission mission() const { return sm::Mission(field, plan.sweep, drones, config); }

  /// Telemetry of a drone as the registry keeps it.
  st::VehicleStatus status(const std::string& id, st::FlightState state, const std::string& plan_id, int waypoint,
                           Eigen::Vector3d position = Eigen::Vector3d::Zero(), double battery = 90.0) const {
    st::VehicleStatus v;
    v.telemetry = {.vehicle_id = id,
                   .stamp_s = 0.0,
                   .state = state,
                   .position_m = position,
                   .velocity_mps = Eigen::Vector3d::Zero(),
                   .attitude_rad = Eigen::Vector3d::Zero(),
                   .battery_percent = battery,
                   .plan_id = plan_id,
                   .waypoint_index = waypoint,
                   .tracking_error_m = 0.0};
    return v;
  }
  /// Every panel of `lines` as seen.
  std::vector<rs::PanelSeen> seen(const std::vector<std::size_t>& lines) const {
    std::vector<rs::PanelSeen> out;
    for (const std::size_t l : lines) {
      for (const sp::RowSpan& r : plan.sweep.lines[l].rows) {
        for (int i = r.first; i <= r.last; ++i) {
          out.push_back({.panel = {static_cast<int>(r.row) + 1, i}, .first_seen_s = 1.0, .best_gsd_m_per_px = 0.02, .times_seen = 1});
        }
      }
    }
    return out;
  }
};

inline st::DispatchResult accepted(const sm::DispatchOrder& d) {
  return {.vehicle_id = d.assignment.vehicle_id,
          .plan_id = d.assignment.plan_id,
          .outcome = st::DispatchOutcome::accepted,
          .reason = {},
          .attempts = 1,
          .started = {},
          .finished = {}};
}

}  // namespace sunfleet::mission::test
