// A fleet across hosts found through a Fast DDS Discovery Server: two network namespaces joined by
// a veth pair with no multicast route stand for two hosts where multicast discovery cannot work.
// Host A runs the Discovery Server (fast-discovery-server, what `fastdds discovery` starts) and
// `sunfleet-station mission`; host B runs three sunfleet-vehicle processes. Every participant uses
// the sunfleet_discovery_client profile, pointed at the server's address in a copy of the QoS
// file. Needs root (CAP_SYS_ADMIN and CAP_NET_ADMIN); skipped, saying so, without it.
#include <sunfleet/test_files.hpp>
#include <sunfleet/test_support.hpp>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "sunfleet/field/generate.hpp"
#include "sunfleet/planner/fleet.hpp"
#include "sunfleet/process/child.hpp"
#include "sunfleet/two_hosts.hpp"

namespace sp = sunfleet::process;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

using sunfleet::test::read_all;
using Host = sunfleet::test::TwoHosts::Host;

class DiscoveryServer : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!hosts_.make()) GTEST_SKIP() << "needs root to make network namespaces";
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // The shipped QoS file with the server's address in place of 127.0.0.1.
    std::string qos = read_all(fs::path(SUNFLEET_SHARE_DIR) / "sunfleet_qos.xml");
    const std::string local = "<address>127.0.0.1</address><port>11811</port>";
    const auto at = qos.find(local);
    ASSERT_NE(at, std::string::npos) << "the discovery client profile's server locator moved";
    qos.replace(at, local.size(), "<address>" + server_address() + "</address><port>11811</port>");
    qos_file_ = dir_ / "sunfleet_qos.xml";
    std::ofstream(qos_file_) << qos;
  }

  sp::Child in(Host h, const std::string& program, std::vector<std::string> args, const std::string& log) const {
    return hosts_.start(h, program, std::move(args), log, {{"SUNFLEET_QOS_FILE", qos_file_.string()}});
  }
  std::string server_address() const { return hosts_.address(Host::a); }

  fs::path dir_ = fs::path(SUNFLEET_ARTIFACT_DIR) / "discovery_server";
  // No multicast on the link: discovery has to go through the server.
  sunfleet::test::TwoHosts hosts_{{.tag = "sd", .subnet = "10.78.0", .multicast = false, .logs = dir_}};
  fs::path qos_file_;
};

TEST_F(DiscoveryServer, AMissionFliesWithTheStationAndTheDronesOnDifferentHosts) {
  // The field of the harness's mission tests: 6 rows of 6 panels with 6 anomalies, 3 drones.
  const auto generated = sunfleet::field::generate(6, 6, 6, 5);
  sunfleet::field::write_generated(dir_ / "field", generated);
  const std::string field = (dir_ / "field" / "field.json").string();
  const std::string truth = (dir_ / "field" / "truth.json").string();
  const std::string domain = std::to_string(sunfleet::test::random_domain());
  const long before = hosts_.received(Host::b);

  sp::Child server = in(Host::a, "/usr/bin/fast-discovery-server", {"-i", "0", "-l", server_address(), "-p", "11811"},
                        "server.log");
  // The server runs before the fleet, as a service would: Fast DDS 2.9 clients that first pinged
  // it within about a second of its start were found only 8 to over 30 s later (measured here:
  // three drones and a station started with the server were not seen in 30 s; one second later,
  // the mission completes in about 13 s).
  ASSERT_TRUE(sunfleet::test::eventually(
      [&] { return read_all(dir_ / "server.log").find("Server is running") != std::string::npos; }, 10s))
      << read_all(dir_ / "server.log");
  std::this_thread::sleep_for(1s);
  std::vector<sp::Child> drones;
  const auto homes = sunfleet::planner::spread_homes(generated.field, 3);
  for (std::size_t i = 0; i < homes.size(); ++i) {
    const std::string id = "uav" + std::to_string(i + 1);
    drones.push_back(in(Host::b, SUNFLEET_VEHICLE_BIN,
                        {"--id", id, "--domain", domain, "--profile", "sunfleet_discovery_client", "--field", field,
                         "--truth", truth, "--speed", "8", "--home",
                         std::to_string(homes[i].x()) + "," + std::to_string(homes[i].y())},
                        id + ".log"));
  }
  sp::Child station = in(Host::a, SUNFLEET_STATION_BIN,
                         {"mission", "--field", field, "--truth", truth, "--drones", "3", "--out",
                          (dir_ / "out").string(), "--json", "--timeout", "90", "--wait-fleet", "30", "--domain",
                          domain, "--profile", "sunfleet_discovery_client"},
                         "station.log");
  const auto status = station.wait_for(150s);
  for (auto& d : drones) d.terminate();
  server.terminate();
  ASSERT_TRUE(status) << "the mission did not end\n" << read_all(dir_ / "station.log");
  const std::string log = read_all(dir_ / "station.log");
  EXPECT_EQ(status->kind, sp::ExitStatus::Kind::exited) << log;
  EXPECT_EQ(status->value, 0) << log;
  EXPECT_NE(log.find("\"outcome\":\"complete\""), std::string::npos) << log;
  // Discovery and data crossed the link: there is no other way between the namespaces but
  // shared memory, which carries no discovery.
  EXPECT_GT(hosts_.received(Host::b) - before, 100);
}

}  // namespace
