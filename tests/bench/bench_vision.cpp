// The synthetic camera and the detector at 640x480 on one core, each beside a baseline measured
// in the same run: for rendering, a naive renderer that casts one ray per pixel onto the field
// (field::FieldIndex::cast) and shades the hit; for detection, decoding the frame's JPEG, which
// the station pays for every frame anyway. The ratios are in the counters (frames per second).

#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "sunfleet/camera/camera.hpp"
#include "sunfleet/detector/detector.hpp"
#include "sunfleet/field/generate.hpp"
#include "sunfleet/field/index.hpp"
#include "sunfleet/renderer/renderer.hpp"

namespace {

using namespace sunfleet;

struct Setup {
  field::GeneratedField generated = field::generate(4, 12, 10, 1);
  renderer::Renderer renderer{generated.field, generated.truth, renderer::Settings{}};
  /// Over row 2 at 3 cm/px, slightly tilted, flying at 3 m/s.
  camera::Pose pose{.position = {6.0, 6.5, 16.0}, .attitude = {0.03, -0.04, 0.2}};
  renderer::Motion motion{.velocity_mps = {3.0, 0.0, 0.0}, .angular_rate_radps = {0.05, 0.1, 0.02}};
};

const Setup& setup() {
  static const Setup s;
  return s;
}

void single_core() { cv::setNumThreads(1); }

void BM_RenderFrame(benchmark::State& state) {
  single_core();
  const Setup& s = setup();
  std::uint64_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(s.renderer.render(s.pose, s.motion, k++));
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderFrame)->Unit(benchmark::kMillisecond);

/// The baseline: one ray per pixel, glass where it hits a panel, sand elsewhere.
void BM_RenderFrameRayPerPixel(benchmark::State& state) {
  const Setup& s = setup();
  const field::FieldIndex index(s.generated.field);
  const camera::Intrinsics& in = s.renderer.settings().intrinsics;
  cv::Mat image(in.height, in.width, CV_8UC3);
  for (auto _ : state) {
    for (int y = 0; y < in.height; ++y) {
      auto* row = image.ptr<cv::Vec3b>(y);
      for (int x = 0; x < in.width; ++x) {
        const Eigen::Vector3d d = camera::ray(in, s.pose, {x + 0.5, y + 0.5});
        row[x] = index.cast(s.pose.position, d) ? cv::Vec3b(92, 50, 27) : cv::Vec3b(118, 158, 186);
      }
    }
    benchmark::DoNotOptimize(image.data);
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderFrameRayPerPixel)->Unit(benchmark::kMillisecond);

struct Encoded {
  std::vector<std::uint8_t> jpeg;
  detector::Image image;
};

const Encoded& encoded() {
  static const Encoded e = [] {
    const Setup& s = setup();
    const renderer::Frame f = s.renderer.render(s.pose, s.motion, 0);
    Encoded out;
    cv::imencode(".jpg", f.visible, out.jpeg, {cv::IMWRITE_JPEG_QUALITY, 90});
    out.image = {.visible = cv::imdecode(out.jpeg, cv::IMREAD_COLOR),
                 .thermal = f.thermal,
                 .thermal_min_c = f.thermal_min_c,
                 .thermal_max_c = f.thermal_max_c};
    return out;
  }();
  return e;
}

void BM_DetectFrame(benchmark::State& state) {
  single_core();
  const detector::Detector detector;
  const Encoded& e = encoded();
  std::size_t found = 0;
  for (auto _ : state) {
    const auto d = detector.detect(e.image);
    found = d.size();
    benchmark::DoNotOptimize(found);
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["detections"] = static_cast<double>(found);
}
BENCHMARK(BM_DetectFrame)->Unit(benchmark::kMillisecond);

/// The baseline: decoding the same frame's JPEG.
void BM_DecodeFrameJpeg(benchmark::State& state) {
  single_core();
  const Encoded& e = encoded();
  for (auto _ : state) benchmark::DoNotOptimize(cv::imdecode(e.jpeg, cv::IMREAD_COLOR));
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DecodeFrameJpeg)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
