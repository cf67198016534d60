// VehicleNode, the vehicle's DDS shell, in this process: a station's readers and writers on a
// random domain see what it publishes and what it answers, step by step, without a wall clock.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <spdlog/spdlog.h>
#include <sunfleet/dds/contract.hpp>
#include <sunfleet/dds/participant.hpp>
#include <sunfleet/test_support.hpp>

#include "sunfleet/log/log.hpp"
#include "sunfleet/vehicle/vehicle_node.hpp"

namespace {

namespace sd = sunfleet::dds_io;
namespace msg = sunfleet::msg;
namespace vh = sunfleet::vehicle;
using namespace std::chrono_literals;
using sunfleet::test::eventually;
using sunfleet::test::random_domain;

struct Rig {
  int domain = random_domain();
  sd::Participant station{{.domain = domain}};
  vh::CameraConfig camera = vh::load_camera_config(std::filesystem::path(SUNFLEET_SHARE_DIR) / "default_camera.json");

  std::unique_ptr<vh::VehicleNode> node(const std::string& id) {
    return std::make_unique<vh::VehicleNode>(vh::NodeConfig{.id = id, .domain = domain, .camera = camera},
                                             vh::VehicleSim(vh::shipped_config()),
                                             sunfleet::renderer::Renderer({}, {}, camera.render),
                                             *sunfleet::log::get("vehicle"));
  }
};

msg::Command command(const std::string& id, sunfleet::fleet::CommandKind kind, std::uint64_t seq) {
  msg::Command c;
  c.vehicle_id(id);
  c.kind(sd::to_msg(kind));
  c.command_seq(seq);
  return c;
}

TEST(VehicleNode, PublishesTelemetryOnTheSimClockAndDisposesItWhenItGoes) {
  Rig rig;
  std::mutex mutex;
  std::vector<double> stamps;
  std::vector<sd::InstanceState> ends;
  const auto count = [&](const auto& values) {
    const std::lock_guard lock(mutex);
    return values.size();
  };
  auto telemetry = rig.station.reader<msg::Telemetry>(
      {.on_sample =
           [&](const msg::Telemetry& t, const sd::SampleInfo&) {
             const std::lock_guard lock(mutex);
             if (t.vehicle_id() == "uav1") stamps.push_back(t.stamp_s());
           },
       .on_instance_state =
           [&](const sd::SampleInfo& i) {
             const std::lock_guard lock(mutex);
             ends.push_back(i.instance_state);
           }});
  auto node = rig.node("uav1");
  ASSERT_TRUE(telemetry.wait_for_writers(1, sunfleet::test::scaled(10s)));

  // Steps of 1 ms at 50 Hz: a sample every 20 steps, stamped with the sim time before its step.
  // The writer may match the reader a little after the reader matched it, so the first samples
  // may go to nobody: the stream is checked from the first that arrives.
  ASSERT_TRUE(eventually(
      [&] {
        for (int k = 0; k < 20; ++k) node->step();
        return count(stamps) >= 5;
      },
      10s));
  {
    const std::lock_guard lock(mutex);
    EXPECT_NEAR(std::remainder(stamps[0], 0.02), 0.0, 1e-9) << stamps[0];
    for (std::size_t i = 1; i < stamps.size(); ++i) EXPECT_NEAR(stamps[i] - stamps[i - 1], 0.02, 1e-9) << i;
  }

  node.reset();
  ASSERT_TRUE(eventually([&] { return count(ends) >= 1; }, 5s));
  const std::lock_guard lock(mutex);
  EXPECT_EQ(ends.front(), sd::InstanceState::disposed) << "the vehicle said it leaves, not just fell silent";
}

TEST(VehicleNode, AnswersItsOwnPlansOnlyAndAppliesEachCommandSequenceOnce) {
  Rig rig;
  auto plans = rig.station.writer<msg::MissionPlan>();
  auto commands = rig.station.writer<msg::Command>();
  auto acks = rig.station.reader<msg::MissionAck>();
  auto node = rig.node("uav1");
  ASSERT_TRUE(plans.wait_for_readers(1, sunfleet::test::scaled(10s)));
  ASSERT_TRUE(commands.wait_for_readers(1, sunfleet::test::scaled(10s)));
  ASSERT_TRUE(acks.wait_for_writers(1, sunfleet::test::scaled(10s)));

  sunfleet::fleet::Plan broken{.plan_id = "broken", .waypoints = {{}}, .capture_spacing_m = 0.0};
  broken.waypoints[0].position_m = {1.0, 2.0, std::numeric_limits<double>::quiet_NaN()};
  plans.write(sd::to_msg("uav2", {.plan_id = "theirs", .waypoints = {{}}, .capture_spacing_m = 0.0}, 0.0));
  plans.write(sd::to_msg("uav1", broken, 0.0));
  std::vector<msg::MissionAck> answers;
  ASSERT_TRUE(eventually(
      [&] {
        node->serve();
        for (const auto& s : acks.take()) {
          if (s.info.valid_data) answers.push_back(s.data);
        }
        return !answers.empty();
      },
      5s));
  ASSERT_EQ(answers.size(), 1u) << "the plan for uav2 is not uav1's to answer";
  EXPECT_EQ(answers[0].vehicle_id(), "uav1");
  EXPECT_EQ(answers[0].plan_id(), "broken");
  EXPECT_FALSE(answers[0].accepted());
  EXPECT_FALSE(answers[0].reason().empty());

  using sunfleet::fleet::CommandKind;
  using sunfleet::fleet::FlightState;
  const auto applied = [&](const msg::Command& c, FlightState expected) {
    commands.write(c);
    return eventually(
        [&] {
          node->serve();
          node->step();
          return node->sim().mission().state() == expected;
        },
        5s);
  };
  ASSERT_TRUE(applied(command("uav1", CommandKind::takeoff, 7), FlightState::taking_off));
  // The same sequence number again is a repeat (a station's retry), whatever its kind.
  commands.write(command("uav1", CommandKind::land, 7));
  // Half a second on loopback is ample for a reliable sample to arrive; in as many steps of sim
  // time the vehicle climbs on (or holds at the top), and a land applied would show.
  for (int k = 0; k < 500; ++k) {
    node->serve();
    node->step();
    std::this_thread::sleep_for(1ms);
  }
  EXPECT_NE(node->sim().mission().state(), FlightState::landing);
  EXPECT_TRUE(node->sim().mission().state() == FlightState::taking_off ||
              node->sim().mission().state() == FlightState::holding);
  EXPECT_TRUE(applied(command("uav1", CommandKind::land, 8), FlightState::landing));
}

}  // namespace
