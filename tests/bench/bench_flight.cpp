// Flight-core speed: one closed-loop step against the plain model step it is built on,
// the paper's whole PSO protocol and the Monte-Carlo study, each at 1 and 2 threads. After
// the table, the ratios those comparisons are about, from the same run.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <utility>

#include "sunfleet/flight/gains.hpp"
#include "sunfleet/flight/model.hpp"
#include "sunfleet/flight/simulation.hpp"
#include "sunfleet/tune/cost.hpp"
#include "sunfleet/tune/pso.hpp"
#include "sunfleet/tune/study.hpp"

using namespace sunfleet;

namespace {

const flight::Params kParams;

flight::ControllerConfig ntsmc() {
  return flight::load_controller_config(std::string(SUNFLEET_SHARE_DIR) + "/gains_ntsmc.json");
}

flight::State hover_state() {
  flight::State x = flight::State::Zero();
  x[flight::idx::z] = 2.0;
  x[flight::idx::dphi] = 0.1;
  x[flight::idx::dtheta] = -0.05;
  return x;
}

}  // namespace

// Baseline: the textbook RK4 step, four calls of the public derivative (libm trig at
// every stage) — what Quadrotor::step computes, written the plain way.
static void BM_PlainModelStep(benchmark::State& state) {
  const flight::Quadrotor q(kParams);
  const flight::State x0 = hover_state();
  const flight::RotorSpeeds w = q.mixer().rotor_speeds(flight::Inputs(kParams.mass * kParams.gravity, 1e-3, -1e-3, 1e-4));
  const flight::Inputs u = q.mixer().inputs(w);
  const double h = 1e-3, wr = flight::gyro_speed(w);
  const flight::Air air{};
  for (auto _ : state) {
    const flight::State k1 = q.derivative(x0, u, wr, air);
    const flight::State k2 = q.derivative(x0 + 0.5 * h * k1, u, wr, air);
    const flight::State k3 = q.derivative(x0 + 0.5 * h * k2, u, wr, air);
    const flight::State k4 = q.derivative(x0 + h * k3, u, wr, air);
    flight::State x = x0 + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_PlainModelStep);

// The model's RK4 step alone.
static void BM_ModelStep(benchmark::State& state) {
  const flight::Quadrotor q(kParams);
  const flight::State x0 = hover_state();
  const flight::RotorSpeeds w = q.mixer().rotor_speeds(flight::Inputs(kParams.mass * kParams.gravity, 1e-3, -1e-3, 1e-4));
  for (auto _ : state) {
    // From the same state each time, so the angles (and libm's cost) stay representative.
    flight::State x = q.step(x0, w, 1e-3, flight::Air{});
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_ModelStep);

static void BM_NtsmcUpdate(benchmark::State& state) {
  const auto c = flight::make_controller(ntsmc(), kParams);
  const flight::State x = hover_state();
  flight::Reference r;
  r.position = Eigen::Vector3d(0.1, -0.1, 2.05);
  for (auto _ : state) {
    benchmark::DoNotOptimize(c->update(x, r, 10.0, 1e-3));
  }
}
BENCHMARK(BM_NtsmcUpdate);

// One step of the closed loop (reference, controller, mixer, metrics, RK4): a whole 20 s
// sweep from the offset start, reported per step. Arg 0 gathers every figure of Metrics
// (simulate, what the study and the tools fly), arg 1 only the cost's J1 and J2
// (simulate_cost with no bound, what the PSO flies). Compare with BM_PlainModelStep, the
// textbook RK4 alone, in the same run.
static void BM_ClosedLoopStep(benchmark::State& state) {
  const auto c = flight::make_controller(ntsmc(), kParams);
  const flight::Scenario s = flight::make_scenario("offset");
  const auto steps = static_cast<long>(s.duration / s.dt);
  const bool cost_only = state.range(0) == 1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(cost_only ? flight::simulate_cost(kParams, *c, s, 0.99) : flight::simulate(kParams, *c, s));
  }
  state.SetItemsProcessed(state.iterations() * steps);
  // An inverted rate of steps·1e-9 reads as nanoseconds per step.
  state.counters["ns_per_step"] = benchmark::Counter(static_cast<double>(state.iterations() * steps) * 1e-9,
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ClosedLoopStep)->ArgName("cost_only")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The paper's protocol: 6 runs x 20 particles x 100 iterations of a 20 s sweep at
// 1 kHz. Args: iterations (100 = the full protocol), evaluation threads, bounded (1: as
// sunfleet-tune flies it, each particle's flight stopped once it cannot beat its own best;
// 0: every flight to its end with every metric, the baseline). The result is the same
// for any thread count and either way, so 1 against 2 threads is the scaling alone and
// bounded against not the stopping alone. CPU time is the whole process's: against the
// wall time it says how many cores the run really got, which on a shared machine is what
// bounds the speed-up.
static void BM_PaperProtocol(benchmark::State& state) {
  tune::CostConfig cost = tune::default_cost(ntsmc());
  tune::PsoConfig pso;
  pso.iterations = static_cast<int>(state.range(0));
  pso.threads = static_cast<int>(state.range(1));
  const auto bounds = tune::search_bounds(flight::ControllerType::ntsmc);
  for (auto _ : state) {
    const auto result =
        state.range(2) == 1
            ? tune::minimize_runs([&](const Eigen::VectorXd& g, double bound) { return tune::bounded_cost(cost, g, bound); },
                                  bounds, pso, 6)
            : tune::minimize_runs([&](const Eigen::VectorXd& g) { return tune::evaluate(cost, g).cost; }, bounds, pso, 6);
    state.counters["best_J"] = result.best().best_cost;
  }
}
BENCHMARK(BM_PaperProtocol)
    ->ArgNames({"iterations", "threads", "bounded"})
    ->Args({10, 1, 0})
    ->Args({10, 1, 1})
    ->Args({10, 2, 1})
    ->Args({100, 1, 1})
    ->Args({100, 2, 1})
    ->Args({100, 2, 0})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// The Monte-Carlo study at its default size: 200 draws x 3 controllers of the sweep
// with wind, mismatch, motor lag and sensor errors. Arg: threads.
static void BM_MonteCarlo(benchmark::State& state) {
  const std::string share = SUNFLEET_SHARE_DIR;
  std::vector<tune::Candidate> candidates;
  for (const char* name : {"ntsmc", "smc", "pid"})
    candidates.push_back({name, flight::load_controller_config(share + "/gains_" + name + ".json")});
  const auto draws = tune::monte_carlo_draws({});
  for (auto _ : state)
    benchmark::DoNotOptimize(tune::monte_carlo(candidates, kParams, flight::make_scenario("sweep"), draws,
                                               static_cast<int>(state.range(0))));
}
BENCHMARK(BM_MonteCarlo)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

namespace {

/// The console table, plus each run's real time per iteration (s) and counters by name.
class Recorder : public benchmark::ConsoleReporter {
 public:
  struct Result {
    double seconds = 0;
    double cpu_seconds = 0;
    std::map<std::string, double> counters;
  };
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred || r.run_type != Run::RT_Iteration) continue;
      Result& out = results_[r.benchmark_name()];
      // CPU time for the per-step figures, which a loaded machine distorts less; wall time
      // for the protocol and the study, whose point is the wall time on the cores.
      const bool wall = r.benchmark_name().find("/real_time") != std::string::npos;
      const double t = wall ? r.GetAdjustedRealTime() : r.GetAdjustedCPUTime();
      out.seconds = t / benchmark::GetTimeUnitMultiplier(r.time_unit);
      out.cpu_seconds = r.GetAdjustedCPUTime() / benchmark::GetTimeUnitMultiplier(r.time_unit);
      for (const auto& [name, c] : r.counters) out.counters[name] = c.value;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  const Result* find(const std::string& name) const {
    const auto it = results_.find(name);
    return it == results_.end() ? nullptr : &it->second;
  }

 private:
  std::map<std::string, Result> results_;
};

/// Wall time at 1 and 2 threads of one workload, and the cores the 2-thread run got (its
/// process CPU time over its wall time): a speed-up short of 2 with fewer than 2 cores
/// busy is the machine's load, not the code.
void print_scaling(const Recorder& rec, const std::string& what, const std::string& name, const std::string& tail = "") {
  const auto* a = rec.find(name + "/threads:1" + tail + "/iterations:1/process_time/real_time");
  const auto* b = rec.find(name + "/threads:2" + tail + "/iterations:1/process_time/real_time");
  if (!a || !b) return;
  std::printf("%-34s %8.2f s at 1 thread, %8.2f s at 2 threads: speed-up %.2f, %.2f cores busy at 2 threads\n",
              what.c_str(), a->seconds, b->seconds, a->seconds / b->seconds, b->cpu_seconds / b->seconds);
}

/// The protocol with every flight to its end against the same with bounded flights, at
/// the same iterations and threads: CPU time, as the two may not get the same cores.
void print_bounding(const Recorder& rec, const std::string& what, const std::string& name) {
  const auto* exact = rec.find(name + "/bounded:0/iterations:1/process_time/real_time");
  const auto* bounded = rec.find(name + "/bounded:1/iterations:1/process_time/real_time");
  if (!exact || !bounded) return;
  std::printf("%-34s %8.2f s CPU with every flight whole, %8.2f s bounded: ratio %.2f; best J %.9g and %.9g\n",
              what.c_str(), exact->cpu_seconds, bounded->cpu_seconds, exact->cpu_seconds / bounded->cpu_seconds,
              exact->counters.at("best_J"), bounded->counters.at("best_J"));
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  Recorder rec;
  benchmark::RunSpecifiedBenchmarks(&rec);
  std::printf("\n");
  const auto* plain = rec.find("BM_PlainModelStep");
  for (const auto& [arg, what] : {std::pair{"0", "closed-loop step, all metrics"}, std::pair{"1", "closed-loop step, cost only"}}) {
    const auto* loop = rec.find(std::string("BM_ClosedLoopStep/cost_only:") + arg);
    if (!plain || !loop) continue;
    const double step_ns = loop->counters.at("ns_per_step");
    std::printf("%-34s %8.1f ns (CPU) per step against %.1f ns for the plain RK4 step alone: ratio %.2f\n", what,
                step_ns, plain->seconds * 1e9, step_ns / (plain->seconds * 1e9));
  }
  print_scaling(rec, "paper protocol, 10 iterations", "BM_PaperProtocol/iterations:10", "/bounded:1");
  print_scaling(rec, "paper protocol, 100 iterations", "BM_PaperProtocol/iterations:100", "/bounded:1");
  print_bounding(rec, "paper protocol, 10 its, 1 thread", "BM_PaperProtocol/iterations:10/threads:1");
  print_bounding(rec, "paper protocol, 100 its, 2 threads", "BM_PaperProtocol/iterations:100/threads:2");
  print_scaling(rec, "Monte-Carlo, 200 draws x 3", "BM_MonteCarlo");
  benchmark::Shutdown();
  return 0;
}
