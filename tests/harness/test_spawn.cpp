// sunfleet-station spawn: N vehicle processes at distinct homes on the test's domain, an exit
// reported and not restarted, all stopped on SIGTERM.
#include <sunfleet/test_files.hpp>
#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include <sunfleet/process/child.hpp>
#include <sunfleet/test_support.hpp>

#include "fleet_fixture.hpp"

namespace sh = sunfleet::harness;
namespace sp = sunfleet::process;
namespace ss = sunfleet::station;
using namespace std::chrono_literals;

namespace {

using sunfleet::test::read_all;

class Spawn : public sh::FleetFixture {};

}  // namespace

TEST_F(Spawn, StartsDistinctVehiclesReportsAnExitAndStopsTheRestOnSigterm) {
  const auto log = dir() / "spawn.log";
  sp::Child spawn(sp::sibling_program("sunfleet-station"),
                  {.args = {"spawn", "--drones", "3", "--domain", std::to_string(domain()), "--speed", "8",
                            "--log-dir", (dir() / "vehicles").string()},
                   .env = {},
                   .log_file = log});
  ss::StationNode& node = station();
  ASSERT_TRUE(sunfleet::test::eventually(
      [&] {
        const auto fleet = node.fleet().snapshot();
        return fleet.size() == 3 && std::all_of(fleet.begin(), fleet.end(), [](const ss::VehicleStatus& v) {
                 return v.link == ss::Link::online;
               });
      },
      15s))
      << read_all(log);
  std::set<std::pair<long, long>> homes;
  for (const ss::VehicleStatus& v : node.fleet().snapshot()) {
    homes.insert(
        {std::lround(v.telemetry.position_m.x() * 100), std::lround(v.telemetry.position_m.y() * 100)});
  }
  EXPECT_EQ(homes.size(), 3u);

  // The launcher logs every pid it started: kill uav2 behind its back.
  std::smatch m;
  const std::string text = read_all(log);
  ASSERT_TRUE(std::regex_search(text, m, std::regex("uav2: started \\(pid ([0-9]+)\\)"))) << text;
  ASSERT_EQ(::kill(static_cast<pid_t>(std::stol(m[1])), SIGKILL), 0);
  ASSERT_TRUE(sunfleet::test::eventually(
      [&] { return read_all(log).find("uav2 exited: signal 9") != std::string::npos; }, 5s))
      << read_all(log);
  ASSERT_TRUE(sunfleet::test::eventually(
      [&] {
        const auto v = node.fleet().find("uav2");
        return v && v->link != ss::Link::online;  // degraded now, lost after the link-loss time
      },
      5s));

  const sp::ExitStatus status = spawn.terminate(10s);
  EXPECT_TRUE(status.success()) << status.describe() << "\n" << read_all(log);
  // Not restarted: uav2 started once; the others stopped cleanly with the spawner.
  const std::string final_text = read_all(log);
  const std::regex started("uav2: started");
  EXPECT_EQ(std::distance(std::sregex_iterator(final_text.begin(), final_text.end(), started),
                          std::sregex_iterator()),
            1);
  EXPECT_NE(final_text.find("uav1 stopped (exit code 0)"), std::string::npos) << final_text;
  EXPECT_NE(final_text.find("uav3 stopped (exit code 0)"), std::string::npos) << final_text;
}
