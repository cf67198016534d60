#pragma once
// Newton–Euler quadrotor of the paper's equation (1) with rotor mixing and saturation.

#include "sunfleet/flight/params.hpp"
#include "sunfleet/flight/state.hpp"

namespace sunfleet::flight {

/// Maps between rotor speeds and the inputs u1..u4:
///   u1 = b Σωi²,  u2 = l b (ω4² − ω2²),  u3 = l b (ω3² − ω1²),  u4 = d (ω1² − ω2² + ω3² − ω4²).
class Mixer {
 public:
  explicit Mixer(const Params& p);
  /// Rotor speeds that realise `u` as closely as the motors allow: ωi² from the inverse
  /// mixing matrix, each clamped to [0, ω_max²]. rad/s. Inline, as inputs(): both run at
  /// every closed-loop step.
  RotorSpeeds rotor_speeds(const Inputs& u) const { return clamped(unmix_ * u).cwiseSqrt(); }
  /// Inputs that the given rotor speeds actually produce.
  Inputs inputs(const RotorSpeeds& omega) const { return mix_ * omega.cwiseAbs2(); }
  /// rotor_speeds(u) and the inputs they achieve. With no rotor at a limit those are `u`
  /// itself, which inputs() of the speeds would return only to rounding, after a square
  /// root, a square and two matrix products.
  struct Realised {
    RotorSpeeds omega;  ///< rad/s
    Inputs achieved;    ///< u1 N, u2..u4 N m
  };
  Realised realise(const Inputs& u) const {
    const RotorSpeeds squared = unmix_ * u;
    const RotorSpeeds limited = clamped(squared);
    const RotorSpeeds omega = limited.cwiseSqrt();
    if ((limited.array() == squared.array()).all()) return {omega, u};
    return {omega, inputs(omega)};
  }

 private:
  /// ωi² within [0, ω_max²]. Clamping ωi² rather than ωi keeps a rotor asked to spin
  /// "negatively" at rest instead of producing NaN; the caller sees what was achieved
  /// through inputs().
  RotorSpeeds clamped(const RotorSpeeds& squared) const { return squared.cwiseMax(0.0).cwiseMin(omega_max_sq_); }

  Eigen::Matrix4d mix_;
  Eigen::Matrix4d unmix_;
  double omega_max_sq_;
};

/// Air the vehicle flies through: a wind velocity (world frame, m/s) and the airframe's
/// quadratic drag coefficient ½ρCdA (kg/m) that turns relative airspeed into force.
/// The paper's linear friction terms act on ground velocity as in equation (1); this
/// term is the extra force of wind and is zero in still air by default.
struct Air {
  Eigen::Vector3d wind = Eigen::Vector3d::Zero();
  double drag_coefficient = 0.0;
};

class Quadrotor {
 public:
  explicit Quadrotor(const Params& p);
  const Params& params() const { return p_; }
  const Mixer& mixer() const { return mixer_; }

  /// Ẋ of equation (1) for achieved inputs `u` and gyroscopic rotor speed
  /// Ω_r = ω1 − ω2 + ω3 − ω4 (rad/s).
  State derivative(const State& x, const Inputs& u, double omega_r, const Air& air) const;

  /// One RK4 step of `h` seconds with the rotor speeds held over the step.
  State step(const State& x, const RotorSpeeds& omega, double h, const Air& air) const;
  /// The same step with what the closed loop already has: `trig` = attitude_trig(x), the
  /// achieved inputs `u` = mixer().inputs(ω) and Ω_r = gyro_speed(ω).
  State step(const State& x, const AttitudeTrig& trig, const Inputs& u, double omega_r, double h,
             const Air& air) const;

 private:
  /// [v; ω] or its rate [a; α]: the half of the state whose derivative equation (1) has to
  /// compute (the other half's derivative is this half itself). One vector of six, so the
  /// stages' updates run two lanes at a time.
  using Motion = Eigen::Matrix<double, 6, 1>;
  /// The linear (m/s²) and angular (rad/s²) accelerations at velocity and body rates
  /// `motion` = [v; ω], with the sines and cosines of the attitude already evaluated.
  /// Nothing in equation (1) depends on the position or reads the angles other than
  /// through `trig`, so step()'s stages carry only these six numbers.
  Motion accelerations(const Motion& motion, const AttitudeTrig& trig, const Inputs& u, double omega_r,
                       const Air& air) const;

  Params p_;
  Mixer mixer_;
  // Ratios of equation (1), precomputed because accelerations() runs four times per step.
  double inv_mass_;                 ///< 1/m, 1/kg
  Eigen::Vector3d inv_inertia_;     ///< 1/Ix, 1/Iy, 1/Iz, 1/(kg m²)
  Eigen::Vector3d coupling_;        ///< (Iy−Iz)/Ix, (Iz−Ix)/Iy, (Ix−Iy)/Iz
  Eigen::Vector2d gyro_;            ///< Jr/Ix, Jr/Iy, dimensionless
  Eigen::Vector3d rotational_drag_;     ///< Kfax/Ix, Kfay/Iy, Kfaz/Iz, 1/rad
  Eigen::Vector3d translational_drag_;  ///< Kftx/m, Kfty/m, Kftz/m, 1/s
};

/// attitude_trig(to) from `start` = attitude_trig(from) by angle addition, with the sine
/// and cosine of the (small) turn from their Taylor series: no libm call for turns up to
/// 0.1 rad, to within a few ulps per call.
AttitudeTrig attitude_trig_after(const AttitudeTrig& start, const State& from, const State& to);

/// Ω_r = ω1 − ω2 + ω3 − ω4.
inline double gyro_speed(const RotorSpeeds& w) { return w[0] - w[1] + w[2] - w[3]; }

/// Mechanical power the rotors turn at speeds ω (rad/s), W: each one's drag torque d ωi² times
/// ωi, with the rotor drag constant `drag_factor` d (N m s²). What the battery pays for and
/// what the paper's J2 spends.
inline double shaft_power(double drag_factor, const RotorSpeeds& omega) {
  return drag_factor * omega.array().abs().cube().sum();
}

/// Rotor speeds at which the four rotors together carry the weight, level, rad/s.
RotorSpeeds hover_rotor_speeds(const Params& p);

}  // namespace sunfleet::flight
