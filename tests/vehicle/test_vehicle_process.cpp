// The real sunfleet-vehicle process on a random domain: its telemetry arrives, a plan is
// acknowledged, a NaN plan is rejected with its reason, a takeoff command is obeyed and paced
// to --speed, SIGTERM ends it cleanly.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <iostream>
#include <limits>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <sunfleet/dds/participant.hpp>
#include <thread>
#include <vector>
#include <sunfleet/test_support.hpp>

extern char** environ;

namespace {

using sunfleet::test::random_domain;
using sunfleet::test::eventually;

namespace sd = sunfleet::dds_io;
namespace msg = sunfleet::msg;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr const char* kVehicle = "uav-process";
constexpr double kSpeed = 5.0;

/// Samples handed over from listener threads to the test thread.
template <class T>
class Inbox {
 public:
  void push(const T& value) {
    const std::lock_guard lock(mutex_);
    values_.push_back(value);
  }
  std::vector<T> values() const {
    const std::lock_guard lock(mutex_);
    return values_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<T> values_;
};

std::optional<msg::MissionAck> ack_of(const Inbox<msg::MissionAck>& acks, const std::string& plan) {
  for (const auto& a : acks.values()) {
    if (a.plan_id() == plan) return a;
  }
  return std::nullopt;
}

msg::MissionPlan plan(const std::string& id, double x) {
  msg::MissionPlan p;
  p.vehicle_id(kVehicle);
  p.plan_id(id);
  for (const double wx : {x, 2.0}) {
    msg::Waypoint w;
    w.position_m({wx, 1.0, 3.0});
    w.speed_mps(1.5);
    p.waypoints().push_back(w);
  }
  return p;
}

class VehicleProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string domain = std::to_string(domain_);
    std::vector<std::string> args{
        SUNFLEET_VEHICLE_BIN,  "--id", kVehicle, "--domain", domain, "--speed",
        std::to_string(kSpeed)};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ASSERT_EQ(posix_spawn(&pid_, SUNFLEET_VEHICLE_BIN, nullptr, nullptr, argv.data(), environ), 0)
        << "cannot start " << SUNFLEET_VEHICLE_BIN;
  }

  /// Whatever happened in the test, the child does not outlive it.
  void TearDown() override {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }

  /// Waits up to `timeout` for the child to exit; its wait status, or empty.
  std::optional<int> wait_exit(std::chrono::milliseconds timeout) {
    const auto end = Clock::now() + timeout;
    int status = 0;
    while (Clock::now() < end) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = 0;
        return status;
      }
      std::this_thread::sleep_for(5ms);
    }
    return std::nullopt;
  }

  int domain_ = random_domain();
  pid_t pid_ = 0;
};

TEST_F(VehicleProcess, PublishesTelemetryAnswersPlansAndStopsOnSigterm) {
  const sd::Participant station({.domain = domain_, .name = "test-station"});
  struct Seen {
    msg::Telemetry telemetry;
    Clock::time_point at;
  };
  Inbox<Seen> telemetry;
  Inbox<msg::MissionAck> acks;
  sd::ReaderCallbacks<msg::Telemetry> on_telemetry;
  on_telemetry.on_sample = [&](const msg::Telemetry& t, const sd::SampleInfo&) {
    telemetry.push({t, Clock::now()});
  };
  sd::ReaderCallbacks<msg::MissionAck> on_ack;
  on_ack.on_sample = [&](const msg::MissionAck& a, const sd::SampleInfo&) { acks.push(a); };
  const auto telemetry_reader = station.reader<msg::Telemetry>(std::move(on_telemetry));
  const auto ack_reader = station.reader<msg::MissionAck>(std::move(on_ack));
  auto plans = station.writer<msg::MissionPlan>();

  ASSERT_TRUE(eventually([&] { return telemetry.values().size() >= 20; }, 15s))
      << "no telemetry from the vehicle";
  const auto first = telemetry.values();
  EXPECT_EQ(first.back().telemetry.vehicle_id(), kVehicle);
  EXPECT_EQ(first.back().telemetry.state(), msg::FLIGHT_STATE_IDLE);
  EXPECT_EQ(first.back().telemetry.plan_id(), "");
  EXPECT_EQ(first.back().telemetry.waypoint_index(), -1);
  EXPECT_DOUBLE_EQ(first.back().telemetry.battery_percent(), 100.0);
  EXPECT_DOUBLE_EQ(first.back().telemetry.battery_voltage_v(), 12.6);

  ASSERT_TRUE(ack_reader.wait_for_writers(1, 5s));
  plans.write(plan("good", 4.0));
  ASSERT_TRUE(eventually([&] { return ack_of(acks, "good").has_value(); }, 5s)) << "no ack";
  EXPECT_TRUE(ack_of(acks, "good")->accepted()) << ack_of(acks, "good")->reason();
  EXPECT_EQ(ack_of(acks, "good")->vehicle_id(), kVehicle);

  msg::MissionPlan nan = plan("nan", std::numeric_limits<double>::quiet_NaN());
  plans.write(nan);
  ASSERT_TRUE(eventually([&] { return ack_of(acks, "nan").has_value(); }, 5s)) << "no ack";
  EXPECT_FALSE(ack_of(acks, "nan")->accepted());
  EXPECT_EQ(ack_of(acks, "nan")->reason(), "waypoint 0: position_m[0] is NaN");

  // Another vehicle's plan on the same topic is none of its business.
  msg::MissionPlan other = plan("other", 1.0);
  other.vehicle_id("uav-other");
  plans.write(other);

  auto commands = station.writer<msg::Command>();
  ASSERT_TRUE(commands.wait_for_readers(1, 5s));
  msg::Command takeoff;
  takeoff.vehicle_id(kVehicle);
  takeoff.command_seq(1);
  takeoff.kind(msg::COMMAND_KIND_TAKEOFF);
  commands.write(takeoff);
  const auto airborne_from = telemetry.values().size();
  ASSERT_TRUE(eventually(
      [&] {
        const auto all = telemetry.values();
        return all.size() >= airborne_from + 100 &&
               all.back().telemetry.state() == msg::FLIGHT_STATE_TAKING_OFF;
      },
      5s))
      << "no takeoff";
  const auto all = telemetry.values();
  const Seen& last = all.back();
  EXPECT_EQ(last.telemetry.plan_id(), "good") << "the rejected plan changed the loaded one";
  EXPECT_EQ(last.telemetry.waypoint_index(), 0);
  EXPECT_GT(last.telemetry.position_m()[2], 0.0);
  EXPECT_LT(last.telemetry.battery_percent(), 100.0);
  EXPECT_FALSE(ack_of(acks, "other").has_value());

  // Sim time against wall time over the last 100 samples, in flight: the pacing of --speed.
  const Seen& from = all[all.size() - 100];
  const double sim = last.telemetry.stamp_s() - from.telemetry.stamp_s();
  const double wall = std::chrono::duration<double>(last.at - from.at).count();
  EXPECT_NEAR(sim / 99.0, 0.02, 1e-6) << "50 Hz in sim time";
  // 0.4 s of wall time: on 2 cores shared with other tests a stall of 80 ms is 20 % of it.
  EXPECT_NEAR(sim / wall, kSpeed, 0.2 * kSpeed);
  std::cout << "telemetry every " << sim / 99.0 << " s of sim time; sim/wall " << sim / wall
            << " at --speed " << kSpeed << "\n";
  ::testing::Test::RecordProperty("real_time_factor", std::to_string(sim / wall));

  const auto sent = Clock::now();
  ASSERT_EQ(kill(pid_, SIGTERM), 0);
  const auto status = wait_exit(2s);
  ASSERT_TRUE(status.has_value()) << "still running 2 s after SIGTERM";
  EXPECT_TRUE(WIFEXITED(*status));
  EXPECT_EQ(WEXITSTATUS(*status), 0);
  std::cout << "exited " << std::chrono::duration<double, std::milli>(Clock::now() - sent).count()
            << " ms after SIGTERM\n";
}

/// Runs the vehicle with `args` and returns its exit code; one still running after 5 s is
/// killed (-1).
int exit_code(std::vector<std::string> args) {
  args.insert(args.begin(), SUNFLEET_VEHICLE_BIN);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, SUNFLEET_VEHICLE_BIN, nullptr, nullptr, argv.data(), environ) != 0) {
    return -1;
  }
  int status = 0;
  if (!eventually([&] { return waitpid(pid, &status, WNOHANG) == pid; }, 5s)) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(VehicleArguments, BadArgumentsAndFilesExitWithTwo) {
  const std::string domain = std::to_string(random_domain());
  EXPECT_EQ(exit_code({"--domain", domain}), 2) << "--id is required";
  EXPECT_EQ(exit_code({"--id", "u", "--field", "/nonexistent/field.json"}), 2);
  EXPECT_EQ(exit_code({"--id", "u", "--speed", "-1"}), 2);
  EXPECT_EQ(exit_code({"--id", "u", "--home", "1"}), 2);
  EXPECT_EQ(exit_code({"--id", "u", "--domain", "500"}), 2);
  EXPECT_EQ(exit_code({"--id", "u", "--gains", SUNFLEET_TEST_DATA_DIR "/field_u.json"}), 2);
  EXPECT_EQ(exit_code({"--id", "u", "--field", SUNFLEET_TEST_DATA_DIR "/field_u.json", "--home",
                       "15,15"}),
            2);
  EXPECT_EQ(exit_code({"--id", "u", "--profile", "no_such_profile", "--domain", domain}), 2);
  EXPECT_EQ(exit_code({"--id", "uav-123456789", "--domain", domain}), 2) << "13 characters do not fit the key";
}

}  // namespace
