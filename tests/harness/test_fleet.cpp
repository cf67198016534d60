// The fleet as real processes: sunfleet-vehicle ×N on a random domain, the station in this
// process or as sunfleet-station. What is asserted is what the station sees over DDS.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <iostream>
#include <numeric>
#include <set>
#include <thread>

#include "fleet_fixture.hpp"

namespace {

using namespace sunfleet::station;
using sunfleet::harness::FleetFixture;
using sunfleet::harness::VehicleSpec;
using namespace std::chrono_literals;

class Fleet : public FleetFixture {};

/// Every event of the station, kept per vehicle.
class Journal {
 public:
  void take(const std::vector<FleetEvent>& events) {
    for (const auto& e : events) {
      if (e.kind == FleetEventKind::discovered || e.kind == FleetEventKind::state_changed) {
        states_[e.vehicle_id].push_back(e.state);
      }
      if (e.kind == FleetEventKind::progress && !e.progress.plan_id.empty()) {
        waypoints_[e.vehicle_id].push_back(e.progress.waypoint_index);
      }
      all_.push_back(e);
    }
  }
  const std::vector<FlightState>& states(const std::string& id) { return states_[id]; }
  const std::vector<int>& waypoints(const std::string& id) { return waypoints_[id]; }
  const std::vector<FleetEvent>& all() const { return all_; }

 private:
  std::map<std::string, std::vector<FlightState>> states_;
  std::map<std::string, std::vector<int>> waypoints_;
  std::vector<FleetEvent> all_;
};

/// Whether `expected` appears in `seen` in order (other states may come between).
bool in_order(const std::vector<FlightState>& seen, const std::vector<FlightState>& expected) {
  auto it = seen.begin();
  for (const FlightState s : expected) {
    it = std::find(it, seen.end(), s);
    if (it == seen.end()) return false;
    ++it;
  }
  return true;
}

std::string text(const std::vector<FlightState>& states) {
  std::string t;
  for (const FlightState s : states)
    t += std::string(t.empty() ? "" : " -> ") + std::string(to_string(s));
  return t;
}

Plan plan(const std::string& id, const std::vector<Eigen::Vector3d>& points, double speed_mps) {
  Plan p{.plan_id = id, .waypoints = {}};
  for (const auto& x : points) p.waypoints.push_back({.position_m = x, .speed_mps = speed_mps});
  return p;
}

Eigen::Vector3d at(const Eigen::Vector2d& home, double dx, double dy, double z) {
  return {home.x() + dx, home.y() + dy, z};
}

std::vector<std::string> ids(const std::vector<VehicleSpec>& fleet) {
  std::vector<std::string> v;
  for (const auto& s : fleet) v.push_back(s.id);
  return v;
}

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

TEST_F(Fleet, ThreeDronesFlyTheirPlansAndLand) {
  const std::vector<VehicleSpec> fleet{
      {"uav1", {0.0, 0.0}}, {"uav2", {15.0, 0.0}}, {"uav3", {30.0, 0.0}}};
  for (const auto& v : fleet) start_vehicle(v);
  ASSERT_TRUE(wait_online(ids(fleet), 30s));

  std::map<std::string, Plan> plans;
  for (std::size_t i = 0; i < fleet.size(); ++i) {
    const auto& home = fleet[i].home;
    const double z = 4.0 + static_cast<double>(i);  // a different altitude for each
    plans[fleet[i].id] =
        plan(fleet[i].id + "-sweep",
             {at(home, 0.0, 2.0, z), at(home, 0.0, 10.0, z), at(home, 5.0, 10.0, z + 1.0)}, 3.0);
    const DispatchResult r = station().dispatch(fleet[i].id, plans[fleet[i].id]);
    ASSERT_EQ(r.outcome, DispatchOutcome::accepted) << fleet[i].id << ": " << r.reason;
  }
  const auto start = Clock::now();
  ASSERT_EQ(station().command_all(CommandKind::takeoff).size(), fleet.size());

  Journal journal;
  std::set<std::string> landing, landed;
  std::map<std::string, double> mission_s;
  while (landed.size() < fleet.size() && Clock::now() - start < 120s) {
    journal.take(station().fleet().wait_events(50ms));
    for (const auto& v : station().fleet().snapshot()) {
      const std::string& id = v.telemetry.vehicle_id;
      ASSERT_EQ(v.link, Link::online) << id << ": " << v.link_reason;
      if (v.progress.complete && !landing.contains(id)) {
        station().command(id, CommandKind::land);
        landing.insert(id);
      }
      if (landing.contains(id) && v.telemetry.state == FlightState::landed &&
          !landed.contains(id)) {
        landed.insert(id);
        mission_s[id] = seconds(Clock::now() - start);
      }
    }
  }
  ASSERT_EQ(landed.size(), fleet.size()) << "landed within 120 s: " << landed.size();

  for (const auto& spec : fleet) {
    const std::string& id = spec.id;
    const Plan& p = plans[id];
    EXPECT_TRUE(in_order(journal.states(id),
                         {FlightState::idle, FlightState::taking_off, FlightState::flying_plan,
                          FlightState::holding, FlightState::landing, FlightState::landed}))
        << id << ": " << text(journal.states(id));
    // Every waypoint in turn, then the plan's length once it is flown.
    std::vector<int> expected(p.waypoints.size() + 1);
    std::iota(expected.begin(), expected.end(), 0);
    EXPECT_EQ(journal.waypoints(id), expected) << id;

    const VehicleStatus end = *station().fleet().find(id);
    EXPECT_EQ(end.telemetry.plan_id, p.plan_id);
    // Landing descends where the vehicle holds: below the plan's last waypoint, on the ground.
    const Eigen::Vector3d& last = p.waypoints.back().position_m;
    EXPECT_LT((end.telemetry.position_m.head<2>() - last.head<2>()).norm(), 0.3) << id;
    EXPECT_LT(std::abs(end.telemetry.position_m.z()), 0.1) << id;
    EXPECT_LT(end.telemetry.battery_percent, 100.0) << id << " flew on no energy";
    std::cout << id << ": " << text(journal.states(id)) << "; landed after " << mission_s[id]
              << " s wall, " << end.telemetry.stamp_s << " s sim, battery "
              << end.telemetry.battery_percent << " %\n";
    RecordProperty(id + "_mission_wall_s", std::to_string(mission_s[id]));
  }
}

TEST_F(Fleet, BadPlansAreRejectedWithTheirReasonAndNothingElseChanges) {
  const std::vector<VehicleSpec> fleet{{"uav1", {0.0, 0.0}}, {"uav2", {10.0, 0.0}}};
  for (const auto& v : fleet) start_vehicle(v);
  ASSERT_TRUE(wait_online(ids(fleet), 30s));
  const Plan good = plan("good", {{0.0, 5.0, 5.0}, {5.0, 5.0, 5.0}}, 2.0);
  ASSERT_EQ(station().dispatch("uav1", good).outcome, DispatchOutcome::accepted);
  ASSERT_TRUE(FleetFixture::wait_online({"uav1"}, 1s));
  std::this_thread::sleep_for(300ms);  // the telemetry of the accepted plan
  station().fleet().drain_events();
  const auto before = station().fleet().snapshot();

  const Plan nan = plan("nan", {{1.0, 1.0, 5.0}, {std::nan(""), 1.0, 5.0}}, 2.0);
  const DispatchResult r1 = station().dispatch("uav1", nan);
  EXPECT_EQ(r1.outcome, DispatchOutcome::rejected);
  EXPECT_NE(r1.reason.find("waypoint 1"), std::string::npos) << r1.reason;
  EXPECT_NE(r1.reason.find("NaN"), std::string::npos) << r1.reason;

  // The field's geofence ends at x = 45 m.
  const Plan outside = plan("outside", {{10.0, 5.0, 5.0}, {20.0, 5.0, 5.0}, {50.0, 5.0, 5.0}}, 2.0);
  const DispatchResult r2 = station().dispatch("uav2", outside);
  EXPECT_EQ(r2.outcome, DispatchOutcome::rejected);
  EXPECT_NE(r2.reason.find("waypoint 2"), std::string::npos) << r2.reason;
  EXPECT_NE(r2.reason.find("geofence"), std::string::npos) << r2.reason;
  std::cout << "rejected: '" << r1.reason << "', '" << r2.reason << "'\n";

  std::this_thread::sleep_for(1s);
  for (const auto& e : station().fleet().drain_events()) {
    ADD_FAILURE() << "a rejected plan changed " << e.vehicle_id << ": " << to_string(e.kind)
                  << " to " << to_string(e.state) << ", plan '" << e.progress.plan_id
                  << "' waypoint " << e.progress.waypoint_index;
  }
  for (const auto& was : before) {
    const VehicleStatus now = *station().fleet().find(was.telemetry.vehicle_id);
    EXPECT_EQ(now.telemetry.state, was.telemetry.state) << was.telemetry.vehicle_id;
    EXPECT_EQ(now.telemetry.plan_id, was.telemetry.plan_id) << was.telemetry.vehicle_id;
    EXPECT_EQ(now.telemetry.waypoint_index, was.telemetry.waypoint_index)
        << was.telemetry.vehicle_id;
    EXPECT_EQ(now.link, Link::online);
  }
  EXPECT_EQ(station().fleet().find("uav1")->telemetry.plan_id, "good");
  EXPECT_EQ(station().fleet().find("uav2")->telemetry.plan_id, "");

  // A vehicle that restarts reads the plan history of its key: it must find the plan it was
  // flying, not the one it rejected.
  kill_vehicle("uav1");
  const auto lost = [&] { return station().fleet().find("uav1")->link != Link::online; };
  auto start = Clock::now();
  while (!lost() && Clock::now() - start < 10s) std::this_thread::sleep_for(20ms);
  ASSERT_TRUE(lost()) << "the killed uav1 was never lost";
  start_vehicle(fleet[0]);
  const auto resumed = [&] {
    const auto v = station().fleet().find("uav1");
    return v->link == Link::online && v->telemetry.plan_id == "good";
  };
  start = Clock::now();
  while (!resumed() && Clock::now() - start < 20s) std::this_thread::sleep_for(20ms);
  EXPECT_TRUE(resumed()) << "restarted uav1 reports plan '" << station().fleet().find("uav1")->telemetry.plan_id
                         << "'";
}

TEST_F(Fleet, KilledVehicleIsDegradedWithinTwoLeasesAndLostAfterTheLinkLossTimeWhileTheOthersFlyOn) {
  station({.registry = {.degraded_after = 1500ms, .lost_after = 3000ms}});
  const std::vector<VehicleSpec> fleet{
      {"uav1", {0.0, 0.0}, 5.0}, {"uav2", {15.0, 0.0}, 5.0}, {"uav3", {30.0, 0.0}, 5.0}};
  for (const auto& v : fleet) start_vehicle(v);
  ASSERT_TRUE(wait_online(ids(fleet), 30s));
  for (const auto& spec : fleet) {
    const Plan p = plan(spec.id + "-long",
                        {at(spec.home, 0.0, 20.0, 5.0), at(spec.home, 5.0, 20.0, 5.0),
                         at(spec.home, 5.0, 0.0, 5.0)},
                        1.5);
    ASSERT_EQ(station().dispatch(spec.id, p).outcome, DispatchOutcome::accepted) << spec.id;
  }
  station().command_all(CommandKind::takeoff);
  const auto flying = [&] {
    const auto all = station().fleet().snapshot();
    return all.size() == fleet.size() &&
           std::all_of(all.begin(), all.end(), [](const VehicleStatus& v) {
             return v.telemetry.state == FlightState::flying_plan;
           });
  };
  const auto start = Clock::now();
  while (!flying() && Clock::now() - start < 60s) std::this_thread::sleep_for(20ms);
  ASSERT_TRUE(flying());
  station().fleet().drain_events();
  const auto before = station().fleet().snapshot();

  const auto killed = Clock::now();
  kill_vehicle("uav2");
  const auto link = [&] { return station().fleet().find("uav2")->link; };
  while (link() == Link::online && Clock::now() - killed < 5s) std::this_thread::sleep_for(5ms);
  const double degraded_s = seconds(Clock::now() - killed);
  ASSERT_EQ(link(), Link::degraded);
  const std::string reason = station().fleet().find("uav2")->link_reason;
  std::cout << "uav2 SIGKILLed: degraded after " << degraded_s * 1e3 << " ms (" << reason << ")\n";
  RecordProperty("degraded_after_ms", std::to_string(degraded_s * 1e3));
  // Whichever comes first: the writer's liveliness lease (1 s) or the registry's lateness
  // (1.5 s; Fast DDS 2.9 misses the lease of one writer among several, see RegistryConfig).
  EXPECT_LT(degraded_s, 2.0) << "2 x the 1 s telemetry lease";
  while (link() != Link::lost && Clock::now() - killed < 8s) std::this_thread::sleep_for(5ms);
  const double lost_s = seconds(Clock::now() - killed);
  ASSERT_EQ(link(), Link::lost);
  std::cout << "uav2 lost after " << lost_s * 1e3 << " ms (" << station().fleet().find("uav2")->link_reason << ")\n";
  EXPECT_GT(lost_s, 2.9) << "lost before the link-loss time";
  EXPECT_LT(lost_s, 4.5);

  // The others fly on, unaware: still online, still flying the plan, moving, and they finish.
  for (const std::string id : {"uav1", "uav3"}) {
    const VehicleStatus now = *station().fleet().find(id);
    const auto was = std::find_if(before.begin(), before.end(), [&](const VehicleStatus& v) {
      return v.telemetry.vehicle_id == id;
    });
    EXPECT_EQ(now.link, Link::online) << id;
    EXPECT_EQ(now.telemetry.state, FlightState::flying_plan) << id;
    EXPECT_GT(now.samples, was->samples) << id;
    EXPECT_GT((now.telemetry.position_m - was->telemetry.position_m).norm(), 0.5) << id;
  }
  const auto done = [&] {
    return station().fleet().find("uav1")->progress.complete &&
           station().fleet().find("uav3")->progress.complete;
  };
  while (!done() && Clock::now() - killed < 90s) std::this_thread::sleep_for(50ms);
  EXPECT_TRUE(done()) << "uav1 and uav3 did not finish their plans";
  for (const auto& e : station().fleet().drain_events()) {
    if (e.vehicle_id != "uav2") {
      EXPECT_NE(e.kind, FleetEventKind::lost) << e.vehicle_id << ": " << e.reason;
      EXPECT_NE(e.kind, FleetEventKind::degraded) << e.vehicle_id << ": " << e.reason;
    }
  }
}

TEST_F(Fleet, VehicleStartedAfterThePlanWasPublishedStillReceivesIt) {
  // Nobody answers yet: one short attempt, which leaves the plan in the writer's history.
  station({.dispatch = {.ack_timeout = 300ms, .attempts = 1}});
  const Plan p = plan("for-latecomer", {{3.0, 3.0, 5.0}, {3.0, 9.0, 5.0}}, 2.0);
  ASSERT_EQ(station().dispatch("uav4", p).outcome, DispatchOutcome::timed_out);

  start_vehicle({"uav4", {3.0, 0.0}});
  ASSERT_TRUE(wait_online({"uav4"}, 30s));
  const auto has_plan = [&] {
    return station().fleet().find("uav4")->telemetry.plan_id == p.plan_id;
  };
  const auto start = Clock::now();
  while (!has_plan() && Clock::now() - start < 10s) std::this_thread::sleep_for(20ms);
  EXPECT_TRUE(has_plan()) << "uav4 reports plan '"
                          << station().fleet().find("uav4")->telemetry.plan_id << "'";
  EXPECT_EQ(station().fleet().find("uav4")->telemetry.waypoint_index, 0);
  std::cout << "late vehicle reported the plan " << seconds(Clock::now() - start) * 1e3
            << " ms after it was first seen\n";
}

TEST_F(Fleet, StatusCliListsTheRunningVehicles) {
  const std::vector<VehicleSpec> fleet{{"uav1", {0.0, 0.0}}, {"uav2", {5.0, 7.5}}};
  for (const auto& v : fleet) start_vehicle(v);
  ASSERT_TRUE(wait_online(ids(fleet), 30s));

  const auto run = run_station_cli({"status", "--json", "--wait", "3"}, 30s);
  ASSERT_TRUE(run.status.success()) << run.status.describe() << "\n" << run.output;
  std::map<std::string, nlohmann::json> listed;
  for (const auto& j : run.json) {
    if (j.at("type") == "vehicle") listed[j.at("vehicle").get<std::string>()] = j;
  }
  ASSERT_EQ(listed.size(), fleet.size()) << run.output;
  for (const auto& spec : fleet) {
    const auto& j = listed.at(spec.id);
    EXPECT_EQ(j.at("state"), "idle");
    EXPECT_EQ(j.at("link"), "online");
    EXPECT_EQ(j.at("battery_percent").get<double>(), 100.0);
    // On the ground at its home.
    const auto position = j.at("position_m").get<std::vector<double>>();
    EXPECT_NEAR(position.at(0), spec.home.x(), 1e-6) << spec.id;
    EXPECT_NEAR(position.at(1), spec.home.y(), 1e-6) << spec.id;
    EXPECT_NEAR(position.at(2), 0.0, 1e-6) << spec.id;
    EXPECT_LT(j.at("last_seen_age_s").get<double>(), 1.0) << spec.id;
  }
}

TEST_F(Fleet, FlyCliFliesAWaypointFileToTheGround) {
  start_vehicle({"uav1", {2.0, 0.0}});
  ASSERT_TRUE(wait_online({"uav1"}, 30s));
  const auto data = std::filesystem::path(SUNFLEET_TEST_DATA_DIR);

  const auto rejected = run_station_cli(
      {"fly", "--plan", (data / "plan_cli_outside.json").string(), "--vehicle", "uav1", "--json"},
      30s);
  EXPECT_EQ(rejected.status,
            (sunfleet::process::ExitStatus{sunfleet::process::ExitStatus::Kind::exited, 4}))
      << rejected.output;
  ASSERT_FALSE(rejected.json.empty()) << rejected.output;
  EXPECT_EQ(rejected.json.back().at("outcome"), "rejected");
  EXPECT_NE(rejected.json.back().at("detail").get<std::string>().find("geofence"),
            std::string::npos)
      << rejected.output;

  const auto start = Clock::now();
  const auto run = run_station_cli(
      {"fly", "--plan", (data / "plan_cli_sweep.json").string(), "--vehicle", "uav1", "--takeoff",
       "--then", "land", "--wait-landed", "--json", "--timeout", "120"},
      150s);
  ASSERT_TRUE(run.status.success()) << run.status.describe() << "\n" << run.output;
  std::vector<FlightState> states;
  std::string dispatch_outcome;
  for (const auto& j : run.json) {
    if (j.at("type") == "dispatch") dispatch_outcome = j.at("outcome");
    if (j.at("type") == "event" && j.at("vehicle") == "uav1" && j.at("event") == "state_changed") {
      const std::string name = j.at("state");
      for (const FlightState s :
           {FlightState::taking_off, FlightState::flying_plan, FlightState::holding,
            FlightState::landing, FlightState::landed}) {
        if (name == to_string(s)) states.push_back(s);
      }
    }
  }
  EXPECT_EQ(dispatch_outcome, "accepted");
  EXPECT_TRUE(in_order(states, {FlightState::taking_off, FlightState::flying_plan,
                                FlightState::holding, FlightState::landing, FlightState::landed}))
      << text(states);
  EXPECT_EQ(run.json.back().at("type"), "result");
  EXPECT_EQ(run.json.back().at("outcome"), "done");
  // The in-process station saw the same flight end on the ground below the last waypoint.
  const VehicleStatus end = *station().fleet().find("uav1");
  EXPECT_EQ(end.telemetry.state, FlightState::landed);
  EXPECT_NEAR(end.telemetry.position_m.x(), 8.0, 0.3);
  EXPECT_NEAR(end.telemetry.position_m.y(), 12.0, 0.3);
  std::cout << "sunfleet-station fly: " << text(states) << " in " << seconds(Clock::now() - start)
            << " s\n";
}

// A fresh `fly` station may hear one twin before it has discovered the other: it must not dispatch
// until every telemetry writer it matched has spoken.
TEST_F(Fleet, TwoVehiclesUnderOneIdAreReportedAndNeitherIsCommanded) {
  start_vehicle({"uav1", {2.0, 0.0}});
  ASSERT_TRUE(wait_online({"uav1"}, 30s));
  // A second drone started by mistake under the same id, somewhere else.
  const auto twin_log = dir() / "uav1-twin.log";
  sunfleet::process::Child twin(sunfleet::process::sibling_program("sunfleet-vehicle"),
                                {.args = {"--id", "uav1", "--domain", std::to_string(domain()), "--field",
                                          field_file().string(), "--home", "20,10", "--speed", "8"},
                                 .env = {},
                                 .log_file = twin_log});
  const auto status = run_station_cli({"status", "--json", "--wait", "3"}, 30s);
  EXPECT_EQ(status.status, (sunfleet::process::ExitStatus{sunfleet::process::ExitStatus::Kind::exited, 11}))
      << status.output;
  std::size_t listed = 0;
  for (const auto& j : status.json) {
    if (j.at("type") != "vehicle") continue;
    ++listed;
    EXPECT_EQ(j.at("duplicate"), true) << j.dump();
  }
  EXPECT_EQ(listed, 1u) << status.output;
  EXPECT_NE(status.output.find("two live vehicles publish telemetry as uav1"), std::string::npos) << status.output;

  const auto data = std::filesystem::path(SUNFLEET_TEST_DATA_DIR);
  const auto fly = run_station_cli(
      {"fly", "--plan", (data / "plan_cli_sweep.json").string(), "--vehicle", "uav1", "--takeoff", "--json"}, 30s);
  EXPECT_EQ(fly.status, (sunfleet::process::ExitStatus{sunfleet::process::ExitStatus::Kind::exited, 11}))
      << fly.output;
  EXPECT_TRUE(twin.terminate(10s).success());
  std::ifstream in(twin_log);
  const std::string twin_text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  EXPECT_EQ(twin_text.find("accepted"), std::string::npos) << "the twin was commanded:\n" << twin_text;
  EXPECT_EQ(twin_text.find("command"), std::string::npos) << "the twin was commanded:\n" << twin_text;
}

}  // namespace
