// The GUI's map under load: 10 000 panels (field::generate(100, 100)), 50 drones at 50 Hz fed
// into a real FleetRegistry from another thread, their trails and plans, 500 findings.
//   BM_MapFrame: one paint of a 1600 × 1000 map into a raster image, frames/s.
//     0 empty map (the baseline), 1 the field alone, 2 everything with the static layer cached
//     (telemetry only moves the drones), 3 everything while panning 4 px a frame (a drag), 4
//     everything redrawn from scratch every frame (what each step of a zoom costs).
//   BM_EventLoop: 2 s of the GUI thread's event loop with the fleet poller at 20 Hz and a pan
//     redrawing the map at up to 60 Hz; a 10 ms probe timer measures how late the loop serves it.
//     0 an idle window (the baseline), 1 the full load.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include <QApplication>
#include <QElapsedTimer>
#include <QImage>
#include <QTimer>

#include <sunfleet/field/generate.hpp>
#include <sunfleet/gui/fleet_poller.hpp>
#include <sunfleet/gui/map_widget.hpp>
#include <sunfleet/gui/mission_panel.hpp>
#include <sunfleet/install/paths.hpp>
#include <sunfleet/planner/fleet.hpp>
#include <sunfleet/station/fleet.hpp>

namespace {

using namespace sunfleet;
using namespace std::chrono_literals;

constexpr int kDrones = 50;
constexpr double kRateHz = 50.0;

/// prefix + n, built without `"literal" + std::string` (GCC 12's false -Wrestrict).
std::string name(const char* prefix, long n) {
  std::string s(prefix);
  s += std::to_string(n);
  return s;
}

const field::Field& big_field() {
  static const field::Field f = field::generate(100, 100, 0, 1).field;
  return f;
}

/// 50 drones flying circles over the field, ingested at 50 Hz each from one thread, as the
/// station's DDS callbacks do.
class Feeder {
 public:
  explicit Feeder(station::FleetRegistry& registry) : registry_(registry) {
    thread_ = std::jthread([this](std::stop_token stop) { run(stop); });
  }

 private:
  void run(const std::stop_token& stop) {
    const auto period = std::chrono::duration_cast<station::Clock::duration>(std::chrono::duration<double>(1.0 / kRateHz));
    auto next = station::Clock::now();
    const auto box = big_field().geofence;
    const double cx = (box[0].x() + box[2].x()) / 2.0, cy = (box[0].y() + box[2].y()) / 2.0;
    for (long tick = 0; !stop.stop_requested(); ++tick) {
      const double t = static_cast<double>(tick) / kRateHz;
      for (int k = 0; k < kDrones; ++k) {
        const double a = 0.2 * t + 2.0 * M_PI * k / kDrones;
        const double r = 40.0 + 4.0 * k;
        station::Telemetry s;
        s.vehicle_id = name("uav", 100 + k);
        s.stamp_s = t;
        s.state = station::FlightState::flying_plan;
        s.position_m = {cx + r * std::cos(a), cy + r * std::sin(a), 15.0};
        s.attitude_rad = {0.0, 0.0, a + M_PI / 2.0};
        s.battery_percent = 100.0 - t;
        s.plan_id = name("gui-", k + 1);
        s.waypoint_index = static_cast<int>(tick / 100);
        s.tracking_error_m = 0.01;
        registry_.ingest(s, station::Clock::now());
      }
      next += period;
      std::this_thread::sleep_until(next);
    }
  }

  station::FleetRegistry& registry_;
  std::jthread thread_;
};

/// The map with everything on it, its trails filled by `polls` polls of a fed registry.
struct Scene {
  station::FleetRegistry registry;
  gui::FleetPoller poller{&registry, 50};
  gui::MapWidget map;
  std::optional<Feeder> feeder;

  explicit Scene(bool loaded) {
    map.resize(1600, 1000);
    map.show();
    if (!loaded) return;
    map.set_field(big_field());
    // The station planner's plan for the fleet, every sortie drawn.
    std::vector<planner::DroneSpec> drones;
    const auto homes = planner::spread_homes(big_field(), kDrones);
    for (int k = 0; k < kDrones; ++k) drones.push_back({.id = name("uav", 100 + k), .home = homes[static_cast<std::size_t>(k)]});
    const auto request = gui::sweep_request(gui::MissionSettings{}, install::share_file("default_camera.json"));
    std::map<std::string, station::Plan> plans;
    const auto planned = gui::sortie_plans(planner::plan_fleet(big_field(), request, drones, planner::VehicleModel{}));
    for (std::size_t k = 0; k < planned.size(); ++k) plans[name("plan", static_cast<long>(k))] = planned[k];
    map.set_plans(plans);
    std::vector<report_store::Report> reports;
    const std::string mission("mission");
    for (int i = 0; i < 500; ++i) {
      const field::PanelId id{1 + (i * 37) % 100, 1 + (i * 53) % 100};
      const field::Panel p = field::panel(big_field(), id);
      report_store::Report r;
      r.id = name("r", i);
      r.mission_id = mission;
      r.anomaly_class = report_store::kAnomalyClasses[static_cast<std::size_t>(i % 4)];
      r.panel = id;
      r.position = p.point({0.5, 1.0});
      reports.push_back(std::move(r));
    }
    map.set_reports(reports);
    map.set_fleet(&poller.history());
    feeder.emplace(registry);
  }
};

void BM_MapFrame(benchmark::State& state) {
  const int variant = static_cast<int>(state.range(0));
  Scene scene(variant >= 1);
  if (variant == 1) scene.map.set_fleet(nullptr);
  if (variant == 1) scene.map.set_plans({});
  if (variant == 1) scene.map.set_reports({});
  // Trails full: 80 samples of each drone.
  for (int i = 0; i < 100; ++i) {
    std::this_thread::sleep_for(10ms);
    scene.poller.poll();
  }
  // What the raster backing store paints into.
  QImage frame(scene.map.size(), QImage::Format_ARGB32_Premultiplied);
  const long before = scene.map.frames();
  for (auto _ : state) {
    scene.poller.poll();
    if (variant == 3) scene.map.pan(QPointF(4.0, 0.0));
    if (variant == 4) scene.map.invalidate_static_layer();
    scene.map.render(&frame);
  }
  if (scene.map.frames() - before != static_cast<long>(state.iterations())) state.SkipWithError("frames were not painted");
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["drones"] = static_cast<double>(scene.poller.history().vehicles().size());
  state.SetLabel(variant == 0 ? "empty map (baseline)" : variant == 1 ? "field only" : variant == 2 ? "full, static layer cached"
                 : variant == 3 ? "full, panning" : "full, redrawn from scratch");
}
BENCHMARK(BM_MapFrame)->DenseRange(0, 4)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_EventLoop(benchmark::State& state) {
  const bool loaded = state.range(0) == 1;
  for (auto _ : state) {
    Scene scene(loaded);
    scene.poller.start();
    // A continuous pan: the whole map redrawn at up to 60 Hz.
    QTimer pan;
    pan.setInterval(16);
    QObject::connect(&pan, &QTimer::timeout, [&] { scene.map.pan(QPointF(4.0, 0.0)); });
    pan.start();
    std::vector<double> late_ms;
    QElapsedTimer clock;
    clock.start();
    qint64 last = 0;
    QTimer probe;
    probe.setTimerType(Qt::PreciseTimer);
    probe.setInterval(10);
    QObject::connect(&probe, &QTimer::timeout, [&] {
      const qint64 now = clock.nsecsElapsed();
      if (last != 0) late_ms.push_back(std::max(0.0, static_cast<double>(now - last) / 1e6 - 10.0));
      last = now;
    });
    probe.start();
    const long frames_before = scene.map.frames();
    const qint64 start = clock.nsecsElapsed();
    while (clock.nsecsElapsed() - start < 2'000'000'000) QCoreApplication::processEvents(QEventLoop::WaitForMoreEvents, 5);
    const double seconds = static_cast<double>(clock.nsecsElapsed() - start) / 1e9;
    std::sort(late_ms.begin(), late_ms.end());
    state.counters["fps"] = static_cast<double>(scene.map.frames() - frames_before) / seconds;
    state.counters["latency_p99_ms"] = late_ms.empty() ? 0.0 : late_ms[late_ms.size() * 99 / 100];
    state.counters["latency_max_ms"] = late_ms.empty() ? 0.0 : late_ms.back();
    state.counters["drones"] = static_cast<double>(scene.poller.history().vehicles().size());
  }
  state.SetLabel(loaded ? "50 drones at 50 Hz, 10 000 panels, panning" : "idle window (baseline)");
}
BENCHMARK(BM_EventLoop)->Arg(0)->Arg(1)->Iterations(1)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

// The QApplication lives in main, so that it ends before the statics Qt's own exit handlers use.
int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
