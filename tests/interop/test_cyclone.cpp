// Cyclone DDS follows a sunfleet-vehicle (Fast DDS) on loopback and sees it leave cleanly: the
// vehicle disposes its telemetry instance when it ends on SIGTERM, and the other vendor gets that
// dispose for the right vehicle id. Fast DDS 2.9 sends a dispose as the instance's key hash only;
// with an unbounded string key that hash is an MD5 digest Cyclone cannot map back to a key
// ("keyhash is MD5 and can't be converted to key value") and the dispose is dropped, so the
// vehicle ids are bounded (string<11> in idl/sunfleet.idl: the key fits the 16-byte hash).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sunfleet/process/child.hpp"
#include "sunfleet/test_support.hpp"

namespace sp = sunfleet::process;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

std::string read_all(const fs::path& file) {
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Cyclone on 127.0.0.1 only, no multicast, discovering by unicast the port range Fast DDS's
/// localhost profile uses (participant indices 0..59).
constexpr const char* cyclone_config = R"(<CycloneDDS>
  <Domain id="any">
    <General>
      <Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>59</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
)";

TEST(Cyclone, SeesAVehicleLeaveCleanly) {
  const fs::path dir = fs::path(SUNFLEET_ARTIFACT_DIR) / "cyclone";
  fs::create_directories(dir);
  std::ofstream(dir / "cyclone.xml") << cyclone_config;
  const std::string domain = std::to_string(sunfleet::test::random_domain());
  const fs::path log = dir / "follow.log";
  sp::Child follow(SUNFLEET_CYCLONE_FOLLOW_BIN,
                   {.args = {domain, "40"},
                    .env = {{"CYCLONEDDS_URI", "file://" + (dir / "cyclone.xml").string()}},
                    .log_file = log});
  sp::Child vehicle(SUNFLEET_VEHICLE_BIN, {.args = {"--id", "uav1", "--domain", domain, "--speed", "2"},
                                           .env = {},
                                           .log_file = dir / "uav1.log"});
  ASSERT_TRUE(sunfleet::test::eventually([&] { return read_all(log).find("data uav1") != std::string::npos; }, 20s))
      << "Cyclone never got uav1's telemetry:\n" << read_all(log);
  const auto ended = vehicle.terminate(5s);
  EXPECT_TRUE(ended.success()) << ended.describe();
  EXPECT_TRUE(sunfleet::test::eventually([&] { return read_all(log).find("disposed uav1") != std::string::npos; }, 3s))
      << "Cyclone did not see uav1 dispose its telemetry:\n" << read_all(log);
  follow.kill();
}

}  // namespace
