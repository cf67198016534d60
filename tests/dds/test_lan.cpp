// The LAN profile, tested where it can do no harm: two network namespaces joined by a veth
// pair stand for two hosts on a LAN. A real sunfleet-vehicle runs in one, a listener in the
// other. Nothing here touches the machine's own interfaces. Needs root (CAP_SYS_ADMIN and
// CAP_NET_ADMIN); skipped, saying so, without it.
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "sunfleet/process/child.hpp"
#include "sunfleet/test_support.hpp"
#include "sunfleet/two_hosts.hpp"

namespace sp = sunfleet::process;
using Host = sunfleet::test::TwoHosts::Host;
using namespace std::chrono_literals;

namespace {

/// Hosts A (10.77.0.1/24) and B (10.77.0.2/24) on one link with multicast.
class TwoHosts : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!hosts_.make()) GTEST_SKIP() << "needs root to make network namespaces";
  }

  /// Whether a listener in B with `profile` hears a vehicle flying `profile` in A within `seconds`.
  bool heard_across(const std::string& profile, double seconds) {
    const std::string domain = std::to_string(sunfleet::test::random_domain());
    sp::Child vehicle = hosts_.start(Host::a, SUNFLEET_VEHICLE_BIN, {"--id", "lan1", "--domain", domain, "--profile", profile},
                                      "lan_vehicle_" + profile + ".log");
    sp::Child probe = hosts_.start(Host::b, SUNFLEET_LAN_PROBE_BIN, {domain, profile, "lan1", std::to_string(seconds)},
                                    "lan_probe_" + profile + ".log");
    const auto status = probe.wait_for(std::chrono::milliseconds(static_cast<int>(seconds * 1000) + 10000));
    vehicle.terminate();
    return status && status->success();
  }

  sunfleet::test::TwoHosts hosts_{{.tag = "sf", .subnet = "10.77.0", .multicast = true, .logs = SUNFLEET_ARTIFACT_DIR}};
};

TEST_F(TwoHosts, LanProfileDiscoversAVehicleOnAnotherHost) {
  const long before = hosts_.received(Host::b);
  EXPECT_TRUE(heard_across("sunfleet_lan", 10.0));
  // The discovery went over the link, not only through shared memory, which both ends share.
  EXPECT_GT(hosts_.received(Host::b) - before, 5);
}

TEST_F(TwoHosts, LocalhostProfileStaysOnItsHost) { EXPECT_FALSE(heard_across("sunfleet_localhost", 3.0)); }

}  // namespace
