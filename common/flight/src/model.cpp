#include "sunfleet/flight/model.hpp"

#include <cmath>

#include <Eigen/LU>

namespace sunfleet::flight {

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
  const double sphi = std::sin(x[idx::phi]), cphi = std::cos(x[idx::phi]);
  const double sth = std::sin(x[idx::theta]), cth = std::cos(x[idx::theta]);
  const double spsi = std::sin(x[idx::psi]), cpsi = std::cos(x[idx::psi]);

  const Eigen::Vector3d v(x[idx::vx], x[idx::vy], x[idx::vz]);
  const Eigen::Vector3d rate(x[idx::dphi], x[idx::dtheta], x[idx::dpsi]);

  // Thrust direction of equation (1): (ux, uy, cosφ cosθ) is the body z axis in the world.
  const Eigen::Vector3d thrust_axis(cphi * sth * cpsi + sphi * spsi, cphi * sth * spsi - sphi * cpsi,
                                    cphi * cth);
  const Eigen::Vector3d relative_air = air.wind - v;
  const Eigen::Vector3d wind_force = air.drag_coefficient * relative_air.norm() * relative_air;
  Eigen::Vector3d accel = (u[0] * inv_mass_) * thrust_axis - translational_drag_.cwiseProduct(v) +
                          inv_mass_ * wind_force;
  accel.z() -= p_.gravity;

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
  const Inputs u = mixer_.inputs(omega);
  const double omega_r = gyro_speed(omega);
  const State k1 = derivative(x, u, omega_r, air);
  const State k2 = derivative(x + (0.5 * h) * k1, u, omega_r, air);
  const State k3 = derivative(x + (0.5 * h) * k2, u, omega_r, air);
  const State k4 = derivative(x + h * k3, u, omega_r, air);
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace sunfleet::flight
