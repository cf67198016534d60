// How many vehicle processes this machine flies at real time: `sunfleet-station mission --spawn
// --speed 1` with N drones on a field of 2N rows (a sweep line for each), with the GUI watching the
// same domain, measured over a window after the fleet is up and the plans are out.
//   BM_FleetAtRealTime/N: CPU per vehicle process (mean and max, % of one core), the station's and
//   the GUI's, and from the station's own recording of the window: telemetry samples lost (gaps
//   in each writer's sequence), the longest silence of any vehicle (the station calls a vehicle
//   degraded after 1.5 s: a longer one is a false loss) and the sim time the vehicles' stamps
//   advanced per wall second (1.0 is real time).
//   N = 1 is the baseline: the per-vehicle CPU of a fleet of N against that of a lone vehicle,
//   in the same run, is the `cpu_vs_alone` counter.
// A fleet keeps real time when lost = 0, max_silence_s < 1.5 and realtime >= 0.99.
// `--window=S` (not a Google Benchmark flag) measures S seconds instead of 30: the ctest smoke
// run measures N = 1 for 2 s.

#include <benchmark/benchmark.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <sunfleet/bench_flag.hpp>
#include <sunfleet/dds/cdr.hpp>
#include <sunfleet/msg/sunfleet.h>
#include <sunfleet/process/child.hpp>
#include <sunfleet/recording/reader.hpp>
#include <sunfleet/test_files.hpp>
#include <sunfleet/test_support.hpp>

namespace {

namespace fs = std::filesystem;
namespace process = sunfleet::process;
using SystemClock = std::chrono::system_clock;

double window_s = 30.0;
/// After the plans are out: discovery among N+2 participants and the spawn's CPU burst settle.
constexpr auto kWarmUp = std::chrono::seconds(8);
/// Per-vehicle CPU of the lone vehicle (N = 1), for the ratio of the larger fleets.
double alone_cpu_percent = 0.0;

/// CPU seconds (user + system) a process has used; 0 once it is gone.
double cpu_seconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Fields after the command name, which is in parentheses and may hold spaces.
  std::istringstream rest(text.substr(text.rfind(')') + 2));
  std::vector<std::string> f((std::istream_iterator<std::string>(rest)), std::istream_iterator<std::string>());
  if (f.size() < 13) return 0.0;
  return static_cast<double>(std::stoll(f[11]) + std::stoll(f[12])) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

/// The processes whose parent is `parent`: the vehicles the mission spawned.
std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> out;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(entry.path() / "stat");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto close = text.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(text.substr(close + 2));
    std::string state;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent) out.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return out;
}

/// The JSON lines the mission has printed so far.
std::vector<nlohmann::json> mission_lines(const fs::path& log) {
  return sunfleet::test::json_lines(sunfleet::test::read_all(log));
}

bool has_line(const fs::path& log, const std::string& type) {
  const auto lines = mission_lines(log);
  return std::any_of(lines.begin(), lines.end(), [&](const nlohmann::json& j) { return j.value("type", "") == type; });
}

struct WindowStats {
  long lost = 0;
  double max_silence_s = 0.0;
  double realtime = 0.0;  ///< sim seconds per wall second, the slowest vehicle
  int vehicles = 0;
};

/// Telemetry of [from, to] in the station's recording.
WindowStats telemetry_window(const fs::path& recording, SystemClock::time_point from, SystemClock::time_point to) {
  const auto ns = [](SystemClock::time_point t) {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
  };
  struct Track {
    std::int64_t last_sequence = -1;
    std::int64_t last_receive = 0;
    double first_stamp = 0.0, last_stamp = 0.0;
    std::int64_t first_receive = 0;
  };
  std::map<std::string, Track> tracks;
  WindowStats w;
  const sunfleet::recording::Reader reader(recording);
  auto cursor = reader.cursor({.topics = {"sunfleet/telemetry"}, .from = ns(from), .to = ns(to)});
  while (const auto s = cursor.next()) {
    if (s->kind != sunfleet::recording::SampleKind::data) continue;
    const auto t = sunfleet::dds_io::from_cdr<sunfleet::msg::Telemetry>(s->payload);
    Track& k = tracks[s->key];
    if (k.last_sequence < 0) {
      k.first_stamp = t.stamp_s();
      k.first_receive = s->receive_ns;
    } else {
      w.lost += std::max<std::int64_t>(0, s->sequence - k.last_sequence - 1);
      w.max_silence_s = std::max(w.max_silence_s, 1e-9 * static_cast<double>(s->receive_ns - k.last_receive));
    }
    k.last_sequence = s->sequence;
    k.last_receive = s->receive_ns;
    k.last_stamp = t.stamp_s();
  }
  w.realtime = tracks.empty() ? 0.0 : 1e9;
  for (const auto& [id, k] : tracks) {
    const double wall = 1e-9 * static_cast<double>(k.last_receive - k.first_receive);
    if (wall > 0.0) w.realtime = std::min(w.realtime, (k.last_stamp - k.first_stamp) / wall);
  }
  w.vehicles = static_cast<int>(tracks.size());
  return w;
}

void BM_FleetAtRealTime(benchmark::State& state) {
  const int drones = static_cast<int>(state.range(0));
  const int domain = sunfleet::test::random_domain();
  const fs::path dir = fs::temp_directory_path() / ("sunfleet-bench-fleet-" + std::to_string(::getpid()) + "-" +
                                                    std::to_string(drones));
  fs::remove_all(dir);
  fs::create_directories(dir / "config");
  const fs::path station = process::sibling_program("sunfleet-station");
  process::Child generate(station, {.args = {"field", "generate", "--rows", std::to_string(2 * drones), "--panels",
                                             "12", "--out", (dir / "field").string()},
                                    .env = {},
                                    .log_file = dir / "generate.log"});
  if (const auto done = generate.wait_for(std::chrono::seconds(60)); !done || !done->success()) {
    state.SkipWithError(("field generate failed: see " + (dir / "generate.log").string()).c_str());
    return;
  }
  const std::string field = (dir / "field" / "field.json").string();
  const fs::path log = dir / "mission.log";
  for (auto _ : state) {
    process::Child mission(
        station, {.args = {"mission", "--drones", std::to_string(drones), "--spawn", "--speed", "1", "--field", field,
                           "--truth", (dir / "field" / "truth.json").string(), "--domain", std::to_string(domain),
                           "--out", (dir / "out").string(), "--json", "--wait-fleet", "120", "--timeout", "900"},
                  .env = {},
                  .log_file = log});
    // Its own settings folder: a benchmark run must not change the user's recent files or layout.
    process::Child gui(process::sibling_program("sunfleet-gui"),
                       {.args = {"--domain", std::to_string(domain), "--field", field},
                        .env = {{"QT_QPA_PLATFORM", "offscreen"}, {"XDG_CONFIG_HOME", (dir / "config").string()}},
                        .log_file = dir / "gui.log"});
    // The launcher starts the drones one after another, slower the more already run.
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120 + 3 * drones);
    while (!has_line(log, "dispatch") && std::chrono::steady_clock::now() < give_up && mission.running()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    if (!has_line(log, "dispatch")) {
      state.SkipWithError(("no plan was dispatched: see " + log.string()).c_str());
      return;
    }
    std::this_thread::sleep_for(kWarmUp);

    const std::vector<pid_t> vehicles = children_of(mission.pid());
    std::map<pid_t, double> before;
    for (pid_t p : vehicles) before[p] = cpu_seconds(p);
    const double station_before = cpu_seconds(mission.pid()), gui_before = cpu_seconds(gui.pid());
    const auto from = SystemClock::now();
    const auto wall_from = std::chrono::steady_clock::now();
    std::this_thread::sleep_for(std::chrono::duration<double>(window_s));
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_from).count();
    const auto to = SystemClock::now();
    double sum = 0.0, most = 0.0;
    for (pid_t p : vehicles) {
      const double percent = 100.0 * (cpu_seconds(p) - before[p]) / wall;
      sum += percent;
      most = std::max(most, percent);
    }
    const double station_percent = 100.0 * (cpu_seconds(mission.pid()) - station_before) / wall;
    const double gui_percent = 100.0 * (cpu_seconds(gui.pid()) - gui_before) / wall;

    ::kill(mission.pid(), SIGINT);
    if (!mission.wait_for(std::chrono::seconds(60))) mission.kill();
    gui.terminate();
    state.SetIterationTime(wall);

    const WindowStats w = telemetry_window(dir / "out" / "mission.sfrec", from, to);
    const double per_vehicle = vehicles.empty() ? 0.0 : sum / static_cast<double>(vehicles.size());
    if (drones == 1) alone_cpu_percent = per_vehicle;
    state.counters["vehicles"] = static_cast<double>(vehicles.size());
    state.counters["heard"] = w.vehicles;
    state.counters["cpu_per_vehicle_pct"] = per_vehicle;
    state.counters["cpu_max_vehicle_pct"] = most;
    state.counters["cpu_station_pct"] = station_percent;
    state.counters["cpu_gui_pct"] = gui_percent;
    state.counters["cpu_total_pct"] = sum + station_percent + gui_percent;
    state.counters["lost"] = static_cast<double>(w.lost);
    state.counters["max_silence_s"] = w.max_silence_s;
    state.counters["realtime"] = w.realtime;
    if (alone_cpu_percent > 0.0) state.counters["cpu_vs_alone"] = per_vehicle / alone_cpu_percent;
    const bool keeps_up = w.lost == 0 && w.max_silence_s < 1.5 && w.realtime >= 0.99 && w.vehicles == drones;
    state.SetLabel(keeps_up ? "real time" : "falls behind");
  }
  fs::remove_all(dir);
}
BENCHMARK(BM_FleetAtRealTime)
    ->ArgName("drones")
    ->Arg(1)
    ->Arg(10)
    ->Arg(25)
    ->Arg(50)
    ->Arg(75)
    ->Arg(100)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kSecond);

}  // namespace

int main(int argc, char** argv) {
  if (!sunfleet::test::take_flag(argc, argv, "window", 0.0, 600.0, window_s)) return 2;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
