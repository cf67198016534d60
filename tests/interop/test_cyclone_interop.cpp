// A second DDS vendor follows a real sunfleet-vehicle: Eclipse Cyclone DDS, with types that idlc
// generated from the same idl/sunfleet.idl, sees the vehicle's telemetry and then, after SIGTERM,
// its clean exit as a dispose of the vehicle's own instance (NOT_ALIVE_DISPOSED with its key).
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "sunfleet/process/child.hpp"
#include "sunfleet/test_files.hpp"
#include "sunfleet/test_support.hpp"

namespace sp = sunfleet::process;
using namespace std::chrono_literals;
using sunfleet::test::eventually;
using sunfleet::test::read_all;

namespace {

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(CycloneInterop, FollowerSeesTelemetryThenTheVehicleDisposingItsInstance) {
  const std::string domain = std::to_string(sunfleet::test::random_domain());
  const std::filesystem::path logs = SUNFLEET_ARTIFACT_DIR;
  const auto follower_log = logs / "cyclone_follower.log";
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(sunfleet::test::scaled(45s));
  // The follower starts first so that it is matched before the first sample.
  sp::Child follower(sp::sibling_program("sunfleet-cyclone-follower"),
                     {.args = {"--domain", domain, "--seconds", std::to_string(seconds.count())},
                      .log_file = follower_log});
  sp::Child vehicle(sp::sibling_program("sunfleet-vehicle"),
                    {.args = {"--id", "uav1", "--domain", domain}, .log_file = logs / "cyclone_vehicle.log"});

  // Discovery across vendors goes by unicast announcements once a second, then 50 samples take
  // a second at 50 Hz.
  ASSERT_TRUE(eventually([&] { return contains(read_all(follower_log), "uav1: 50 sample(s)"); }, 20s))
      << "Cyclone did not see 50 telemetry samples of uav1:\n"
      << read_all(follower_log);

  const sp::ExitStatus stopped = vehicle.terminate(sunfleet::test::scaled(10s));
  EXPECT_TRUE(stopped.success()) << "vehicle: " << stopped.describe();
  // The follower ends by itself once the instance has left and the writer is gone.
  const auto ended = follower.wait_for(sunfleet::test::scaled(20s));
  const std::string seen = read_all(follower_log);
  ASSERT_TRUE(ended.has_value()) << "the follower did not end after the vehicle left:\n" << seen;
  EXPECT_TRUE(ended->success()) << "follower: " << ended->describe() << "\n" << seen;
  EXPECT_TRUE(contains(seen, "uav1: NOT_ALIVE_DISPOSED after")) << "no dispose of uav1 seen:\n" << seen;
  EXPECT_FALSE(contains(seen, "<no key for instance")) << "an event Cyclone could not map to a key:\n" << seen;
  EXPECT_FALSE(contains(seen, "on this instance")) << "a sample whose vehicle_id is not its instance's key:\n" << seen;
  EXPECT_TRUE(contains(seen, "uav1: NOT_ALIVE_DISPOSED at the end")) << seen;
}

}  // namespace
