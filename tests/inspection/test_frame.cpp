// Decoding CameraFrame content with OpenCV, refusing what is broken, and the frame queue.

#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "sunfleet/inspection/frame.hpp"
#include "sunfleet/inspection/frame_queue.hpp"

namespace {

namespace si = sunfleet::inspection;
namespace sc = sunfleet::camera;

si::Frame jpeg_frame(int width = 640, int height = 480) {
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(40, 90, 30));
  cv::circle(image, {width / 2, height / 2}, 20, cv::Scalar(250, 250, 250), cv::FILLED);
  si::Frame f;
  f.vehicle_id = "uav7";
  f.frame_seq = 42;
  f.stamp_s = 3.5;
  f.pose = {.position = {1, 2, 5}, .attitude = {0, 0, 0}};
  f.intrinsics = sc::from_fov(width, height, 1.0);
  f.encoding = "jpeg";
  cv::imencode(".jpg", image, f.data);
  return f;
}

std::string problem(const si::Frame& f) {
  try {
    si::decode(f);
  } catch (const si::BadFrame& e) {
    return e.what();
  }
  return {};
}

TEST(Frame, AJpegFrameDecodesToItsAnnouncedSizeWithItsThermalChannel) {
  si::Frame f = jpeg_frame();
  cv::Mat thermal(480, 640, CV_8UC1, cv::Scalar(60));
  cv::imencode(".jpg", thermal, f.thermal_data);
  f.thermal_encoding = "jpeg";
  f.thermal_min_c = 10;
  f.thermal_max_c = 80;
  const auto image = si::decode(f);
  EXPECT_EQ(image.visible.size(), cv::Size(640, 480));
  EXPECT_EQ(image.visible.type(), CV_8UC3);
  EXPECT_GT(image.visible.at<cv::Vec3b>(240, 320)[0], 200);
  EXPECT_EQ(image.thermal.type(), CV_8UC1);
  EXPECT_NEAR(image.thermal.at<std::uint8_t>(10, 10), 60, 2);
  EXPECT_DOUBLE_EQ(image.thermal_max_c, 80);
}

TEST(Frame, ARawRgbFrameComesOutBgr) {
  si::Frame f = jpeg_frame(4, 2);
  f.encoding = "rgb8";
  f.data.assign(4 * 2 * 3, 0);
  f.data[0] = 255;  // pixel (0, 0) red
  const auto image = si::decode(f);
  EXPECT_EQ(image.visible.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 255));
}

TEST(Frame, TruncatedCorruptMisSizedAndUnknownFramesAreNamedAndRefused) {
  si::Frame truncated = jpeg_frame();
  truncated.data.resize(truncated.data.size() * 2 / 3);
  const std::string t = problem(truncated);
  EXPECT_NE(t.find("frame 42 of uav7"), std::string::npos) << t;
  EXPECT_NE(t.find("not a complete JPEG"), std::string::npos) << t;

  si::Frame garbage = jpeg_frame();
  std::fill(garbage.data.begin() + 2, garbage.data.end() - 2, 0x11);
  EXPECT_NE(problem(garbage).find("no frame header"), std::string::npos) << problem(garbage);

  si::Frame empty = jpeg_frame();
  empty.data.clear();
  EXPECT_NE(problem(empty).find("not a complete JPEG"), std::string::npos);

  si::Frame wrong_size = jpeg_frame();
  wrong_size.intrinsics = sc::from_fov(320, 240, 1.0);
  EXPECT_NE(problem(wrong_size).find("640x480 px, the frame announces 320x240"), std::string::npos)
      << problem(wrong_size);

  si::Frame raw = jpeg_frame();
  raw.encoding = "rgb8";
  EXPECT_NE(problem(raw).find("640x480 needs 921600"), std::string::npos) << problem(raw);

  si::Frame unknown = jpeg_frame();
  unknown.encoding = "png";
  EXPECT_NE(problem(unknown).find("unknown encoding 'png'"), std::string::npos);

  si::Frame no_focal = jpeg_frame();
  no_focal.intrinsics.fx = 0;
  EXPECT_NE(problem(no_focal).find("intrinsics: fx"), std::string::npos);

  si::Frame thermal_range = jpeg_frame();
  thermal_range.thermal_encoding = "mono8";
  thermal_range.thermal_data.assign(640 * 480, 0);
  thermal_range.thermal_min_c = thermal_range.thermal_max_c = 20;
  EXPECT_NE(problem(thermal_range).find("thermal range"), std::string::npos);
}

TEST(Frame, AJpegThatDeclaresAnotherSizeIsRefusedBeforeItIsDecoded) {
  // A header claiming 60000 x 60000 px would have libjpeg allocate about 10 GB.
  si::Frame liar = jpeg_frame();
  const std::uint8_t frame_header[] = {0xFF, 0xC0};
  const auto marker = std::search(liar.data.begin(), liar.data.end(), std::begin(frame_header), std::end(frame_header));
  ASSERT_NE(marker, liar.data.end());
  const auto sof = marker + 1;
  for (int i : {4, 6}) {  // height then width, big-endian, after the length and the precision
    *(sof + i) = 0xEA;
    *(sof + i + 1) = 0x60;
  }
  EXPECT_NE(problem(liar).find("the JPEG declares 60000x60000 px, the frame announces 640x480"), std::string::npos)
      << problem(liar);
}

TEST(Frame, AThumbnailIsASmallJpegAroundTheBoxClippedToTheImage) {
  const si::Frame f = jpeg_frame();
  const auto image = si::decode(f);
  const auto t = si::thumbnail(image, cv::Rect(300, 220, 40, 40), 0.9);
  EXPECT_EQ(t.width_px, 80);
  EXPECT_EQ(t.height_px, 80);
  EXPECT_TRUE(si::complete_jpeg(t.jpeg));
  EXPECT_EQ(cv::imdecode(t.jpeg, cv::IMREAD_COLOR).size(), cv::Size(80, 80));
  EXPECT_EQ(t.box, (sunfleet::report_store::PixelBox{20, 20, 40, 40})) << "the box in the crop";
  EXPECT_FALSE(t.thermal) << "the frame has no thermal channel";
  const auto corner = si::thumbnail(image, cv::Rect(0, 0, 10, 10), 0.5);
  EXPECT_EQ(corner.width_px, 37);  // a 64 px square centred on (5, 5), clipped at 0
  EXPECT_EQ(corner.box, (sunfleet::report_store::PixelBox{0, 0, 10, 10}));
  EXPECT_THROW(si::thumbnail(image, cv::Rect(700, 10, 10, 10), 0.5), std::invalid_argument);
}

TEST(Frame, AThumbnailKeepsTheThermalCropLosslessWithItsScale) {
  si::Frame f = jpeg_frame();
  f.thermal_encoding = "mono8";
  f.thermal_min_c = -20.0;
  f.thermal_max_c = 80.0;
  cv::Mat thermal(480, 640, CV_8UC1);
  cv::randu(thermal, 0, 256);  // every level, which JPEG would not keep
  f.thermal_data.assign(thermal.datastart, thermal.dataend);
  const auto t = si::thumbnail(si::decode(f), cv::Rect(300, 220, 40, 40), 0.9);
  ASSERT_TRUE(t.thermal);
  EXPECT_EQ(t.thermal->min_c, -20.0);
  EXPECT_EQ(t.thermal->max_c, 80.0);
  const cv::Mat back = cv::imdecode(t.thermal->png, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_8UC1);
  ASSERT_EQ(back.size(), cv::Size(80, 80));
  EXPECT_EQ(cv::countNonZero(back != thermal(cv::Rect(280, 200, 80, 80))), 0) << "the same crop, level for level";
}

TEST(FrameQueue, KeepsTheNewestFramesOfEachVehicleAndCountsWhatItDrops) {
  si::FrameQueue q(2);
  const auto frame = [](const std::string& v, std::uint64_t seq) {
    si::Frame f;
    f.vehicle_id = v;
    f.frame_seq = seq;
    return f;
  };
  EXPECT_FALSE(q.push(frame("a", 1)));
  EXPECT_FALSE(q.push(frame("b", 1)));
  EXPECT_FALSE(q.push(frame("a", 2)));
  EXPECT_TRUE(q.push(frame("a", 3)));  // a's frame 1 goes, b's stays
  EXPECT_EQ(q.size(), 3u);
  std::vector<std::pair<std::string, std::uint64_t>> order;
  while (auto f = q.pop(std::chrono::milliseconds(0))) order.emplace_back(f->vehicle_id, f->frame_seq);
  const std::vector<std::pair<std::string, std::uint64_t>> expected{{"b", 1}, {"a", 2}, {"a", 3}};
  EXPECT_EQ(order, expected);
  EXPECT_EQ(q.dropped().at("a"), 1u);
  EXPECT_FALSE(q.dropped().contains("b"));
}

TEST(FrameQueue, AClosedQueueHandsOutWhatWaitsThenEndsAWaitingWorker) {
  si::FrameQueue q(4);
  si::Frame f;
  f.vehicle_id = "a";
  q.push(f);
  std::thread closer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    q.close();
  });
  EXPECT_TRUE(q.pop(std::chrono::seconds(5)));
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(q.pop(std::chrono::seconds(5)));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
  closer.join();
  EXPECT_TRUE(q.push(f)) << "a closed queue takes nothing";
}

}  // namespace
