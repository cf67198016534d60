// The mission state against the real planner and a real station database: who flies which
// lines, what a lost or leaving drone leaves and where it goes, coverage from the panels seen,
// and a restart from what the store kept.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <numbers>
#include <numeric>
#include <set>

#include <sunfleet/field/generate.hpp>
#include <sunfleet/mission/mission.hpp>
#include <sunfleet/planner/fleet.hpp>
#include <sunfleet/report_store/report_store.hpp>

#include "mission_fixture.hpp"

namespace {

namespace sm = sunfleet::mission;
namespace sp = sunfleet::planner;
namespace sf = sunfleet::field;
namespace st = sunfleet::station;
namespace rs = sunfleet::report_store;
using namespace std::chrono_literals;
using sunfleet::mission::test::accepted;
using sunfleet::mission::test::Fixture;

const sm::Assignment& of(const std::vector<sm::Assignment>& all, const std::string& id) {
  for (const auto& a : all) {
    if (a.vehicle_id == id) return a;
  }
  throw std::runtime_error("no assignment of " + id);
}

}  // namespace

TEST(Mission, StartHandsEachDroneItsShareAndFollowsItToTheLanding) {
  Fixture f;
  ASSERT_GE(f.plan.sweep.lines.size(), 3u) << "the field must give each drone a line";
  sm::Mission m = f.mission();
  const sm::Actions start = m.start(f.plan.drones);
  ASSERT_EQ(start.dispatches.size(), 3u);
  std::set<std::size_t> lines;
  for (const auto& d : start.dispatches) {
    EXPECT_EQ(d.assignment.plan_id, sm::plan_id("m1", d.assignment.vehicle_id, 1));
    const st::Plan p = sm::to_plan(d.assignment);
    EXPECT_EQ(p.waypoints.size(), d.assignment.sorties.front().waypoints.size());
    for (const auto l : d.assignment.sorties.front().lines) EXPECT_TRUE(lines.insert(l).second) << "line " << l << " twice";
  }
  EXPECT_EQ(lines.size(), f.plan.sweep.lines.size());
  const std::vector<std::string> owners = m.owners();
  for (const auto& d : start.dispatches) {
    for (const auto l : d.assignment.sorties.front().lines) EXPECT_EQ(owners[l], d.assignment.vehicle_id);
  }

  for (const auto& d : start.dispatches) m.dispatched(accepted(d), f.t0);
  std::vector<st::VehicleStatus> fleet;
  for (const auto& d : start.dispatches) {
    fleet.push_back(f.status(d.assignment.vehicle_id, st::FlightState::idle, d.assignment.plan_id, 0));
  }
  sm::Actions a = m.update(fleet, f.t0);
  ASSERT_EQ(a.commands.size(), 3u);
  for (const auto& c : a.commands) EXPECT_EQ(c.kind, st::CommandKind::takeoff);
  EXPECT_TRUE(a.dispatches.empty());

  // uav1 flies half its waypoints: the lines behind it are flown, not yet covered.
  const sm::Assignment first = of(m.assignments(), "uav1");
  const auto& wps = first.sorties.front().waypoints;
  fleet[0] = f.status("uav1", st::FlightState::flying_plan, first.plan_id, static_cast<int>(wps.size()));
  for (std::size_t i = 1; i < 3; ++i) fleet[i].telemetry.state = st::FlightState::flying_plan;
  m.panels_seen(f.seen(first.sorties.front().lines));
  a = m.update(fleet, f.t0 + 1s);
  ASSERT_EQ(a.commands.size(), 1u) << "the sortie's end asks for a landing";
  EXPECT_EQ(a.commands[0].vehicle_id, "uav1");
  EXPECT_EQ(a.commands[0].kind, st::CommandKind::land);
  EXPECT_TRUE(a.reassignments.empty());
  sm::Progress p = m.progress(fleet);
  EXPECT_EQ(p.lines_done, first.sorties.front().lines.size());
  EXPECT_LT(p.fraction(), 1.0);
  EXPECT_GT(p.time_left_s, 0.0);

  fleet[0].telemetry.state = st::FlightState::landed;
  a = m.update(fleet, f.t0 + 2s);
  EXPECT_TRUE(a.empty());
  EXPECT_EQ(m.progress(fleet).drones[0].stage, sm::DroneStage::done);
  EXPECT_FALSE(m.finished());

  // The others finish; everything seen: the mission is done once they landed.
  std::vector<std::size_t> all(f.plan.sweep.lines.size());
  std::iota(all.begin(), all.end(), 0);
  m.panels_seen(f.seen(all));
  for (std::size_t i = 1; i < 3; ++i) {
    const sm::Assignment as = of(m.assignments(), fleet[i].telemetry.vehicle_id);  // a copy: assignments() is a temporary
    fleet[i].telemetry.waypoint_index = static_cast<int>(as.sorties.front().waypoints.size());
  }
  a = m.update(fleet, f.t0 + 3s);
  EXPECT_EQ(a.commands.size(), 2u);
  EXPECT_FALSE(m.finished());
  for (std::size_t i = 1; i < 3; ++i) fleet[i].telemetry.state = st::FlightState::landed;
  m.update(fleet, f.t0 + 4s);
  EXPECT_TRUE(m.complete());
  EXPECT_TRUE(m.finished());
  EXPECT_EQ(m.progress(fleet).fraction(), 1.0);
}

TEST(Mission, ADroneRestartedOnItsPadWithItsPlanUnfinishedIsToldToTakeOffAgain) {
  Fixture f;
  sm::Mission m = f.mission();
  const sm::Actions start = m.start(f.plan.drones);
  for (const auto& d : start.dispatches) m.dispatched(accepted(d), f.t0);
  std::vector<st::VehicleStatus> fleet;
  for (const auto& d : start.dispatches) {
    fleet.push_back(f.status(d.assignment.vehicle_id, st::FlightState::flying_plan, d.assignment.plan_id, 1));
  }
  m.update(fleet, f.t0);
  // uav1 is killed and started again within the link-loss time: on its pad, it took its plan up
  // from the plan topic at the first waypoint.
  fleet[0].telemetry.state = st::FlightState::idle;
  fleet[0].telemetry.waypoint_index = 0;
  sm::Actions a = m.update(fleet, f.t0 + 1s);
  ASSERT_EQ(a.notes.size(), 1u);
  EXPECT_NE(a.notes[0].find("uav1 holds " + fleet[0].telemetry.plan_id + " on the ground"), std::string::npos)
      << a.notes[0];
  EXPECT_TRUE(a.reassignments.empty()) << "its lines stay its own";
  a = m.update(fleet, f.t0 + 1200ms);
  ASSERT_EQ(a.commands.size(), 1u);
  EXPECT_EQ(a.commands[0].vehicle_id, "uav1");
  EXPECT_EQ(a.commands[0].kind, st::CommandKind::takeoff);
  fleet[0].telemetry.state = st::FlightState::flying_plan;
  fleet[0].telemetry.waypoint_index = 1;
  EXPECT_TRUE(m.update(fleet, f.t0 + 2s).commands.empty()) << "flying again: nothing more to tell it";

  // Told to land after its sortie, it is killed and started again on its pad: idle, not landed,
  // and down all the same.
  const sm::Assignment mine = of(m.assignments(), "uav1");
  fleet[0].telemetry.waypoint_index = static_cast<int>(mine.sorties.front().waypoints.size());
  a = m.update(fleet, f.t0 + 3s);
  ASSERT_EQ(a.commands.size(), 1u);
  EXPECT_EQ(a.commands[0].kind, st::CommandKind::land);
  fleet[0].telemetry.state = st::FlightState::idle;
  fleet[0].telemetry.waypoint_index = 0;
  m.update(fleet, f.t0 + 4s);
  EXPECT_EQ(m.progress(fleet).drones[0].stage, sm::DroneStage::done);
}

TEST(Mission, ALostDronesUncoveredLinesGoToTheOthersFromWhereTheyAre) {
  Fixture f;
  sm::Mission m = f.mission();
  const sm::Actions start = m.start(f.plan.drones);
  for (const auto& d : start.dispatches) m.dispatched(accepted(d), f.t0);
  std::vector<st::VehicleStatus> fleet;
  for (const auto& d : start.dispatches) {
    const auto& wps = d.assignment.sorties.front().waypoints;
    fleet.push_back(f.status(d.assignment.vehicle_id, st::FlightState::flying_plan, d.assignment.plan_id, 1,
                             wps.front().position));
  }
  m.update(fleet, f.t0);

  // uav2 flew its first line (seen), then its link went.
  const sm::Assignment lost = of(m.assignments(), "uav2");
  const auto& lost_lines = lost.sorties.front().lines;
  ASSERT_GE(lost_lines.size(), 2u);
  const std::vector<std::size_t> flown{lost_lines.front()};
  m.panels_seen(f.seen(flown));
  fleet[1].link = st::Link::lost;
  fleet[1].link_reason = "telemetry stale";
  const st::TimePoint noticed = f.t0 + 5s;
  const sm::Actions a = m.update(fleet, noticed);

  ASSERT_EQ(a.reassignments.size(), 1u);
  const sm::Reassignment& r = a.reassignments.front();
  EXPECT_NE(r.trigger.find("uav2 lost (telemetry stale)"), std::string::npos) << r.trigger;
  std::set<std::size_t> moved_from_uav2;
  for (const sm::Move& mv : r.moves) {
    EXPECT_NE(mv.to, "uav2");
    if (mv.from == "uav2") moved_from_uav2.insert(mv.line);
  }
  const std::set<std::size_t> expected(lost_lines.begin() + 1, lost_lines.end());
  EXPECT_EQ(moved_from_uav2, expected) << "the lines it had not covered, and only those";
  const std::string text = r.describe(f.plan.sweep);
  EXPECT_NE(text.find("from uav2 to uav"), std::string::npos) << text;

  // Both others get a new plan starting where they are, with no takeoff.
  ASSERT_EQ(a.dispatches.size(), 2u);
  std::set<std::size_t> replanned;
  for (const auto& d : a.dispatches) {
    EXPECT_EQ(d.assignment.version, 2);
    EXPECT_EQ(d.assignment.issue, 1);
    EXPECT_NE(d.assignment.vehicle_id, "uav2");
    for (const auto l : d.assignment.sorties.front().lines) replanned.insert(l);
  }
  for (const auto l : expected) EXPECT_TRUE(replanned.contains(l)) << "line " << l << " not re-planned";
  EXPECT_FALSE(replanned.contains(flown.front())) << "a covered line is not flown again";
  const std::vector<std::string> owners = m.owners();
  for (const auto l : expected) EXPECT_TRUE(owners[l] == "uav1" || owners[l] == "uav3") << "line " << l;

  // The lost drone's stage and no second re-plan while the answers are awaited.
  EXPECT_EQ(m.progress(fleet).drones[1].stage, sm::DroneStage::lost);
  EXPECT_TRUE(m.update(fleet, noticed + 100ms).dispatches.empty());
  for (const auto& d : a.dispatches) m.dispatched(accepted(d), noticed + 200ms);
  for (auto& v : fleet) {
    if (v.telemetry.vehicle_id != "uav2") v.telemetry.plan_id = of(m.assignments(), v.telemetry.vehicle_id).plan_id;
  }
  const sm::Actions after = m.update(fleet, noticed + 300ms);
  EXPECT_TRUE(after.dispatches.empty());
  EXPECT_TRUE(after.reassignments.empty());
}

TEST(Mission, ADroneLeavingOnLowBatteryOrRefusingItsPlanGivesItsLinesUp) {
  Fixture f;
  sm::Mission m = f.mission();
  const sm::Actions start = m.start(f.plan.drones);
  // uav3 refuses its plan; uav1 and uav2 take theirs and fly.
  for (const auto& d : start.dispatches) {
    st::DispatchResult r = accepted(d);
    if (d.assignment.vehicle_id == "uav3") {
      r.outcome = st::DispatchOutcome::rejected;
      r.reason = "waypoint 4: outside the geofence";
    }
    m.dispatched(r, f.t0);
  }
  std::vector<st::VehicleStatus> fleet;
  for (const auto& d : start.dispatches) {
    fleet.push_back(f.status(d.assignment.vehicle_id, st::FlightState::flying_plan, d.assignment.plan_id, 1,
                             d.assignment.sorties.front().waypoints.front().position));
  }
  fleet[2].telemetry.state = st::FlightState::idle;
  fleet[2].telemetry.plan_id.clear();
  sm::Actions a = m.update(fleet, f.t0);
  ASSERT_EQ(a.reassignments.size(), 1u);
  EXPECT_NE(a.reassignments[0].trigger.find("uav3 left (rejected plan m1/uav3/v1: waypoint 4"), std::string::npos)
      << a.reassignments[0].trigger;
  for (const auto& d : a.dispatches) EXPECT_NE(d.assignment.vehicle_id, "uav3") << "it refused: not asked again";

  for (const auto& d : a.dispatches) m.dispatched(accepted(d), f.t0 + 1s);
  for (auto& v : fleet) {
    if (v.telemetry.vehicle_id != "uav3") v.telemetry.plan_id = of(m.assignments(), v.telemetry.vehicle_id).plan_id;
  }
  m.update(fleet, f.t0 + 1s);
  // uav1 turns home on its own below the low-battery threshold: its lines go to uav2.
  fleet[0].telemetry.battery_percent = 24.0;
  fleet[0].telemetry.state = st::FlightState::returning_home;
  a = m.update(fleet, f.t0 + 2s);
  ASSERT_EQ(a.reassignments.size(), 1u);
  EXPECT_NE(a.reassignments[0].trigger.find("uav1 left (battery low"), std::string::npos) << a.reassignments[0].trigger;
  ASSERT_EQ(a.dispatches.size(), 1u) << "uav3 refused and uav1 is low: only uav2 is left";
  EXPECT_EQ(a.dispatches[0].assignment.vehicle_id, "uav2");
  const std::vector<std::string> owners = m.owners();
  for (std::size_t l = 0; l < owners.size(); ++l) EXPECT_EQ(owners[l], "uav2") << "line " << l;
}

TEST(Mission, ADroneThatIsHeardButSlowToAnswerItsPlanIsAskedAgainAndLeavesOnlyAfterThreeRounds) {
  Fixture f;
  sm::Mission m = f.mission();
  const sm::Actions start = m.start(f.plan.drones);
  std::vector<st::VehicleStatus> fleet;
  for (const auto& d : start.dispatches) {
    fleet.push_back(f.status(d.assignment.vehicle_id, st::FlightState::idle, "", -1,
                             d.assignment.sorties.front().waypoints.front().position));
  }
  std::string plan = of(m.assignments(), "uav3").plan_id;
  for (const auto& d : start.dispatches) {
    if (d.assignment.vehicle_id != "uav3") m.dispatched(accepted(d), f.t0);
  }
  auto t = f.t0;
  for (int round = 1; round <= 3; ++round) {
    st::DispatchResult late = accepted({.assignment = of(m.assignments(), "uav3"), .saved = false});
    late.plan_id = plan;
    late.outcome = st::DispatchOutcome::timed_out;
    m.dispatched(late, t);
    t += 10s;  // past the settle time, so the re-plan is due
    const sm::Actions a = m.update(fleet, t);
    ASSERT_EQ(a.reassignments.size(), 1u) << "round " << round;
    const std::string& trigger = a.reassignments[0].trigger;
    bool asked_again = false;
    for (const auto& d : a.dispatches) {
      if (d.assignment.vehicle_id != "uav3") {
        m.dispatched(accepted(d), t);
        continue;
      }
      asked_again = true;
      plan = d.assignment.plan_id;
    }
    if (round < 3) {
      EXPECT_NE(trigger.find("uav3 lost (did not answer plan"), std::string::npos) << trigger;
      EXPECT_NE(trigger.find("round " + std::to_string(round) + " of 3"), std::string::npos) << trigger;
      EXPECT_TRUE(asked_again) << "round " << round << ": heard on its pad, it takes work again";
    } else {
      EXPECT_NE(trigger.find("uav3 left (did not answer plan"), std::string::npos) << trigger;
      EXPECT_FALSE(asked_again) << "three rounds unanswered: it is not asked again";
    }
  }
  for (const std::string& owner : m.owners()) EXPECT_NE(owner, "uav3");
}

TEST(Mission, AFlownLineWithPanelsMissingIsFlownAgainOnceItsFramesHadTimeToArrive) {
  Fixture f;
  f.config.max_attempts = 2;
  sm::Mission m = f.mission();
  const sm::Actions start = m.start(f.plan.drones);
  for (const auto& d : start.dispatches) m.dispatched(accepted(d), f.t0);
  std::vector<st::VehicleStatus> fleet;
  for (const auto& d : start.dispatches) {
    fleet.push_back(f.status(d.assignment.vehicle_id, st::FlightState::flying_plan, d.assignment.plan_id,
                             static_cast<int>(d.assignment.sorties.front().waypoints.size())));
  }
  std::vector<std::size_t> all(f.plan.sweep.lines.size());
  std::iota(all.begin(), all.end(), 0);
  std::vector<rs::PanelSeen> seen = f.seen(all);
  const rs::PanelSeen missed = seen.back();
  seen.pop_back();
  m.panels_seen(seen);
  m.update(fleet, f.t0);  // every sortie flown: land
  for (auto& v : fleet) v.telemetry.state = st::FlightState::landed;
  EXPECT_TRUE(m.update(fleet, f.t0 + 1s).dispatches.empty()) << "the frames may still be on their way";
  const sm::Actions again = m.update(fleet, f.t0 + f.config.settle + 1s);
  ASSERT_EQ(again.reassignments.size(), 1u);
  EXPECT_EQ(again.reassignments[0].trigger, "lines flown with panels still missing");
  ASSERT_EQ(again.dispatches.size(), 1u) << "one drone flies the one line again";
  const auto& lines = again.dispatches[0].assignment.sorties.front().lines;
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(m.missing(lines[0]), std::vector<sf::PanelId>{missed.panel});

  // Flown a second time, still missing: given up, the mission ends incomplete.
  const sm::DispatchOrder& d = again.dispatches[0];
  m.dispatched(accepted(d), f.t0 + 10s);
  for (auto& v : fleet) {
    if (v.telemetry.vehicle_id == d.assignment.vehicle_id) {
      v.telemetry.plan_id = d.assignment.plan_id;
      v.telemetry.state = st::FlightState::flying_plan;
      v.telemetry.waypoint_index = static_cast<int>(d.assignment.sorties.front().waypoints.size());
    }
  }
  m.update(fleet, f.t0 + 11s);
  for (auto& v : fleet) v.telemetry.state = st::FlightState::landed;
  m.update(fleet, f.t0 + 12s);
  const sm::Actions end = m.update(fleet, f.t0 + 20s);
  EXPECT_TRUE(end.dispatches.empty());
  EXPECT_TRUE(m.finished());
  EXPECT_FALSE(m.complete());
}

TEST(Mission, APanelHoldingAnUnreportedSightingCountsAsSeenOnlyOnceEnoughFramesCoveredIt) {
  Fixture f;
  sm::Mission m = f.mission();
  std::vector<std::size_t> all(f.plan.sweep.lines.size());
  std::iota(all.begin(), all.end(), 0);
  std::vector<rs::PanelSeen> seen = f.seen(all);  // each covered by one frame
  const sf::PanelId doubtful = seen.front().panel;
  const rs::PendingSighting pending{.report_id = "m/" + sf::to_string(doubtful) + "/BIRD/1",
                                    .mission_id = f.config.mission_id,
                                    .anomaly_class = sf::AnomalyClass::bird,
                                    .panel = doubtful,
                                    .vehicle_id = "uav1",
                                    .frame_seq = 1,
                                    .stamp_s = 1.0,
                                    .extent_m = 0.1,
                                    .confidence = 0.5};
  m.panels_seen(seen, std::span(&pending, 1));
  EXPECT_FALSE(m.complete()) << "one frame, one sighting: the anomaly is undecided";
  for (auto& p : seen) p.times_seen = f.config.min_observations;
  m.panels_seen(seen, std::span(&pending, 1));
  EXPECT_TRUE(m.complete()) << "enough frames and the sighting still alone: a stray detection";
}

TEST(Mission, PausedItSendsNoPlanUntilResumed) {
  Fixture f;
  sm::Mission m = f.mission();
  const sm::Actions start = m.start(f.plan.drones);
  for (const auto& d : start.dispatches) m.dispatched(accepted(d), f.t0);
  std::vector<st::VehicleStatus> fleet;
  for (const auto& d : start.dispatches) {
    fleet.push_back(f.status(d.assignment.vehicle_id, st::FlightState::flying_plan, d.assignment.plan_id, 1,
                             d.assignment.sorties.front().waypoints.front().position));
  }
  m.update(fleet, f.t0);
  m.pause();
  for (auto& v : fleet) v.telemetry.state = st::FlightState::holding;
  fleet[0].link = st::Link::lost;
  const sm::Actions paused = m.update(fleet, f.t0 + 1s);
  EXPECT_TRUE(paused.dispatches.empty());
  EXPECT_TRUE(paused.commands.empty()) << "held drones are not resumed while the mission is paused";
  m.resume();
  const sm::Actions resumed = m.update(fleet, f.t0 + 2s);
  ASSERT_EQ(resumed.reassignments.size(), 1u);
  EXPECT_EQ(resumed.reassignments[0].noticed, f.t0 + 1s) << "noticed when it was lost, sent when resumed";
  EXPECT_EQ(resumed.dispatches.size(), 2u);
}

TEST(Mission, ARestartedStationTakesItsPlansBackFromTheStoreAndSendsOnlyWhatTheVehiclesLack) {
  Fixture f;
  const std::filesystem::path file =
      std::filesystem::path(SUNFLEET_ARTIFACT_DIR) / "mission" / "restart.db";
  std::filesystem::create_directories(file.parent_path());
  std::filesystem::remove(file);
  std::vector<sm::Assignment> before;
  {
    rs::ReportStore store(file);
    store.record_mission({.id = "m1", .name = "m1", .field_name = f.field.name});
    sm::Mission m = f.mission();
    const sm::Actions start = m.start(f.plan.drones);
    for (const auto& d : start.dispatches) {
      store.save_plan({.mission_id = "m1", .vehicle_id = d.assignment.vehicle_id, .version = d.assignment.version,
                       .plan = sm::write_assignment(d.assignment)});
      m.dispatched(accepted(d), f.t0);
    }
    std::vector<st::VehicleStatus> fleet;
    for (const auto& d : start.dispatches) {
      fleet.push_back(f.status(d.assignment.vehicle_id, st::FlightState::flying_plan, d.assignment.plan_id, 1,
                               d.assignment.sorties.front().waypoints.front().position));
    }
    m.update(fleet, f.t0);
    fleet[1].link = st::Link::lost;  // uav2 lost: a re-plan, version 2 of the others
    const sm::Actions a = m.update(fleet, f.t0 + 1s);
    ASSERT_EQ(a.dispatches.size(), 2u);
    for (const auto& d : a.dispatches) {
      store.save_plan({.mission_id = "m1", .vehicle_id = d.assignment.vehicle_id, .version = d.assignment.version,
                       .plan = sm::write_assignment(d.assignment)});
    }
    before = m.assignments();
  }

  const rs::ReportStore store(file, rs::OpenMode::read_only);
  const std::vector<rs::VehiclePlan> stored = store.latest_plans("m1");
  ASSERT_EQ(stored.size(), 3u);
  sm::Mission m = f.mission();
  m.restore(stored);
  const std::vector<sm::Assignment> after = m.assignments();
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t i = 0; i < after.size(); ++i) {
    EXPECT_EQ(after[i].plan_id, before[i].plan_id);
    EXPECT_EQ(after[i].version, before[i].version);
    EXPECT_EQ(after[i].issue, before[i].issue);
    ASSERT_EQ(after[i].sorties.size(), before[i].sorties.size());
    EXPECT_EQ(after[i].sorties[0].lines, before[i].sorties[0].lines);
    ASSERT_EQ(after[i].sorties[0].waypoints.size(), before[i].sorties[0].waypoints.size());
    for (std::size_t k = 0; k < after[i].sorties[0].waypoints.size(); ++k) {
      EXPECT_EQ(after[i].sorties[0].waypoints[k].position, before[i].sorties[0].waypoints[k].position);
      EXPECT_EQ(after[i].sorties[0].waypoints[k].line, before[i].sorties[0].waypoints[k].line);
    }
  }
  // The later re-plan wins over the lost drone's older plan: uav2 holds nothing.
  for (const std::string& owner : m.owners()) EXPECT_NE(owner, "uav2");

  // uav1 flies its plan: left alone. uav3 came back without it (restarted): sent again, not saved
  // again. uav2 is still gone: nothing of it to hand out.
  std::vector<st::VehicleStatus> fleet{
      f.status("uav1", st::FlightState::flying_plan, of(after, "uav1").plan_id, 2,
               of(after, "uav1").sorties[0].waypoints[1].position),
      f.status("uav3", st::FlightState::idle, "", -1)};
  const sm::Actions a = m.update(fleet, f.t0 + 10s);
  ASSERT_EQ(a.dispatches.size(), 1u);
  EXPECT_EQ(a.dispatches[0].assignment.vehicle_id, "uav3");
  EXPECT_EQ(a.dispatches[0].assignment.plan_id, of(after, "uav3").plan_id);
  EXPECT_TRUE(a.dispatches[0].saved);
  EXPECT_TRUE(a.reassignments.empty());
  EXPECT_TRUE(a.commands.empty());

  // A record that is not an assignment is named.
  rs::VehiclePlan broken = stored.front();
  broken.plan.erase("sorties");
  sm::Mission fresh = f.mission();
  try {
    fresh.restore(std::vector{broken});
    FAIL() << "a broken record was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stored plan of " + broken.vehicle_id + " in mission m1"), std::string::npos)
        << e.what();
  }
}

namespace {

/// A started mission with every drone flying waypoint 1 of its plan.
struct Flying {
  Fixture f;
  sm::Mission m = f.mission();
  std::vector<st::VehicleStatus> fleet;

  Flying() {
    const sm::Actions start = m.start(f.plan.drones);
    for (const auto& d : start.dispatches) {
      m.dispatched(accepted(d), f.t0);
      fleet.push_back(f.status(d.assignment.vehicle_id, st::FlightState::flying_plan, d.assignment.plan_id, 1,
                               d.assignment.sorties.front().waypoints.front().position));
    }
    m.update(fleet, f.t0);
  }
};

}  // namespace

TEST(Mission, ADegradedDroneKeepsItsLinesAndNothingIsReplanned) {
  Flying s;
  const std::vector<std::string> owners = s.m.owners();
  s.fleet[1].link = st::Link::degraded;
  s.fleet[1].link_reason = "telemetry late: none for 4000 ms";
  for (int i = 1; i <= 20; ++i) {
    const sm::Actions a = s.m.update(s.fleet, s.f.t0 + i * 500ms);
    EXPECT_TRUE(a.reassignments.empty()) << "late is not lost";
    EXPECT_TRUE(a.dispatches.empty());
    EXPECT_TRUE(a.commands.empty()) << "nothing is decided on stale telemetry";
  }
  EXPECT_EQ(s.m.owners(), owners);
  EXPECT_EQ(s.m.progress(s.fleet).drones[1].stage, sm::DroneStage::flying);
  s.fleet[1].link = st::Link::online;
  EXPECT_TRUE(s.m.update(s.fleet, s.f.t0 + 11s).reassignments.empty());
  EXPECT_EQ(s.m.owners(), owners);
}

TEST(Mission, ALostDroneThatComesBackIsPausedAndSentHomeWhenItsLinesWentToOthers) {
  Flying s;
  const sm::Assignment old = of(s.m.assignments(), "uav2");
  s.fleet[1].link = st::Link::lost;
  s.fleet[1].link_reason = "not heard for 10001 ms";
  const sm::Actions a = s.m.update(s.fleet, s.f.t0 + 10s);
  ASSERT_EQ(a.reassignments.size(), 1u);
  for (const auto& d : a.dispatches) {
    s.m.dispatched(accepted(d), s.f.t0 + 10s);
    for (auto& v : s.fleet) {
      if (v.telemetry.vehicle_id == d.assignment.vehicle_id) v.telemetry.plan_id = d.assignment.plan_id;
    }
  }
  s.m.update(s.fleet, s.f.t0 + 10s + 200ms);

  // uav2 was only frozen: it is heard again, still on its old plan, which flies lines now others'.
  s.fleet[1].link = st::Link::online;
  s.fleet[1].link_reason.clear();
  s.fleet[1].telemetry.position_m = {old.sorties[0].waypoints[1].position};
  const sm::Actions back = s.m.update(s.fleet, s.f.t0 + 12s);
  ASSERT_EQ(back.commands.size(), 1u);
  EXPECT_EQ(back.commands[0].vehicle_id, "uav2");
  EXPECT_EQ(back.commands[0].kind, st::CommandKind::pause) << "its old plan must not fly on";
  bool noted = false;
  for (const auto& n : back.notes) noted = noted || n.find("uav2 is back") != std::string::npos;
  EXPECT_TRUE(noted);
  ASSERT_EQ(back.dispatches.size(), 1u) << "told what to do: home, there is nothing left for it";
  const sm::Assignment& home = back.dispatches[0].assignment;
  EXPECT_EQ(home.vehicle_id, "uav2");
  EXPECT_EQ(home.version, old.version + 1);
  ASSERT_EQ(home.sorties.size(), 1u);
  EXPECT_TRUE(home.sorties[0].lines.empty());
  EXPECT_TRUE(home.sorties[0].waypoints.back().position.head<2>().isApprox(s.f.drones[1].home));
  for (const std::string& owner : s.m.owners()) EXPECT_NE(owner, "uav2");

  // It flies home and lands: the mission does not end with it in the air.
  s.m.dispatched(accepted(back.dispatches[0]), s.f.t0 + 12s);
  s.fleet[1].telemetry.plan_id = home.plan_id;
  s.fleet[1].telemetry.state = st::FlightState::flying_plan;
  s.fleet[1].telemetry.waypoint_index = static_cast<int>(home.sorties[0].waypoints.size());
  const sm::Actions flown = s.m.update(s.fleet, s.f.t0 + 20s);
  ASSERT_EQ(flown.commands.size(), 1u);
  EXPECT_EQ(flown.commands[0].kind, st::CommandKind::land);
}

TEST(Mission, ALostDroneThatComesBackWhileItsLinesWaitGetsThemAgain) {
  Flying s;
  const sm::Assignment first = of(s.m.assignments(), "uav2");
  // The others are late (degraded): they keep their lines and take none, so uav2's wait.
  s.fleet[0].link = s.fleet[2].link = st::Link::degraded;
  s.fleet[1].link = st::Link::lost;
  const sm::Actions lost = s.m.update(s.fleet, s.f.t0 + 10s);
  EXPECT_TRUE(lost.dispatches.empty()) << "nobody can fly its lines now";
  EXPECT_FALSE(s.m.finished());

  s.fleet[1].link = st::Link::online;
  s.fleet[1].telemetry.state = st::FlightState::failsafe;  // it did not hear the station either
  const sm::Actions back = s.m.update(s.fleet, s.f.t0 + 15s);
  ASSERT_EQ(back.commands.size(), 1u);
  EXPECT_EQ(back.commands[0].kind, st::CommandKind::pause);
  ASSERT_EQ(back.dispatches.size(), 1u);
  const sm::Assignment& again = back.dispatches[0].assignment;
  EXPECT_EQ(again.vehicle_id, "uav2");
  EXPECT_EQ(again.version, first.version + 1);
  std::vector<std::size_t> lines;
  for (const auto& sortie : again.sorties) lines.insert(lines.end(), sortie.lines.begin(), sortie.lines.end());
  std::vector<std::size_t> before;
  for (const auto& sortie : first.sorties) before.insert(before.end(), sortie.lines.begin(), sortie.lines.end());
  std::sort(lines.begin(), lines.end());
  std::sort(before.begin(), before.end());
  EXPECT_EQ(lines, before) << "its own lines, re-planned from where it is";
}

TEST(Mission, ADroneFlyingHomeOnItsFailsafeIsStoppedAndReplannedNotDropped) {
  Flying s;
  // uav2 heard no station for its link timeout (this station restarted): it flies home by itself.
  s.fleet[1].telemetry.state = st::FlightState::returning_home;
  const sm::Actions a = s.m.update(s.fleet, s.f.t0 + 20s);
  bool paused = false;
  for (const auto& c : a.commands) paused = paused || (c.vehicle_id == "uav2" && c.kind == st::CommandKind::pause);
  EXPECT_TRUE(paused) << "its way home is stopped";
  ASSERT_EQ(a.reassignments.size(), 1u);
  EXPECT_NE(a.reassignments[0].trigger.find("uav2 lost (returning_home on its failsafe)"), std::string::npos)
      << a.reassignments[0].trigger;
  bool uav2_replanned = false;
  for (const auto& d : a.dispatches) uav2_replanned = uav2_replanned || d.assignment.vehicle_id == "uav2";
  EXPECT_TRUE(uav2_replanned) << "it is still in the mission: its battery is good";
  EXPECT_NE(s.m.progress(s.fleet).drones[1].stage, sm::DroneStage::left);
}

TEST(Mission, TwoVehiclesUnderOneIdAreNotCommandedAndTheirLinesGoToOthers) {
  Flying s;
  s.fleet[2].duplicate = true;
  const sm::Actions a = s.m.update(s.fleet, s.f.t0 + 1s);
  ASSERT_EQ(a.reassignments.size(), 1u);
  EXPECT_NE(a.reassignments[0].trigger.find("two live vehicles publish as uav3"), std::string::npos)
      << a.reassignments[0].trigger;
  for (const auto& d : a.dispatches) EXPECT_NE(d.assignment.vehicle_id, "uav3");
  for (const auto& c : a.commands) EXPECT_NE(c.vehicle_id, "uav3");
}
