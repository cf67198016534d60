// The parts of the vehicle process's loop that are not DDS: pacing to the wall clock, telling
// repeated commands from new ones, encoding frames.
#include <gtest/gtest.h>

#include <chrono>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "sunfleet/vehicle/command_filter.hpp"
#include "sunfleet/vehicle/frame_encoding.hpp"
#include "sunfleet/vehicle/pacer.hpp"

namespace sunfleet::vehicle {
namespace {

using namespace std::chrono_literals;
using Clock = Pacer::Clock;

TEST(Pacer, HandsOutTheStepsDueAtTheWallTime) {
  const Clock::time_point t0{};
  Pacer p(0.001, 2.0, t0, 100);  // 1 ms steps at twice real time: one step per 0.5 ms
  EXPECT_EQ(p.due(t0), 0);
  EXPECT_EQ(p.due(t0 + 5ms), 10);
  EXPECT_FALSE(p.behind());
  EXPECT_EQ(p.due(t0 + 5ms), 0) << "steps handed out once";
  EXPECT_EQ(p.due(t0 + 7500us), 5);
  EXPECT_EQ(p.done(), 15);
  // The next step (16) is due at 8 ms; a wake is never sooner than the tick.
  EXPECT_EQ(p.next_wake(t0 + 7500us, 0ms), t0 + 8ms);
  EXPECT_EQ(p.next_wake(t0 + 7500us, 1ms), t0 + 8500us);
}

TEST(Pacer, LetsLagBeyondTheBatchGoInsteadOfCatchingUp) {
  const Clock::time_point t0{};
  Pacer p(0.001, 1.0, t0, 100);
  EXPECT_EQ(p.due(t0 + 1s), 100) << "at most one batch";
  EXPECT_TRUE(p.behind());
  // The 900 steps beyond the batch are dropped: 10 ms later 10 more are due, not 910.
  EXPECT_EQ(p.due(t0 + 1010ms), 10);
  EXPECT_FALSE(p.behind());
  EXPECT_THROW(Pacer(0.0, 1.0, t0, 100), std::invalid_argument);
  EXPECT_THROW(Pacer(0.001, 0.0, t0, 100), std::invalid_argument);
}

TEST(CommandFilter, AppliesEachCommandOnce) {
  CommandFilter f;
  EXPECT_TRUE(f.fresh(7));
  EXPECT_FALSE(f.fresh(7)) << "the same sample again";
  EXPECT_TRUE(f.fresh(8));
  EXPECT_TRUE(f.fresh(3)) << "a restarted station numbers anew";
  EXPECT_FALSE(f.fresh(3));
}

renderer::Frame frame(bool thermal) {
  renderer::Frame f;
  f.visible = cv::Mat(48, 64, CV_8UC3, cv::Scalar(40, 120, 200));
  if (thermal) {
    f.thermal = cv::Mat(48, 64, CV_8UC1);
    for (int r = 0; r < f.thermal.rows; ++r) {
      for (int c = 0; c < f.thermal.cols; ++c) f.thermal.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(r + c);
    }
  }
  return f;
}

TEST(FrameEncoding, VisibleAsJpegThermalRawOrJpeg) {
  const renderer::Frame f = frame(true);
  const EncodedFrame raw = encode(f, 90, "mono8");
  const cv::Mat visible = cv::imdecode(raw.visible, cv::IMREAD_COLOR);
  ASSERT_FALSE(visible.empty());
  EXPECT_EQ(visible.size(), f.visible.size());
  EXPECT_EQ(raw.thermal_encoding, "mono8");
  ASSERT_EQ(raw.thermal.size(), f.thermal.total());
  EXPECT_EQ(raw.thermal[65], f.thermal.at<std::uint8_t>(1, 1));
  const EncodedFrame jpeg = encode(f, 90, "jpeg");
  EXPECT_EQ(jpeg.thermal_encoding, "jpeg");
  EXPECT_EQ(cv::imdecode(jpeg.thermal, cv::IMREAD_GRAYSCALE).size(), f.thermal.size());
  EXPECT_LT(encode(f, 10, "mono8").visible.size(), encode(f, 100, "mono8").visible.size());
}

TEST(FrameEncoding, NoThermalChannelNoThermalDataAndUnknownEncodingsAreNamed) {
  const EncodedFrame e = encode(frame(false), 90, "mono8");
  EXPECT_TRUE(e.thermal_encoding.empty());
  EXPECT_TRUE(e.thermal.empty());
  EXPECT_THROW(encode(frame(true), 90, "png"), std::invalid_argument);
}

}  // namespace
}  // namespace sunfleet::vehicle
