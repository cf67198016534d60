// The real sunfleet-vehicle process with its camera: flown over the shipped field with its
// ground truth, it publishes one CameraFrame per capture, numbered, stamped with the capture's
// sim time, the estimated pose and the intrinsics, with a JPEG visible image and a mono8
// thermal channel.
#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <thread>
#include <sunfleet/dds/participant.hpp>
#include <sunfleet/test_support.hpp>
#include <vector>

#include "sunfleet/process/child.hpp"

namespace {

namespace sd = sunfleet::dds_io;
namespace msg = sunfleet::msg;
using namespace std::chrono_literals;

constexpr const char* kVehicle = "uav-camera";

msg::Waypoint waypoint(double x, double y, double z, bool capture) {
  msg::Waypoint w;
  w.position_m({x, y, z});
  w.speed_mps(3.0);
  w.capture(capture);
  return w;
}

TEST(VehicleCamera, PublishesOneFramePerCapture) {
  const int domain = sunfleet::test::random_domain();
  const std::string share = SUNFLEET_SHARE_DIR;
  // 8 times real time, slowed by the time scale of an instrumented build: a camera that cannot
  // render and encode a capture in time drops it (and counts it), and this test wants every one.
  const std::string speed = std::to_string(8.0 / sunfleet::test::time_scale());
  sunfleet::process::Child vehicle(
      SUNFLEET_VEHICLE_BIN,
      {.args = {"--id", kVehicle, "--domain", std::to_string(domain), "--speed", speed, "--field",
                share + "/default_field.json", "--truth", share + "/default_truth.json"},
       .env = {},
       .log_file = std::string(SUNFLEET_ARTIFACT_DIR) + "/vehicle_camera_test.log"});
  const sd::Participant station({.domain = domain, .name = "test-station"});
  std::mutex mutex;
  std::vector<msg::CameraFrame> frames;
  bool done = false;
  sd::ReaderCallbacks<msg::CameraFrame> on_frame;
  on_frame.on_sample = [&](const msg::CameraFrame& f, const sd::SampleInfo&) {
    const std::lock_guard lock(mutex);
    frames.push_back(f);
  };
  sd::ReaderCallbacks<msg::Telemetry> on_telemetry;
  on_telemetry.on_sample = [&](const msg::Telemetry& t, const sd::SampleInfo&) {
    const std::lock_guard lock(mutex);
    done = done || (t.plan_id() == "camera" && t.state() == msg::FLIGHT_STATE_HOLDING);
  };
  const auto frame_reader = station.reader<msg::CameraFrame>(std::move(on_frame));
  const auto telemetry_reader = station.reader<msg::Telemetry>(std::move(on_telemetry));
  auto plans = station.writer<msg::MissionPlan>();
  auto commands = station.writer<msg::Command>();

  // Along row 1 of the field at 8 m, shooting every metre of the 6 m capture leg and on arrival.
  msg::MissionPlan plan;
  plan.vehicle_id(kVehicle);
  plan.plan_id("camera");
  plan.capture_spacing_m(1.0);
  plan.waypoints({waypoint(2.0, 0.9, 8.0, false), waypoint(8.0, 0.9, 8.0, true)});
  msg::Command takeoff;
  takeoff.vehicle_id(kVehicle);
  takeoff.command_seq(1);
  takeoff.kind(msg::COMMAND_KIND_TAKEOFF);
  ASSERT_TRUE(sunfleet::test::eventually(
      [&] {
        plans.write(plan);
        commands.write(takeoff);
        const std::lock_guard lock(mutex);
        return done;
      },
      sunfleet::test::scaled(60s)))
      << "the plan was not flown";
  std::this_thread::sleep_for(500ms);  // the last frame is rendered after the arrival

  const std::lock_guard lock(mutex);
  EXPECT_GT(frames.at(0).frame_seq(), std::uint64_t{1'700'000'000'000'000}) << "not numbered from the run's start time";
  // Six spaced shots and the arrival shot (the sixth may coincide with it).
  ASSERT_GE(frames.size(), 6U);
  ASSERT_LE(frames.size(), 7U);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const msg::CameraFrame& f = frames[i];
    EXPECT_EQ(f.vehicle_id(), kVehicle);
    // Numbered on from the run's start in microseconds since the epoch: unique across restarts.
    EXPECT_EQ(f.frame_seq(), frames[0].frame_seq() + i);
    if (i > 0) {
      EXPECT_GE(f.stamp_s() - frames[i - 1].stamp_s(), 0.1 - 1e-9) << "at most 10 frames a second";
    }
    EXPECT_NEAR(f.position_m()[2], 8.0, 0.1);
    EXPECT_NEAR(f.position_m()[1], 0.9, 0.1);
    EXPECT_GE(f.position_m()[0], 2.5);
    EXPECT_LE(f.position_m()[0], 8.1);
    EXPECT_EQ(f.intrinsics().width_px(), 640U);
    EXPECT_EQ(f.intrinsics().height_px(), 480U);
    EXPECT_EQ(f.encoding(), "jpeg");
    const cv::Mat visible = cv::imdecode(f.data(), cv::IMREAD_COLOR);
    ASSERT_EQ(visible.cols, 640);
    ASSERT_EQ(visible.rows, 480);
    EXPECT_EQ(f.thermal_encoding(), "mono8");
    EXPECT_EQ(f.thermal_data().size(), 640U * 480U);
    EXPECT_LT(f.thermal_min_c(), f.thermal_max_c());
    if (i == 2) cv::imwrite(std::string(SUNFLEET_ARTIFACT_DIR) + "/vision/vehicle_frame.png", visible);
  }
  EXPECT_TRUE(vehicle.terminate().success());
}

}  // namespace
