// Recording and replay, each against its baseline in the same run:
//   - Writer/Max vs PlainSqlite/Max: the recording Writer (writer thread, batched transactions,
//     topic / instance / writer ids, the per-instance time index) against a plain SQLite loop
//     inserting the same payloads into one table in batches of the same size: samples and MB per
//     second, the ratio from the best of 5 iterations of each.
//   - Recorder/LiveFleet: 100 drones' telemetry at 50 Hz and 10 camera streams at 2 Hz, published
//     over DDS for 5 s to a `sunfleet-replay record` process: samples dropped and lost (must be 0),
//     the recorder's CPU and MB/s.
//   - Play/Max vs Read/File: `play --speed max` of a 60 s, 10-drone telemetry recording (the
//     Player publishing to a station-like reader) against reading the same file alone.
//   - Seek: cursor seeks and the fleet's state at a moment in a one-hour, 10-drone recording.
#include <benchmark/benchmark.h>
#include <sqlite3.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include <sunfleet/dds/cdr.hpp>
#include <sunfleet/dds/participant.hpp>
#include <sunfleet/process/child.hpp>
#include <sunfleet/recording/reader.hpp>
#include <sunfleet/recording/writer.hpp>
#include <sunfleet/replay/player.hpp>
#include <sunfleet/test_messages.hpp>
#include <sunfleet/test_support.hpp>
#include <sunfleet/test_files.hpp>

namespace {

namespace fs = std::filesystem;
namespace rec = sunfleet::recording;
namespace msg = sunfleet::msg;
namespace dds = sunfleet::dds_io;
using namespace std::chrono_literals;

fs::path temp_dir() {
  static const fs::path dir = [] {
    std::string pattern = (fs::temp_directory_path() / "sunfleet_bench_replay_XXXXXX").string();
    if (!::mkdtemp(pattern.data())) throw std::runtime_error("cannot create " + pattern);
    return fs::path(pattern);
  }();
  return dir;
}

fs::path fresh(const std::string& name) {
  const fs::path f = temp_dir() / name;
  sunfleet::test::remove_database(f);
  return f;
}

/// One second of the fleet's traffic: 100 drones' telemetry at 50 Hz, 10 cameras at 2 Hz with a
/// 60 KB JPEG and a 640x480 mono8 thermal image each.
struct Load {
  std::vector<std::uint8_t> telemetry = dds::to_cdr(sunfleet::test::sample_telemetry("uav042"));
  std::vector<std::uint8_t> frame = std::vector<std::uint8_t>(60'000 + 307'200, 0x5a);
  static constexpr int drones = 100, rate_hz = 50, cameras = 10, camera_hz = 2;
  std::int64_t samples_per_second() const { return drones * rate_hz + cameras * camera_hz; }
  std::int64_t bytes_per_second() const {
    return drones * rate_hz * static_cast<std::int64_t>(telemetry.size()) +
           cameras * camera_hz * static_cast<std::int64_t>(frame.size());
  }
};

std::map<std::string, double> results;

void Writer_Max(benchmark::State& state) {
  const Load load;
  std::int64_t samples = 0, bytes = 0;
  double seconds = 0.0, best = 1e9;
  for (auto _ : state) {
    const fs::path file = fresh("writer.sfrec");
    // The samples exist before they are written, as they do in the recorder (each arrives from
    // DDS in a buffer of its own): making them is not the Writer's cost.
    std::vector<rec::Sample> traffic;
    traffic.reserve(static_cast<std::size_t>(5 * load.samples_per_second()));
    rec::Nanoseconds now = rec::now_ns();
    for (int second = 0; second < 5; ++second) {
      for (int tick = 0; tick < Load::rate_hz; ++tick) {
        for (int d = 0; d < Load::drones; ++d) {
          rec::Sample s{.topic = 1, .key = "uav", .receive_ns = ++now, .payload = load.telemetry};
          s.instance[0] = static_cast<std::uint8_t>(d);
          s.writer[0] = static_cast<std::uint8_t>(d);
          traffic.push_back(std::move(s));
        }
        if (tick % (Load::rate_hz / Load::camera_hz) == 0) {
          for (int d = 0; d < Load::cameras; ++d) {
            rec::Sample s{.topic = 2, .key = "uav", .receive_ns = ++now, .payload = load.frame};
            s.instance[0] = static_cast<std::uint8_t>(d);
            traffic.push_back(std::move(s));
          }
        }
      }
    }
    const auto started = std::chrono::steady_clock::now();
    rec::Writer w(file, {});
    w.topic("sunfleet/telemetry", "sunfleet::msg::Telemetry", "vehicle_id");
    w.topic("sunfleet/camera", "sunfleet::msg::CameraFrame", "vehicle_id");
    for (rec::Sample& s : traffic) w.write(std::move(s));
    w.close();
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    state.SetIterationTime(took);
    seconds += took;
    best = std::min(best, took);
    samples += 5 * load.samples_per_second();
    bytes += 5 * load.bytes_per_second();
  }
  state.counters["samples/s"] = static_cast<double>(samples) / seconds;
  state.counters["MB/s"] = static_cast<double>(bytes) / 1e6 / seconds;
  // The best iteration: on a shared machine the others measure the neighbours too.
  results["writer"] = static_cast<double>(load.bytes_per_second()) * 5 / 1e6 / best;
}

void PlainSqlite_Max(benchmark::State& state) {
  const Load load;
  std::int64_t samples = 0, bytes = 0;
  double best = 1e9;
  for (auto _ : state) {
    const auto started = std::chrono::steady_clock::now();
    const fs::path file = fresh("plain.db");
    sqlite3* db = nullptr;
    sqlite3_open(file.c_str(), &db);
    sqlite3_exec(db,
                 "PRAGMA page_size = 16384; PRAGMA journal_mode = WAL; PRAGMA synchronous = NORMAL;"
                 "CREATE TABLE m (id INTEGER PRIMARY KEY, t INTEGER, data BLOB)",
                 nullptr, nullptr, nullptr);
    sqlite3_stmt* insert = nullptr;
    sqlite3_prepare_v2(db, "INSERT INTO m (t, data) VALUES (?1, ?2)", -1, &insert, nullptr);
    std::int64_t now = 0;
    const auto put = [&](const std::vector<std::uint8_t>& p) {
      sqlite3_bind_int64(insert, 1, ++now);
      sqlite3_bind_blob64(insert, 2, p.data(), p.size(), SQLITE_STATIC);
      sqlite3_step(insert);
      sqlite3_reset(insert);
    };
    // One transaction per 200 ms of traffic: the Writer's commit interval.
    for (int batch = 0; batch < 25; ++batch) {
      sqlite3_exec(db, "BEGIN", nullptr, nullptr, nullptr);
      for (int tick = 0; tick < Load::rate_hz / 5; ++tick) {
        for (int d = 0; d < Load::drones; ++d) put(load.telemetry);
        if ((batch * 10 + tick) % (Load::rate_hz / Load::camera_hz) == 0)
          for (int d = 0; d < Load::cameras; ++d) put(load.frame);
      }
      sqlite3_exec(db, "COMMIT", nullptr, nullptr, nullptr);
    }
    sqlite3_finalize(insert);
    sqlite3_close(db);
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
    samples += 5 * load.samples_per_second();
    bytes += 5 * load.bytes_per_second();
  }
  state.counters["samples/s"] = benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
  state.counters["MB/s"] = benchmark::Counter(static_cast<double>(bytes) / 1e6, benchmark::Counter::kIsRate);
  results["plain"] = static_cast<double>(load.bytes_per_second()) * 5 / 1e6 / best;
}

double cpu_seconds(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  std::istringstream fields(text.substr(text.rfind(')') + 2));
  std::string skip;
  for (int i = 0; i < 11; ++i) fields >> skip;
  double utime = 0, stime = 0;
  fields >> utime >> stime;
  return (utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

void Recorder_LiveFleet(benchmark::State& state) {
  const Load load;
  for (auto _ : state) {
    const int domain = sunfleet::test::random_domain();
    const fs::path file = fresh("live.sfrec");
    const fs::path log = temp_dir() / "record.log";
    dds::Participant fleet({.domain = domain});
    auto telemetry = fleet.writer<msg::Telemetry>();
    auto camera = fleet.writer<msg::CameraFrame>();
    sunfleet::process::Child recorder(
        sunfleet::process::sibling_program("sunfleet-replay"),
        {.args = {"record", "--domain", std::to_string(domain), "--out", file.string(), "--json"}, .env = {},
         .log_file = log});
    if (!telemetry.wait_for_readers(1, 20s) || !camera.wait_for_readers(1, 20s)) {
      state.SkipWithError("the recorder did not come up");
      return;
    }
    // The writers matched the recorder's readers; the readers match the writers on their own
    // discovery thread a moment later, and drop what comes before (a sample published before a
    // recorder listens is not one it lost): 356 of 25 100 went that way without this pause.
    std::this_thread::sleep_for(1s);
    std::vector<msg::Telemetry> drones(Load::drones, sunfleet::test::sample_telemetry(""));
    for (int d = 0; d < Load::drones; ++d) drones[d].vehicle_id("uav" + std::to_string(d));
    std::vector<msg::CameraFrame> frames(Load::cameras);
    for (int d = 0; d < Load::cameras; ++d) {
      frames[d].vehicle_id("uav" + std::to_string(d));
      frames[d].encoding("jpeg");
      frames[d].data(std::vector<std::uint8_t>(60'000, 0x5a));
      frames[d].thermal_encoding("mono8");
      frames[d].thermal_data(std::vector<std::uint8_t>(307'200, 0x20));
    }
    const double cpu_before = cpu_seconds(recorder.pid());
    const auto start = std::chrono::steady_clock::now();
    auto next = start;
    std::int64_t published = 0;
    for (int tick = 0; tick < 5 * Load::rate_hz; ++tick) {
      for (auto& d : drones) {
        d.stamp_s(tick * 0.02);
        telemetry.write(d);
        ++published;
      }
      if (tick % (Load::rate_hz / Load::camera_hz) == 0) {
        for (auto& f : frames) {
          f.frame_seq(f.frame_seq() + 1);
          camera.write(f);
          ++published;
        }
      }
      next += 20ms;
      std::this_thread::sleep_until(next);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::this_thread::sleep_for(500ms);
    const double cpu = cpu_seconds(recorder.pid()) - cpu_before;
    ::kill(recorder.pid(), SIGINT);
    recorder.wait_for(30s);
    std::string line;
    std::ifstream in(log);
    for (std::string l; std::getline(in, l);)
      if (l.starts_with('{')) line = l;
    const auto stats = nlohmann::json::parse(line, nullptr, false);
    if (!stats.is_object()) {
      state.SkipWithError("no statistics from the recorder");
      return;
    }
    state.counters["published"] = static_cast<double>(published);
    state.counters["recorded"] = stats["samples"].get<double>();
    state.counters["lost"] = stats["lost"].get<double>();
    state.counters["dropped"] = stats["dropped"].get<double>();
    state.counters["recorder_cpu_%"] = 100.0 * cpu / wall;
    state.counters["MB/s"] = static_cast<double>(load.bytes_per_second()) / 1e6;
    results["live_lost"] = stats["lost"].get<double>() + static_cast<double>(published) - stats["samples"].get<double>();
    results["live_cpu"] = 100.0 * cpu / wall;
  }
}

/// 10 drones' telemetry at 50 Hz for `seconds`.
fs::path telemetry_recording(const std::string& name, int seconds) {
  const fs::path file = temp_dir() / name;
  if (fs::exists(file)) return file;
  rec::Writer w(file, {});
  const int t = w.topic("sunfleet/telemetry", dds::type_name<msg::Telemetry>(), "vehicle_id");
  const rec::Nanoseconds start = rec::now_ns() - static_cast<rec::Nanoseconds>(seconds) * 1'000'000'000;
  std::vector<std::vector<std::uint8_t>> payloads;
  for (int d = 0; d < 10; ++d) payloads.push_back(dds::to_cdr(sunfleet::test::sample_telemetry("uav" + std::to_string(d))));
  for (std::int64_t tick = 0; tick < seconds * 50LL; ++tick) {
    for (int d = 0; d < 10; ++d) {
      rec::Sample s{.topic = t, .key = "uav" + std::to_string(d), .sequence = tick + 1,
                    .receive_ns = start + tick * 20'000'000 + d * 1000, .payload = payloads[d]};
      s.instance[0] = static_cast<std::uint8_t>(d + 1);
      s.writer[0] = static_cast<std::uint8_t>(d + 1);
      while (!w.write(s)) std::this_thread::sleep_for(10ms);
    }
  }
  w.close();
  return file;
}

void Read_File(benchmark::State& state) {
  const rec::Reader r(telemetry_recording("play.sfrec", 60));
  std::int64_t n = 0;
  double wall = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    for (auto c = r.cursor(); auto s = c.next();) ++n;
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  state.counters["samples/s"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
  state.counters["speedup"] = 60.0 * static_cast<double>(state.iterations()) / wall;
  results["read"] = 60.0 * static_cast<double>(state.iterations()) / wall;
}

void Play_Max(benchmark::State& state) {
  const rec::Reader r(telemetry_recording("play.sfrec", 60));
  const int domain = sunfleet::test::random_domain();
  dds::Participant station({.domain = domain});
  std::atomic<std::int64_t> received{0};
  auto reader = station.reader<msg::Telemetry>({.on_sample = [&](const msg::Telemetry&, const dds::SampleInfo&) { ++received; }});
  std::int64_t published = 0;
  double wall = 0;
  for (auto _ : state) {
    sunfleet::replay::Player player(r, {.domain = domain, .speed = 0.0});
    const auto stats = player.run();
    published += stats.published;
    wall += stats.wall_s;
  }
  const double recorded_s = 60.0 * static_cast<double>(state.iterations());
  state.counters["samples/s"] = benchmark::Counter(static_cast<double>(published), benchmark::Counter::kIsRate);
  state.counters["speedup"] = recorded_s / wall;
  state.counters["received_%"] = 100.0 * static_cast<double>(received.load()) / static_cast<double>(published);
  results["play_speedup"] = recorded_s / wall;
  results["play_rate"] = static_cast<double>(published) / wall;
}

void Seek(benchmark::State& state) {
  const fs::path file = telemetry_recording("hour.sfrec", 3600);
  const rec::Reader r(file);
  std::mt19937 pick(1);
  const rec::Nanoseconds span = r.last_ns() - r.first_ns();
  auto cursor = r.cursor();
  double worst_ms = 0;
  for (auto _ : state) {
    const rec::Nanoseconds t = r.first_ns() + static_cast<rec::Nanoseconds>(pick() % static_cast<std::uint64_t>(span));
    const auto start = std::chrono::steady_clock::now();
    cursor.seek(t);
    benchmark::DoNotOptimize(cursor.next());
    // What a view needs at that moment: every drone's last state.
    benchmark::DoNotOptimize(r.latest("sunfleet/telemetry", t));
    worst_ms = std::max(worst_ms, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  std::uintmax_t bytes = fs::file_size(file);
  state.counters["worst_ms"] = worst_ms;
  state.counters["MB_per_drone_hour"] = static_cast<double>(bytes) / 1e6 / 10.0;
  results["seek_worst_ms"] = worst_ms;
  results["mb_per_drone_hour"] = static_cast<double>(bytes) / 1e6 / 10.0;
}

BENCHMARK(Writer_Max)->Unit(benchmark::kMillisecond)->Iterations(5)->UseManualTime();
BENCHMARK(PlainSqlite_Max)->Unit(benchmark::kMillisecond)->Iterations(5)->UseRealTime();
BENCHMARK(Recorder_LiveFleet)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(Read_File)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(Play_Max)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(Seek)->Unit(benchmark::kMillisecond)->Iterations(50);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (results.contains("writer") && results.contains("plain")) {
    std::cout << "recording Writer vs plain SQLite loop: " << results["writer"] / results["plain"] << "x (target >= 0.8)\n";
  }
  if (results.contains("live_lost")) {
    std::cout << "live fleet: " << results["live_lost"] << " samples missing, recorder CPU " << results["live_cpu"]
              << " %\n";
  }
  if (results.contains("play_speedup")) {
    std::cout << "play --speed max: " << results["play_speedup"] << "x real time (target >= 50), "
              << results["play_rate"] << " samples/s; reading alone: " << results["read"] << "x real time\n";
  }
  if (results.contains("seek_worst_ms")) {
    std::cout << "seek + fleet state in a one-hour 10-drone recording: worst " << results["seek_worst_ms"]
              << " ms (target < 200); " << results["mb_per_drone_hour"] << " MB per drone-hour\n";
  }
  std::filesystem::remove_all(temp_dir());
}
