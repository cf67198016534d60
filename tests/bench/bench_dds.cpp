// DDS benchmarks (Google Benchmark; `bench_dds`, not run by ctest):
//  - TelemetryLatency: one Telemetry sample at a time, writer -> reader callback, through the
//    sunfleet DDS layer and, interleaved in the same run, through Fast DDS's API directly (the
//    baseline: same payload, same XML profiles, same transports). Target: the layer adds at most
//    20 % to the raw p50 / p99.
//  - StationIngest: 50 lightweight vehicles (one publisher process, one writer each) at 100 Hz
//    into a station in this process: samples lost and this process's CPU (target < 25 % of a
//    core). best_effort is the real telemetry path into StationNode; reliable is the same load on
//    a reliable keep-last-10 topic into a FleetRegistry, where no sample may be lost.
//  - CameraFrames: a 640x480 rgb8 frame at 10 Hz from each of 10 vehicles (10 participants) over
//    shared memory only: delivered rate and latency.
// Every run picks a random DDS domain. `bench_dds --fleet-publisher ...` is the publisher process
// of StationIngest, started by the benchmark itself.
#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <sunfleet/msg/sunfleetPubSubTypes.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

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
namespace fdds = eprosima::fastdds::dds;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using sunfleet::test::percentile;
using sunfleet::test::PingLog;
using sunfleet::test::ping_in_turn;




// --- telemetry latency --------------------------------------------------------------------------


/// Writer and reader of Telemetry through Fast DDS's own API, with sunfleet's XML profiles.
class RawPair : public fdds::DataReaderListener {
 public:
  RawPair(int domain, PingLog& log) : log_(log), type_(new msg::TelemetryPubSubType()) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    if (factory->load_XML_profiles_file(sd::default_qos_file().string()) !=
        ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("raw Fast DDS: cannot load " + sd::default_qos_file().string());
    }
    for (auto** p : {&pub_participant_, &sub_participant_}) {
      *p = factory->create_participant_with_profile(domain, std::string(sd::default_profile));
      if (*p == nullptr) throw std::runtime_error("raw Fast DDS: no participant");
      type_.register_type(*p);
    }
    auto* pub_topic = pub_participant_->create_topic("bench/raw_telemetry", type_.get_type_name(),
                                                     fdds::TOPIC_QOS_DEFAULT);
    auto* sub_topic = sub_participant_->create_topic("bench/raw_telemetry", type_.get_type_name(),
                                                     fdds::TOPIC_QOS_DEFAULT);
    writer_ = pub_participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT)
                  ->create_datawriter_with_profile(pub_topic, "telemetry_writer");
    reader_ = sub_participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT)
                  ->create_datareader_with_profile(sub_topic, "telemetry_reader", this);
    if (writer_ == nullptr || reader_ == nullptr)
      throw std::runtime_error("raw Fast DDS: no endpoints");
  }
  ~RawPair() override {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    for (auto* p : {pub_participant_, sub_participant_}) {
      p->delete_contained_entities();
      factory->delete_participant(p);
    }
  }
  RawPair(const RawPair&) = delete;
  RawPair& operator=(const RawPair&) = delete;

  void write(msg::Telemetry& t) { writer_->write(&t); }
  bool matched() const {
    fdds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count > 0;
  }

  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) log_.arrived(sample_.stamp_s());
    }
  }

 private:
  PingLog& log_;
  fdds::TypeSupport type_;
  msg::Telemetry sample_;
  fdds::DomainParticipant* pub_participant_ = nullptr;
  fdds::DomainParticipant* sub_participant_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
};

/// p50 and p99 of one round of each path, µs.
struct RoundLatency {
  double sunfleet_p50, sunfleet_p99, raw_p50, raw_p99;
  int lost;
};

/// One round: fresh participants for both paths on a fresh domain, then alternating pings, so
/// that both see the same load of a shared machine.
RoundLatency latency_round(int pings) {
  const int domain = random_domain();
  PingLog wrapped_log;
  PingLog raw_log;
  const sd::Participant vehicle({.domain = domain});
  const sd::Participant station({.domain = domain});
  auto reader = station.reader<msg::Telemetry>(
      {.on_sample = [&](const msg::Telemetry& t, const sd::SampleInfo&) {
        wrapped_log.arrived(t.stamp_s());
      }});
  auto writer = vehicle.writer<msg::Telemetry>();
  RawPair raw(domain, raw_log);
  const auto end = Clock::now() + 10s;
  while ((!writer.wait_for_readers(1, 10ms) || !raw.matched()) && Clock::now() < end) {
  }
  msg::Telemetry sample = sunfleet::test::sample_telemetry("uav1");
  const int lost = ping_in_turn(pings, {{.log = raw_log,
                                         .write =
                                             [&](double stamp) {
                                               sample.stamp_s(stamp);
                                               raw.write(sample);
                                             }},
                                        {.log = wrapped_log, .write = [&](double stamp) {
                                           sample.stamp_s(stamp);
                                           writer.write(sample);
                                         }}});
  const auto wrapped = wrapped_log.latencies_us();
  const auto direct = raw_log.latencies_us();
  return {percentile(wrapped, 0.5), percentile(wrapped, 0.99), percentile(direct, 0.5),
          percentile(direct, 0.99), lost};
}

void TelemetryLatency(benchmark::State& state) {
  // Where Fast DDS's threads land varies by tens of percent from one set of participants to the
  // next; the median over rounds of new participants shows the layer's cost, not that luck.
  constexpr int rounds = 7;
  constexpr int pings = 1000;
  std::vector<RoundLatency> all;
  for (auto _ : state) {
    for (int r = 0; r < rounds; ++r) all.push_back(latency_round(pings));
  }
  const auto median = [&](double RoundLatency::*field) {
    std::vector<double> values;
    for (const auto& r : all) values.push_back(r.*field);
    return percentile(values, 0.5);
  };
  const double w50 = median(&RoundLatency::sunfleet_p50), w99 = median(&RoundLatency::sunfleet_p99);
  const double r50 = median(&RoundLatency::raw_p50), r99 = median(&RoundLatency::raw_p99);
  state.counters["sunfleet_p50_us"] = w50;
  state.counters["sunfleet_p99_us"] = w99;
  state.counters["raw_p50_us"] = r50;
  state.counters["raw_p99_us"] = r99;
  state.counters["overhead_p50_pct"] = (w50 / r50 - 1.0) * 100.0;
  state.counters["overhead_p99_pct"] = (w99 / r99 - 1.0) * 100.0;
  int lost = 0;
  for (const auto& r : all) lost += r.lost;
  state.counters["lost"] = lost;
  state.counters["pings"] = 2.0 * rounds * pings;
}
BENCHMARK(TelemetryLatency)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// --- station ingest ------------------------------------------------------------------------------

constexpr const char* reliable_topic = "bench/telemetry_reliable";
/// Reliable, keep last 10, volatile: the command profiles.
constexpr const char* reliable_writer_profile = "command_writer";
constexpr const char* reliable_reader_profile = "command_reader";
constexpr int ingest_vehicles = 50;
constexpr double ingest_rate_hz = 100.0;
constexpr double ingest_seconds = 5.0;

std::string vehicle_name(int i) {
  std::string id = "bench";
  id += std::to_string(100 + i).substr(1);
  return id;
}

/// The publisher process of StationIngest: `vehicles` writers, each at `rate_hz`, for `seconds`
/// once every writer has a reader; prints "sent N" and exits.
int publish_fleet(int domain, int vehicles, double rate_hz, double seconds, bool reliable) {
  const sd::Participant participant({.domain = domain, .name = "bench-fleet"});
  std::vector<sd::Writer<msg::Telemetry>> writers;
  std::vector<msg::Telemetry> samples;
  for (int i = 0; i < vehicles; ++i) {
    writers.push_back(
        reliable ? participant.writer<msg::Telemetry>(reliable_topic, reliable_writer_profile)
                 : participant.writer<msg::Telemetry>());
    samples.push_back(sunfleet::test::sample_telemetry(vehicle_name(i)));
  }
  for (auto& w : writers) {
    if (!w.wait_for_readers(1, 20s)) {
      std::cerr << "fleet publisher: no station within 20 s\n";
      return 1;
    }
  }
  std::this_thread::sleep_for(300ms);  // the station's side of the match
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
  const auto start = Clock::now();
  long sent = 0;
  for (auto next = start; next - start < std::chrono::duration<double>(seconds); next += period) {
    for (int i = 0; i < vehicles; ++i) {
      samples[static_cast<std::size_t>(i)].stamp_s(static_cast<double>(sent / vehicles));
      writers[static_cast<std::size_t>(i)].write(samples[static_cast<std::size_t>(i)]);
      ++sent;
    }
    std::this_thread::sleep_until(next + period);
  }
  std::cout << "sent " << sent << std::endl;
  // Reliable repairs of the last samples wait for a heartbeat (3 s by default).
  std::this_thread::sleep_for(reliable ? 4s : 500ms);
  return 0;
}


/// Runs the publisher process for one ingest run; `received` counts what arrived so far.
template <class Received>
void ingest(benchmark::State& state, int domain, bool reliable, Received received) {
  const auto log = std::filesystem::temp_directory_path() /
                   ("bench_dds_fleet." + std::to_string(::getpid()) + ".log");
  sunfleet::process::Child publisher(
      sunfleet::install::running_program(),
      {.args = {"--fleet-publisher", std::to_string(domain), std::to_string(ingest_vehicles),
                std::to_string(ingest_rate_hz), std::to_string(ingest_seconds),
                reliable ? "reliable" : "best_effort"},
       .env = {},
       .log_file = log});
  const auto window = sunfleet::test::receive_window(publisher, log, received, ingest_seconds, 30s, 30s);
  if (!window.ok) {
    state.SkipWithError("the fleet publisher failed");
    return;
  }
  state.counters["sent"] = static_cast<double>(window.sent);
  state.counters["received"] = static_cast<double>(received());
  state.counters["lost"] = static_cast<double>(window.sent - received());
  state.counters["rate_hz"] = ingest_vehicles * ingest_rate_hz;
  state.counters["station_cpu_pct"] = window.cpu_pct;
}

void StationIngestBestEffort(benchmark::State& state) {
  for (auto _ : state) {
    const int domain = random_domain();
    st::StationNode station({.domain = domain});
    ingest(state, domain, false, [&] {
      long total = 0;
      for (const auto& v : station.fleet().snapshot()) total += static_cast<long>(v.samples);
      return total;
    });
  }
}
BENCHMARK(StationIngestBestEffort)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void StationIngestReliable(benchmark::State& state) {
  for (auto _ : state) {
    const int domain = random_domain();
    st::FleetRegistry registry;
    std::atomic<long> count{0};
    const sd::Participant station({.domain = domain});
    auto reader = station.reader<msg::Telemetry>(
        reliable_topic, reliable_reader_profile,
        {.on_sample = [&](const msg::Telemetry& t, const sd::SampleInfo&) {
          const auto& p = t.position_m();
          registry.ingest({.vehicle_id = t.vehicle_id().to_string(),
                           .stamp_s = t.stamp_s(),
                           .position_m = {p[0], p[1], p[2]},
                           .battery_percent = t.battery_percent(),
                           .plan_id = t.plan_id(),
                           .waypoint_index = t.waypoint_index()},
                          st::Clock::now());
          ++count;
        }});
    ingest(state, domain, true, [&] { return count.load(); });
  }
}
BENCHMARK(StationIngestReliable)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// --- camera frames -------------------------------------------------------------------------------

void CameraFrames(benchmark::State& state) {
  constexpr int cameras = 10;
  constexpr double rate_hz = 10.0;
  constexpr auto duration = 5s;
  constexpr std::size_t width = 640, height = 480;
  const int domain = random_domain();
  const sd::Participant detector({.domain = domain, .profile = "sunfleet_shm_only"});
  std::mutex mutex;
  std::vector<double> latencies_ms;
  std::map<std::string, int> frames;
  auto reader = detector.reader<msg::CameraFrame>(
      {.on_sample = [&](const msg::CameraFrame& f, const sd::SampleInfo& info) {
        const double ms = std::chrono::duration<double, std::milli>(
                              std::chrono::system_clock::now() - info.source_time)
                              .count();
        const std::lock_guard lock(mutex);
        latencies_ms.push_back(ms);
        ++frames[f.vehicle_id().to_string()];
      }});
  std::vector<sd::Participant> vehicles;
  std::vector<sd::Writer<msg::CameraFrame>> writers;
  for (int i = 0; i < cameras; ++i) {
    vehicles.emplace_back(sd::ParticipantConfig{.domain = domain, .profile = "sunfleet_shm_only"});
    writers.push_back(vehicles.back().writer<msg::CameraFrame>());
  }
  for (auto& w : writers) w.wait_for_readers(1, 10s);
  reader.wait_for_writers(cameras, 10s);

  msg::CameraFrame frame;
  frame.encoding("rgb8");
  frame.intrinsics().width_px(width);
  frame.intrinsics().height_px(height);
  frame.data().assign(width * height * 3, 0x80);
  long sent = 0;
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
  for (auto _ : state) {
    const auto start = Clock::now();
    for (auto next = start; next - start < duration; next += period) {
      // Each camera at its own phase in the period, as independent vehicles would be.
      for (int i = 0; i < cameras; ++i) {
        std::this_thread::sleep_until(next + i * period / cameras);
        frame.vehicle_id(vehicle_name(i));
        frame.frame_seq(static_cast<std::uint64_t>(sent));
        writers[static_cast<std::size_t>(i)].write(frame);
        ++sent;
      }
    }
    std::this_thread::sleep_for(200ms);  // the last frames in flight
  }
  const std::lock_guard lock(mutex);
  const double seconds = std::chrono::duration<double>(duration).count();
  state.counters["sent_hz"] = static_cast<double>(sent) / seconds;
  state.counters["delivered_hz"] = static_cast<double>(latencies_ms.size()) / seconds;
  state.counters["delivered_pct"] =
      100.0 * static_cast<double>(latencies_ms.size()) / static_cast<double>(sent);
  state.counters["latency_p50_ms"] = percentile(latencies_ms, 0.5);
  state.counters["latency_p99_ms"] = percentile(latencies_ms, 0.99);
  state.counters["cameras_heard"] = static_cast<double>(frames.size());
}
BENCHMARK(CameraFrames)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  if (argc == 7 && std::string(argv[1]) == "--fleet-publisher") {
    try {
      return publish_fleet(std::stoi(argv[2]), std::stoi(argv[3]), std::stod(argv[4]),
                           std::stod(argv[5]), std::string(argv[6]) == "reliable");
    } catch (const std::exception& e) {
      std::cerr << "fleet publisher: " << e.what() << '\n';
      return 1;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
