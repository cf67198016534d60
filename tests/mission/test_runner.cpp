// MissionRunner, the shell that carries out what Mission decides, against a fake fleet link:
// what it dispatches and commands, and what it tells its front end.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <thread>
#include <unistd.h>

#include <sunfleet/mission/runner.hpp>
#include <sunfleet/test_files.hpp>

#include "mission_fixture.hpp"

namespace {

using namespace sunfleet::mission::test;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

/// The fleet as the test says it is: a real registry fed by the test, every plan accepted, every
/// command recorded.
class FakeLink final : public st::FleetLink {
 public:
  st::FleetRegistry& fleet() override { return registry_; }
  st::DispatchResult dispatch(const std::string& vehicle_id, const st::Plan& plan) override {
    const std::lock_guard lock(mutex_);
    plans_.push_back(plan);
    const st::TimePoint now = st::Clock::now();
    return {.vehicle_id = vehicle_id,
            .plan_id = plan.plan_id,
            .outcome = st::DispatchOutcome::accepted,
            .reason = {},
            .attempts = 1,
            .started = now,
            .finished = now};
  }
  st::Command command(const std::string& vehicle_id, st::CommandKind kind) override {
    const std::lock_guard lock(mutex_);
    commands_.push_back({.vehicle_id = vehicle_id, .seq = commands_.size() + 1, .kind = kind});
    return commands_.back();
  }
  std::vector<st::Command> command_all(st::CommandKind kind) override {
    std::vector<st::Command> out;
    for (const st::VehicleStatus& v : registry_.snapshot()) out.push_back(command(v.telemetry.vehicle_id, kind));
    return out;
  }

  std::vector<st::Plan> plans() const {
    const std::lock_guard lock(mutex_);
    return plans_;
  }
  std::vector<st::Command> commands() const {
    const std::lock_guard lock(mutex_);
    return commands_;
  }
  /// A telemetry sample of `id` received now.
  void heard(const std::string& id, st::FlightState state, const std::string& plan_id) {
    registry_.ingest({.vehicle_id = id, .state = state, .battery_percent = 90.0, .plan_id = plan_id,
                      .waypoint_index = plan_id.empty() ? -1 : 0},
                     st::Clock::now());
  }

 private:
  st::FleetRegistry registry_;
  mutable std::mutex mutex_;
  std::vector<st::Plan> plans_;
  std::vector<st::Command> commands_;
};

struct RunnerTest : ::testing::Test {
  Fixture f;
  sm::Mission mission = f.mission();
  FakeLink link;
  fs::path store = fs::temp_directory_path() / ("sunfleet_test_runner_" + std::to_string(::getpid()) + '_' +
                                               ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".db");
  std::vector<sm::RunnerEvent> events;

  /// The mission recorded as the session records it, and its drones heard on the ground.
  void SetUp() override {
    rs::ReportStore(store).record_mission({.id = "m1", .name = "m1", .field_name = f.field.name});
    for (const sp::DroneSpec& d : f.drones) link.heard(d.id, st::FlightState::idle, "");
  }
  void TearDown() override {
    sunfleet::test::remove_database(store);
  }
  sm::RunnerConfig config() {
    return {.coverage_period = 200ms, .on_event = [this](const sm::RunnerEvent& e) { events.push_back(e); }};
  }
  std::size_t count(sm::RunnerEvent::Kind kind) const {
    return static_cast<std::size_t>(
        std::count_if(events.begin(), events.end(), [kind](const sm::RunnerEvent& e) { return e.kind == kind; }));
  }
  /// Steps `runner` until `done` holds, for at most 5 s.
  template <class Done>
  bool step_until(sm::MissionRunner& runner, Done done) {
    const auto end = std::chrono::steady_clock::now() + 5s;
    while (!done() && std::chrono::steady_clock::now() < end) {
      runner.step();
      std::this_thread::sleep_for(10ms);
    }
    return done();
  }
};

TEST_F(RunnerTest, EveryPlanGoesThroughTheLinkAndALoadedDroneIsToldToTakeOff) {
  sm::MissionRunner runner(link, mission, store, config());
  runner.carry_out(mission.start(f.plan.drones));
  // The link accepts every plan at once, and an accepted plan is a loaded one: each drone is
  // then told to take off, never before its own plan went out.
  ASSERT_TRUE(step_until(runner, [&] { return link.commands().size() == 3; })) << link.commands().size();
  ASSERT_EQ(link.plans().size(), 3u);
  EXPECT_EQ(count(sm::RunnerEvent::Kind::dispatch), 3u);
  EXPECT_EQ(count(sm::RunnerEvent::Kind::command), 3u);
  for (const st::Plan& p : link.plans()) EXPECT_EQ(p.plan_id.rfind("m1/", 0), 0u) << p.plan_id;
  for (const st::Command& c : link.commands()) {
    EXPECT_EQ(c.kind, st::CommandKind::takeoff) << c.vehicle_id;
    const auto first = [&](sm::RunnerEvent::Kind kind) {
      return std::find_if(events.begin(), events.end(),
                          [&](const sm::RunnerEvent& e) { return e.kind == kind && e.vehicle_id == c.vehicle_id; });
    };
    ASSERT_NE(first(sm::RunnerEvent::Kind::dispatch), events.end()) << c.vehicle_id;
    EXPECT_LT(first(sm::RunnerEvent::Kind::dispatch) - events.begin(), first(sm::RunnerEvent::Kind::command) - events.begin())
        << c.vehicle_id << " was told to take off before its plan went out";
  }
}

TEST_F(RunnerTest, FleetWideCommandsReachEveryDroneTheLinkSeesAndStopTheMission) {
  sm::MissionRunner runner(link, mission, store, config());
  runner.carry_out(mission.start(f.plan.drones));
  ASSERT_TRUE(step_until(runner, [&] { return link.plans().size() == 3; }));
  for (const sm::Assignment& a : mission.assignments()) link.heard(a.vehicle_id, st::FlightState::flying_plan, a.plan_id);
  runner.pause();
  EXPECT_EQ(mission.phase(), sm::MissionPhase::paused);
  std::size_t pauses = 0;
  for (const st::Command& c : link.commands()) pauses += c.kind == st::CommandKind::pause;
  EXPECT_EQ(pauses, 3u);
  runner.abort();
  EXPECT_EQ(mission.phase(), sm::MissionPhase::aborted);
  std::size_t aborts = 0;
  for (const st::Command& c : link.commands()) aborts += c.kind == st::CommandKind::abort;
  EXPECT_EQ(aborts, 3u) << "every drone is aborted (it returns home and lands)";
}

}  // namespace
