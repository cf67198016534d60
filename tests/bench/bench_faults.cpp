// What the fault handling costs: the bounded JSON parse of outside files against nlohmann's own
// parse (the baseline) on the same text, and the fleet registry's ingest with duplicate-id tracking
// against the same samples without writer ids (the baseline: no tracking).
#include <benchmark/benchmark.h>

#include <string>

#include <nlohmann/json.hpp>
#include <sunfleet/bounded_json/parse.hpp>
#include <sunfleet/field/generate.hpp>
#include <sunfleet/field/io.hpp>
#include <sunfleet/field/truth.hpp>
#include <sunfleet/station/fleet.hpp>

namespace {

namespace st = sunfleet::station;

/// A large field and truth as text: 60 rows of 40 panels with 400 anomalies (about 100 kB).
const std::string& document() {
  static const std::string text = [] {
    const auto g = sunfleet::field::generate(60, 40, 400, 7);
    return nlohmann::json{{"field", sunfleet::field::to_json(g.field)}, {"truth", sunfleet::field::to_json(g.truth)}}
        .dump();
  }();
  return text;
}

void BM_NlohmannParse(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(nlohmann::json::parse(document()));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * document().size()));
}
BENCHMARK(BM_NlohmannParse);

void BM_BoundedParse(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(sunfleet::bounded_json::parse(document(), "bench"));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * document().size()));
}
BENCHMARK(BM_BoundedParse);

void ingest(benchmark::State& state, bool writers) {
  st::FleetRegistry fleet;
  st::Telemetry t;
  t.state = st::FlightState::flying_plan;
  t.battery_percent = 80.0;
  st::TimePoint now{};
  std::int64_t i = 0;
  for (auto _ : state) {
    t.vehicle_id = "uav" + std::to_string(i % 50);
    now += std::chrono::microseconds(400);  // 50 vehicles at 50 Hz
    st::WriterKey w{};
    w[0] = static_cast<std::uint8_t>(i % 50);
    if (writers) {
      fleet.ingest(t, now, w, w);
    } else {
      fleet.ingest(t, now, w);
    }
    if (++i % 1000 == 0) benchmark::DoNotOptimize(fleet.drain_events());
  }
}
void BM_IngestWithoutWriterTracking(benchmark::State& state) { ingest(state, false); }
void BM_IngestWithDuplicateIdTracking(benchmark::State& state) { ingest(state, true); }
BENCHMARK(BM_IngestWithoutWriterTracking);
BENCHMARK(BM_IngestWithDuplicateIdTracking);

}  // namespace

BENCHMARK_MAIN();
