// PSO on the real objective: the paper's cost flown by the closed loop, at a size a
// test can afford.

#include <cmath>
#include <cstdio>
#include <limits>

#include <gtest/gtest.h>

#include "sunfleet/tune/cost.hpp"
#include "sunfleet/tune/pso.hpp"

using namespace sunfleet;
using flight::ControllerType;

namespace {

flight::ControllerConfig shipped_config(ControllerType type) {
  return flight::load_controller_config(std::string(SUNFLEET_SHARE_DIR) + "/gains_" +
                                        std::string(flight::to_string(type)) + ".json");
}

flight::GainVector shipped(ControllerType type) { return flight::pack(shipped_config(type).sliding); }

/// The default cost, shortened to the first 6 s of the offset start: the recovery from
/// the offset is where the gains differ most.
tune::CostConfig short_cost(ControllerType type) {
  tune::CostConfig c = tune::default_cost(shipped_config(type));
  c.scenarios.front().duration = 6.0;
  return c;
}

tune::Objective objective(const tune::CostConfig& c) {
  return [&c](const Eigen::VectorXd& g) { return tune::evaluate(c, g).cost; };
}

tune::Bounds bounds(ControllerType type) {
  const tune::GainBounds b = tune::default_bounds(type);
  return {b.lower, b.upper};
}

}  // namespace

TEST(Tuning, ShippedGainsLieInsideTheSearchBounds) {
  for (auto type : {ControllerType::ntsmc, ControllerType::smc}) {
    const auto g = shipped(type);
    const auto b = tune::default_bounds(type);
    EXPECT_TRUE((g.array() >= b.lower.array()).all() && (g.array() <= b.upper.array()).all())
        << flight::to_string(type);
  }
}

TEST(Tuning, ADivergingRunCostsMoreThanAnyFlightAndNeverThrows) {
  tune::CostConfig c = short_cost(ControllerType::ntsmc);
  const tune::Evaluation ok = tune::evaluate(c, shipped(ControllerType::ntsmc));
  // A plant three times heavier than its rotors can lift falls out of the sky.
  c.scenarios.front().mismatch.mass_scale = 3.0;
  const tune::Evaluation e = tune::evaluate(c, shipped(ControllerType::ntsmc));
  std::printf("  falling plant J = %.4g (flew %.2f s), shipped gains J = %.4g\n", e.cost, e.metrics.front().duration, ok.cost);
  EXPECT_TRUE(e.metrics.front().diverged);
  EXPECT_GE(e.cost, tune::kDivergedCost);
  EXPECT_LT(ok.cost, 10.0);
}

TEST(Tuning, SameSeedSameGainsWithOneAndTwoThreads) {
  const tune::CostConfig c = short_cost(ControllerType::ntsmc);
  tune::PsoConfig p;
  p.particles = 6;
  p.iterations = 3;
  p.seed = 11;
  p.threads = 1;
  const auto one = tune::minimize(objective(c), bounds(ControllerType::ntsmc), p);
  p.threads = 2;
  const auto two = tune::minimize(objective(c), bounds(ControllerType::ntsmc), p);
  EXPECT_EQ(one.best, two.best);
  EXPECT_EQ(one.history, two.history);
}

// bounded_cost is what sunfleet-tune hands the swarm: a particle's flight stops once it
// cannot beat the particle's best. That must change nothing the swarm does, only its cost.
TEST(Tuning, BoundedFlightsMoveTheSwarmExactlyAsWholeOnes) {
  tune::CostConfig c = short_cost(ControllerType::ntsmc);
  // Two scenarios, so that a bound carries over from one to the next.
  c.scenarios.push_back(c.scenarios.front());
  c.scenarios.back().initial_offset *= -1.0;
  const tune::Bounds b = bounds(ControllerType::ntsmc);
  tune::PsoConfig p;
  p.particles = 8;
  p.iterations = 4;
  p.seed = 5;
  for (int threads : {1, 2}) {
    p.threads = threads;
    const auto whole = tune::minimize(objective(c), b, p);
    const auto bounded = tune::minimize(
        [&c](const Eigen::VectorXd& g, double bound) { return tune::bounded_cost(c, g, bound); }, b, p);
    EXPECT_EQ(whole.best, bounded.best) << threads << " threads";
    EXPECT_EQ(whole.history, bounded.history) << threads << " threads";
    EXPECT_EQ(whole.best_cost, bounded.best_cost) << threads << " threads";
    EXPECT_EQ(whole.failed_evaluations, bounded.failed_evaluations) << threads << " threads";
  }
}

TEST(Tuning, ABoundedCostIsExactUnderItsBoundAndAtLeastTheBoundAbove) {
  tune::CostConfig c = short_cost(ControllerType::ntsmc);
  c.scenarios.push_back(c.scenarios.front());
  const Eigen::VectorXd g = shipped(ControllerType::ntsmc);
  const double exact = tune::evaluate(c, g).cost;
  EXPECT_EQ(tune::bounded_cost(c, g, std::numeric_limits<double>::infinity()), exact);
  EXPECT_EQ(tune::bounded_cost(c, g, std::nextafter(exact, 1e300)), exact);
  // Bounds the first scenario alone passes, and bounds it passes only with the second.
  for (const double share : {0.1, 0.4, 0.6, 0.99}) {
    const double bound = share * exact;
    const double got = tune::bounded_cost(c, g, bound);
    EXPECT_GE(got, bound) << "bound " << share << " of the cost";
    EXPECT_LE(got, exact) << "bound " << share << " of the cost";
  }
  // A diverging flight is never mistaken for a good one, with or without a bound.
  c.scenarios.front().mismatch.mass_scale = 3.0;
  EXPECT_GE(tune::bounded_cost(c, g, std::numeric_limits<double>::infinity()), tune::kDivergedCost);
  EXPECT_GE(tune::bounded_cost(c, g, 1.0), 1.0);
}

// Swarms started purely at random can stall far from the optimum on this problem;
// seeding with known gains and clamping the velocity are the two remedies offered.
TEST(Tuning, SeedingAndVelocityClampingAgainstAPurelyRandomSwarm) {
  const tune::CostConfig c = short_cost(ControllerType::ntsmc);
  tune::PsoConfig base;
  base.particles = 10;
  base.iterations = 8;
  base.seed = 5;
  tune::PsoConfig random = base, clamped = base, seeded = base;
  random.velocity_clamp = 0.0;
  seeded.seeds = {shipped(ControllerType::ntsmc)};
  const auto r = tune::minimize(objective(c), bounds(ControllerType::ntsmc), random);
  const auto k = tune::minimize(objective(c), bounds(ControllerType::ntsmc), clamped);
  const auto s = tune::minimize(objective(c), bounds(ControllerType::ntsmc), seeded);
  std::printf("  best J after %d iterations of %d particles: random %.5g, clamped %.5g, seeded+clamped %.5g\n",
              base.iterations, base.particles, r.best_cost, k.best_cost, s.best_cost);
  const double seed_cost = tune::evaluate(c, shipped(ControllerType::ntsmc)).cost;
  EXPECT_LE(s.best_cost, seed_cost);
  EXPECT_LT(s.best_cost, r.best_cost);
  // PSO improves on its own initial swarm.
  EXPECT_LT(r.history.back(), r.history.front());
}
