// The controller study's computations on the real closed loop, at sizes a test affords.

#include <cmath>
#include <cstdio>
#include <limits>

#include <gtest/gtest.h>

#include "sunfleet/tune/cost.hpp"
#include "sunfleet/tune/study.hpp"

using namespace sunfleet;
using flight::ControllerType;

namespace {

flight::ControllerConfig shipped(const std::string& name) {
  return flight::load_controller_config(std::string(SUNFLEET_SHARE_DIR) + "/gains_" + name + ".json");
}

}  // namespace

TEST(Study, QuantilesInterpolateAndRankDivergedRunsLast) {
  EXPECT_DOUBLE_EQ(tune::quantile({3, 1, 2}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(tune::quantile({1, 2, 3, 4}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(tune::quantile({1, 2, 3, 4, 5}, 0.95), 4.8);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_DOUBLE_EQ(tune::quantile({1, 2, inf}, 0.5), 2.0);
  EXPECT_EQ(tune::quantile({1, 2, inf}, 0.95), inf);
  flight::Metrics ok, far, lost;
  ok.rms_position_error = 0.01;
  far.rms_position_error = 0.2;
  lost.rms_position_error = 0.001;
  lost.diverged = true;
  const tune::MonteCarloSummary s = tune::summarise({ok, far, lost, ok});
  EXPECT_DOUBLE_EQ(s.within_5cm, 0.5);
  EXPECT_DOUBLE_EQ(s.diverged, 0.25);
  EXPECT_DOUBLE_EQ(s.median_rms, (0.01 + 0.2) / 2);  // the diverged run sorts last, not first
}

TEST(Study, DrawsAreSeededAndRealismOnlyAddsToThem) {
  tune::MonteCarloConfig c;
  c.draws = 20;
  const auto a = tune::monte_carlo_draws(c), b = tune::monte_carlo_draws(c);
  c.realism = false;
  const auto ideal = tune::monte_carlo_draws(c);
  for (std::size_t d = 0; d < a.size(); ++d) {
    EXPECT_EQ(a[d].wind.mean, b[d].wind.mean);
    EXPECT_EQ(a[d].wind.mean, ideal[d].wind.mean);
    EXPECT_EQ(a[d].mismatch.mass_scale, ideal[d].mismatch.mass_scale);
    EXPECT_LE(a[d].wind.mean.norm(), c.max_wind);
    EXPECT_GE(a[d].realism.motor_time_constant, c.motor_lo);
    EXPECT_LE(a[d].realism.motor_time_constant, c.motor_hi);
    EXPECT_FALSE(ideal[d].realism.any());
  }
}

TEST(Study, MonteCarloIsTheSameForOneAndTwoThreads) {
  tune::MonteCarloConfig c;
  c.draws = 4;
  flight::Scenario base = flight::make_scenario("sweep");
  base.duration = 2.0;
  const std::vector<tune::Candidate> candidates{{"NTSMC", shipped("ntsmc")}, {"PID", shipped("pid")}};
  const auto draws = tune::monte_carlo_draws(c);
  const auto one = tune::monte_carlo(candidates, flight::Params{}, base, draws, 1);
  const auto two = tune::monte_carlo(candidates, flight::Params{}, base, draws, 2);
  for (std::size_t i = 0; i < candidates.size(); ++i)
    for (std::size_t d = 0; d < draws.size(); ++d) {
      EXPECT_EQ(one[i][d].je, two[i][d].je);
      EXPECT_EQ(one[i][d].ju, two[i][d].ju);
    }
}

// The issue-14 finding: on the ideal plant |S| never leaves the layer, so the
// "sliding modes" are continuous laws there; from the offset start they do switch.
TEST(Study, LayerOccupancyAndReachingFromTheOffsetStart) {
  for (const char* name : {"ntsmc", "smc"}) {
    const auto c = shipped(name);
    const tune::LayerOccupancy sweep = tune::layer_occupancy(c, flight::Params{}, flight::make_scenario("sweep"));
    const tune::LayerOccupancy offset = tune::layer_occupancy(c, flight::Params{}, flight::make_scenario("offset"));
    std::printf("  %s: inside the layer %.1f %% on the sweep (max |S|/Φ %.3g), %.1f %% from the offset start\n", name,
                100 * sweep.inside, sweep.max_ratio, 100 * offset.inside);
    EXPECT_LT(offset.inside, 1.0) << name;
    EXPECT_GT(offset.max_ratio, 1.0) << name;
    EXPECT_LE(sweep.inside, 1.0);
    const auto r = tune::reaching(c, flight::Params{}, flight::make_scenario("offset"), {0.01, 0.01, 0.01, 0.006});
    for (const auto& ch : r) {
      EXPECT_GT(ch.reach, 0.0) << name;
      EXPECT_GT(ch.settle, ch.reach) << name;
    }
  }
  EXPECT_THROW(tune::layer_occupancy(shipped("pid"), flight::Params{}, flight::make_scenario("sweep")), std::invalid_argument);
}

TEST(Study, PidIsTunedThroughTheSameParameterVector) {
  const auto pid = shipped("pid_hand");
  const Eigen::VectorXd v = tune::tuned_parameters(pid);
  ASSERT_EQ(v.size(), 18);
  EXPECT_EQ(tune::with_parameters(pid, v).pid.kd, pid.pid.kd);
  const tune::Bounds b = tune::search_bounds(ControllerType::pid);
  EXPECT_TRUE((v.array() >= b.lower.array()).all() && (v.array() <= b.upper.array()).all());
  EXPECT_THROW(tune::with_parameters(pid, Eigen::VectorXd::Ones(12)), std::invalid_argument);
  tune::CostConfig cost = tune::default_cost(pid);
  cost.scenarios.front().duration = 2.0;
  EXPECT_TRUE(std::isfinite(tune::evaluate(cost, v).cost));
}
