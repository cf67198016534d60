// The LAN profile, tested where it can do no harm: two network namespaces joined by a veth
// pair stand for two hosts on a LAN. A real sunfleet-vehicle runs in one, a listener in the
// other. Nothing here touches the machine's own interfaces. Needs root (CAP_SYS_ADMIN and
// CAP_NET_ADMIN); skipped, saying so, without it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "sunfleet/process/child.hpp"
#include "sunfleet/test_support.hpp"

namespace sp = sunfleet::process;
using namespace std::chrono_literals;

namespace {

/// Runs `ip` with the arguments; true when it succeeds.
bool ip(const std::vector<std::string>& args) {
  sp::Child child("/usr/sbin/ip", {.args = args, .env = {}, .log_file = {}});
  const auto status = child.wait_for(10s);
  return status && status->success();
}

/// Two namespaces "hosts" A (10.77.0.1/24) and B (10.77.0.2/24) on one link with multicast.
class TwoHosts : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string tag = std::to_string(::getpid());
    a_ = "sf-lan-a-" + tag;
    b_ = "sf-lan-b-" + tag;
    if (::geteuid() != 0 || !ip({"netns", "add", a_})) GTEST_SKIP() << "needs root to make network namespaces";
    ASSERT_TRUE(ip({"netns", "add", b_}));
    veth_b_ = "sfb" + tag;
    const std::string veth_a = "sfa" + tag, veth_b = veth_b_;
    ASSERT_TRUE(ip({"link", "add", veth_a, "netns", a_, "type", "veth", "peer", "name", veth_b, "netns", b_}));
    for (const auto& [ns, dev, address] : {std::tuple{a_, veth_a, "10.77.0.1/24"}, std::tuple{b_, veth_b, "10.77.0.2/24"}}) {
      ASSERT_TRUE(ip({"-n", ns, "link", "set", "lo", "up"}));
      ASSERT_TRUE(ip({"-n", ns, "addr", "add", address, "dev", dev}));
      ASSERT_TRUE(ip({"-n", ns, "link", "set", dev, "up", "multicast", "on"}));
      ASSERT_TRUE(ip({"-n", ns, "route", "add", "224.0.0.0/4", "dev", dev}));
    }
  }
  void TearDown() override {
    for (const auto& ns : {a_, b_}) {
      if (!ns.empty()) ip({"netns", "del", ns});
    }
  }

  /// `program` with `args` inside namespace `ns`.
  static sp::Child in(const std::string& ns, const std::string& program, std::vector<std::string> args,
                      const std::string& log) {
    args.insert(args.begin(), {"netns", "exec", ns, program});
    return sp::Child("/usr/sbin/ip", {.args = args, .env = {}, .log_file = std::string(SUNFLEET_ARTIFACT_DIR) + "/" + log});
  }

  /// Packets B's end of the link has received.
  long received_by_b() {
    const std::string out = "lan_rx_packets.txt";
    sp::Child cat = in(b_, "/bin/cat", {"/sys/class/net/" + veth_b_ + "/statistics/rx_packets"}, out);
    cat.wait_for(10s);
    long packets = -1;
    std::ifstream(std::string(SUNFLEET_ARTIFACT_DIR) + "/" + out) >> packets;
    return packets;
  }

  /// Whether a listener in B with `profile` hears a vehicle flying `profile` in A within `seconds`.
  bool heard_across(const std::string& profile, double seconds) {
    const std::string domain = std::to_string(sunfleet::test::random_domain());
    sp::Child vehicle = in(a_, SUNFLEET_VEHICLE_BIN, {"--id", "lan1", "--domain", domain, "--profile", profile},
                           "lan_vehicle_" + profile + ".log");
    sp::Child probe = in(b_, SUNFLEET_LAN_PROBE_BIN, {domain, profile, "lan1", std::to_string(seconds)},
                         "lan_probe_" + profile + ".log");
    const auto status = probe.wait_for(std::chrono::milliseconds(static_cast<int>(seconds * 1000) + 10000));
    vehicle.terminate();
    return status && status->success();
  }

  std::string a_, b_, veth_b_;
};

TEST_F(TwoHosts, LanProfileDiscoversAVehicleOnAnotherHost) {
  const long before = received_by_b();
  EXPECT_TRUE(heard_across("sunfleet_lan", 10.0));
  // The discovery went over the link, not only through shared memory, which both ends share.
  EXPECT_GT(received_by_b() - before, 5);
}

TEST_F(TwoHosts, LocalhostProfileStaysOnItsHost) { EXPECT_FALSE(heard_across("sunfleet_localhost", 3.0)); }

}  // namespace
