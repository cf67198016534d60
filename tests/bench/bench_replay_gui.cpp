// Seeking in the GUI's replay of a one-hour, 10-drone recording: 10 drones' telemetry at 50 Hz
// (1.8 million samples), a camera frame from each every 5 s, a plan each every 5 min and 200
// findings updated as they are re-sighted, written once with recording::Writer (real CDR
// samples of the IDL types) and kept in the build folder.
//   BM_ReplaySeek/0: reading the file alone (the baseline): each drone's telemetry at a random
//     moment, decoded (recording::Reader::latest).
//   BM_ReplaySeek/1: an empty 1600 × 1000 map painted (the GUI's redraw baseline).
//   BM_ReplaySeek/2: the whole seek: the window moved to a random moment (every view fed: fleet,
//     trails, plots, plans, coverage, findings, the selected drone's camera frame decoded with the
//     detector's boxes) and the whole window painted. Target: under 200 ms.
// Counters: the file's size, MB per drone-hour, and the time to open the recording.
// `--hours=H` (not a Google Benchmark flag) records H hours instead of 1: the ctest smoke run's
// short file.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <QApplication>
#include <QImage>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <nlohmann/json.hpp>

#include <sunfleet/bench_flag.hpp>
#include <sunfleet/dds/cdr.hpp>
#include <sunfleet/dds/topics.hpp>
#include <sunfleet/field/generate.hpp>
#include <sunfleet/field/io.hpp>
#include <sunfleet/gui/fleet_table.hpp>
#include <sunfleet/gui/main_window.hpp>
#include <sunfleet/gui/map_widget.hpp>
#include <sunfleet/gui/recording_timeline.hpp>
#include <sunfleet/gui/replay_bar.hpp>
#include <sunfleet/gui/report_source.hpp>
#include <sunfleet/recording/writer.hpp>
#include <sunfleet/replay/decode.hpp>

namespace {

using namespace sunfleet;
namespace fs = std::filesystem;

constexpr int kDrones = 10;
/// Hours recorded (--hours).
double hours = 1.0;
constexpr double kRateHz = 50.0;
constexpr double kFramePeriodS = 5.0;
constexpr double kPlanPeriodS = 300.0;
constexpr int kReports = 200;

template <class T>
std::string topic_name() {
  return std::string(dds_io::topic_of(std::type_identity<T>{}).name);
}

std::string drone(int k) { return "uav" + std::to_string(k + 1); }

const field::Field& bench_field() {
  static const field::Field f = field::generate(10, 30, 0, 3).field;
  return f;
}

/// Drone k's place at t: a boustrophedon over its share of the field, 4 m above the panels.
Eigen::Vector3d where(int k, double t) {
  const auto& fence = bench_field().geofence;
  const double x0 = fence[0].x() + 5.0, x1 = fence[2].x() - 5.0;
  const double y0 = fence[0].y() + 5.0, y1 = fence[2].y() - 5.0;
  const double lane = (y1 - y0) / kDrones;
  const double length = x1 - x0, speed = 3.0;
  const double s = std::fmod(t * speed, 2.0 * length);
  const double x = s < length ? x0 + s : x1 - (s - length);
  const double y = y0 + lane * (k + 0.5) + 0.3 * lane * std::sin(0.01 * t);
  return {x, y, 6.0};
}

/// The recording, written once.
fs::path recording_file() {
  const fs::path file = fs::path(SUNFLEET_BENCH_DATA_DIR) /
                        ("replay_" + std::to_string(static_cast<int>(hours * 3600.0)) + "s_10drones.sfrec");
  if (fs::exists(file)) return file;
  fs::create_directories(file.parent_path());
  const fs::path part = file.string() + ".part";
  fs::remove(part);
  recording::Metadata meta;
  meta.mission_id = "bench";
  meta.field_name = "bench_field.json";
  meta.field_json = field::to_json(bench_field()).dump();
  for (int k = 0; k < kDrones; ++k) meta.fleet.push_back(drone(k));
  const recording::Nanoseconds start = 1'800'000'000'000'000'000;
  meta.start_ns = start;
  {
    recording::Writer out(part, meta);
    const int telemetry = out.topic(topic_name<msg::Telemetry>(), dds_io::type_name<msg::Telemetry>(), "vehicle_id");
    const int camera = out.topic(topic_name<msg::CameraFrame>(), dds_io::type_name<msg::CameraFrame>(), "vehicle_id");
    const int plan = out.topic(topic_name<msg::MissionPlan>(), dds_io::type_name<msg::MissionPlan>(), "vehicle_id");
    const int anomaly = out.topic(topic_name<msg::AnomalyReport>(), dds_io::type_name<msg::AnomalyReport>(), "report_id");
    // One frame image (a JPEG of the ground with a few panels), shared by every capture.
    cv::Mat image(480, 640, CV_8UC3, cv::Scalar(60, 110, 90));
    for (int i = 0; i < 4; ++i) cv::rectangle(image, cv::Rect(40 + 150 * i, 100, 120, 280), cv::Scalar(120, 60, 30), -1);
    std::vector<std::uint8_t> jpeg;
    cv::imencode(".jpg", image, jpeg, {cv::IMWRITE_JPEG_QUALITY, 85});
    std::vector<std::int64_t> seq(4 * kDrones + 1, 0);
    const auto put = [&](int topic, const std::string& key, int writer, std::vector<std::uint8_t> payload, double t) {
      recording::Sample s;
      s.topic = topic;
      s.key = key;
      // The instance handle DDS gives each key (a recorder stores it as it came).
      const std::size_t h = std::hash<std::string>{}(key);
      std::memcpy(s.instance.data(), &h, sizeof h);
      s.writer[0] = static_cast<std::uint8_t>(writer);
      s.sequence = ++seq[static_cast<std::size_t>(writer)];
      s.source_ns = start + static_cast<recording::Nanoseconds>(t * 1e9);
      s.receive_ns = s.source_ns + 300'000;
      s.payload = std::move(payload);
      while (!out.write(s)) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    };
    const long ticks = static_cast<long>(hours * 3600.0 * kRateHz);
    const long frame_every = static_cast<long>(kFramePeriodS * kRateHz);
    const long plan_every = static_cast<long>(kPlanPeriodS * kRateHz);
    const long report_every = std::max(1L, ticks / (3 * kReports));
    int reports_made = 0;
    for (long tick = 0; tick < ticks; ++tick) {
      const double t = static_cast<double>(tick) / kRateHz;
      for (int k = 0; k < kDrones; ++k) {
        const Eigen::Vector3d p = where(k, t), ahead = where(k, t + 0.02);
        if (tick % plan_every == 0) {
          msg::MissionPlan m;
          m.vehicle_id(drone(k));
          m.plan_id("bench/" + drone(k) + "/v" + std::to_string(tick / plan_every + 1));
          m.stamp_s(t);
          for (int w = 0; w < 50; ++w) {
            const Eigen::Vector3d q = where(k, t + 6.0 * w);
            msg::Waypoint wp;
            wp.position_m({q.x(), q.y(), q.z()});
            wp.speed_mps(3.0);
            wp.capture(true);
            m.waypoints().push_back(wp);
          }
          put(plan, drone(k), 4 * k + 2, dds_io::to_cdr(m), t);
        }
        msg::Telemetry m;
        m.vehicle_id(drone(k));
        m.stamp_s(t);
        m.state(msg::FLIGHT_STATE_FLYING_PLAN);
        m.position_m({p.x(), p.y(), p.z()});
        m.velocity_mps({(ahead.x() - p.x()) * kRateHz, (ahead.y() - p.y()) * kRateHz, 0.0});
        m.attitude_rad({0.0, 0.0, std::atan2(ahead.y() - p.y(), ahead.x() - p.x())});
        m.battery_percent(100.0 - 70.0 * std::fmod(t, 1200.0) / 1200.0);
        m.plan_id("bench/" + drone(k) + "/v" + std::to_string(tick / plan_every + 1));
        m.waypoint_index(static_cast<std::int32_t>((tick % plan_every) / 300));
        m.tracking_error_m(0.01);
        m.reference_m({p.x(), p.y(), p.z()});
        m.inputs({16.2, 0.01, -0.01, 0.0});
        put(telemetry, drone(k), 4 * k + 1, dds_io::to_cdr(m), t);
        if (tick % frame_every == k) {
          msg::CameraFrame f;
          f.vehicle_id(drone(k));
          f.stamp_s(t);
          f.frame_seq(static_cast<std::uint64_t>(tick / frame_every));
          f.position_m({p.x(), p.y(), p.z() + 0.1});
          f.attitude_rad({0.0, 0.0, 0.0});
          msg::CameraIntrinsics in;
          in.fx_px(554.3);
          in.fy_px(554.3);
          in.cx_px(320.0);
          in.cy_px(240.0);
          in.width_px(640);
          in.height_px(480);
          f.intrinsics(in);
          f.encoding("jpeg");
          f.data(jpeg);
          put(camera, drone(k), 4 * k + 3, dds_io::to_cdr(f), t);
        }
      }
      if (tick % report_every == 0 && tick > 0) {
        const int r = reports_made % kReports;
        ++reports_made;
        msg::AnomalyReport a;
        const field::PanelId panel{1 + r % 10, 1 + (r * 7) % 30};
        a.report_id("bench/" + field::to_string(panel) + "/CRACK/" + std::to_string(r));
        a.anomaly_class(msg::ANOMALY_CLASS_CRACK);
        a.panel_id(field::to_string(panel));
        const Eigen::Vector3d q = field::panel(bench_field(), panel).point({0.5, 1.0});
        a.position_m({q.x(), q.y(), q.z()});
        a.confidence(0.9);
        a.observations(static_cast<std::uint32_t>(3 + reports_made / kReports));
        a.vehicle_id(drone(r % kDrones));
        a.stamp_s(t);
        put(anomaly, a.report_id(), 4 * kDrones, dds_io::to_cdr(a), t);
      }
    }
    out.close();
  }
  fs::rename(part, file);
  return file;
}

/// Random moments of the recording, the same every run.
std::vector<recording::Nanoseconds> moments(recording::Nanoseconds begin, recording::Nanoseconds end) {
  std::mt19937_64 random(7);
  std::uniform_int_distribution<recording::Nanoseconds> pick(begin, end);
  std::vector<recording::Nanoseconds> out(64);
  for (auto& t : out) t = pick(random);
  return out;
}

void BM_ReplaySeek(benchmark::State& state) {
  const int variant = static_cast<int>(state.range(0));
  const fs::path file = recording_file();
  const auto opened = std::chrono::steady_clock::now();
  gui::RecordingTimeline timeline(file);
  const double open_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - opened).count();
  const auto ts = moments(timeline.begin_ns(), timeline.end_ns());
  std::size_t i = 0;
  std::vector<double> ms;
  if (variant == 0) {
    for (auto _ : state) {
      const auto start = std::chrono::steady_clock::now();
      for (const recording::Sample& s : timeline.reader().latest(topic_name<msg::Telemetry>(), ts[i++ % ts.size()])) {
        benchmark::DoNotOptimize(replay::decode_or_throw<msg::Telemetry>(timeline.reader(), s));
      }
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    }
    state.SetLabel("reading each drone's telemetry at the moment (baseline)");
  } else if (variant == 1) {
    gui::MapWidget map;
    map.resize(1600, 1000);
    map.show();
    QImage frame(map.size(), QImage::Format_ARGB32_Premultiplied);
    for (auto _ : state) {
      const auto start = std::chrono::steady_clock::now();
      map.invalidate_static_layer();
      map.render(&frame);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    }
    state.SetLabel("empty map painted (baseline)");
  } else {
    gui::MainWindowOptions o;
    o.domain = 230;
    o.settings_file = QString::fromStdString((fs::temp_directory_path() / "bench_replay_gui.ini").string());
    o.log_dir = fs::temp_directory_path() / "bench_replay_gui";
    gui::MainWindow window(o);
    window.resize(1600, 1000);
    window.show();
    if (const QString problem = window.open_recording(file); !problem.startsWith("replaying")) {
      state.SkipWithError(problem.toStdString().c_str());
      return;
    }
    window.fleet_table().select(drone(0));
    QImage frame(window.size(), QImage::Format_ARGB32_Premultiplied);
    for (auto _ : state) {
      const auto start = std::chrono::steady_clock::now();
      window.replay().seek(ts[i++ % ts.size()]);
      window.render(&frame);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    }
    state.counters["drones"] = static_cast<double>(window.poller().history().vehicles().size());
    state.counters["findings"] = static_cast<double>(window.reports().reports().size());
    state.SetLabel("seek + every view fed + the window painted");
  }
  std::sort(ms.begin(), ms.end());
  state.counters["mean_ms"] = std::accumulate(ms.begin(), ms.end(), 0.0) / static_cast<double>(ms.size());
  state.counters["max_ms"] = ms.back();
  state.counters["open_s"] = open_s;
  const double mb = static_cast<double>(fs::file_size(file)) / 1e6;
  state.counters["file_MB"] = mb;
  state.counters["MB_per_drone_hour"] = mb / (kDrones * hours);
}
BENCHMARK(BM_ReplaySeek)->DenseRange(0, 2)->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(64);

}  // namespace

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  if (!sunfleet::test::take_flag(argc, argv, "hours", 0.0, 10.0, hours)) return 2;
  QApplication app(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
