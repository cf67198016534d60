// Planning a 100 MW field (250 000 panels in 5 000 rows) for 10 drones, against the sweep
// lines alone (the baseline: what planning costs before any allocation) in the same run; and
// the mission time the estimate gives for the default field with 1, 3 and 6 drones; and a field
// with no-fly zones over its panels against the same field without them, in the same run.
#include <benchmark/benchmark.h>

#include <chrono>
#include <numbers>
#include <string>
#include <vector>

#include <sunfleet/field/generate.hpp>
#include <sunfleet/field/io.hpp>
#include <sunfleet/planner/fleet.hpp>

namespace sp = sunfleet::planner;
namespace sf = sunfleet::field;

namespace {

sp::SweepRequest request() {
  sp::SweepRequest r;
  r.camera = sunfleet::camera::from_fov(640, 480, std::numbers::pi / 3.0);
  return r;
}

std::vector<sp::DroneSpec> fleet(const sf::Field& f, std::size_t n) {
  std::vector<sp::DroneSpec> out;
  const auto homes = sp::spread_homes(f, n);
  for (std::size_t i = 0; i < n; ++i) out.push_back({.id = "uav" + std::to_string(i + 1), .home = homes[i]});
  return out;
}

const sf::Field& big_field() {
  static const sf::Field f = sf::generate(5000, 50, 0, 1).field;
  return f;
}

/// The shipped drone's 24 Wh pack cannot reach the far corner of a 1.5 km plant and back; a
/// 100 Wh pack can, which is what the 100 MW case plans with.
sp::VehicleModel big_model() {
  sp::VehicleModel m;
  m.capacity_wh = 100.0;
  return m;
}

void BM_Sweep100MW(benchmark::State& state) {
  const sf::Field& f = big_field();
  std::size_t lines = 0;
  for (auto _ : state) {
    const sp::Sweep s = sp::plan_sweep(f, request());
    lines = s.lines.size();
    benchmark::DoNotOptimize(lines);
  }
  state.counters["lines"] = static_cast<double>(lines);
}
BENCHMARK(BM_Sweep100MW)->Unit(benchmark::kMillisecond);

void BM_PlanFleet100MW(benchmark::State& state) {
  const sf::Field& f = big_field();
  const auto drones = fleet(f, 10);
  const sp::VehicleModel model = big_model();
  sp::FleetPlan plan;
  double sweep_s = 0.0, total_s = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(sp::plan_sweep(f, request()).lines.size());
    const auto t1 = std::chrono::steady_clock::now();
    plan = sp::plan_fleet(f, request(), drones, model);
    const auto t2 = std::chrono::steady_clock::now();
    sweep_s += std::chrono::duration<double>(t1 - t0).count();
    total_s += std::chrono::duration<double>(t2 - t1).count();
  }
  std::size_t sorties = 0;
  for (const sp::DronePlan& d : plan.drones) sorties += d.sorties.size();
  state.counters["panels"] = static_cast<double>(plan.panels);
  state.counters["sorties"] = static_cast<double>(sorties);
  state.counters["mission_h"] = plan.end_s / 3600.0;
  state.counters["bound_h"] = plan.lower_bound_s / 3600.0;
  // The whole plan against the sweep lines alone, measured in the same iterations.
  state.counters["x_sweep_only"] = total_s / sweep_s;
}
BENCHMARK(BM_PlanFleet100MW)->Unit(benchmark::kMillisecond);

/// 40 rows of 30 panels for 3 drones with, over the panels, a power line's corridor across every
/// row and a substation over a corner, against the same field without them, planned alternately
/// in the same iterations.
void BM_PlanFleetZonesOverPanels(benchmark::State& state) {
  const sf::Field plain = sf::generate(40, 30, 0, 1).field;
  sf::Field zoned = plain;
  zoned.no_fly_zones.push_back({{12.4, -5.0}, {13.2, -5.0}, {13.2, 200.0}, {12.4, 200.0}});
  zoned.no_fly_zones.push_back({{-1.0, -1.0}, {9.0, -1.0}, {9.0, 24.0}, {-1.0, 24.0}});
  const auto drones = fleet(plain, 3);
  sp::FleetPlan with, without;
  double plain_s = 0.0, zoned_s = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    without = sp::plan_fleet(plain, request(), drones, {});
    const auto t1 = std::chrono::steady_clock::now();
    with = sp::plan_fleet(zoned, request(), drones, {});
    const auto t2 = std::chrono::steady_clock::now();
    plain_s += std::chrono::duration<double>(t1 - t0).count();
    zoned_s += std::chrono::duration<double>(t2 - t1).count();
  }
  state.counters["panels"] = static_cast<double>(with.panels);
  state.counters["unreachable"] = static_cast<double>(with.sweep.unreachable.size());
  state.counters["lines"] = static_cast<double>(with.sweep.lines.size());
  state.counters["lines_no_zone"] = static_cast<double>(without.sweep.lines.size());
  state.counters["mission_s"] = with.end_s;
  state.counters["mission_s_no_zone"] = without.end_s;
  // Planning with the zones over the panels against the same field without them.
  state.counters["x_no_zone"] = zoned_s / plain_s;
}
BENCHMARK(BM_PlanFleetZonesOverPanels)->Unit(benchmark::kMillisecond);

/// Mission time of the shipped field by fleet size: sim time of the last touchdown.
void BM_DefaultFieldMission(benchmark::State& state) {
  const sf::Field f = sf::load_field(SUNFLEET_SHARE_DIR "/default_field.json");
  const auto drones = fleet(f, static_cast<std::size_t>(state.range(0)));
  sp::FleetPlan plan;
  for (auto _ : state) {
    plan = sp::plan_fleet(f, request(), drones, {});
    benchmark::DoNotOptimize(plan.end_s);
  }
  state.counters["mission_s"] = plan.end_s;
  state.counters["bound_s"] = plan.lower_bound_s;
  state.counters["lines"] = static_cast<double>(plan.sweep.lines.size());
}
BENCHMARK(BM_DefaultFieldMission)->Arg(1)->Arg(3)->Arg(6)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
