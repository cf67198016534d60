#include "sunfleet/flight/disturbance.hpp"

#include <cmath>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace sunfleet::flight {
namespace {

std::vector<Eigen::Vector3d> gusts(Wind& wind, double dt, int steps) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(steps));
  for (int k = 0; k < steps; ++k) out.push_back(wind.advance(dt).wind);
  return out;
}

TEST(Wind, SteadyWindPushesAHoveringVehicleDownwind) {
  WindConfig c;
  c.mean = {3.0, -4.0, 0.0};
  Wind wind(c);
  const Air air = wind.advance(0.01);
  EXPECT_EQ(air.wind, c.mean) << "σ = 0 is a steady wind";
  EXPECT_DOUBLE_EQ(air.drag_coefficient, 0.5 * c.air_density * c.drag_area);

  const Params p;
  const Quadrotor q(p);
  const double hover = std::sqrt(p.mass * p.gravity / (4.0 * p.thrust_factor));
  const State dx = q.derivative(State::Zero(), q.mixer().inputs(RotorSpeeds::Constant(hover)),
                                0.0, air);
  // At rest the airspeed is the wind itself: a = c |w|² / m along w, |w| = 5 m/s.
  const double a = air.drag_coefficient * 25.0 / p.mass;
  const Eigen::Vector3d along = c.mean / 5.0;
  EXPECT_NEAR(dx[idx::vx], a * along.x(), 1e-12);
  EXPECT_NEAR(dx[idx::vy], a * along.y(), 1e-12);
  EXPECT_NEAR(dx[idx::vz], 0.0, 1e-12);

  State x = State::Zero();
  for (int k = 0; k < 1000; ++k) x = q.step(x, RotorSpeeds::Constant(hover), 1e-3, air);
  EXPECT_GT(x[idx::x], 0.0);
  EXPECT_LT(x[idx::y], 0.0);
  EXPECT_NEAR(x[idx::y] / x[idx::x], -4.0 / 3.0, 1e-9) << "it drifts straight downwind";
}

TEST(Wind, GustsHaveTheConfiguredStdAndCorrelationAtAnyStep) {
  WindConfig c;
  c.mean = {1.0, 0.0, 0.0};
  c.gust_sigma = 1.5;
  c.gust_time_constant = 0.5;
  for (const double dt : {0.01, 0.25}) {
    Wind wind(c);
    // About 10 000 correlation times per axis, after a burn-in of 20 τ.
    const int burn = static_cast<int>(20.0 * c.gust_time_constant / dt);
    const int n = static_cast<int>(5000.0 / dt);
    gusts(wind, dt, burn);
    const std::vector<Eigen::Vector3d> g = gusts(wind, dt, n);
    const int lag = static_cast<int>(std::lround(c.gust_time_constant / dt));
    Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero();
    Eigen::Vector3d lagged = Eigen::Vector3d::Zero();
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d gust = g[k] - c.mean;
      sum += gust;
      sq += gust.cwiseAbs2();
      if (k + lag < n) lagged += gust.cwiseProduct(g[k + lag] - c.mean);
    }
    const Eigen::Vector3d mean = sum / n;
    const Eigen::Vector3d stdev = (sq / n - mean.cwiseAbs2()).cwiseSqrt();
    // Gauss–Markov autocorrelation at lag τ is e^(−1).
    const Eigen::Vector3d corr = (lagged / (n - lag)).cwiseQuotient(stdev.cwiseAbs2());
    std::cout << "dt " << dt << " s: gust std " << stdev.transpose() << " (σ " << c.gust_sigma
              << "), correlation at τ " << corr.transpose() << " (e^-1 " << std::exp(-1.0)
              << ")\n";
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(stdev[i], c.gust_sigma, 0.1 * c.gust_sigma) << "axis " << i << ", dt " << dt;
      EXPECT_NEAR(corr[i], std::exp(-1.0), 0.05) << "axis " << i << ", dt " << dt;
      EXPECT_NEAR(mean[i], 0.0, 0.1 * c.gust_sigma) << "axis " << i << ", dt " << dt;
    }
  }
}

TEST(Wind, SeedDeterminesTheGustHistory) {
  WindConfig c;
  c.gust_sigma = 2.0;
  Wind a(c), b(c);
  const auto first = gusts(a, 0.01, 500);
  EXPECT_EQ(first, gusts(b, 0.01, 500));
  a.reset();
  EXPECT_EQ(first, gusts(a, 0.01, 500)) << "reset() replays from the seed";

  c.seed = 2;
  Wind other(c);
  const auto different = gusts(other, 0.01, 500);
  EXPECT_NE(first, different);
  EXPECT_NE(first.front(), different.front());
}

TEST(Wind, RejectsBadConfigNamingTheField) {
  const auto message = [](const WindConfig& c) -> std::string {
    try {
      [[maybe_unused]] const Wind wind(c);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "accepted";
  };
  WindConfig c;
  c.gust_time_constant = 0.0;
  EXPECT_NE(message(c).find("gust_time_constant"), std::string::npos) << message(c);
  c = {};
  c.gust_sigma = -1.0;
  EXPECT_NE(message(c).find("gust_sigma"), std::string::npos) << message(c);
  c = {};
  c.drag_area = std::nan("");
  EXPECT_NE(message(c).find("drag_area"), std::string::npos) << message(c);
  c = {};
  c.air_density = 0.0;
  EXPECT_NE(message(c).find("air_density"), std::string::npos) << message(c);
  c = {};
  c.mean.y() = INFINITY;
  EXPECT_NE(message(c).find("mean"), std::string::npos) << message(c);

  Wind wind;
  EXPECT_THROW(wind.advance(-0.01), std::invalid_argument);
}

}  // namespace
}  // namespace sunfleet::flight
