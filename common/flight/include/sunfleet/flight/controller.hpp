#pragma once
// One small interface for every flight controller: a cascade of an outer position loop
// (z → u1; x, y → ux, uy → desired φ, θ) and an inner attitude loop (u2, u3, u4).

#include <memory>
#include <string_view>

#include "sunfleet/flight/state.hpp"

namespace sunfleet::flight {

/// What a controller asks for in one step.
struct Command {
  Inputs u = Inputs::Zero();                          ///< u1 N; u2..u4 N m (before saturation)
  Eigen::Vector2d virtual_xy = Eigen::Vector2d::Zero();  ///< ux, uy of equation (1), dimensionless
  Eigen::Vector3d attitude_ref = Eigen::Vector3d::Zero();  ///< φd, θd, ψd the inner loop tracks, rad
  /// Sliding variable S of each channel (x, y, z, φ, θ, ψ; units of S) as the law evaluated
  /// it; zero for laws without one (PID). What the boundary-layer study reads.
  Eigen::Matrix<double, 6, 1> surface = Eigen::Matrix<double, 6, 1>::Zero();
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// One control step of `dt` seconds. `omega_r` is the gyroscopic rotor speed
  /// Ω_r = ω1 − ω2 + ω3 − ω4 (rad/s) of the rotor speeds currently applied.
  Command update(const State& x, const Reference& r, double omega_r, double dt) {
    return update(x, attitude_trig(x), r, omega_r, dt);
  }
  /// The same with the sines and cosines of x's attitude already evaluated (`trig` must be
  /// attitude_trig(x)); the closed loop shares them with the model.
  virtual Command update(const State& x, const AttitudeTrig& trig, const Reference& r, double omega_r,
                         double dt) = 0;
  /// Forgets filter and integrator states, as before a new flight.
  virtual void reset() = 0;
  virtual std::string_view name() const = 0;
};

}  // namespace sunfleet::flight
