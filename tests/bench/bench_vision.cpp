// The synthetic camera and the detector at 640x480 on one core, each beside a baseline measured
// in the same run: for rendering, a naive renderer that casts one ray per pixel onto the field
// (field::FieldIndex::cast) and shades the hit; for detection, decoding the frame's JPEG, which
// the station pays for every frame anyway. The ratios are in the counters (frames per second).
// Detection is timed on a frame of the classic default field and on one of the held-out family
// with every hard case. Before the timings the program prints the detector's accuracy per class
// on the development and held-out families and the reliability curve of its confidence on each.

#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "sunfleet/detector/evaluation.hpp"
#include "sunfleet/camera/camera.hpp"
#include "sunfleet/detector/detector.hpp"
#include "sunfleet/field/generate.hpp"
#include "sunfleet/field/index.hpp"
#include "sunfleet/renderer/renderer.hpp"

namespace {

using namespace sunfleet;
namespace evaluation = sunfleet::detector::evaluation;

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

/// A frame of the held-out family, over a panel with an anomaly, many around it.
const detector::Image& held_out() {
  static const detector::Image image = [] {
    const field::GeneratedField g = field::generate_varied(3, 8, 40, 9001, field::evaluation_variety());
    renderer::Settings settings;
    settings.seed = 9001;
    const renderer::Renderer r(g.field, g.truth, settings);
    const evaluation::Shot shot = evaluation::shot_of(g.field, g.truth.anomalies.front(), settings.intrinsics, 0.025, 1);
    return evaluation::as_received(r.render(shot.pose, shot.motion, 1));
  }();
  return image;
}

void BM_DetectHeldOutFrame(benchmark::State& state) {
  single_core();
  const detector::Detector detector;
  std::size_t found = 0;
  for (auto _ : state) {
    const auto d = detector.detect(held_out());
    found = d.size();
    benchmark::DoNotOptimize(found);
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["detections"] = static_cast<double>(found);
}
BENCHMARK(BM_DetectHeldOutFrame)->Unit(benchmark::kMillisecond);

void print_family(const char* name, const evaluation::Evaluation& e) {
  std::printf("%s: %d frames at 2 and 3 cm/px\n", name, e.frames);
  std::printf("| class | precision | recall | median localisation | detections | truths |\n|---|---|---|---|---|---|\n");
  for (const auto c : evaluation::kClasses) {
    const evaluation::Tally& t = e.all.at(c);
    std::printf("| %s | %.3f | %.3f | %.1f cm | %d | %d |\n", std::string(field::to_string(c)).c_str(), t.precision(),
                t.recall(), 100.0 * t.median_error_m(), t.detections, t.truths);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const detector::Detector detector;
  for (const evaluation::ReportFamily& f : evaluation::report_families()) {
    const evaluation::Evaluation e = evaluation::evaluate(detector, f.looks, f.first_seed, evaluation::kReportFields, {0.02, 0.03});
    print_family(f.name, e);
    std::printf("reliability of the confidence (%s)\n| confidence | detections | right |\n|---|---|---|\n", f.name);
    for (const evaluation::Bin& b : evaluation::reliability(e.confidences)) {
      std::printf("| [%.2f, %.2f) | %d | %.3f |\n", b.lo, std::min(b.hi, 1.0), b.count, b.accuracy());
    }
    const evaluation::Confident c = evaluation::confident(e.confidences, 0.9);
    std::printf("confidence >= 0.9: %d detections, %.3f right\n\n", c.detections, c.share_right());
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
