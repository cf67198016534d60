// FleetRegistry with a fake clock: what it knows of each vehicle and every change it reports.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include <sunfleet/station/fleet.hpp>
#include <sunfleet/station/sample_checks.hpp>

namespace {

using namespace sunfleet::station;
using namespace std::chrono_literals;

const TimePoint t0 = TimePoint{} + 1000s;

Telemetry sample(const std::string& id, FlightState state, double stamp_s = 0.0,
                 const std::string& plan = "", int waypoint = -1) {
  Telemetry t;
  t.vehicle_id = id;
  t.stamp_s = stamp_s;
  t.state = state;
  t.position_m = {1.0, 2.0, 3.0};
  t.battery_percent = 90.0;
  t.plan_id = plan;
  t.waypoint_index = waypoint;
  return t;
}

std::vector<FleetEventKind> kinds(const std::vector<FleetEvent>& events) {
  std::vector<FleetEventKind> k;
  for (const auto& e : events) k.push_back(e.kind);
  return k;
}

StreamKey key(std::uint8_t n) {
  StreamKey k{};
  k[0] = n;
  return k;
}

TEST(FleetRegistry, FirstSampleDiscoversTheVehicle) {
  FleetRegistry fleet;
  Telemetry t = sample("uav1", FlightState::idle, 4.5);
  t.velocity_mps = {0.5, 0.0, -0.1};
  fleet.ingest(t, t0);

  const auto events = fleet.drain_events();
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].kind, FleetEventKind::discovered);
  EXPECT_EQ(events[0].vehicle_id, "uav1");
  EXPECT_EQ(events[0].stamp_s, 4.5);
  EXPECT_EQ(events[0].at, t0);

  const auto all = fleet.snapshot();
  ASSERT_EQ(all.size(), 1U);
  EXPECT_EQ(all[0].telemetry.position_m, Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_EQ(all[0].telemetry.velocity_mps, Eigen::Vector3d(0.5, 0.0, -0.1));
  EXPECT_EQ(all[0].telemetry.battery_percent, 90.0);
  EXPECT_EQ(all[0].link, Link::online);
  EXPECT_EQ(all[0].first_seen, t0);
  EXPECT_EQ(all[0].last_seen, t0);
  EXPECT_EQ(all[0].samples, 1U);
  EXPECT_TRUE(fleet.drain_events().empty()) << "events are handed out once";
}

TEST(FleetRegistry, EveryStateChangeIsAnEventWithItsPreviousState) {
  FleetRegistry fleet;
  const std::vector<FlightState> flight{FlightState::idle,        FlightState::idle,
                                        FlightState::taking_off,  FlightState::taking_off,
                                        FlightState::flying_plan, FlightState::holding,
                                        FlightState::landing,     FlightState::landed};
  for (std::size_t i = 0; i < flight.size(); ++i) {
    fleet.ingest(sample("uav1", flight[i], 0.1 * static_cast<double>(i)), t0 + i * 20ms);
  }
  std::vector<std::pair<FlightState, FlightState>> changes;
  for (const auto& e : fleet.drain_events()) {
    if (e.kind == FleetEventKind::state_changed) changes.emplace_back(e.previous.value(), e.state);
  }
  const std::vector<std::pair<FlightState, FlightState>> expected{
      {FlightState::idle, FlightState::taking_off},
      {FlightState::taking_off, FlightState::flying_plan},
      {FlightState::flying_plan, FlightState::holding},
      {FlightState::holding, FlightState::landing},
      {FlightState::landing, FlightState::landed}};
  EXPECT_EQ(changes, expected);
  EXPECT_EQ(fleet.find("uav1")->samples, flight.size());
  EXPECT_EQ(fleet.find("uav1")->last_seen, t0 + (flight.size() - 1) * 20ms);
}

TEST(FleetRegistry, ProgressCountsWaypointsOfTheKnownPlanAndCompletesAfterTheLast) {
  FleetRegistry fleet;
  fleet.set_plan("uav1", "p1", 3);  // before the vehicle is heard: it must not appear yet
  fleet.expire(t0 + 1h);
  EXPECT_TRUE(fleet.snapshot().empty());
  EXPECT_TRUE(fleet.drain_events().empty()) << "a vehicle never heard cannot be lost";

  fleet.ingest(sample("uav1", FlightState::idle, 0.0, "p1", 0), t0);
  fleet.ingest(sample("uav1", FlightState::flying_plan, 1.0, "p1", 0), t0 + 1s);
  fleet.ingest(sample("uav1", FlightState::flying_plan, 2.0, "p1", 1), t0 + 2s);
  // Paused on the way to the last waypoint: holding, but not done.
  fleet.ingest(sample("uav1", FlightState::flying_plan, 3.0, "p1", 2), t0 + 3s);
  fleet.ingest(sample("uav1", FlightState::holding, 4.0, "p1", 2), t0 + 4s);
  PlanProgress p = fleet.find("uav1")->progress;
  EXPECT_EQ(p.plan_id, "p1");
  EXPECT_EQ(p.waypoint_index, 2);
  EXPECT_EQ(p.total, 3U);
  EXPECT_FALSE(p.complete);
  // The vehicle reports the plan's length as its index once it has flown all of it.
  fleet.ingest(sample("uav1", FlightState::holding, 5.0, "p1", 3), t0 + 5s);
  EXPECT_TRUE(fleet.find("uav1")->progress.complete);
  fleet.ingest(sample("uav1", FlightState::landed, 6.0, "p1", 3), t0 + 6s);
  EXPECT_TRUE(fleet.find("uav1")->progress.complete);

  std::vector<int> waypoints;
  for (const auto& e : fleet.drain_events()) {
    if (e.kind == FleetEventKind::progress) waypoints.push_back(e.progress.waypoint_index);
  }
  EXPECT_EQ(waypoints, (std::vector<int>{1, 2, 3}));

  // The same plan sent again is a new mission, not finished by the earlier flight: it completes
  // only after the vehicle has been seen flying it again.
  fleet.set_plan("uav1", "p1", 3);
  EXPECT_FALSE(fleet.find("uav1")->progress.complete);
  fleet.ingest(sample("uav1", FlightState::landed, 7.0, "p1", 3), t0 + 7s);
  EXPECT_FALSE(fleet.find("uav1")->progress.complete);
  fleet.ingest(sample("uav1", FlightState::landed, 8.0, "p1", 0), t0 + 8s);
  fleet.ingest(sample("uav1", FlightState::holding, 9.0, "p1", 3), t0 + 9s);
  EXPECT_TRUE(fleet.find("uav1")->progress.complete);
}

TEST(FleetRegistry, PlanOfUnknownLengthNeverCompletes) {
  FleetRegistry fleet;
  fleet.ingest(sample("uav1", FlightState::flying_plan, 0.0, "other-station", 0), t0);
  fleet.ingest(sample("uav1", FlightState::holding, 1.0, "other-station", 1), t0 + 1s);
  const PlanProgress p = fleet.find("uav1")->progress;
  EXPECT_EQ(p.total, 0U);
  EXPECT_FALSE(p.complete);
}

TEST(FleetRegistry, ALateVehicleIsDegradedThenLostAfterTheLinkLossTimeAndReappearsWithItsNextSample) {
  FleetRegistry fleet({.degraded_after = 500ms, .lost_after = 3s});
  fleet.ingest(sample("uav1", FlightState::flying_plan), t0);
  fleet.ingest(sample("uav2", FlightState::idle), t0 + 300ms);
  fleet.drain_events();

  fleet.expire(t0 + 500ms);
  EXPECT_TRUE(fleet.drain_events().empty()) << "exactly degraded_after old is not late yet";
  fleet.expire(t0 + 501ms);
  auto events = fleet.drain_events();
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].kind, FleetEventKind::degraded);
  EXPECT_EQ(events[0].vehicle_id, "uav1");
  EXPECT_NE(events[0].reason.find("late: none for 501 ms"), std::string::npos) << events[0].reason;
  EXPECT_EQ(fleet.find("uav1")->link, Link::degraded);
  EXPECT_EQ(fleet.find("uav2")->link, Link::online);

  fleet.expire(t0 + 2s);
  events = fleet.drain_events();
  EXPECT_EQ(kinds(events), std::vector<FleetEventKind>{FleetEventKind::degraded}) << "uav2 only, once";
  EXPECT_EQ(events[0].vehicle_id, "uav2");

  fleet.expire(t0 + 3s);
  EXPECT_TRUE(fleet.drain_events().empty()) << "exactly lost_after old is not lost yet";
  fleet.expire(t0 + 3001ms);
  events = fleet.drain_events();
  ASSERT_EQ(kinds(events), std::vector<FleetEventKind>{FleetEventKind::lost});
  EXPECT_EQ(events[0].vehicle_id, "uav1");
  EXPECT_NE(events[0].reason.find("not heard for 3001 ms"), std::string::npos) << events[0].reason;
  EXPECT_EQ(fleet.find("uav1")->link, Link::lost);
  EXPECT_EQ(fleet.find("uav2")->link, Link::degraded);

  fleet.ingest(sample("uav1", FlightState::holding), t0 + 4s);
  fleet.ingest(sample("uav2", FlightState::idle), t0 + 4s);
  EXPECT_EQ(kinds(fleet.drain_events()),
            (std::vector<FleetEventKind>{FleetEventKind::reappeared, FleetEventKind::state_changed,
                                         FleetEventKind::reappeared}));
  const auto back = fleet.find("uav1");
  EXPECT_EQ(back->link, Link::online);
  EXPECT_TRUE(back->link_reason.empty());
  EXPECT_EQ(back->first_seen, t0);
}

TEST(FleetRegistry, AnEndedStreamDegradesItsVehicleUnlessItLeftWhichLosesItAtOnce) {
  FleetRegistry fleet;
  fleet.ingest(sample("uav1", FlightState::idle), t0, key(1));
  fleet.ingest(sample("uav2", FlightState::idle), t0, key(2));
  fleet.drain_events();

  fleet.stream_ended(key(9), "never seen", false, t0 + 1s);
  EXPECT_TRUE(fleet.drain_events().empty());
  fleet.stream_ended(key(2), "liveliness lost", false, t0 + 1s);
  fleet.stream_ended(key(2), "liveliness lost", false, t0 + 2s);
  auto events = fleet.drain_events();
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].kind, FleetEventKind::degraded) << "a frozen process and a killed one look alike";
  EXPECT_EQ(events[0].vehicle_id, "uav2");
  EXPECT_EQ(fleet.find("uav2")->link_reason, "liveliness lost");
  EXPECT_EQ(fleet.find("uav1")->link, Link::online);

  fleet.stream_ended(key(1), "left: it disposed its telemetry", true, t0 + 2s);
  events = fleet.drain_events();
  ASSERT_EQ(kinds(events), std::vector<FleetEventKind>{FleetEventKind::lost});
  EXPECT_EQ(fleet.find("uav1")->link, Link::lost);
}

TEST(FleetRegistry, TwoLiveWritersUnderOneIdAreADuplicateAndARestartIsNot) {
  FleetRegistry fleet({.degraded_after = 500ms, .lost_after = 2s});
  StreamKey a = key(1), b = key(2), c = key(3);
  // uav1 restarted: its samples come from a new writer, once.
  fleet.ingest(sample("uav1", FlightState::idle), t0, key(10), a);
  fleet.ingest(sample("uav1", FlightState::idle), t0 + 20ms, key(10), a);
  fleet.ingest(sample("uav1", FlightState::idle), t0 + 40ms, key(10), b);
  fleet.ingest(sample("uav1", FlightState::idle), t0 + 60ms, key(10), b);
  EXPECT_FALSE(fleet.find("uav1")->duplicate);
  fleet.drain_events();

  // A second vehicle starts as uav1: the samples alternate.
  const TimePoint t1 = t0 + 1s;
  fleet.ingest(sample("uav1", FlightState::idle), t1, key(10), c);
  EXPECT_FALSE(fleet.find("uav1")->duplicate) << "one change of writer is a restart";
  fleet.ingest(sample("uav1", FlightState::idle), t1 + 10ms, key(10), b);
  EXPECT_TRUE(fleet.find("uav1")->duplicate);
  auto events = fleet.drain_events();
  ASSERT_EQ(kinds(events), std::vector<FleetEventKind>{FleetEventKind::duplicate_id});
  EXPECT_NE(events[0].reason.find("two live vehicles publish telemetry as uav1"), std::string::npos);
  for (int i = 0; i < 10; ++i) {
    fleet.ingest(sample("uav1", FlightState::idle), t1 + 20ms + i * 10ms, key(10), i % 2 ? b : c);
  }
  EXPECT_TRUE(fleet.drain_events().empty()) << "reported once";

  // The impostor stops (its last sample at t1 + 110 ms): resolved once no change is that recent.
  fleet.ingest(sample("uav1", FlightState::idle), t1 + 300ms, key(10), b);
  fleet.expire(t1 + 500ms);
  EXPECT_TRUE(fleet.find("uav1")->duplicate);
  fleet.ingest(sample("uav1", FlightState::idle), t1 + 700ms, key(10), b);
  fleet.expire(t1 + 700ms);
  EXPECT_FALSE(fleet.find("uav1")->duplicate);
  EXPECT_EQ(kinds(fleet.drain_events()), std::vector<FleetEventKind>{FleetEventKind::duplicate_resolved});
}

TEST(FleetRegistry, SnapshotIsSortedById) {
  FleetRegistry fleet;
  for (const char* id : {"uav3", "uav1", "uav2"}) fleet.ingest(sample(id, FlightState::idle), t0);
  const auto all = fleet.snapshot();
  ASSERT_EQ(all.size(), 3U);
  EXPECT_EQ(all[0].telemetry.vehicle_id, "uav1");
  EXPECT_EQ(all[2].telemetry.vehicle_id, "uav3");
  EXPECT_FALSE(fleet.find("uav4"));
}

TEST(FleetRegistry, ConcurrentWritersAndReaders) {
  FleetRegistry fleet;
  constexpr int writers = 4;
  constexpr int samples = 2000;
  std::atomic<bool> done{false};
  std::atomic<bool> monotonic{true};
  std::thread reader([&] {
    std::map<std::string, std::uint64_t> last;
    while (!done) {
      for (const auto& v : fleet.snapshot()) {
        // A snapshot is consistent: the stamp is the one of the samples-th sample.
        if (v.samples < last[v.telemetry.vehicle_id] ||
            v.telemetry.stamp_s != static_cast<double>(v.samples)) {
          monotonic = false;
        }
        last[v.telemetry.vehicle_id] = v.samples;
      }
      fleet.drain_events();
    }
  });
  std::vector<std::thread> threads;
  for (int w = 0; w < writers; ++w) {
    threads.emplace_back([&, w] {
      for (int i = 1; i <= samples; ++i) {
        fleet.ingest(sample("uav" + std::to_string(w), FlightState::flying_plan, i), t0 + i * 1ms);
      }
    });
  }
  for (auto& t : threads) t.join();
  done = true;
  reader.join();
  EXPECT_TRUE(monotonic);
  const auto all = fleet.snapshot();
  ASSERT_EQ(all.size(), static_cast<std::size_t>(writers));
  for (const auto& v : all) EXPECT_EQ(v.samples, static_cast<std::uint64_t>(samples));
}

TEST(FleetRegistry, WaitEventsWakesOnAnEventAndTimesOutWithoutOne) {
  FleetRegistry fleet;
  const auto start = Clock::now();
  EXPECT_TRUE(fleet.wait_events(50ms).empty());
  EXPECT_GE(Clock::now() - start, 50ms);

  std::thread producer([&] {
    std::this_thread::sleep_for(20ms);
    fleet.ingest(sample("uav1", FlightState::idle), t0);
  });
  const auto before = Clock::now();
  const auto events = fleet.wait_events(5s);
  producer.join();
  ASSERT_EQ(events.size(), 1U);
  EXPECT_LT(Clock::now() - before, 2s);
}

TEST(FleetRegistry, BadInputIsRejected) {
  EXPECT_THROW(FleetRegistry({.degraded_after = 0ms}), std::invalid_argument);
  EXPECT_THROW(FleetRegistry({.degraded_after = 2s, .lost_after = 1s}), std::invalid_argument);
  FleetRegistry fleet;
  EXPECT_THROW(fleet.ingest(sample("", FlightState::idle), t0), std::invalid_argument);
  EXPECT_TRUE(fleet.snapshot().empty());
}

}  // namespace

TEST(TelemetryChecks, OutOfRangeSamplesAreNamedAndSaneOnesPass) {
  using namespace sunfleet::station;
  const Telemetry good = sample("uav1", FlightState::flying_plan, 12.5, "p", 3);
  EXPECT_FALSE(telemetry_problem(good));
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const auto problem = [&](auto change) {
    Telemetry t = good;
    change(t);
    return telemetry_problem(t).value_or("");
  };
  EXPECT_EQ(problem([&](Telemetry& t) { t.position_m.x() = nan; }), "position_m is not finite");
  EXPECT_EQ(problem([&](Telemetry& t) { t.velocity_mps.z() = inf; }), "velocity_mps is not finite");
  EXPECT_EQ(problem([&](Telemetry& t) { t.position_m.y() = 1e300; }), "position_m is beyond 1e+06");
  EXPECT_EQ(problem([&](Telemetry& t) { t.battery_percent = 140.0; }), "battery_percent 140 is outside 0..100");
  EXPECT_EQ(problem([&](Telemetry& t) { t.battery_percent = nan; }), "battery_percent nan is outside 0..100");
  EXPECT_EQ(problem([&](Telemetry& t) { t.stamp_s = -1.0; }), "stamp_s -1 is not a sim time");
  EXPECT_EQ(problem([&](Telemetry& t) { t.waypoint_index = -7; }), "waypoint_index -7 is below -1");
  EXPECT_EQ(problem([&](Telemetry& t) { t.vehicle_id = std::string(300, 'u'); }),
            "vehicle id '" + std::string(300, 'u') + "' has 300 characters, at most 11 fit the key");
  EXPECT_EQ(problem([&](Telemetry& t) { t.inputs[2] = nan; }), "inputs are not finite");
}
