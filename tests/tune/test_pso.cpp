// PSO against problems whose optimum is known in closed form: sphere, Rastrigin, a linear
// cost with its optimum on the boundary, plus the determinism, seeding, clamping and
// failure-handling guarantees of sunfleet/tune/pso.hpp.

#include "sunfleet/tune/pso.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <iostream>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace sunfleet::tune {
namespace {

Bounds box(Eigen::Index dim, double lower, double upper) {
  return {Eigen::VectorXd::Constant(dim, lower), Eigen::VectorXd::Constant(dim, upper)};
}

/// Minimum 0 at `center`.
Objective sphere(const Eigen::VectorXd& center) {
  return [center](const Eigen::VectorXd& x) { return (x - center).squaredNorm(); };
}

/// Minimum 0 at the origin, 10^dim local minima on [-5.12, 5.12]^dim.
double rastrigin(const Eigen::VectorXd& x) {
  const double two_pi = 2.0 * std::numbers::pi;
  return 10.0 * static_cast<double>(x.size()) +
         (x.array().square() - 10.0 * (two_pi * x.array()).cos()).sum();
}

/// First history index whose gbest cost is ≤ threshold; history.size() if never.
std::size_t iterations_to(const std::vector<double>& history, double threshold) {
  for (std::size_t k = 0; k < history.size(); ++k)
    if (history[k] <= threshold) return k;
  return history.size();
}

void expect_non_increasing(const std::vector<double>& history) {
  for (std::size_t k = 1; k < history.size(); ++k)
    EXPECT_LE(history[k], history[k - 1]) << "gbest cost rose at iteration " << k;
}

/// Records every position the swarm evaluates. With threads = 1 the calls come in
/// particle order, so call c is particle c % particles of iteration c / particles.
class Recorder {
 public:
  Objective wrap(Objective f) {
    return [this, f = std::move(f)](const Eigen::VectorXd& x) {
      std::lock_guard lock(mutex_);
      positions_.push_back(x);
      costs_.push_back(f(x));
      return costs_.back();
    };
  }
  const Eigen::VectorXd& position(int iteration, int particle, int particles) const {
    return positions_.at(static_cast<std::size_t>(iteration * particles + particle));
  }
  double cost(int iteration, int particle, int particles) const {
    return costs_.at(static_cast<std::size_t>(iteration * particles + particle));
  }
  std::size_t calls() const { return positions_.size(); }

 private:
  std::mutex mutex_;
  std::vector<Eigen::VectorXd> positions_;
  std::vector<double> costs_;
};

template <typename F>
void expect_invalid(F&& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no std::invalid_argument, expected one mentioning \"" << needle << '"';
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "message \"" << e.what() << "\" does not mention \"" << needle << '"';
  }
}

TEST(Pso, SphereTenDimensionsFindsOffsetOptimum) {
  const Eigen::VectorXd optimum = 0.3 * Eigen::VectorXd::LinSpaced(10, 1.0, 10.0);
  PsoConfig config;
  config.particles = 40;
  config.iterations = 300;
  const PsoResult r = minimize(sphere(optimum), box(10, -5.0, 5.0), config);

  const double error = (r.best - optimum).lpNorm<Eigen::Infinity>();
  std::cout << "sphere 10-D, 40 x 300: best cost " << r.best_cost << ", max |x - x*| " << error
            << '\n';
  EXPECT_LT(error, 1e-4);  // tolerance: every coordinate within 1e-4 of x*
  EXPECT_LT(r.best_cost, 1e-6);
  EXPECT_DOUBLE_EQ(r.best_cost, (r.best - optimum).squaredNorm());
  EXPECT_EQ(r.history.size(), 301u);
  EXPECT_EQ(r.history.back(), r.best_cost);
  EXPECT_EQ(r.evaluations, 40L * 301L);
  EXPECT_EQ(r.failed_evaluations, 0);
  EXPECT_TRUE(r.found_finite());
  expect_non_increasing(r.history);
}

TEST(Pso, RastriginTwoDimensionsMultiRunReachesGlobalMinimum) {
  const Bounds bounds = box(2, -5.12, 5.12);
  PsoConfig config;  // the paper's 20 particles x 100 iterations, 6 runs
  const MultiRunResult m = minimize_runs(rastrigin, bounds, config, 6);

  ASSERT_EQ(m.runs.size(), 6u);
  for (std::size_t k = 0; k < m.runs.size(); ++k) {
    std::cout << "rastrigin 2-D run " << k << ": best cost " << m.runs[k].best_cost << '\n';
    EXPECT_LE(m.best().best_cost, m.runs[k].best_cost);
    EXPECT_DOUBLE_EQ(m.runs[k].best_cost, rastrigin(m.runs[k].best));
  }
  std::cout << "rastrigin 2-D best of 6: " << m.best().best_cost << " (run " << m.best_run << ")\n";
  EXPECT_LT(m.best().best_cost, 1e-6);
  EXPECT_LT(m.best().best.norm(), 1e-3);

  // Run k is exactly a single run seeded seed + k.
  for (int k : {0, 5}) {
    PsoConfig single = config;
    single.seed = config.seed + static_cast<std::uint64_t>(k);
    EXPECT_EQ(minimize(rastrigin, bounds, single).history,
              m.runs[static_cast<std::size_t>(k)].history);
  }
}

TEST(Pso, RastriginFiveDimensionsMultiRun) {
  const MultiRunResult m = minimize_runs(rastrigin, box(5, -5.12, 5.12), PsoConfig{}, 6);
  for (std::size_t k = 0; k < m.runs.size(); ++k)
    std::cout << "rastrigin 5-D run " << k << ": best cost " << m.runs[k].best_cost << '\n';
  std::cout << "rastrigin 5-D best of 6: " << m.best().best_cost << '\n';
  EXPECT_LT(m.best().best_cost, 2.0);
}

TEST(Pso, SameSeedIsBitwiseIdenticalForAnyThreadCount) {
  PsoConfig config;
  config.seed = 42;
  const Bounds bounds = box(4, -5.12, 5.12);
  config.threads = 1;
  const PsoResult one = minimize(rastrigin, bounds, config);
  for (int threads : {2, 3}) {
    config.threads = threads;
    const PsoResult many = minimize(rastrigin, bounds, config);
    EXPECT_EQ(many.history, one.history) << threads << " threads";
    EXPECT_TRUE((many.best.array() == one.best.array()).all()) << threads << " threads";
    EXPECT_EQ(many.best_cost, one.best_cost);
  }
  config.seed = 43;
  EXPECT_NE(minimize(rastrigin, bounds, config).history, one.history);
}

// A bounded objective may answer "at least the bound" for any particle that cannot beat its
// own best; the swarm must move exactly as with the exact costs, and be told each
// particle's own best (+inf before its first evaluation).
TEST(Pso, ABoundedObjectiveMovesTheSwarmAsTheExactOne) {
  PsoConfig config;
  config.seed = 9;
  config.particles = 12;
  config.iterations = 30;
  const Bounds bounds = box(3, -5.12, 5.12);
  for (int threads : {1, 2}) {
    config.threads = threads;
    std::mutex mutex;
    std::vector<double> told;
    long lazy = 0;
    const BoundedObjective bounded = [&](const Eigen::VectorXd& x, double bound) {
      const double cost = rastrigin(x);
      std::lock_guard lock(mutex);
      told.push_back(bound);
      if (cost < bound) return cost;
      ++lazy;
      return bound + 1.0;  // any value at or above the bound
    };
    const PsoResult exact = minimize(rastrigin, bounds, config);
    const PsoResult lazily = minimize(bounded, bounds, config);
    EXPECT_EQ(lazily.history, exact.history) << threads << " threads";
    EXPECT_TRUE((lazily.best.array() == exact.best.array()).all()) << threads << " threads";
    EXPECT_EQ(lazily.best_cost, exact.best_cost);
    EXPECT_EQ(lazily.evaluations, exact.evaluations);
    EXPECT_GT(lazy, 0) << "no evaluation was above its particle's best";
    ASSERT_EQ(told.size(), static_cast<std::size_t>(config.particles * (config.iterations + 1)));
    EXPECT_EQ(std::count(told.begin(), told.end(), std::numeric_limits<double>::infinity()), config.particles)
        << "only the initial swarm has no best yet";
  }
}

TEST(Pso, SeedNearOptimumConvergesSoonerAndNeverWorse) {
  const Eigen::VectorXd optimum = Eigen::VectorXd::LinSpaced(6, -2.0, 3.0);
  const Bounds bounds = box(6, -5.0, 5.0);
  const Eigen::VectorXd seed = optimum + Eigen::VectorXd::Constant(6, 0.01);
  const double seed_cost = (seed - optimum).squaredNorm();  // 6e-4
  const double threshold = 1e-3;  // just above the seed: a random swarm starts far above it

  PsoConfig config;
  const PsoResult plain = minimize(sphere(optimum), bounds, config);
  config.seeds = {seed};
  const PsoResult seeded = minimize(sphere(optimum), bounds, config);

  for (double t : {threshold, 1e-5})
    std::cout << "iterations to cost <= " << t << ": unseeded " << iterations_to(plain.history, t)
              << ", seeded " << iterations_to(seeded.history, t) << " (of "
              << plain.history.size() - 1 << ")\n";
  std::cout << "history unseeded / seeded:";
  for (std::size_t k = 0; k < plain.history.size(); k += 10)
    std::cout << " [" << k << "] " << plain.history[k] << " / " << seeded.history[k];
  std::cout << '\n';

  EXPECT_LT(iterations_to(seeded.history, threshold), iterations_to(plain.history, threshold));
  EXPECT_LE(seeded.history.front(), seed_cost);
  for (double h : seeded.history) EXPECT_LE(h, seed_cost);
  expect_non_increasing(seeded.history);
  expect_non_increasing(plain.history);
}

TEST(Pso, TiesKeepTheEarlierPosition) {
  // On a flat cost every particle ties, so gbest stays particle 0 of the initial swarm.
  const Objective flat = [](const Eigen::VectorXd&) { return 1.0; };
  PsoConfig config;
  config.iterations = 10;
  config.seeds = {Eigen::Vector2d(0.25, -0.75)};
  const PsoResult r = minimize(flat, box(2, -1.0, 1.0), config);
  EXPECT_EQ(r.best, config.seeds.front());
  EXPECT_EQ(r.best_cost, 1.0);
}

TEST(Pso, VelocityClampLimitsEveryStep) {
  const Bounds bounds = box(1, -10.0, 10.0);
  const double range = 20.0;
  PsoConfig config;
  config.particles = 10;
  config.iterations = 60;
  config.threads = 1;
  // A far optimum at the edge pulls particles across the box in big steps.
  const auto max_step = [&](double clamp) {
    config.velocity_clamp = clamp;
    Recorder rec;
    minimize(rec.wrap(sphere(Eigen::VectorXd::Constant(1, 9.5))), bounds, config);
    EXPECT_EQ(rec.calls(), static_cast<std::size_t>(config.particles * (config.iterations + 1)));
    double largest = 0.0;
    for (int t = 0; t < config.iterations; ++t) {
      for (int i = 0; i < config.particles; ++i) {
        const double x = rec.position(t + 1, i, config.particles)(0);
        EXPECT_GE(x, bounds.lower(0));
        EXPECT_LE(x, bounds.upper(0));
        largest = std::max(largest, std::abs(x - rec.position(t, i, config.particles)(0)));
      }
    }
    return largest;
  };
  const double clamped = max_step(0.05);
  const double free = max_step(0.0);
  std::cout << "largest step, clamp 0.05 x range (= " << 0.05 * range << "): " << clamped
            << "; no clamp: " << free << '\n';
  EXPECT_LE(clamped, 0.05 * range * (1.0 + 1e-12));
  EXPECT_GT(free, 0.05 * range);  // without the clamp the same swarm does jump further
}

TEST(Pso, InertiaWeightDecreasesLinearly) {
  // One particle with c1 = c2 = 0 only coasts: step t+1 = w_t * step t, so the ratio of
  // consecutive steps is the schedule w_t = 0.9 - 0.5 t / (iterations - 1).
  PsoConfig config;
  config.particles = 1;
  config.iterations = 5;
  config.c1 = config.c2 = 0.0;
  config.velocity_clamp = 0.0;
  config.threads = 1;
  config.seeds = {Eigen::VectorXd::Zero(1)};  // the centre: 5 coasting steps cannot hit a wall
  Recorder rec;
  minimize(rec.wrap(sphere(Eigen::VectorXd::Ones(1))), box(1, -1.0, 1.0), config);
  const auto step = [&](int t) { return rec.position(t, 0, 1)(0) - rec.position(t - 1, 0, 1)(0); };
  ASSERT_NE(step(1), 0.0);
  for (int t = 1; t < config.iterations; ++t)
    EXPECT_NEAR(step(t + 1) / step(t), 0.9 - 0.5 * t / 4.0, 1e-12) << "update " << t;
}

TEST(Pso, SocialTermMovesParticlesTowardsGbest) {
  // With w = 0 and c1 = 0, c2 = 1, equation (10) gives x' = x + r (gbest - x), r in [0, 1]:
  // every coordinate lands between the particle and the gbest of the previous iteration,
  // which the test recomputes from the recorded costs.
  PsoConfig config;
  config.particles = 5;
  config.iterations = 10;
  config.w_start = config.w_end = 0.0;
  config.c1 = 0.0;
  config.c2 = 1.0;
  config.velocity_clamp = 0.0;
  config.threads = 1;
  const int n = config.particles;
  Recorder rec;
  minimize(rec.wrap(sphere(Eigen::Vector2d(0.5, -0.5))), box(2, -2.0, 2.0), config);
  Eigen::VectorXd gbest = rec.position(0, 0, n);
  double gbest_cost = rec.cost(0, 0, n);
  for (int t = 0; t < config.iterations; ++t) {
    for (int i = 0; i < n; ++i) {
      if (rec.cost(t, i, n) < gbest_cost) {
        gbest_cost = rec.cost(t, i, n);
        gbest = rec.position(t, i, n);
      }
    }
    for (int i = 0; i < n; ++i) {
      const Eigen::VectorXd& from = rec.position(t, i, n);
      const Eigen::VectorXd& to = rec.position(t + 1, i, n);
      for (Eigen::Index j = 0; j < 2; ++j) {
        EXPECT_GE(to(j), std::min(from(j), gbest(j)) - 1e-12);
        EXPECT_LE(to(j), std::max(from(j), gbest(j)) + 1e-12);
      }
    }
  }
}

TEST(Pso, OptimumOnTheBoundaryIsReachedExactly) {
  // -Σx is lowest at the upper corner; positions are clamped there, not beyond.
  const Objective linear = [](const Eigen::VectorXd& x) { return -x.sum(); };
  const PsoResult r = minimize(linear, box(3, 0.0, 1.0), PsoConfig{});
  EXPECT_TRUE((r.best.array() == 1.0).all()) << r.best.transpose();
  EXPECT_EQ(r.best_cost, -3.0);
}

TEST(Pso, NanHalfOfTheDomainStillFindsTheOptimum) {
  const Eigen::Vector2d optimum(2.0, -1.0);
  const Objective half_nan = [&](const Eigen::VectorXd& x) {
    return x(0) < 0.0 ? std::nan("") : (x - optimum).squaredNorm();
  };
  const PsoResult r = minimize(half_nan, box(2, -5.0, 5.0), PsoConfig{});
  std::cout << "NaN on x0 < 0: best cost " << r.best_cost << ", failed evaluations "
            << r.failed_evaluations << " of " << r.evaluations << '\n';
  EXPECT_LT((r.best - optimum).norm(), 1e-3);
  EXPECT_GT(r.failed_evaluations, 0);
  EXPECT_NE(r.first_failure.find("nan"), std::string::npos) << r.first_failure;
  expect_non_increasing(r.history);
}

TEST(Pso, ThrowingHalfOfTheDomainStillFindsTheOptimum) {
  const Eigen::Vector2d optimum(-3.0, 1.5);
  const Objective half_throws = [&](const Eigen::VectorXd& x) {
    if (x(1) < 0.0) throw std::runtime_error("simulation diverged");
    return (x - optimum).squaredNorm();
  };
  PsoConfig config;
  config.threads = 2;
  const PsoResult r = minimize(half_throws, box(2, -5.0, 5.0), config);
  EXPECT_LT((r.best - optimum).norm(), 1e-3);
  EXPECT_GT(r.failed_evaluations, 0);
  EXPECT_NE(r.first_failure.find("simulation diverged"), std::string::npos) << r.first_failure;
}

TEST(Pso, AllNanObjectiveReportsInfinity) {
  const Objective all_nan = [](const Eigen::VectorXd&) { return std::nan(""); };
  PsoConfig config;
  config.iterations = 5;
  const PsoResult r = minimize(all_nan, box(3, -1.0, 1.0), config);
  std::cout << "all NaN: best cost " << r.best_cost << ", first failure: " << r.first_failure
            << '\n';
  EXPECT_FALSE(r.found_finite());
  EXPECT_EQ(r.best_cost, std::numeric_limits<double>::infinity());
  EXPECT_EQ(r.best.size(), 3);
  EXPECT_EQ(r.failed_evaluations, r.evaluations);
  EXPECT_EQ(r.evaluations, 20L * 6L);
  EXPECT_EQ(r.first_failure.rfind("iteration 0, particle 0:", 0), 0u) << r.first_failure;

  const MultiRunResult m = minimize_runs(all_nan, box(3, -1.0, 1.0), config, 2);
  EXPECT_EQ(m.best_run, 0u);
  EXPECT_FALSE(m.best().found_finite());
}

TEST(Pso, ProgressIsReportedOnTheCallingThreadForEveryIteration) {
  PsoConfig config;
  config.iterations = 4;
  config.threads = 2;
  const auto caller = std::this_thread::get_id();
  std::vector<Progress> seen;
  const MultiRunResult m =
      minimize_runs(rastrigin, box(2, -5.12, 5.12), config, 2, [&](const Progress& p) {
        EXPECT_EQ(std::this_thread::get_id(), caller);
        seen.push_back(p);
      });
  ASSERT_EQ(seen.size(), 10u);
  for (std::size_t k = 0; k < seen.size(); ++k) {
    const int run = static_cast<int>(k / 5);
    const int iteration = static_cast<int>(k % 5);
    EXPECT_EQ(seen[k].run, run);
    EXPECT_EQ(seen[k].runs, 2);
    EXPECT_EQ(seen[k].iteration, iteration);
    EXPECT_EQ(seen[k].iterations, 4);
    EXPECT_EQ(seen[k].best_cost,
              m.runs[static_cast<std::size_t>(run)].history[static_cast<std::size_t>(iteration)]);
  }
}

TEST(Pso, ZeroIterationsEvaluatesOnlyTheInitialSwarm) {
  PsoConfig config;
  config.iterations = 0;
  config.particles = 7;
  const PsoResult r = minimize(rastrigin, box(2, -5.12, 5.12), config);
  EXPECT_EQ(r.evaluations, 7);
  ASSERT_EQ(r.history.size(), 1u);
  EXPECT_EQ(r.history[0], r.best_cost);
}

TEST(Pso, BadConfigIsRejectedWithTheCulpritNamed) {
  const Bounds bounds = box(3, -1.0, 1.0);
  const auto run = [&](PsoConfig c, Bounds b = box(3, -1.0, 1.0)) {
    return [c = std::move(c), b = std::move(b)] { minimize(rastrigin, b, c); };
  };
  PsoConfig c;
  c.particles = 0;
  expect_invalid(run(c), "particles = 0");
  c = {};
  c.iterations = -1;
  expect_invalid(run(c), "iterations = -1");
  c = {};
  c.threads = -2;
  expect_invalid(run(c), "threads = -2");
  c = {};
  c.velocity_clamp = -0.1;
  expect_invalid(run(c), "velocity_clamp");
  c = {};
  c.seeds = {Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(2)};
  expect_invalid(run(c), "seeds[1] has 2 coordinates");
  c = {};
  c.seeds = {Eigen::Vector3d(0.0, 0.5, 1.5)};
  expect_invalid(run(c), "seeds[0][2] = 1.5 is outside");
  c = {};
  c.seeds = {Eigen::Vector3d(0.0, std::nan(""), 0.0)};
  expect_invalid(run(c), "seeds[0][1]");
  c = {};
  c.particles = 1;
  c.seeds = {Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3)};
  expect_invalid(run(c), "2 seeds but only 1 particles");

  Bounds inverted = bounds;
  inverted.upper(1) = -1.0;
  expect_invalid(run({}, inverted), "coordinate 1: lower = -1 must be < upper = -1");
  Bounds mismatched{Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(2)};
  expect_invalid(run({}, mismatched), "lower has 3 coordinates but upper has 2");
  Bounds infinite = bounds;
  infinite.upper(0) = std::numeric_limits<double>::infinity();
  expect_invalid(run({}, infinite), "coordinate 0");
  expect_invalid(run({}, Bounds{}), "empty");
  expect_invalid([&] { minimize_runs(rastrigin, bounds, PsoConfig{}, 0); }, "runs = 0");
}

}  // namespace
}  // namespace sunfleet::tune
