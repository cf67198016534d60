// StationNode over real Fast DDS on loopback, against stand-in vehicles in this process that
// speak the topics directly: discovery, plan answers, retries, commands, lost vehicles.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <iostream>
#include <mutex>
#include <random>
#include <thread>

#include <sunfleet/dds/participant.hpp>
#include <sunfleet/station/station_node.hpp>
#include <sunfleet/test_support.hpp>

namespace {

using sunfleet::test::random_domain;
using sunfleet::test::eventually;

namespace sd = sunfleet::dds_io;
namespace msg = sunfleet::msg;
using namespace sunfleet::station;
using namespace std::chrono_literals;

double seconds_since(TimePoint start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// A vehicle reduced to its DDS contract: telemetry at 50 Hz, an answer to every plan (rejected
/// when a coordinate is not finite, or when told to stay silent: none), commands recorded.
class StandInVehicle {
 public:
  StandInVehicle(int domain, std::string id, bool answers = true)
      : id_(std::move(id)),
        answers_(answers),
        participant_({.domain = domain}),
        acks_(participant_.writer<msg::MissionAck>()),
        telemetry_(participant_.writer<msg::Telemetry>()),
        plans_(participant_.reader<msg::MissionPlan>(
            {.on_sample = [this](const msg::MissionPlan& p,
                                 const sd::SampleInfo&) { on_plan(p); }})),
        commands_(participant_.reader<msg::Command>(
            {.on_sample =
                 [this](const msg::Command& c, const sd::SampleInfo&) {
                   if (c.vehicle_id() != id_) return;
                   const std::lock_guard lock(mutex_);
                   commands_seen_.push_back(c);
                 }})),
        publisher_([this](std::stop_token stop) { publish(stop); }) {}

  void stop_publishing() { publishing_ = false; }
  int plans_received() const { return plans_received_; }
  std::vector<msg::Command> commands() const {
    const std::lock_guard lock(mutex_);
    return commands_seen_;
  }

 private:
  void on_plan(const msg::MissionPlan& p) {
    if (p.vehicle_id() != id_) return;
    ++plans_received_;
    if (!answers_) return;
    std::string reason;
    for (std::size_t i = 0; i < p.waypoints().size(); ++i) {
      for (const double x : p.waypoints()[i].position_m()) {
        if (!std::isfinite(x)) reason = "waypoint " + std::to_string(i) + " is not finite";
      }
    }
    msg::MissionAck ack;
    ack.vehicle_id(id_);
    ack.plan_id(p.plan_id());
    ack.accepted(reason.empty());
    ack.reason(reason);
    acks_.write(ack);
  }

  void publish(const std::stop_token& stop) {
    msg::Telemetry t;
    t.vehicle_id(id_);
    t.state(msg::FLIGHT_STATE_IDLE);
    t.position_m({1.0, 2.0, 0.0});
    t.battery_percent(99.0);
    t.waypoint_index(-1);
    for (double stamp = 0.0; !stop.stop_requested(); stamp += 0.02) {
      if (publishing_) {
        t.stamp_s(stamp);
        telemetry_.write(t);
      }
      std::this_thread::sleep_for(20ms);
    }
  }

  std::string id_;
  bool answers_;
  std::atomic<bool> publishing_{true};
  std::atomic<int> plans_received_{0};
  mutable std::mutex mutex_;
  std::vector<msg::Command> commands_seen_;
  sd::Participant participant_;
  sd::Writer<msg::MissionAck> acks_;
  sd::Writer<msg::Telemetry> telemetry_;
  sd::Reader<msg::MissionPlan> plans_;
  sd::Reader<msg::Command> commands_;
  std::jthread publisher_;
};

Plan line_plan(const std::string& id, double x_last) {
  return {.plan_id = id,
          .waypoints = {{.position_m = {0.0, 0.0, 5.0}}, {.position_m = {x_last, 0.0, 5.0}}}};
}

bool online(const StationNode& station, const std::string& id) {
  const auto v = station.fleet().find(id);
  return v && v->link == Link::online;
}

TEST(StationNode, SeesVehiclesAndTheirPlansAreAccepted) {
  const int domain = random_domain();
  StationNode station({.domain = domain});
  StandInVehicle uav1(domain, "uav1");
  StandInVehicle uav2(domain, "uav2");
  ASSERT_TRUE(eventually([&] { return online(station, "uav1") && online(station, "uav2"); }, 10s));
  const VehicleStatus seen = *station.fleet().find("uav1");
  EXPECT_EQ(seen.telemetry.position_m, Eigen::Vector3d(1.0, 2.0, 0.0));
  EXPECT_EQ(seen.telemetry.battery_percent, 99.0);
  EXPECT_EQ(seen.telemetry.state, FlightState::idle);

  const auto start = Clock::now();
  const DispatchResult r = station.dispatch("uav2", line_plan("east", 8.0));
  std::cout << "plan accepted " << seconds_since(start) * 1e3 << " ms after dispatch()\n";
  EXPECT_EQ(r.outcome, DispatchOutcome::accepted);
  EXPECT_EQ(r.attempts, 1);
  EXPECT_EQ(r.plan_id, "east");
  EXPECT_EQ(uav1.plans_received(), 0) << "uav1 must ignore uav2's plan";
  EXPECT_EQ(uav2.plans_received(), 1);

  std::vector<std::string> discovered;
  for (const auto& e : station.fleet().drain_events()) {
    if (e.kind == FleetEventKind::discovered) discovered.push_back(e.vehicle_id);
  }
  std::sort(discovered.begin(), discovered.end());
  EXPECT_EQ(discovered, (std::vector<std::string>{"uav1", "uav2"}));
}

TEST(StationNode, RejectionReasonReachesTheStation) {
  const int domain = random_domain();
  StationNode station({.domain = domain});
  StandInVehicle uav(domain, "uav1");
  ASSERT_TRUE(eventually([&] { return online(station, "uav1"); }, 10s));
  const DispatchResult r = station.dispatch("uav1", line_plan("nan", std::nan("")));
  EXPECT_EQ(r.outcome, DispatchOutcome::rejected);
  EXPECT_EQ(r.reason, "waypoint 1 is not finite");
}

TEST(StationNode, SilentVehicleGetsEveryAttemptThenTimesOut) {
  const int domain = random_domain();
  const DispatchPolicy policy{.ack_timeout = 300ms, .attempts = 3};
  StationNode station({.domain = domain, .dispatch = policy});
  StandInVehicle uav(domain, "uav1", /*answers=*/false);
  ASSERT_TRUE(eventually([&] { return online(station, "uav1"); }, 10s));
  const auto start = Clock::now();
  const DispatchResult r = station.dispatch("uav1", line_plan("p", 3.0));
  const double took_s = seconds_since(start);
  std::cout << "timed out after " << took_s << " s (" << policy.attempts << " x "
            << policy.ack_timeout.count() << " ms)\n";
  EXPECT_EQ(r.outcome, DispatchOutcome::timed_out);
  EXPECT_EQ(r.attempts, policy.attempts);
  EXPECT_GE(took_s, 0.9);
  EXPECT_LT(took_s, 0.9 + 0.3 + 0.5);
  EXPECT_TRUE(eventually([&] { return uav.plans_received() == policy.attempts; }, 2s))
      << "received " << uav.plans_received();
}

TEST(StationNode, CommandsCarryIncreasingSequencePerVehicle) {
  const int domain = random_domain();
  StationNode station({.domain = domain, .first_command_seq = 100});
  StandInVehicle uav1(domain, "uav1");
  StandInVehicle uav2(domain, "uav2");
  ASSERT_TRUE(eventually([&] { return online(station, "uav1") && online(station, "uav2"); }, 10s));
  ASSERT_TRUE(station.wait_for_endpoints(5s));

  const auto all = station.command_all(CommandKind::takeoff);
  ASSERT_EQ(all.size(), 2U);
  station.command("uav1", CommandKind::pause);
  station.command("uav1", CommandKind::resume);
  ASSERT_TRUE(
      eventually([&] { return uav1.commands().size() == 3 && uav2.commands().size() == 1; }, 5s));
  const auto c1 = uav1.commands();
  EXPECT_EQ(c1[0].command_seq(), 100U);
  EXPECT_EQ(c1[0].kind(), msg::COMMAND_KIND_TAKEOFF);
  EXPECT_EQ(c1[1].command_seq(), 101U);
  EXPECT_EQ(c1[1].kind(), msg::COMMAND_KIND_PAUSE);
  EXPECT_EQ(c1[2].command_seq(), 102U);
  EXPECT_EQ(c1[2].kind(), msg::COMMAND_KIND_RESUME);
  EXPECT_EQ(uav2.commands()[0].command_seq(), 100U);
}

TEST(StationNode, VehicleWhoseParticipantGoesIsDegradedWithinTwoLeases) {
  const int domain = random_domain();
  StationNode station({.domain = domain});
  auto uav1 = std::make_unique<StandInVehicle>(domain, "uav1");
  StandInVehicle uav2(domain, "uav2");
  ASSERT_TRUE(eventually([&] { return online(station, "uav1") && online(station, "uav2"); }, 10s));

  const auto gone = Clock::now();
  uav1.reset();
  ASSERT_TRUE(eventually([&] { return !online(station, "uav1"); }, 2s));  // lease 1 s
  const double lost_ms = seconds_since(gone) * 1e3;
  std::cout << "vehicle degraded " << lost_ms << " ms after its participant was deleted: "
            << station.fleet().find("uav1")->link_reason << "\n";
  RecordProperty("lost_ms", std::to_string(lost_ms));
  EXPECT_NE(station.fleet().find("uav1")->link_reason.find("liveliness"), std::string::npos);
  EXPECT_TRUE(online(station, "uav2"));
}

TEST(StationNode, VehicleThatFallsSilentIsLostWhenStale) {
  const int domain = random_domain();
  StationNode station({.domain = domain, .registry = {.degraded_after = 400ms, .lost_after = 400ms}});
  StandInVehicle uav(domain, "uav1");
  ASSERT_TRUE(eventually([&] { return online(station, "uav1"); }, 10s));
  // Its writer stays alive (automatic liveliness): only the registry's staleness can tell.
  uav.stop_publishing();
  const auto silent = Clock::now();
  ASSERT_TRUE(eventually([&] { return !online(station, "uav1"); }, 2s));
  const double lost_ms = seconds_since(silent) * 1e3;
  std::cout << "silent vehicle lost after " << lost_ms << " ms (link-loss time 400 ms)\n";
  EXPECT_GE(lost_ms, 400.0 - 25.0);  // the last sample may be up to one period older than `silent`
  EXPECT_NE(station.fleet().find("uav1")->link_reason.find("not heard for"), std::string::npos);
}

}  // namespace
