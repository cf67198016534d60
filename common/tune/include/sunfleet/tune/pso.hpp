#pragma once
// Particle Swarm Optimisation of the paper's section 4, equations (10)–(11):
//   v ← w v + c1 r1 (pbest − x) + c2 r2 (gbest − x),   x ← x + v,
// synchronous (pbest/gbest updated after each full iteration), with a linearly decreasing
// inertia weight, optional velocity clamping and parallel evaluation of the swarm.
// A run is a pure function of (objective, bounds, config): the outcome is bit-for-bit
// identical for any number of threads.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace sunfleet::tune {

/// The search box, in the units of the parameters being optimised. Valid bounds are
/// non-empty, of equal size, finite, and lower < upper in every coordinate.
struct Bounds {
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
};

struct PsoConfig {
  int particles = 20;    ///< swarm size (paper: 20)
  int iterations = 100;  ///< velocity/position updates after the initial swarm (paper: 100)
  double c1 = 1.8;       ///< cognitive acceleration coefficient (paper: 1.8)
  double c2 = 1.5;       ///< social acceleration coefficient (paper: 1.5)
  /// Inertia weight, linear from w_start at the first update to w_end at the last; set
  /// both equal for a constant w.
  double w_start = 0.9;
  double w_end = 0.4;
  /// |v_j| ≤ velocity_clamp · (upper_j − lower_j) after every update; 0 = no clamp.
  double velocity_clamp = 0.2;
  /// Known positions (e.g. hand-tuned gains) that replace the first particles of the
  /// initial swarm; each must lie inside the bounds. At most `particles` of them.
  std::vector<Eigen::VectorXd> seeds;
  std::uint64_t seed = 1;  ///< RNG seed of this run
  /// Evaluation threads including the calling one; 0 = std::thread::hardware_concurrency().
  /// Never more than `particles` are used. With 1 thread, particles are evaluated on the
  /// calling thread in index order.
  int threads = 0;
};

/// Cost to minimise. Called concurrently from several threads, so it must be thread-safe.
/// NaN, ±inf or an exception counts as +inf for that particle.
using Objective = std::function<double(const Eigen::VectorXd&)>;
/// An objective that may stop early. It is told `bound`, the cost the particle has to beat
/// to change anything (its own best so far; +inf at first), and may return any value ≥ bound
/// as soon as it knows that its exact cost would not come in under it. The swarm then moves
/// exactly as it would with every cost exact. Thread-safe, as Objective.
using BoundedObjective = std::function<double(const Eigen::VectorXd&, double bound)>;

struct PsoResult {
  Eigen::VectorXd best;  ///< gbest position
  /// Objective at `best`; +inf when every evaluation failed (`best` is then the first
  /// particle's initial position).
  double best_cost = std::numeric_limits<double>::infinity();
  /// gbest cost after each iteration; history[0] is the initial swarm, so its size is
  /// iterations + 1 and it never increases.
  std::vector<double> history;
  long evaluations = 0;         ///< objective calls
  long failed_evaluations = 0;  ///< calls that returned NaN/±inf or threw
  std::string first_failure;    ///< what the first failed call did (empty if none failed)

  /// False when no evaluation of the run returned a finite cost.
  bool found_finite() const { return std::isfinite(best_cost); }
};

struct Progress {
  int run = 0;  ///< 0-based run index
  int runs = 1;
  int iteration = 0;  ///< 0 = initial swarm, up to `iterations`
  int iterations = 0;
  double best_cost = std::numeric_limits<double>::infinity();  ///< gbest cost of the run so far
};
/// Called on the calling thread after the initial swarm and after every iteration.
using ProgressCallback = std::function<void(const Progress&)>;

/// One PSO run. Throws std::invalid_argument, naming the field, seed or coordinate, when
/// the bounds or the config are invalid. Never throws because of the objective.
PsoResult minimize(const Objective& objective, const Bounds& bounds, const PsoConfig& config,
                   const ProgressCallback& progress = {});
PsoResult minimize(const BoundedObjective& objective, const Bounds& bounds, const PsoConfig& config,
                   const ProgressCallback& progress = {});

/// The paper's protocol: `runs` independent runs seeded config.seed, config.seed + 1, ...
/// Every run is kept; best_run is the one with the lowest cost (the earliest on a tie).
struct MultiRunResult {
  std::vector<PsoResult> runs;
  std::size_t best_run = 0;
  const PsoResult& best() const { return runs.at(best_run); }
};

/// Throws std::invalid_argument for runs < 1 and for everything minimize() rejects.
MultiRunResult minimize_runs(const Objective& objective, const Bounds& bounds,
                             const PsoConfig& config, int runs,
                             const ProgressCallback& progress = {});
MultiRunResult minimize_runs(const BoundedObjective& objective, const Bounds& bounds,
                             const PsoConfig& config, int runs,
                             const ProgressCallback& progress = {});

}  // namespace sunfleet::tune
