#include "sunfleet/flight/model.hpp"

#include <vector>

#include <cmath>
#include <iostream>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "sunfleet/flight/gains.hpp"
#include "sunfleet/flight/simulation.hpp"

namespace sunfleet::flight {
namespace {

/// Rotor speed (rad/s) at which four equal rotors carry the weight: 4 b ω² = m g.
double hover_speed(const Params& p) {
  return std::sqrt(p.mass * p.gravity / (4.0 * p.thrust_factor));
}

/// Flies `seconds` with the rotor speeds held constant at steps of `h`.
State fly(const Quadrotor& q, State x, const RotorSpeeds& omega, double h, double seconds,
          const Air& air = {}) {
  const auto steps = static_cast<int>(std::lround(seconds / h));
  for (int k = 0; k < steps; ++k) x = q.step(x, omega, h, air);
  return x;
}

TEST(Model, HoverThrustKeepsTheVehicleAtRest) {
  const Params p;
  const Quadrotor q(p);
  const State end = fly(q, State::Zero(), RotorSpeeds::Constant(hover_speed(p)), 1e-3, 10.0);
  const double drift = Eigen::Vector3d(end[idx::x], end[idx::y], end[idx::z]).norm();
  std::cout << "hover position drift after 10 s: " << drift << " m\n";
  RecordProperty("hover_drift_m", std::to_string(drift));
  EXPECT_LT(drift, 1e-9);
  EXPECT_LT(end.segment<6>(idx::phi).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Model, FreeFallFollowsTheLinearDragSolution) {
  const Params p;
  const Quadrotor q(p);
  const double k = p.translational_friction.z() / p.mass;  // 1/s
  const double g = p.gravity;
  State x = State::Zero();
  x[idx::z] = 100.0;
  const double h = 1e-3;
  for (int step = 1; step <= 5000; ++step) {
    x = q.step(x, RotorSpeeds::Zero(), h, {});
    if (step % 1000 != 0) continue;
    const double t = step * h;
    // ż' = −g − k ż from rest: ż = −(g/k)(1 − e^(−kt)), z = z0 − (g/k) t + (g/k²)(1 − e^(−kt)).
    const double one_minus_e = -std::expm1(-k * t);
    EXPECT_NEAR(x[idx::vz], -(g / k) * one_minus_e, 1e-9) << "t = " << t;
    EXPECT_NEAR(x[idx::z], 100.0 - (g / k) * t + (g / (k * k)) * one_minus_e, 1e-6) << "t = " << t;
  }
  EXPECT_EQ(x[idx::x], 0.0);
  EXPECT_EQ(x[idx::y], 0.0);
  EXPECT_LT(x[idx::z], 100.0 - 0.5 * g * 25.0 + 1.0) << "it must actually have fallen ≈ 122 m";
}

TEST(Model, PureYawTorqueSpinsOnlyAboutZ) {
  const Params p;
  const Quadrotor q(p);
  const double u4 = 1e-3;  // N m
  // u2 = u3 = 0 needs ω1 = ω3 and ω2 = ω4; then u1 = 2b(ω1² + ω2²) = mg and
  // u4 = 2d(ω1² − ω2²) fix the two squares.
  const double sum = p.mass * p.gravity / (2.0 * p.thrust_factor);
  const double diff = u4 / (2.0 * p.drag_factor);
  const double w1 = std::sqrt(0.5 * (sum + diff)), w2 = std::sqrt(0.5 * (sum - diff));
  const RotorSpeeds omega(w1, w2, w1, w2);

  // Iz ψ̈ = u4 − K ψ̇|ψ̇| from rest: ψ̇ = v tanh(t/T), ψ = v T ln cosh(t/T),
  // v = √(u4/K), T = Iz/√(u4 K).
  const double kfaz = p.rotational_drag.z(), iz = p.inertia.z();
  const double v = std::sqrt(u4 / kfaz), big_t = iz / std::sqrt(u4 * kfaz);
  const double t = 3.0;
  const State end = fly(q, State::Zero(), omega, 1e-3, t);

  EXPECT_NEAR(end[idx::dpsi], v * std::tanh(t / big_t), 1e-10);
  EXPECT_NEAR(end[idx::psi], v * big_t * std::log(std::cosh(t / big_t)), 1e-10);
  EXPECT_GT(end[idx::dpsi], 0.5 * u4 * t / iz) << "the spin must be well under way";
  for (const int i : {idx::x, idx::vx, idx::y, idx::vy, idx::phi, idx::dphi, idx::theta,
                      idx::dtheta}) {
    EXPECT_EQ(end[i], 0.0) << "state " << i;
  }
  EXPECT_LT(std::abs(end[idx::z]), 1e-9);
}

TEST(Model, LinearDragDecaysHorizontalVelocity) {
  const Params p;
  const Quadrotor q(p);
  State x = State::Zero();
  x[idx::vx] = 2.0;
  const double t = 10.0;
  const State end = fly(q, x, RotorSpeeds::Constant(hover_speed(p)), 1e-3, t);
  const double k = p.translational_friction.x() / p.mass;
  EXPECT_NEAR(end[idx::vx], 2.0 * std::exp(-k * t), 1e-12);
  EXPECT_NEAR(end[idx::x], 2.0 * -std::expm1(-k * t) / k, 1e-10);
  EXPECT_LT(std::abs(end[idx::z]), 1e-9);
}

TEST(Mixer, MatchesTheMixingMatrixByHand) {
  const Params p;
  const Mixer m(p);
  const RotorSpeeds omega(100.0, 200.0, 300.0, 400.0);
  const double b = p.thrust_factor, lb = p.arm_length * p.thrust_factor, d = p.drag_factor;
  const Inputs expected(b * 30e4, lb * (16e4 - 4e4), lb * (9e4 - 1e4), d * (1e4 - 4e4 + 9e4 - 16e4));
  EXPECT_TRUE(m.inputs(omega).isApprox(expected, 1e-14)) << m.inputs(omega).transpose();
  EXPECT_DOUBLE_EQ(gyro_speed(omega), 100.0 - 200.0 + 300.0 - 400.0);
}

TEST(Mixer, InvertsFeasibleInputs) {
  const Params p;
  const Mixer m(p);
  const Inputs u(p.mass * p.gravity, 2e-3, -3e-3, 5e-4);
  const RotorSpeeds omega = m.rotor_speeds(u);
  EXPECT_TRUE((omega.array() > 0.0).all() && (omega.array() < p.rotor_speed_max).all());
  const Inputs back = m.inputs(omega);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(back[i], u[i], 1e-12 * u.cwiseAbs().maxCoeff()) << i;
}

TEST(Mixer, SaturationIsWhatTheModelFeels) {
  const Params p;
  const Quadrotor q(p);
  const double max_thrust = 4.0 * p.thrust_factor * p.rotor_speed_max * p.rotor_speed_max;
  const RotorSpeeds omega = q.mixer().rotor_speeds(Inputs(10.0 * max_thrust, 0.0, 0.0, 0.0));
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(omega[i], p.rotor_speed_max);
  EXPECT_NEAR(q.mixer().inputs(omega)[0], max_thrust, 1e-12 * max_thrust);

  // A rotor cannot pull down: a negative thrust request stops all four.
  EXPECT_EQ(q.mixer().rotor_speeds(Inputs(-1.0, 0.0, 0.0, 0.0)), RotorSpeeds::Zero());
  // A roll torque beyond what one rotor gives clamps that rotor and leaves the other at 0.
  const RotorSpeeds roll = q.mixer().rotor_speeds(Inputs(0.0, 10.0, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(roll[3], p.rotor_speed_max);
  EXPECT_EQ(roll[1], 0.0);

  // From rest the vertical speed after h is (a/k)(1 − e^(−kh)) with a = u1,max/m − g.
  const double h = 1e-2, k = p.translational_friction.z() / p.mass;
  const double a = max_thrust / p.mass - p.gravity;
  const State x = q.step(State::Zero(), omega, h, {});
  EXPECT_NEAR(x[idx::vz], a / k * -std::expm1(-k * h), 1e-12);
}

TEST(Model, Rk4IsFourthOrder) {
  const Params p;
  const Quadrotor q(p);
  const double w = hover_speed(p);
  // Unequal rotors: thrust above hover with roll, pitch and yaw torques and gyroscopic
  // coupling, from a state that already moves and turns.
  const RotorSpeeds omega = w * RotorSpeeds(1.02, 1.005, 1.0, 1.015);
  State x0 = State::Zero();
  x0[idx::vx] = 1.0;
  x0[idx::vy] = -0.5;
  x0[idx::dphi] = 0.4;
  x0[idx::dtheta] = -0.3;
  x0[idx::dpsi] = 0.8;
  const Air air{Eigen::Vector3d(2.0, 1.0, 0.0), 0.01};
  const double t = 2.0;
  const State reference = fly(q, x0, omega, 1e-4, t, air);
  const double coarse = (fly(q, x0, omega, 0.02, t, air) - reference).norm();
  const double fine = (fly(q, x0, omega, 0.01, t, air) - reference).norm();
  const double ratio = coarse / fine;
  std::cout << "RK4 error h=0.02: " << coarse << ", h=0.01: " << fine << ", ratio " << ratio
            << "\n";
  RecordProperty("rk4_error_ratio", std::to_string(ratio));
  EXPECT_GT(reference.segment<3>(idx::phi).cwiseAbs().sum(), 0.5) << "the manoeuvre must turn";
  EXPECT_GT(ratio, 10.0);
  EXPECT_LT(ratio, 22.0);
}

TEST(Model, StepIsClassicRk4OfTheDerivative) {
  const Params p;
  const Quadrotor q(p);
  const RotorSpeeds omega = hover_speed(p) * RotorSpeeds(1.03, 0.98, 1.01, 0.99);
  const Inputs u = q.mixer().inputs(omega);
  const double wr = gyro_speed(omega);
  const Air air{Eigen::Vector3d(-1.0, 2.0, 0.5), 0.02};
  // step() turns the stage angles by series up to 0.1 rad and by libm beyond: at 1 ms a
  // 150 rad/s roll is a 0.075 rad half-step turn (series at its limit) and a 0.15 rad
  // full-step one (libm), 400 rad/s is libm throughout. All must be the textbook scheme.
  for (const double roll_rate : {0.7, 150.0, 400.0}) {
    State x = State::Zero();
    x << 1.0, 0.5, -2.0, 0.3, 3.0, -0.2, 0.3, roll_rate, -0.2, -0.6, 2.5, 1.1;
    const double h = 1e-3;
    const State k1 = q.derivative(x, u, wr, air);
    const State k2 = q.derivative(x + 0.5 * h * k1, u, wr, air);
    const State k3 = q.derivative(x + 0.5 * h * k2, u, wr, air);
    const State k4 = q.derivative(x + h * k3, u, wr, air);
    const State expected = x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    const State got = q.step(x, omega, h, air);
    for (int i = 0; i < 12; ++i) {
      EXPECT_NEAR(got[i], expected[i], 1e-14 * (1.0 + std::abs(expected[i])))
          << "state " << i << ", roll rate " << roll_rate;
    }
  }
}

TEST(Model, GyroscopicAndCouplingTermsMatchEquationOne) {
  const Params p;
  const Quadrotor q(p);
  State x = State::Zero();
  x[idx::dphi] = 0.3;
  x[idx::dtheta] = -0.2;
  x[idx::dpsi] = 0.5;
  const Inputs u(4.0, 1e-3, -2e-3, 3e-4);
  const double wr = 50.0;
  const State dx = q.derivative(x, u, wr, {});
  const double ix = p.inertia.x(), iy = p.inertia.y(), iz = p.inertia.z(), jr = p.rotor_inertia;
  const Eigen::Vector3d ka = p.rotational_drag;
  EXPECT_NEAR(dx[idx::dphi],
              (iy - iz) / ix * -0.2 * 0.5 - jr / ix * wr * -0.2 - ka.x() / ix * 0.3 * 0.3 + 1e-3 / ix,
              1e-12);
  EXPECT_NEAR(dx[idx::dtheta],
              (iz - ix) / iy * 0.3 * 0.5 + jr / iy * wr * 0.3 + ka.y() / iy * 0.2 * 0.2 - 2e-3 / iy,
              1e-12);
  EXPECT_NEAR(dx[idx::dpsi], (ix - iy) / iz * 0.3 * -0.2 - ka.z() / iz * 0.5 * 0.5 + 3e-4 / iz,
              1e-12);
  EXPECT_EQ(dx[idx::phi], 0.3);
  EXPECT_EQ(dx[idx::theta], -0.2);
  EXPECT_EQ(dx[idx::psi], 0.5);
}

TEST(Model, TiltedThrustPointsAlongTheBodyZAxis) {
  const Params p;
  const Quadrotor q(p);
  State x = State::Zero();
  const double phi = 0.2, theta = -0.3, psi = 1.1;
  x[idx::phi] = phi;
  x[idx::theta] = theta;
  x[idx::psi] = psi;
  const double u1 = 6.0;
  const State dx = q.derivative(x, Inputs(u1, 0.0, 0.0, 0.0), 0.0, {});
  // Third column of R = Rz(ψ) Ry(θ) Rx(φ), built independently of equation (1).
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Vector3d expected = u1 / p.mass * r.col(2) - p.gravity * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(dx[idx::vx], expected.x(), 1e-12);
  EXPECT_NEAR(dx[idx::vy], expected.y(), 1e-12);
  EXPECT_NEAR(dx[idx::vz], expected.z(), 1e-12);
}

}  // namespace
}  // namespace sunfleet::flight

namespace sunfleet::flight {

namespace {

ClosedLoop hovering_loop(Controller& c, const Realism& realism) {
  ClosedLoop loop(Params{}, c, {}, std::nullopt, realism);
  State x = State::Zero();
  x[idx::z] = 2.0;
  loop.reset(x);
  return loop;
}

Reference hover_at(double z) {
  Reference r;
  r.position.z() = z;
  return r;
}

}  // namespace

TEST(Realism, LatencyShowsTheControllerTheStateOfNStepsAgo) {
  const auto controller = make_controller(load_controller_config(std::string(SUNFLEET_SHARE_DIR) + "/gains_pid.json"), Params{});
  Realism r;
  r.sensors.latency = 0.005;  // five steps of 1 ms
  ClosedLoop loop = hovering_loop(*controller, r);
  std::vector<State> truth;
  for (int k = 0; k < 50; ++k) {
    truth.push_back(loop.state());
    loop.step(k * 1e-3, hover_at(2.5), 1e-3);
    if (k >= 5) {
      EXPECT_EQ(loop.measured(), truth[static_cast<std::size_t>(k - 5)]) << "step " << k;
    }
  }
}

TEST(Realism, SensorNoiseHasItsSigmaAndPositionIsHeldBetweenFixes) {
  const auto controller = make_controller(load_controller_config(std::string(SUNFLEET_SHARE_DIR) + "/gains_pid.json"), Params{});
  Realism r;
  r.sensors.position_sigma = 0.01;
  r.sensors.attitude_sigma = 0.002;
  r.sensors.position_rate = 10.0;
  ClosedLoop loop = hovering_loop(*controller, r);
  double sq_att = 0, sq_pos = 0;
  int changes = 0;
  double last = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const State truth = loop.state();
    loop.step(k * 1e-3, hover_at(2.0), 1e-3);
    const State e = loop.measured() - truth;
    sq_att += e[idx::phi] * e[idx::phi];
    sq_pos += e[idx::x] * e[idx::x];
    // The true x drifts by far less than a 1 cm fix's jump between steps.
    changes += k > 0 && std::abs(e[idx::x] - last) > 1e-4;
    last = e[idx::x];
  }
  EXPECT_NEAR(std::sqrt(sq_att / n), 0.002, 0.0001);
  EXPECT_NEAR(std::sqrt(sq_pos / n), 0.01, 0.002);
  EXPECT_NEAR(changes, 199, 3);  // a new fix every 100 steps (a jump below 1e-4 m is rare, not impossible)
}

TEST(Realism, MotorsLagTheirCommandAndStillAirDragSlowsTheVehicle) {
  const auto controller = make_controller(load_controller_config(std::string(SUNFLEET_SHARE_DIR) + "/gains_pid.json"), Params{});
  Realism r;
  r.motor_time_constant = 0.04;
  ClosedLoop loop = hovering_loop(*controller, r);
  // Asked to climb: the rotors can move only 1 − e^(−dt/τ) of the way per step.
  const double fraction = -std::expm1(-1e-3 / 0.04);
  RotorSpeeds before = loop.rotor_speeds();
  loop.step(0.0, hover_at(3.0), 1e-3);
  const double moved = (loop.rotor_speeds() - before).cwiseAbs().maxCoeff();
  EXPECT_GT(moved, 0.0);
  EXPECT_LE(moved, fraction * Params{}.rotor_speed_max);

  const Quadrotor q(Params{});
  State x = State::Zero();
  x[idx::vx] = 5.0;
  const RotorSpeeds hover = hover_rotor_speeds(Params{});
  const double still = q.step(x, hover, 1e-3, Air{})[idx::vx];
  const double dragged = q.step(x, hover, 1e-3, Air{Eigen::Vector3d::Zero(), default_realism().still_air_drag})[idx::vx];
  EXPECT_LT(dragged, still);
  Realism negative;
  negative.motor_time_constant = -1.0;
  EXPECT_THROW(ClosedLoop(Params{}, *controller, {}, std::nullopt, negative), std::invalid_argument);
}

TEST(Model, SharedTrigonometryFollowsTheStateToRounding) {
  State a = State::Zero(), b = State::Zero();
  a[idx::phi] = 0.2;
  a[idx::theta] = -0.4;
  a[idx::psi] = 3.0;
  b = a;
  b[idx::phi] += 0.01;
  b[idx::theta] -= 0.003;
  b[idx::psi] += 0.08;
  const AttitudeTrig turned = attitude_trig_after(attitude_trig(a), a, b);
  const AttitudeTrig exact = attitude_trig(b);
  EXPECT_LT((turned.sin - exact.sin).abs().maxCoeff(), 4e-16);
  EXPECT_LT((turned.cos - exact.cos).abs().maxCoeff(), 4e-16);
}

}  // namespace sunfleet::flight
