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

RotorSpeeds Mixer::rotor_speeds(const Inputs& u) const {
  // Clamping ωi² rather than ωi keeps a rotor asked to spin "negatively" at rest instead
  // of producing NaN; the caller sees what was achieved through inputs().
  return (unmix_ * u).cwiseMax(0.0).cwiseMin(omega_max_sq_).cwiseSqrt();
}

Inputs Mixer::inputs(const RotorSpeeds& omega) const { return mix_ * omega.cwiseAbs2(); }

namespace {

Eigen::Array3d angles(const State& x) { return {x[idx::phi], x[idx::theta], x[idx::psi]}; }

}  // namespace

AttitudeTrig attitude_trig(const State& x) {
  const Eigen::Array3d angle = angles(x);
  AttitudeTrig a;
  // Sine and cosine of the same angle side by side: GCC fuses them into one sincos call.
  for (int i = 0; i < 3; ++i) {
    a.sin[i] = std::sin(angle[i]);
    a.cos[i] = std::cos(angle[i]);
  }
  return a;
}

namespace {

/// Attitude at the angles `start` + `turn` (rad) of an RK4 stage, `stage` being that
/// stage's state. The sines and cosines of a whole step otherwise cost twelve libm calls,
/// as much as the rest of the step; by angle addition with sin δ and cos δ from their
/// Taylor series, only the start of the step needs libm. Truncated after δ⁹ and δ¹⁰, the
/// series err by less than δ¹¹/11! ≈ 3e-19 for |δ| ≤ 0.1 rad, below rounding; larger
/// turns (over 100 rad/s at 1 kHz) go back to libm.
AttitudeTrig turned(const AttitudeTrig& start, const Eigen::Array3d& turn, const State& stage) {
  if ((turn.abs() > 0.1).any()) return attitude_trig(stage);
  const Eigen::Array3d d2 = turn.square();
  const Eigen::Array3d s =
      turn * (1.0 - d2 * (1.0 / 6.0) *
                        (1.0 - d2 * (1.0 / 20.0) *
                                   (1.0 - d2 * (1.0 / 42.0) * (1.0 - d2 * (1.0 / 72.0)))));
  const Eigen::Array3d c =
      1.0 - d2 * (1.0 / 2.0) *
                (1.0 - d2 * (1.0 / 12.0) *
                           (1.0 - d2 * (1.0 / 30.0) *
                                      (1.0 - d2 * (1.0 / 56.0) * (1.0 - d2 * (1.0 / 90.0)))));
  return {start.sin * c + start.cos * s, start.cos * c - start.sin * s};
}

}  // namespace

AttitudeTrig attitude_trig_after(const AttitudeTrig& start, const State& from, const State& to) {
  return turned(start, angles(to) - angles(from), to);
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
  const AttitudeTrig a = attitude_trig(x);
  return derivative(x, a.sin, a.cos, u, omega_r, air);
}

State Quadrotor::derivative(const State& x, const Eigen::Array3d& sin, const Eigen::Array3d& cos,
                            const Inputs& u, double omega_r, const Air& air) const {
  const double sphi = sin[0], cphi = cos[0];
  const double sth = sin[1], cth = cos[1];
  const double spsi = sin[2], cpsi = cos[2];
  const Eigen::Vector3d v(x[idx::vx], x[idx::vy], x[idx::vz]);
  const Eigen::Vector3d rate(x[idx::dphi], x[idx::dtheta], x[idx::dpsi]);

  // Thrust direction of equation (1): (ux, uy, cosφ cosθ) is the body z axis in the world.
  const Eigen::Vector3d thrust_axis(cphi * sth * cpsi + sphi * spsi, cphi * sth * spsi - sphi * cpsi,
                                    cphi * cth);
  Eigen::Vector3d accel = (u[0] * inv_mass_) * thrust_axis - translational_drag_.cwiseProduct(v);
  accel.z() -= p_.gravity;
  // Still air, the tuning case, skips the square root.
  if (air.drag_coefficient != 0.0) {
    const Eigen::Vector3d relative_air = air.wind - v;
    accel += (inv_mass_ * air.drag_coefficient * relative_air.norm()) * relative_air;
  }

  // Rate-squared drag written as ω|ω| so that it always opposes the rotation.
  const Eigen::Vector3d cross(rate.y() * rate.z(), rate.x() * rate.z(), rate.x() * rate.y());
  Eigen::Vector3d angular = coupling_.cwiseProduct(cross) -
                            rotational_drag_.cwiseProduct(rate.cwiseProduct(rate.cwiseAbs())) +
                            inv_inertia_.cwiseProduct(u.tail<3>());
  angular.x() -= gyro_.x() * omega_r * rate.y();
  angular.y() += gyro_.y() * omega_r * rate.x();

  State dx;
  dx << v.x(), accel.x(), v.y(), accel.y(), v.z(), accel.z(),  //
      rate.x(), angular.x(), rate.y(), angular.y(), rate.z(), angular.z();
  return dx;
}

State Quadrotor::step(const State& x, const RotorSpeeds& omega, double h, const Air& air) const {
  return step(x, attitude_trig(x), mixer_.inputs(omega), gyro_speed(omega), h, air);
}

// Flattening inlines the four derivative() calls, which lets the stages' state stay in
// registers; measured ≈ 40 % faster than calling out.
[[gnu::flatten]] State Quadrotor::step(const State& x, const AttitudeTrig& a1, const Inputs& u, double omega_r,
                                       double h, const Air& air) const {
  const auto stage = [&](const State& xs, const AttitudeTrig& a) {
    return derivative(xs, a.sin, a.cos, u, omega_r, air);
  };
  const State k1 = stage(x, a1);
  const State x2 = x + (0.5 * h) * k1;
  const State k2 = stage(x2, turned(a1, (0.5 * h) * angles(k1), x2));
  const State x3 = x + (0.5 * h) * k2;
  const State k3 = stage(x3, turned(a1, (0.5 * h) * angles(k2), x3));
  const State x4 = x + h * k3;
  const State k4 = stage(x4, turned(a1, h * angles(k3), x4));
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace sunfleet::flight
