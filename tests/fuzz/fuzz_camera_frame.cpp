// Arbitrary CameraFrame content, as the station receives it, through inspection::decode: NaN and
// infinite poses, unknown encodings, raw images of the wrong size, and JPEGs that lie, among them
// a real JPEG whose header claims another size (up to 65535 x 65535, which decoded would take
// gigabytes). What decode accepts must be the size the frame announces.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include <sunfleet/inspection/frame.hpp>

namespace in = sunfleet::inspection;

namespace {

/// A small real JPEG, the seed every lying variant is made from.
const std::vector<std::uint8_t>& small_jpeg() {
  static const std::vector<std::uint8_t> bytes = [] {
    cv::Mat image(48, 64, CV_8UC3, cv::Scalar(40, 90, 160));
    cv::rectangle(image, cv::Rect(10, 10, 20, 12), cv::Scalar(250, 250, 250), cv::FILLED);
    std::vector<std::uint8_t> out;
    cv::imencode(".jpg", image, out);
    return out;
  }();
  return bytes;
}

double number(FuzzedDataProvider& data, double lo, double hi) {
  return data.ConsumeBool() ? data.ConsumeFloatingPointInRange(lo, hi) : data.ConsumeFloatingPoint<double>();
}

std::vector<std::uint8_t> image_bytes(FuzzedDataProvider& data) {
  switch (data.ConsumeIntegralInRange(0, 2)) {
    case 0:
      return data.ConsumeBytes<std::uint8_t>(data.ConsumeIntegralInRange<std::size_t>(0, 1 << 16));
    case 1: {
      // The real JPEG with a few bytes overwritten: its frame header (size, components) among them.
      std::vector<std::uint8_t> jpeg = small_jpeg();
      const int patches = data.ConsumeIntegralInRange(0, 8);
      for (int i = 0; i < patches; ++i) {
        jpeg[data.ConsumeIntegralInRange<std::size_t>(0, jpeg.size() - 1)] = data.ConsumeIntegral<std::uint8_t>();
      }
      return jpeg;
    }
    default:
      return std::vector<std::uint8_t>(data.ConsumeIntegralInRange<std::size_t>(0, 64 * 48 * 3 + 8),
                                       data.ConsumeIntegral<std::uint8_t>());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  FuzzedDataProvider data(bytes, size);
  in::Frame f;
  f.vehicle_id = data.ConsumeRandomLengthString(300);
  f.frame_seq = data.ConsumeIntegral<std::uint64_t>();
  f.stamp_s = number(data, 0.0, 1e4);
  for (int i = 0; i < 3; ++i) {
    f.pose.position[i] = number(data, -50.0, 50.0);
    f.pose.attitude[i] = number(data, -3.2, 3.2);
  }
  const bool plausible = data.ConsumeBool();
  f.intrinsics.width = plausible ? 64 : data.ConsumeIntegral<int>();
  f.intrinsics.height = plausible ? 48 : data.ConsumeIntegral<int>();
  f.intrinsics.fx = number(data, 1.0, 2000.0);
  f.intrinsics.fy = number(data, 1.0, 2000.0);
  f.intrinsics.cx = number(data, 0.0, 64.0);
  f.intrinsics.cy = number(data, 0.0, 48.0);
  constexpr const char* encodings[] = {"jpeg", "rgb8", "mono8", "", "png"};
  f.encoding = encodings[data.ConsumeIntegralInRange(0, 4)];
  f.data = image_bytes(data);
  f.thermal_encoding = encodings[data.ConsumeIntegralInRange(0, 4)];
  f.thermal_min_c = number(data, -40.0, 100.0);
  f.thermal_max_c = number(data, -40.0, 100.0);
  f.thermal_data = image_bytes(data);
  try {
    const sunfleet::detector::Image image = in::decode(f);
    if (image.visible.cols != f.intrinsics.width || image.visible.rows != f.intrinsics.height) __builtin_trap();
    if (!image.thermal.empty() &&
        (image.thermal.cols != f.intrinsics.width || image.thermal.rows != f.intrinsics.height)) {
      __builtin_trap();
    }
  } catch (const in::BadFrame&) {
  }
  return 0;
}
