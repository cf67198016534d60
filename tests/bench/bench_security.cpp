// DDS-Security against plain DDS, measured in the same run (Google Benchmark; `bench_security`,
// not run by ctest). The fleet PKI is made once per run with scripts/fleet-pki.
//  - TelemetryLatency: one Telemetry sample at a time, drone -> station callback; a plain pair and
//    a secure pair (drone identity uav1, station identity station; telemetry signed, discovery
//    encrypted) created side by side in each round and pinged alternately. p50 / p99 of both and
//    their ratio.
//  - StationIngest/drones/secure: N drones, one participant each (a secure drone can speak only
//    for itself), at 50 Hz for 5 s from a publisher process into a StationNode in this process:
//    samples lost and this process's CPU, plain (secure = 0) and secure (secure = 1).
// `bench_security --drones DIR DOMAIN N RATE SECONDS` is the publisher process of StationIngest
// (DIR empty: plain).
#include <benchmark/benchmark.h>

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <sunfleet/dds/participant.hpp>
#include <sunfleet/install/paths.hpp>
#include <sunfleet/process/child.hpp>
#include <sunfleet/station/station_node.hpp>
#include <sunfleet/ping_log.hpp>
#include <sunfleet/receive_window.hpp>
#include <sunfleet/test_messages.hpp>
#include <sunfleet/test_support.hpp>

namespace {

using sunfleet::test::random_domain;
namespace sd = sunfleet::dds_io;
namespace msg = sunfleet::msg;
namespace st = sunfleet::station;
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using sunfleet::test::percentile;
using sunfleet::test::PingLog;
using sunfleet::test::PingPath;
using sunfleet::test::ping_in_turn;

constexpr int pki_drones = 20;



fs::path pki_dir() { return fs::temp_directory_path() / ("bench_security_pki." + std::to_string(::getpid())); }

/// The run's fleet PKI: station and uav1..uav20, made on first use.
const fs::path& pki() {
  static const fs::path dir = [] {
    const fs::path d = pki_dir();
    sunfleet::process::Child make(fs::path(SUNFLEET_SOURCE_DIR) / "scripts" / "fleet-pki",
                                  {.args = {d.string(), "fleet", std::to_string(pki_drones)},
                                   .env = {},
                                   .log_file = d.string() + ".log"});
    const auto status = make.wait_for(120s);
    if (!status || !status->success()) throw std::runtime_error("scripts/fleet-pki failed, see " + d.string() + ".log");
    return d;
  }();
  return dir;
}

std::optional<sd::Security> identity(bool secure, const std::string& name) {
  return secure ? sd::security_from(pki(), name) : std::nullopt;
}


/// A drone and a station participant on a fresh domain, plain or secure.
struct Pair {
  explicit Pair(bool secure)
      : domain(random_domain()),
        drone({.domain = domain, .security = identity(secure, "uav1")}),
        station({.domain = domain, .security = identity(secure, "station")}),
        reader(station.reader<msg::Telemetry>(
            {.on_sample = [this](const msg::Telemetry& t, const sd::SampleInfo&) { log.arrived(t.stamp_s()); }})),
        writer(drone.writer<msg::Telemetry>()) {}
  int domain;
  PingLog log;
  sd::Participant drone;
  sd::Participant station;
  sd::Reader<msg::Telemetry> reader;
  sd::Writer<msg::Telemetry> writer;
};

void TelemetryLatency(benchmark::State& state) {
  constexpr int rounds = 5;
  constexpr int pings = 1000;
  std::vector<double> plain50, plain99, secure50, secure99;
  int lost = 0;
  for (auto _ : state) {
    for (int r = 0; r < rounds; ++r) {
      Pair plain(false), secure(true);
      const auto end = Clock::now() + 30s;
      while ((!plain.writer.wait_for_readers(1, 10ms) || !secure.writer.wait_for_readers(1, 10ms)) &&
             Clock::now() < end) {
      }
      msg::Telemetry sample = sunfleet::test::sample_telemetry("uav1");
      const auto through = [&sample](Pair& p) {
        return PingPath{.log = p.log, .write = [&sample, &p](double stamp) {
                          sample.stamp_s(stamp);
                          p.writer.write(sample);
                        }};
      };
      lost += ping_in_turn(pings, {through(plain), through(secure)});
      plain50.push_back(percentile(plain.log.latencies_us(), 0.5));
      plain99.push_back(percentile(plain.log.latencies_us(), 0.99));
      secure50.push_back(percentile(secure.log.latencies_us(), 0.5));
      secure99.push_back(percentile(secure.log.latencies_us(), 0.99));
    }
  }
  const double p50 = percentile(plain50, 0.5), p99 = percentile(plain99, 0.5);
  const double s50 = percentile(secure50, 0.5), s99 = percentile(secure99, 0.5);
  state.counters["plain_p50_us"] = p50;
  state.counters["plain_p99_us"] = p99;
  state.counters["secure_p50_us"] = s50;
  state.counters["secure_p99_us"] = s99;
  state.counters["ratio_p50"] = s50 / p50;
  state.counters["ratio_p99"] = s99 / p99;
  state.counters["lost"] = lost;
}
BENCHMARK(TelemetryLatency)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

constexpr double ingest_rate_hz = 50.0;
constexpr double ingest_seconds = 5.0;

/// The publisher process: `drones` participants uav1..uavN (secure when `dir` is not empty), one
/// telemetry writer each at `rate_hz` for `seconds` once every writer has its reader; prints
/// "sent N".
int publish_drones(const std::string& dir, int domain, int drones, double rate_hz, double seconds) {
  std::vector<sd::Participant> participants;
  std::vector<sd::Writer<msg::Telemetry>> writers;
  std::vector<msg::Telemetry> samples;
  for (int i = 1; i <= drones; ++i) {
    const std::string id = "uav" + std::to_string(i);
    participants.emplace_back(sd::ParticipantConfig{.domain = domain, .security = sd::security_from(dir, id)});
    writers.push_back(participants.back().writer<msg::Telemetry>());
    samples.push_back(sunfleet::test::sample_telemetry(id));
  }
  for (auto& w : writers) {
    if (!w.wait_for_readers(1, 60s)) {
      std::cerr << "drones: no station within 60 s\n";
      return 1;
    }
  }
  std::this_thread::sleep_for(300ms);
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
  const auto start = Clock::now();
  long sent = 0;
  for (auto next = start; next - start < std::chrono::duration<double>(seconds); next += period) {
    for (std::size_t i = 0; i < writers.size(); ++i) {
      samples[i].stamp_s(static_cast<double>(sent));
      writers[i].write(samples[i]);
      ++sent;
    }
    std::this_thread::sleep_until(next + period);
  }
  std::cout << "sent " << sent << std::endl;
  std::this_thread::sleep_for(500ms);
  return 0;
}


void StationIngest(benchmark::State& state) {
  const int drones = static_cast<int>(state.range(0));
  const bool secure = state.range(1) != 0;
  for (auto _ : state) {
    const int domain = random_domain();
    st::StationNode station({.domain = domain, .security = identity(secure, "station")});
    const auto received = [&] {
      long total = 0;
      for (const auto& v : station.fleet().snapshot()) total += static_cast<long>(v.samples);
      return total;
    };
    const fs::path log = fs::temp_directory_path() / ("bench_security_drones." + std::to_string(::getpid()) + ".log");
    sunfleet::process::Child publisher(
        sunfleet::install::running_program(),
        {.args = {"--drones", secure ? pki().string() : std::string(), std::to_string(domain), std::to_string(drones),
                  std::to_string(ingest_rate_hz), std::to_string(ingest_seconds)},
         .env = {},
         .log_file = log});
    const auto window = sunfleet::test::receive_window(publisher, log, received, ingest_seconds, 90s, 60s);
    if (!window.ok) {
      state.SkipWithError("the drone publisher failed");
      return;
    }
    state.counters["sent"] = static_cast<double>(window.sent);
    state.counters["lost"] = static_cast<double>(window.sent - received());
    state.counters["rate_hz"] = drones * ingest_rate_hz;
    state.counters["station_cpu_pct"] = window.cpu_pct;
  }
}
BENCHMARK(StationIngest)
    ->ArgNames({"drones", "secure"})
    ->Args({10, 0})
    ->Args({10, 1})
    ->Args({20, 0})
    ->Args({20, 1})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  if (argc == 7 && std::string(argv[1]) == "--drones") {
    try {
      return publish_drones(argv[2], std::stoi(argv[3]), std::stoi(argv[4]), std::stod(argv[5]), std::stod(argv[6]));
    } catch (const std::exception& e) {
      std::cerr << "drones: " << e.what() << '\n';
      return 1;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  fs::remove_all(pki_dir());
  return 0;
}
