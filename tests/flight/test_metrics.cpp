#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "sunfleet/flight/metrics.hpp"

namespace sunfleet::flight {
namespace {

/// One synthetic sample: what the vehicle, the reference and the controller were doing.
struct Sample {
  State x = State::Zero();
  Reference r;
  Command c;
  RotorSpeeds omega = RotorSpeeds::Zero();
};

/// Feeds `n` samples of `dt` seconds at t_k = k dt, as the closed loop would.
Metrics run(const Params& p, int n, double dt, const std::function<Sample(int k, double t)>& at,
            double threshold = 0.05) {
  MetricsAccumulator acc(p, threshold);
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    const Sample s = at(k, t);
    acc.add(t, dt, s.x, s.r, s.c, s.omega);
  }
  return acc.finish();
}

double hover_thrust(const Params& p) { return p.mass * p.gravity; }

/// The rotor speed at which four rotors carry the weight: b ω² · 4 = m g.
double hover_rotor_speed(const Params& p) {
  return std::sqrt(hover_thrust(p) / (4.0 * p.thrust_factor));
}

Sample hover_sample(const Params& p) {
  Sample s;
  s.x[idx::z] = 2.0;
  s.r.position = {0.0, 0.0, 2.0};
  s.c.u[0] = hover_thrust(p);
  s.omega.setConstant(hover_rotor_speed(p));
  return s;
}

TEST(Metrics, ConstantErrorRunMatchesHandComputation) {
  const Params p;
  const int n = 1000;
  const double dt = 0.01, e = 0.1;
  const Metrics m = run(p, n, dt, [&](int, double) {
    Sample s = hover_sample(p);
    s.x[idx::x] = e;
    return s;
  });
  const double T = n * dt;
  const double mg = hover_thrust(p);
  const double mean_t = 0.5 * (n - 1) * dt;  // mean of t_k = k dt, k = 0..n-1
  const double w = hover_rotor_speed(p);
  std::cout << "constant error: je " << m.je << ", ju " << m.ju << ", j1 " << m.j1 << ", j2 "
            << m.j2 << ", energy " << m.energy << " J\n";

  EXPECT_NEAR(m.duration, T, 1e-9);
  EXPECT_NEAR(m.je, e * e * T, 1e-12);
  EXPECT_NEAR(m.ju, mg * mg * T, 1e-9);
  EXPECT_NEAR(m.j1, e * e * mean_t, 1e-12);
  EXPECT_NEAR(m.j2, mg * mg, 1e-9);
  EXPECT_NEAR(m.rms_position_error, e, 1e-12);
  EXPECT_NEAR(m.max_position_error, e, 1e-15);
  EXPECT_NEAR(m.energy, 4.0 * p.drag_factor * w * w * w * T, 1e-9 * m.energy);
  EXPECT_NEAR(m.chattering, 0.0, 1e-15);
  // Over the threshold to the very end: never settled, unsettled until the run ended.
  EXPECT_FALSE(m.settled);
  EXPECT_NEAR(m.settling_time, T, 1e-9);
  EXPECT_FALSE(m.diverged);
  EXPECT_NEAR(m.cost(0.3), 0.3 * m.j1 + 0.7 * m.j2, 1e-12);
}

TEST(Metrics, HoverCostsExactlyTheFloor) {
  const Params p;
  const int n = 2000;
  const double dt = 0.001;
  const Metrics m = run(p, n, dt, [&](int, double) { return hover_sample(p); });
  const double mg = hover_thrust(p);
  EXPECT_NEAR(m.ju, m.ju_floor, 1e-9);
  EXPECT_NEAR(m.ju_floor, mg * mg * n * dt, 1e-9);
  EXPECT_NEAR(m.j2, m.j2_floor, 1e-9);
  EXPECT_DOUBLE_EQ(m.j2_floor, mg * mg);
  EXPECT_EQ(m.je, 0.0);
  EXPECT_TRUE(m.settled);
  EXPECT_EQ(m.settling_time, 0.0);
}

TEST(Metrics, EveryChannelCountsInTheErrorAndEveryInputInTheEffort) {
  const Params p;
  const int n = 500;
  const double dt = 0.002;
  const Eigen::Vector3d dp(0.01, -0.02, 0.03);
  const Eigen::Vector3d dangle(0.04, -0.05, 0.06);
  // J(u) counts what the rotors deliver, so the inputs are feasible ones.
  const Inputs u(3.0, 0.1, -0.2, 0.03);
  const RotorSpeeds w = Mixer(p).rotor_speeds(u);
  ASSERT_TRUE((Mixer(p).inputs(w) - u).norm() < 1e-9) << "inputs not feasible";
  const Eigen::Vector2d uxy(0.05, -0.04);
  const Metrics m = run(p, n, dt, [&](int, double) {
    Sample s;
    s.r.position = {1.0, 2.0, 3.0};
    s.x[idx::x] = 1.0 + dp.x();
    s.x[idx::y] = 2.0 + dp.y();
    s.x[idx::z] = 3.0 + dp.z();
    s.c.attitude_ref = {0.1, 0.2, 0.3};
    s.x[idx::phi] = 0.1 + dangle.x();
    s.x[idx::theta] = 0.2 + dangle.y();
    s.x[idx::psi] = 0.3 + dangle.z();
    s.c.u = u;
    s.c.virtual_xy = uxy;
    s.omega = w;
    return s;
  });
  const double T = n * dt;
  const double e2 = 0.0001 + 0.0004 + 0.0009 + 0.0016 + 0.0025 + 0.0036;
  const double u2 = 9.0 + 0.01 + 0.04 + 0.0009 + 0.0025 + 0.0016;
  EXPECT_NEAR(m.je, e2 * T, 1e-12);
  EXPECT_NEAR(m.ju, u2 * T, 1e-9);
  EXPECT_NEAR(m.j2, u2, 1e-9);
  EXPECT_NEAR(m.max_position_error, std::sqrt(0.0001 + 0.0004 + 0.0009), 1e-12);
  EXPECT_NEAR(m.energy, p.drag_factor * w.array().cube().sum() * T, 1e-9);
}

// A command the motors cannot follow costs what the saturated rotors deliver: asking
// for no thrust while the torque request pins two rotors at full speed is not cheap.
TEST(Metrics, EffortCountsTheAchievedNotTheCommandedInputs) {
  const Params p;
  const Mixer mixer(p);
  const Inputs asked(0.5, 5.0, 0.0, 0.0);  // far beyond the roll torque the rotors have
  const RotorSpeeds w = mixer.rotor_speeds(asked);
  const Inputs got = mixer.inputs(w);
  const Metrics m = run(p, 10, 0.1, [&](int, double) {
    Sample s;
    s.c.u = asked;
    s.omega = w;
    return s;
  });
  EXPECT_NEAR(m.ju, got.squaredNorm() * 1.0, 1e-9);
  EXPECT_GT(m.ju, asked[0] * asked[0]);
}

TEST(Metrics, YawErrorIsWrapped) {
  const Params p;
  const int n = 100;
  const double dt = 0.01;
  const Metrics m = run(p, n, dt, [&](int, double) {
    Sample s = hover_sample(p);
    s.x[idx::psi] = 3.1;
    s.c.attitude_ref.z() = -3.1;
    return s;
  });
  const double e = 6.2 - 2.0 * std::numbers::pi;  // the short way from −3.1 to 3.1
  EXPECT_NEAR(m.je, e * e * n * dt, 1e-12);
}

TEST(Metrics, ChatteringIsTotalVariationPerSecond) {
  const Params p;
  const int n = 400;
  const double dt = 0.005;
  const Metrics m = run(p, n, dt, [&](int k, double) {
    Sample s = hover_sample(p);
    s.c.u[0] += (k % 2 == 0) ? 1.0 : -1.0;
    return s;
  });
  // Each step after the first swings u1 by 2 N.
  const double expected = 2.0 * (n - 1) / (n * dt);
  std::cout << "chattering of ±1 N: " << m.chattering << " N/s (expected " << expected << ")\n";
  EXPECT_NEAR(m.chattering, expected, 1e-9);
}

TEST(Metrics, SettlingTimeIsWhenTheErrorLastLeftTheBand) {
  const Params p;
  const int n = 500;
  const double dt = 0.01;
  const Metrics m = run(p, n, dt, [&](int k, double) {
    Sample s = hover_sample(p);
    // Over the 0.05 m band until t = 3 s (k = 300), well inside it afterwards.
    s.x[idx::y] = k < 300 ? 0.2 : 0.01;
    return s;
  });
  std::cout << "settling time " << m.settling_time << " s\n";
  EXPECT_TRUE(m.settled);
  EXPECT_NEAR(m.settling_time, 3.0, 1e-9);
  EXPECT_NEAR(m.max_position_error, 0.2, 1e-15);
  EXPECT_NEAR(m.rms_position_error, std::sqrt((0.04 * 3.0 + 0.0001 * 2.0) / 5.0), 1e-12);
}

TEST(Metrics, ThresholdUsesTheThreeDimensionalError) {
  const Params p;
  // Just over 0.05 m away although each axis alone is inside the band.
  const Metrics m = run(p, 100, 0.01, [&](int, double) {
    Sample s = hover_sample(p);
    s.x[idx::x] = 0.03;
    s.x[idx::y] = 0.04 + 1e-12;
    return s;
  });
  EXPECT_FALSE(m.settled);
  EXPECT_NEAR(m.max_position_error, 0.05, 1e-11);
}

TEST(Metrics, DivergenceAndEmptyRuns) {
  const Params p;
  MetricsAccumulator acc(p);
  const Metrics empty = acc.finish();
  EXPECT_EQ(empty.duration, 0.0);
  EXPECT_EQ(empty.j1, 0.0);
  EXPECT_EQ(empty.rms_position_error, 0.0);
  EXPECT_FALSE(empty.settled);
  acc.mark_diverged();
  EXPECT_TRUE(acc.finish().diverged);
}

TEST(Metrics, RejectsBadThreshold) {
  const Params p;
  EXPECT_THROW(MetricsAccumulator(p, 0.0), std::invalid_argument);
  EXPECT_THROW(MetricsAccumulator(p, std::numeric_limits<double>::quiet_NaN()),
               std::invalid_argument);
  try {
    MetricsAccumulator(p, -1.0);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("settle_threshold"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sunfleet::flight
