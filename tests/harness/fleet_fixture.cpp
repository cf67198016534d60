#include <sunfleet/test_files.hpp>
#include "fleet_fixture.hpp"

#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <thread>
#include <sunfleet/test_support.hpp>

namespace sunfleet::harness {
namespace {

using namespace std::chrono_literals;

using sunfleet::test::read_all;

/// The last `count` lines of a text.
std::string tail(const std::string& text, std::size_t count) {
  std::size_t start = text.size();
  for (std::size_t lines = 0; start > 0 && lines <= count; --start) {
    if (text[start - 1] == '\n') ++lines;
  }
  return text.substr(start);
}

std::string number(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

}  // namespace

void FleetFixture::SetUp() {
  domain_ = test::random_domain();
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  dir_ = std::filesystem::path(SUNFLEET_ARTIFACT_DIR) / "harness" /
         (std::string(test->test_suite_name()) + "." + test->name());
  std::filesystem::remove_all(dir_);
  std::filesystem::create_directories(dir_);
  std::cout << "domain " << domain_ << ", logs in " << dir_.string() << "\n";
}

void FleetFixture::TearDown() {
  for (auto& [id, child] : vehicles_) {
    const process::ExitStatus status = child.terminate(3s);
    if (HasFailure()) {
      std::cout << "--- " << id << " (pid " << child.pid() << ", " << status.describe()
                << "), last lines of its log:\n"
                << tail(read_all(dir_ / (id + ".log")), 15);
    }
  }
  vehicles_.clear();
  station_.reset();
  // A SIGKILLed Fast DDS process leaves its shared-memory segment in /dev/shm; Fast DDS's tool
  // removes the segments whose owner is dead, and only those.
  if (killed_any_ && std::filesystem::exists("/usr/bin/fastdds")) {
    process::Child clean("/usr/bin/fastdds",
                         {.args = {"shm", "clean"}, .log_file = dir_ / "shm_clean.log"});
    if (!clean.wait_for(20s)) std::cout << "note: 'fastdds shm clean' did not finish in 20 s\n";
  }
}

std::filesystem::path FleetFixture::field_file() {
  return std::filesystem::path(SUNFLEET_TEST_DATA_DIR) / "field_harness.json";
}

void FleetFixture::start_vehicle(const VehicleSpec& spec) {
  ASSERT_FALSE(vehicles_.contains(spec.id)) << spec.id << " started twice";
  std::vector<std::string> args{"--id", spec.id, "--domain", std::to_string(domain_), "--field",
                                (spec.field.empty() ? field_file() : spec.field).string(), "--speed",
                                number(spec.speed), "--home", number(spec.home.x()) + "," + number(spec.home.y())};
  if (!spec.truth.empty()) args.insert(args.end(), {"--truth", spec.truth.string()});
  args.insert(args.end(), spec.extra_args.begin(), spec.extra_args.end());
  try {
    vehicles_.emplace(
        spec.id,
        process::Child(process::sibling_program("sunfleet-vehicle"),
                       {.args = args, .env = {}, .log_file = dir_ / (spec.id + ".log")}));
  } catch (const std::runtime_error& e) {
    FAIL() << e.what();
  }
}

void FleetFixture::kill_vehicle(const std::string& id) {
  ASSERT_TRUE(vehicles_.contains(id)) << "no vehicle " << id;
  vehicles_.at(id).kill();
  vehicles_.erase(id);  // reaped; the id may be started again, as a restarted vehicle
  killed_any_ = true;
}

station::StationNode& FleetFixture::station(station::StationConfig config) {
  if (!station_) {
    config.domain = domain_;
    station_ = std::make_unique<station::StationNode>(std::move(config));
  }
  return *station_;
}

::testing::AssertionResult FleetFixture::wait_online(const std::vector<std::string>& ids,
                                                     std::chrono::milliseconds timeout) {
  timeout = test::scaled(timeout);
  const auto end = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    std::vector<std::string> missing;
    for (const auto& id : ids) {
      const auto v = station().fleet().find(id);
      if (!v || v->link != station::Link::online) missing.push_back(id);
    }
    if (missing.empty()) return ::testing::AssertionSuccess();
    for (const auto& id : missing) {
      const auto child = vehicles_.find(id);
      if (child != vehicles_.end() && !child->second.running()) {
        return ::testing::AssertionFailure()
               << id << " exited (" << child->second.wait_for(0ms)->describe() << "), see "
               << (dir_ / (id + ".log")).string();
      }
    }
    if (std::chrono::steady_clock::now() > end) {
      auto failure = ::testing::AssertionFailure()
                     << "not online after " << timeout.count() << " ms:";
      for (const auto& id : missing) failure << " " << id;
      return failure;
    }
    std::this_thread::sleep_for(20ms);
  }
}

CliRun FleetFixture::run_station_cli(std::vector<std::string> args,
                                     std::chrono::milliseconds timeout) {
  args.insert(args.end(), {"--domain", std::to_string(domain_)});
  const auto log = dir_ / ("station-cli-" + std::to_string(++cli_runs_) + ".log");
  process::Child cli(process::sibling_program("sunfleet-station"),
                     {.args = args, .env = {}, .log_file = log});
  const auto status = cli.wait_for(test::scaled(timeout));
  CliRun run{.status = status ? *status : cli.kill(), .output = read_all(log), .json = {}};
  std::istringstream lines(run.output);
  for (std::string line; std::getline(lines, line);) {
    if (line.starts_with('{')) run.json.push_back(nlohmann::json::parse(line));
  }
  return run;
}

}  // namespace sunfleet::harness
