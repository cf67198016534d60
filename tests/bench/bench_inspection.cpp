// The station's ingest of camera frames on one core: decode (JPEG visible + thermal channel),
// detect, geolocate, merge and write the store (batched as InspectionNode batches: one transaction
// per 16 frames), in frames per second at 640×480, against decoding alone (the baseline) in the
// same run, on frames the vehicle's renderer draws of a sweep over a generated field (thermal
// channel as the vehicle sends it by default: raw mono8). BM_DecodeDetect splits the detector's
// share off the rest.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "sunfleet/detector/detector.hpp"
#include "sunfleet/field/generate.hpp"
#include "sunfleet/inspection/inspector.hpp"
#include "sunfleet/renderer/renderer.hpp"

namespace {

namespace sf = sunfleet::field;
namespace sc = sunfleet::camera;
namespace si = sunfleet::inspection;
namespace rs = sunfleet::report_store;

constexpr int kBatch = 16;

const sf::GeneratedField& field() {
  static const sf::GeneratedField g = sf::generate(3, 8, 12, 1);
  return g;
}

/// Frames of a sweep along the rows at 1.75 cm/px every 1.5 m, JPEG as the vehicle sends them.
const std::vector<si::Frame>& frames() {
  static const std::vector<si::Frame> all = [] {
    const sunfleet::renderer::Settings settings;
    const sunfleet::renderer::Renderer renderer(field().field, field().truth, settings);
    std::vector<si::Frame> out;
    for (const sf::Row& row : field().field.rows) {
      const double y = row.origin.y() + 0.5 * row.panel_length * std::cos(row.tilt);
      for (double x = row.origin.x() - 2.0; x <= row.origin.x() + sf::row_length(row) + 2.0; x += 1.5) {
        const sc::Pose pose{.position = {x, y, 9.8}, .attitude = {0.02, -0.02, 0.0}};
        const auto image = renderer.render(pose, {.velocity_mps = {3.0, 0.0, 0.0}}, out.size());
        si::Frame f;
        f.vehicle_id = "uav1";
        f.pose = pose;
        f.intrinsics = settings.intrinsics;
        f.encoding = "jpeg";
        cv::imencode(".jpg", image.visible, f.data, {cv::IMWRITE_JPEG_QUALITY, 90});
        f.thermal_encoding = "mono8";
        f.thermal_data.assign(image.thermal.datastart, image.thermal.dataend);
        f.thermal_min_c = image.thermal_min_c;
        f.thermal_max_c = image.thermal_max_c;
        out.push_back(std::move(f));
      }
    }
    return out;
  }();
  return all;
}

/// A fresh store in a folder of its own, removed with it.
class TempStore {
 public:
  TempStore() {
    std::string pattern = (std::filesystem::temp_directory_path() / "sunfleet_bench_inspection_XXXXXX").string();
    if (!::mkdtemp(pattern.data())) throw std::runtime_error("cannot create a folder like " + pattern);
    dir_ = pattern;
  }
  ~TempStore() { std::filesystem::remove_all(dir_); }
  TempStore(const TempStore&) = delete;
  TempStore& operator=(const TempStore&) = delete;
  std::filesystem::path file() const { return dir_ / "station.db"; }

 private:
  std::filesystem::path dir_;
};

void BM_DecodeOnly(benchmark::State& state) {
  const auto& all = frames();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(si::decode(all[i++ % all.size()]));
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_DecodeDetect(benchmark::State& state) {
  const auto& all = frames();
  const sunfleet::detector::Detector detector;
  std::size_t i = 0, detections = 0;
  for (auto _ : state) {
    detections += detector.detect(si::decode(all[i++ % all.size()])).size();
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["detections_per_frame"] = static_cast<double>(detections) / static_cast<double>(state.iterations());
}

void BM_Ingest(benchmark::State& state) {
  std::vector<si::Frame> all = frames();
  const TempStore temp;
  rs::ReportStore store(temp.file());
  si::Inspector inspector(field().field, "bench", store);
  std::uint64_t seq = 0;
  for (auto _ : state) {
    si::Frame& f = all[seq % all.size()];
    f.frame_seq = seq;
    f.stamp_s = static_cast<double>(seq);
    benchmark::DoNotOptimize(inspector.ingest(f));
    if (++seq % kBatch == 0) inspector.flush();
  }
  inspector.flush();
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["reports"] = static_cast<double>(inspector.report_count());
}

BENCHMARK(BM_DecodeOnly)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DecodeDetect)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Ingest)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
