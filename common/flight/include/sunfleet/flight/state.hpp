#pragma once
// The quadrotor's 12-state vector in the paper's order and the value types that travel
// with it through the closed loop.

#include <Eigen/Core>

namespace sunfleet::flight {

/// [x, ẋ, y, ẏ, z, ż, φ, φ̇, θ, θ̇, ψ, ψ̇] — metres, m/s, radians, rad/s; world frame ENU,
/// z up, Z-Y-X Euler angles (roll φ, pitch θ, yaw ψ). Index with the constants below.
using State = Eigen::Matrix<double, 12, 1>;

namespace idx {
inline constexpr int x = 0, vx = 1, y = 2, vy = 3, z = 4, vz = 5;
inline constexpr int phi = 6, dphi = 7, theta = 8, dtheta = 9, psi = 10, dpsi = 11;
}  // namespace idx

/// The six controlled channels, in the order of the paper's gains (k1..k6, λ1..λ11).
enum class Channel : int { x = 0, y = 1, z = 2, phi = 3, theta = 4, psi = 5 };
inline constexpr int kChannels = 6;
/// Names used in files and tables, indexed by Channel.
inline constexpr const char* kChannelNames[kChannels] = {"x", "y", "z", "phi", "theta", "psi"};

/// Position, velocity and acceleration a controller must track. Metres, m/s, m/s²,
/// radians, rad/s, rad/s².
struct Reference {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  double yaw_rate = 0.0;
  double yaw_acceleration = 0.0;
};

/// Controller inputs in the paper's convention: u1 total thrust (N), u2, u3, u4 roll,
/// pitch and yaw torques (N m). See common/flight/DERIVATION.md for why the arm length
/// lives in the mixer and not in the dynamics.
using Inputs = Eigen::Vector4d;

/// Rotor speeds ω1..ω4 in rad/s.
using RotorSpeeds = Eigen::Vector4d;

/// Sines and cosines of a state's φ, θ, ψ. The model and the controller both need them for
/// the same state at every step; ClosedLoop evaluates them once and hands them to both.
struct AttitudeTrig {
  Eigen::Array3d sin, cos;
};
/// libm's sines and cosines of x's φ, θ, ψ.
AttitudeTrig attitude_trig(const State& x);

}  // namespace sunfleet::flight
