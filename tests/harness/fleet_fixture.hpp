#pragma once
// The fleet as real processes for tests: sunfleet-vehicle processes on a random DDS domain, a
// station in this process (or sunfleet-station runs), every wait bounded, every child killed by
// pid at the end of each test whatever happened.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <sunfleet/process/child.hpp>
#include <sunfleet/station/station_node.hpp>

namespace sunfleet::harness {

struct VehicleSpec {
  std::string id;
  Eigen::Vector2d home = Eigen::Vector2d::Zero();  ///< m, inside field_file()'s geofence
  /// Sim time per wall time: missions of minutes take seconds.
  double speed = 8.0;
  /// The field it flies over; empty: field_file().
  std::filesystem::path field{};
  /// Ground truth its camera sees on the field; empty: no camera scene (a clean field).
  std::filesystem::path truth{};
  /// Appended to its command line (--link-timeout 60, say).
  std::vector<std::string> extra_args{};
};

/// What a sunfleet-station run printed and how it ended.
struct CliRun {
  process::ExitStatus status;
  std::string output;  ///< stdout and stderr
  /// The lines of output that are JSON objects (what --json prints), parsed.
  std::vector<nlohmann::json> json;
};

class FleetFixture : public ::testing::Test {
 protected:
  void SetUp() override;
  /// Stops every vehicle (SIGTERM, then SIGKILL), shows their logs when the test failed.
  void TearDown() override;

  int domain() const { return domain_; }
  /// The test's folder under the artifact dir: vehicle and CLI logs.
  const std::filesystem::path& dir() const { return dir_; }
  /// A field whose geofence is the rectangle x ∈ [-5, 45] m, y ∈ [-5, 25] m; only "geofence" is
  /// given, the key the vehicle reads, so the vehicle's default altitude limits apply.
  static std::filesystem::path field_file();

  /// Starts a vehicle process on the test's domain with its field (field_file() by default). Fails the test (fatal)
  /// when the program cannot start.
  void start_vehicle(const VehicleSpec& spec);
  /// SIGKILLs a vehicle now (no clean shutdown, no goodbye on DDS); its id may then be started
  /// again.
  void kill_vehicle(const std::string& id);
  /// The pid of a running vehicle, to signal it (SIGSTOP, SIGCONT).
  pid_t vehicle_pid(const std::string& id) const { return vehicles_.at(id).pid(); }
  /// Says that the test SIGKILLed a DDS process of its own (a station), so that TearDown
  /// removes the shared-memory segments it left.
  void killed_a_process() { killed_any_ = true; }

  /// The station in this process, created on first use with `config` (its domain is the test's).
  station::StationNode& station(station::StationConfig config = {});
  /// Waits up to `timeout` (test::scaled()) until the station sees every vehicle of `ids` online;
  /// fails at once when one of their processes has exited.
  ::testing::AssertionResult wait_online(const std::vector<std::string>& ids,
                                         std::chrono::milliseconds timeout);

  /// Runs sunfleet-station with `args` and `--domain`, killing it after `timeout` (test::scaled()).
  CliRun run_station_cli(std::vector<std::string> args, std::chrono::milliseconds timeout);

 private:
  int domain_ = 0;
  std::filesystem::path dir_;
  std::map<std::string, process::Child> vehicles_;
  bool killed_any_ = false;
  int cli_runs_ = 0;
  std::unique_ptr<station::StationNode> station_;
};

}  // namespace sunfleet::harness
