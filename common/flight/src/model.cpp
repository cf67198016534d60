#include "sunfleet/flight/model.hpp"

#include <cmath>

#include <Eigen/LU>

namespace sunfleet::flight {

RotorSpeeds hover_rotor_speeds(const Params& p) { return Mixer(p).rotor_speeds(Inputs(p.mass * p.gravity, 0, 0, 0)); }

Mixer::Mixer(const Params& p) : omega_max_sq_(p.rotor_speed_max * p.rotor_speed_max) {
  const double b = p.thrust_factor;
  const double lb = p.arm_length * p.thrust_factor;
  const double d = p.drag_factor;
  // clang-format off
  mix_ <<  b,   b,  b,   b,
           0, -lb,  0,  lb,
         -lb,   0, lb,   0,
           d,  -d,  d,  -d;
  // clang-format on
  unmix_ = mix_.inverse();
}

namespace {

Eigen::Array3d angles(const State& x) { return {x[idx::phi], x[idx::theta], x[idx::psi]}; }
/// [v; ω] of x.
Eigen::Matrix<double, 6, 1> motion(const State& x) {
  Eigen::Matrix<double, 6, 1> y;
  y << x[idx::vx], x[idx::vy], x[idx::vz], x[idx::dphi], x[idx::dtheta], x[idx::dpsi];
  return y;
}

AttitudeTrig trig_of(const Eigen::Array3d& angle) {
  AttitudeTrig a;
  // Sine and cosine of the same angle side by side: GCC fuses them into one sincos call.
  for (int i = 0; i < 3; ++i) {
    a.sin[i] = std::sin(angle[i]);
    a.cos[i] = std::cos(angle[i]);
  }
  return a;
}

/// Attitude at the angles `end` = start's angles + `turn` (rad). The sines and cosines of a
/// whole step otherwise cost twelve libm calls, as much as the rest of the step; by angle
/// addition with sin δ and cos δ from their Taylor series, only the start of the step needs
/// libm. Truncated after δ⁹ and δ¹⁰, the series err by less than δ¹¹/11! ≈ 3e-19 for
/// |δ| ≤ 0.1 rad, below rounding; larger turns (over 100 rad/s at 1 kHz) go back to libm.
/// The turns of a 1 kHz step are mostly under 2e-3 rad (2 rad/s), where the terms past δ⁵
/// and δ⁴ are below 1e-19: there the short series is as exact and costs half as much.
AttitudeTrig turned(const AttitudeTrig& start, const Eigen::Array3d& turn, const Eigen::Array3d& end) {
  const double largest = turn.abs().maxCoeff();
  if (largest > 0.1) return trig_of(end);
  const Eigen::Array3d d2 = turn.square();
  Eigen::Array3d s, c;
  if (largest <= 2e-3) {
    s = turn * (1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0)));
    c = 1.0 - d2 * (1.0 / 2.0) * (1.0 - d2 * (1.0 / 12.0));
  } else {
    s = turn * (1.0 - d2 * (1.0 / 6.0) *
                          (1.0 - d2 * (1.0 / 20.0) * (1.0 - d2 * (1.0 / 42.0) * (1.0 - d2 * (1.0 / 72.0)))));
    c = 1.0 - d2 * (1.0 / 2.0) *
                  (1.0 - d2 * (1.0 / 12.0) *
                             (1.0 - d2 * (1.0 / 30.0) * (1.0 - d2 * (1.0 / 56.0) * (1.0 - d2 * (1.0 / 90.0)))));
  }
  return {start.sin * c + start.cos * s, start.cos * c - start.sin * s};
}

}  // namespace

AttitudeTrig attitude_trig(const State& x) { return trig_of(angles(x)); }

AttitudeTrig attitude_trig_after(const AttitudeTrig& start, const State& from, const State& to) {
  return turned(start, angles(to) - angles(from), angles(to));
}

Quadrotor::Quadrotor(const Params& p)
    : p_(p),
      mixer_(p),
      inv_mass_(1.0 / p.mass),
      inv_inertia_(p.inertia.cwiseInverse()),
      coupling_((p.inertia.y() - p.inertia.z()) / p.inertia.x(),
                (p.inertia.z() - p.inertia.x()) / p.inertia.y(),
                (p.inertia.x() - p.inertia.y()) / p.inertia.z()),
      gyro_(p.rotor_inertia / p.inertia.x(), p.rotor_inertia / p.inertia.y()),
      rotational_drag_(p.rotational_drag.cwiseQuotient(p.inertia)),
      translational_drag_(p.translational_friction / p.mass) {}

State Quadrotor::derivative(const State& x, const Inputs& u, double omega_r, const Air& air) const {
  const Motion y = motion(x);
  const Motion a = accelerations(y, attitude_trig(x), u, omega_r, air);
  State dx;
  dx << y[0], a[0], y[1], a[1], y[2], a[2], y[3], a[3], y[4], a[4], y[5], a[5];
  return dx;
}

Quadrotor::Motion Quadrotor::accelerations(const Motion& motion, const AttitudeTrig& trig, const Inputs& u,
                                           double omega_r, const Air& air) const {
  // Component by component rather than as Eigen 3-vectors: SSE2 holds two doubles, so a
  // 3-vector built from scalars is written to memory a double at a time and read back a
  // pair at a time, and the CPU cannot forward such stores to the load. The operations and
  // their order per component are those of equation (1) as before.
  const double sphi = trig.sin[0], cphi = trig.cos[0];
  const double sth = trig.sin[1], cth = trig.cos[1];
  const double spsi = trig.sin[2], cpsi = trig.cos[2];
  const double vx = motion[0], vy = motion[1], vz = motion[2];
  const double p = motion[3], q = motion[4], r = motion[5];

  // Thrust direction of equation (1): (ux, uy, cosφ cosθ) is the body z axis in the world.
  const double thrust = u[0] * inv_mass_;
  double ax = thrust * (cphi * sth * cpsi + sphi * spsi) - translational_drag_.x() * vx;
  double ay = thrust * (cphi * sth * spsi - sphi * cpsi) - translational_drag_.y() * vy;
  double az = thrust * (cphi * cth) - translational_drag_.z() * vz;
  az -= p_.gravity;
  // Still air, the tuning case, skips the square root.
  if (air.drag_coefficient != 0.0) {
    const double wx = air.wind.x() - vx, wy = air.wind.y() - vy, wz = air.wind.z() - vz;
    const double k = inv_mass_ * air.drag_coefficient * std::sqrt(wx * wx + wy * wy + wz * wz);
    ax += k * wx;
    ay += k * wy;
    az += k * wz;
  }

  // Rate-squared drag written as ω|ω| so that it always opposes the rotation.
  double dp = coupling_.x() * (q * r) - rotational_drag_.x() * (p * std::abs(p)) + inv_inertia_.x() * u[1];
  double dq = coupling_.y() * (p * r) - rotational_drag_.y() * (q * std::abs(q)) + inv_inertia_.y() * u[2];
  const double dr = coupling_.z() * (p * q) - rotational_drag_.z() * (r * std::abs(r)) + inv_inertia_.z() * u[3];
  dp -= gyro_.x() * omega_r * q;
  dq += gyro_.y() * omega_r * p;
  Motion d;
  d << ax, ay, az, dp, dq, dr;
  return d;
}

State Quadrotor::step(const State& x, const RotorSpeeds& omega, double h, const Air& air) const {
  return step(x, attitude_trig(x), mixer_.inputs(omega), gyro_speed(omega), h, air);
}

// Flattening inlines the four accelerations() calls, which lets the stages stay in
// registers; measured ≈ 40 % faster than calling out. Each stage is the textbook
// x + c·h·k written for the velocities and rates alone: a stage's position and angles feed
// nothing but the trigonometry, which follows from the turn.
[[gnu::flatten]] State Quadrotor::step(const State& x, const AttitudeTrig& a1, const Inputs& u, double omega_r,
                                       double h, const Air& air) const {
  const Motion y1 = motion(x);
  const Eigen::Array3d angle = angles(x);
  const auto stage = [&](const Motion& y, const AttitudeTrig& a) { return accelerations(y, a, u, omega_r, air); };
  const auto turn = [&](double c, const Motion& y) {
    const Eigen::Array3d delta = (c * h) * y.tail<3>().array();
    return turned(a1, delta, angle + delta);
  };
  const Motion k1 = stage(y1, a1);
  const Motion y2 = y1 + (0.5 * h) * k1;
  const Motion k2 = stage(y2, turn(0.5, y1));
  const Motion y3 = y1 + (0.5 * h) * k2;
  const Motion k3 = stage(y3, turn(0.5, y2));
  const Motion y4 = y1 + h * k3;
  const Motion k4 = stage(y4, turn(1.0, y3));
  Motion pose;  // [position; angles], whose rates are the stages' [v; ω]
  pose << x[idx::x], x[idx::y], x[idx::z], angle.matrix();
  const Motion p = pose + (h / 6.0) * (y1 + 2.0 * y2 + 2.0 * y3 + y4);
  const Motion y = y1 + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  State next;
  next << p[0], y[0], p[1], y[1], p[2], y[2], p[3], y[3], p[4], y[4], p[5], y[5];
  return next;
}

}  // namespace sunfleet::flight
