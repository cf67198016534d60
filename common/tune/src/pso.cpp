#include "sunfleet/tune/pso.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <random>
#include <stdexcept>
#include <stop_token>
#include <thread>

#include <sunfleet/bounded_json/message.hpp>

namespace sunfleet::tune {
namespace {

using bounded_json::num;

constexpr double kInf = std::numeric_limits<double>::infinity();

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

void validate(const Bounds& b) {
  require(b.lower.size() > 0, "PSO bounds: lower is empty");
  require(b.lower.size() == b.upper.size(),
          "PSO bounds: lower has " + std::to_string(b.lower.size()) +
              " coordinates but upper has " + std::to_string(b.upper.size()));
  for (Eigen::Index j = 0; j < b.lower.size(); ++j) {
    const std::string where = "PSO bounds: coordinate " + std::to_string(j) + ": ";
    require(
        std::isfinite(b.lower(j)) && std::isfinite(b.upper(j)),
        where + "lower = " + num(b.lower(j)) + ", upper = " + num(b.upper(j)) + " must be finite");
    require(b.lower(j) < b.upper(j),
            where + "lower = " + num(b.lower(j)) + " must be < upper = " + num(b.upper(j)));
  }
}

void validate(const PsoConfig& c, const Bounds& b) {
  require(c.particles >= 1,
          "PsoConfig.particles = " + std::to_string(c.particles) + " must be >= 1");
  require(c.iterations >= 0,
          "PsoConfig.iterations = " + std::to_string(c.iterations) + " must be >= 0");
  require(std::isfinite(c.c1) && c.c1 >= 0,
          "PsoConfig.c1 = " + num(c.c1) + " must be finite and >= 0");
  require(std::isfinite(c.c2) && c.c2 >= 0,
          "PsoConfig.c2 = " + num(c.c2) + " must be finite and >= 0");
  require(std::isfinite(c.w_start), "PsoConfig.w_start = " + num(c.w_start) + " must be finite");
  require(std::isfinite(c.w_end), "PsoConfig.w_end = " + num(c.w_end) + " must be finite");
  require(std::isfinite(c.velocity_clamp) && c.velocity_clamp >= 0,
          "PsoConfig.velocity_clamp = " + num(c.velocity_clamp) + " must be finite and >= 0");
  require(c.threads >= 0, "PsoConfig.threads = " + std::to_string(c.threads) + " must be >= 0");
  require(c.seeds.size() <= static_cast<std::size_t>(c.particles),
          "PsoConfig.seeds: " + std::to_string(c.seeds.size()) + " seeds but only " +
              std::to_string(c.particles) + " particles");
  for (std::size_t k = 0; k < c.seeds.size(); ++k) {
    const Eigen::VectorXd& s = c.seeds[k];
    const std::string name = "PsoConfig.seeds[" + std::to_string(k) + "]";
    require(s.size() == b.lower.size(), name + " has " + std::to_string(s.size()) +
                                            " coordinates but the bounds have " +
                                            std::to_string(b.lower.size()));
    for (Eigen::Index j = 0; j < s.size(); ++j) {
      // Written so that NaN fails too.
      require(s(j) >= b.lower(j) && s(j) <= b.upper(j),
              name + "[" + std::to_string(j) + "] = " + num(s(j)) + " is outside the bounds [" +
                  num(b.lower(j)) + ", " + num(b.upper(j)) + "]");
    }
  }
}

/// Uniform doubles in [0, 1) from the top 53 bits, because std::uniform_real_distribution
/// may differ between standard libraries and runs must be reproducible everywhere.
class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : rng_(seed) {}
  double operator()() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }

 private:
  std::mt19937_64 rng_;
};

struct Evaluation {
  double cost = kInf;
  std::string failure;  ///< empty when the cost is finite
};

Evaluation evaluate_one(const BoundedObjective& objective, const Eigen::VectorXd& x, double bound) {
  try {
    const double cost = objective(x, bound);
    if (std::isfinite(cost)) return {cost, {}};
    return {kInf, "objective returned " + num(cost)};
  } catch (const std::exception& e) {
    return {kInf, std::string("objective threw: ") + e.what()};
  } catch (...) {
    return {kInf, "objective threw a non-standard exception"};
  }
}

/// Evaluates a swarm on the calling thread plus `threads` − 1 workers that live as long as
/// the pool. Particles are handed out by an atomic index and each cost lands in its
/// particle's slot, so the result does not depend on scheduling. The handout goes longest
/// first by each particle's last evaluation time: a particle that diverged early costs a
/// fraction of one that flew the whole run, and the iteration waits for its slowest
/// thread, so the long ones must not come last.
class EvaluationPool {
 public:
  EvaluationPool(const BoundedObjective& objective, int threads) : objective_(objective) {
    workers_.reserve(static_cast<std::size_t>(threads - 1));
    for (int i = 1; i < threads; ++i)
      workers_.emplace_back([this](std::stop_token stop) { serve(stop); });
  }

  /// out[i] = cost of column i of `positions`, told bounds[i] (see BoundedObjective).
  void evaluate(const Eigen::MatrixXd& positions, const Eigen::VectorXd& bounds, std::vector<Evaluation>& out) {
    const auto n = static_cast<std::size_t>(positions.cols());
    if (order_.size() != n) {
      order_.resize(n);
      seconds_.assign(n, 0.0);
      for (std::size_t i = 0; i < n; ++i) order_[i] = static_cast<Eigen::Index>(i);
    }
    // One thread keeps the index order PsoConfig::threads promises.
    if (!workers_.empty())
      std::stable_sort(order_.begin(), order_.end(), [&](Eigen::Index a, Eigen::Index b) {
        return seconds_[static_cast<std::size_t>(a)] > seconds_[static_cast<std::size_t>(b)];
      });
    {
      std::lock_guard lock(mutex_);
      positions_ = &positions;
      bounds_ = &bounds;
      out_ = &out;
      next_.store(0, std::memory_order_relaxed);
      busy_ = workers_.size();
      ++generation_;
    }
    wake_.notify_all();
    drain();
    std::unique_lock lock(mutex_);
    done_.wait(lock, [this] { return busy_ == 0; });
  }

 private:
  void serve(std::stop_token stop) {
    std::uint64_t seen = 0;
    for (;;) {
      {
        std::unique_lock lock(mutex_);
        if (!wake_.wait(lock, stop, [&] { return generation_ != seen; })) return;
        seen = generation_;
      }
      drain();
      std::lock_guard lock(mutex_);
      if (--busy_ == 0) done_.notify_one();
    }
  }

  void drain() {
    const std::size_t n = order_.size();
    for (std::size_t k = next_.fetch_add(1, std::memory_order_relaxed); k < n;
         k = next_.fetch_add(1, std::memory_order_relaxed)) {
      const auto i = static_cast<std::size_t>(order_[k]);
      const auto start = std::chrono::steady_clock::now();
      (*out_)[i] = evaluate_one(objective_, positions_->col(order_[k]), (*bounds_)(order_[k]));
      seconds_[i] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
  }

  const BoundedObjective& objective_;
  std::mutex mutex_;
  std::condition_variable_any wake_;
  std::condition_variable done_;
  std::uint64_t generation_ = 0;
  std::size_t busy_ = 0;
  const Eigen::MatrixXd* positions_ = nullptr;
  const Eigen::VectorXd* bounds_ = nullptr;
  std::vector<Evaluation>* out_ = nullptr;
  std::vector<Eigen::Index> order_;  ///< handout order of this generation
  std::vector<double> seconds_;      ///< each particle's last evaluation, s; written by whoever ran it
  std::atomic<std::size_t> next_{0};
  // Last, so the workers are stopped and joined before anything they use is destroyed.
  std::vector<std::jthread> workers_;
};

int thread_count(const PsoConfig& c) {
  const int wanted = c.threads > 0
                         ? c.threads
                         : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return std::min(wanted, c.particles);
}

/// One run on validated input.
PsoResult run(const BoundedObjective& objective, const Bounds& b, const PsoConfig& c, int run_index,
              int runs, const ProgressCallback& progress) {
  const Eigen::Index dim = b.lower.size();
  const Eigen::Index n = c.particles;
  const Eigen::VectorXd range = b.upper - b.lower;
  const bool clamp = c.velocity_clamp > 0;
  const Eigen::MatrixXd vmax = ((clamp ? c.velocity_clamp : 0.1) * range).replicate(1, n);
  const Eigen::MatrixXd lower = b.lower.replicate(1, n);
  const Eigen::MatrixXd upper = b.upper.replicate(1, n);

  // Every random number is drawn here, on the calling thread, in a fixed order.
  Uniform uniform(c.seed);
  Eigen::MatrixXd x(dim, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (static_cast<std::size_t>(i) < c.seeds.size()) {
      x.col(i) = c.seeds[static_cast<std::size_t>(i)];
      continue;
    }
    for (Eigen::Index j = 0; j < dim; ++j) x(j, i) = b.lower(j) + uniform() * range(j);
  }
  Eigen::MatrixXd v(dim, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < dim; ++j) v(j, i) = (2.0 * uniform() - 1.0) * vmax(j, i);

  PsoResult result;
  result.best = x.col(0);
  result.history.reserve(static_cast<std::size_t>(c.iterations) + 1);
  Eigen::MatrixXd pbest = x;
  Eigen::VectorXd pbest_cost = Eigen::VectorXd::Constant(n, kInf);
  std::vector<Evaluation> evaluations(static_cast<std::size_t>(n));
  EvaluationPool pool(objective, thread_count(c));

  const auto evaluate_swarm = [&](int iteration) {
    pool.evaluate(x, pbest_cost, evaluations);
    for (Eigen::Index i = 0; i < n; ++i) {
      const Evaluation& e = evaluations[static_cast<std::size_t>(i)];
      ++result.evaluations;
      if (!e.failure.empty()) {
        ++result.failed_evaluations;
        if (result.first_failure.empty())
          result.first_failure = "iteration " + std::to_string(iteration) + ", particle " +
                                 std::to_string(i) + ": " + e.failure;
      }
      // Strict comparisons: on a tie the earlier pbest / gbest stays.
      if (e.cost < pbest_cost(i)) {
        pbest_cost(i) = e.cost;
        pbest.col(i) = x.col(i);
      }
      if (pbest_cost(i) < result.best_cost) {
        result.best_cost = pbest_cost(i);
        result.best = pbest.col(i);
      }
    }
    result.history.push_back(result.best_cost);
    if (progress) progress({run_index, runs, iteration, c.iterations, result.best_cost});
  };

  evaluate_swarm(0);
  Eigen::MatrixXd r1(dim, n);
  Eigen::MatrixXd r2(dim, n);
  for (int t = 0; t < c.iterations; ++t) {
    const double w =
        c.iterations > 1 ? c.w_start + (c.w_end - c.w_start) * t / (c.iterations - 1) : c.w_start;
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < dim; ++j) {
        r1(j, i) = uniform();
        r2(j, i) = uniform();
      }
    }
    v = w * v + c.c1 * r1.cwiseProduct(pbest - x) +
        c.c2 * r2.cwiseProduct(result.best.replicate(1, n) - x);
    if (clamp) v = v.cwiseMin(vmax).cwiseMax(-vmax);
    x += v;
    // A particle that hits a wall stops there in that coordinate instead of pushing on.
    v = ((x.array() < lower.array()) || (x.array() > upper.array())).select(0.0, v);
    x = x.cwiseMax(lower).cwiseMin(upper);
    evaluate_swarm(t + 1);
  }
  return result;
}

BoundedObjective ignoring_bound(const Objective& objective) {
  return [&objective](const Eigen::VectorXd& x, double) { return objective(x); };
}

}  // namespace

PsoResult minimize(const Objective& objective, const Bounds& bounds, const PsoConfig& config,
                   const ProgressCallback& progress) {
  return minimize(ignoring_bound(objective), bounds, config, progress);
}

MultiRunResult minimize_runs(const Objective& objective, const Bounds& bounds, const PsoConfig& config, int runs,
                             const ProgressCallback& progress) {
  return minimize_runs(ignoring_bound(objective), bounds, config, runs, progress);
}

PsoResult minimize(const BoundedObjective& objective, const Bounds& bounds, const PsoConfig& config,
                   const ProgressCallback& progress) {
  validate(bounds);
  validate(config, bounds);
  return run(objective, bounds, config, 0, 1, progress);
}

MultiRunResult minimize_runs(const BoundedObjective& objective, const Bounds& bounds,
                             const PsoConfig& config, int runs, const ProgressCallback& progress) {
  require(runs >= 1, "minimize_runs: runs = " + std::to_string(runs) + " must be >= 1");
  validate(bounds);
  validate(config, bounds);
  MultiRunResult result;
  result.runs.reserve(static_cast<std::size_t>(runs));
  for (int r = 0; r < runs; ++r) {
    PsoConfig run_config = config;
    run_config.seed = config.seed + static_cast<std::uint64_t>(r);
    result.runs.push_back(run(objective, bounds, run_config, r, runs, progress));
    if (result.runs.back().best_cost < result.best().best_cost)
      result.best_run = result.runs.size() - 1;
  }
  return result;
}

}  // namespace sunfleet::tune
