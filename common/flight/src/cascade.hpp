#pragma once
// The cascade every controller shares: the model inversion of equation (1) around a
// per-channel law that turns a tracking error into the error acceleration it wants.
// Keeping the inversion in one place is what lets NTSMC, SMC and PID be compared on
// their laws alone.

#include <algorithm>
#include <cmath>
#include <string>

#include "sunfleet/flight/gains.hpp"
#include "sunfleet/flight/reference_filter.hpp"

namespace sunfleet::flight::detail {

/// A Law provides `double accel(int channel, double e, double de, double dt, double& s)` —
/// the error acceleration ë (m/s², rad/s²) channel `channel` asks for given its error e and
/// error rate ė, with its sliding variable written to s (0 for a law without one) — and
/// `void reset()`.
template <class Law>
class Cascade final : public Controller {
 public:
  Cascade(std::string name, Law law, const ControllerConfig& c, const Params& nominal)
      : name_(std::move(name)),
        law_(std::move(law)),
        phi_filter_(c.attitude_reference),
        theta_filter_(c.attitude_reference),
        m_(nominal.mass),
        g_(nominal.gravity),
        inertia_(nominal.inertia),
        jr_(nominal.rotor_inertia),
        drag_per_mass_(nominal.translational_friction / nominal.mass),
        kfa_(nominal.rotational_drag),
        sin_max_tilt_(std::sin(c.max_tilt)),
        // Past this tilt the thrust needed to hold altitude grows without bound; the
        // outer loop never asks for more than max_tilt, so only transients reach it.
        min_cos_tilt_(std::cos(c.max_tilt) * std::cos(c.max_tilt)),
        max_thrust_(4.0 * nominal.thrust_factor * nominal.rotor_speed_max * nominal.rotor_speed_max) {}

  // Flattened so the six law evaluations and both filters inline into one body: this
  // runs once per step of the 240-million-step PSO protocol.
  using Controller::update;
  [[gnu::flatten]] Command update(const State& s, const AttitudeTrig& trig, const Reference& r, double omega_r,
                                  double dt) override {
    using namespace idx;
    Command out;
    auto& S = out.surface;
    const double cphi = trig.cos[0], ctheta = trig.cos[1];
    const double spsi = trig.sin[2], cpsi = trig.cos[2];

    // Outer loop: z → u1, then x, y → ux, uy (which carry m / u1).
    const double az = r.acceleration.z() + law_.accel(2, s[z] - r.position.z(), s[vz] - r.velocity.z(), dt, S[2]);
    const double thrust = m_ * (az + g_ + drag_per_mass_.z() * s[vz]);
    const double tilt = std::max(cphi * ctheta, min_cos_tilt_);
    const double u1_free = thrust / tilt;
    const double u1 = std::clamp(u1_free, 0.0, max_thrust_);
    const double ax = r.acceleration.x() + law_.accel(0, s[x] - r.position.x(), s[vx] - r.velocity.x(), dt, S[0]);
    const double ay = r.acceleration.y() + law_.accel(1, s[y] - r.position.y(), s[vy] - r.velocity.y(), dt, S[1]);
    // Where the clamp did not act, 1/u1 as tilt/thrust: the two divisions run side by side
    // instead of one after the other on the step's longest chain.
    const double inv_u1 = u1 <= 1e-6 ? 0.0 : (u1 == u1_free ? tilt / thrust : 1.0 / u1);
    const double ux = m_ * (ax + drag_per_mass_.x() * s[vx]) * inv_u1;
    const double uy = m_ * (ay + drag_per_mass_.y() * s[vy]) * inv_u1;

    // ux = cφ sθ cψ + sφ sψ and uy = cφ sθ sψ − sφ cψ solved for the desired φ, θ.
    const double sphi_d = std::clamp(ux * spsi - uy * cpsi, -sin_max_tilt_, sin_max_tilt_);
    const double phi_d = asin_of_tilt(sphi_d);
    const double stheta_d =
        std::clamp((ux * cpsi + uy * spsi) / std::sqrt(1.0 - sphi_d * sphi_d), -sin_max_tilt_, sin_max_tilt_);
    const double theta_d = asin_of_tilt(stheta_d);
    const Filtered fphi = phi_filter_.update(phi_d, dt);
    const Filtered ftheta = theta_filter_.update(theta_d, dt);

    // Inner loop: the attitude rows of equation (1) inverted for u2, u3, u4 (torques).
    const double p = s[dphi], q = s[dtheta], rr = s[dpsi];
    const double aphi = fphi.acceleration + law_.accel(3, s[phi] - fphi.value, p - fphi.rate, dt, S[3]);
    const double atheta = ftheta.acceleration + law_.accel(4, s[theta] - ftheta.value, q - ftheta.rate, dt, S[4]);
    const double apsi = r.yaw_acceleration + law_.accel(5, wrap(s[psi] - r.yaw), rr - r.yaw_rate, dt, S[5]);
    const double u2 = inertia_.x() * aphi - (inertia_.y() - inertia_.z()) * q * rr + jr_ * omega_r * q +
                      kfa_.x() * p * std::abs(p);
    const double u3 = inertia_.y() * atheta - (inertia_.z() - inertia_.x()) * p * rr - jr_ * omega_r * p +
                      kfa_.y() * q * std::abs(q);
    const double u4 = inertia_.z() * apsi - (inertia_.x() - inertia_.y()) * p * q + kfa_.z() * rr * std::abs(rr);

    out.u << u1, u2, u3, u4;
    out.virtual_xy << ux, uy;
    out.attitude_ref << fphi.value, ftheta.value, r.yaw;
    return out;
  }

  void reset() override {
    law_.reset();
    phi_filter_.reset();
    theta_filter_.reset();
  }

  std::string_view name() const override { return name_; }

 private:
  /// asin of the sine of a desired tilt. Those are mostly under 3.6°, where the odd series
  /// through x¹³ is exact to 2e-19 relative (the next term is 0.014 x¹⁵) and, evaluated by
  /// Estrin's scheme, waits on fewer operations than libm's asin; the rest go to libm.
  static double asin_of_tilt(double x) {
    if (!(std::abs(x) <= 0.0625)) return std::asin(x);
    const double y = x * x, y2 = y * y;
    // (2n)! / (4ⁿ (n!)² (2n + 1)) for n = 1..6
    const double p = (1.0 / 6.0 + 3.0 / 40.0 * y) +
                     y2 * ((5.0 / 112.0 + 35.0 / 1152.0 * y) + y2 * (63.0 / 2816.0 + 231.0 / 13312.0 * y));
    return x + x * y * p;
  }

  /// Yaw error onto (−π, π]; the common case needs no libm call.
  static double wrap(double a) { return std::abs(a) <= M_PI ? a : std::remainder(a, 2.0 * M_PI); }

  std::string name_;
  Law law_;
  ReferenceFilter phi_filter_, theta_filter_;
  double m_, g_;
  Eigen::Vector3d inertia_;
  double jr_;
  Eigen::Vector3d drag_per_mass_, kfa_;  ///< Kft/m (1/s), Kfa (N m s²)
  double sin_max_tilt_, min_cos_tilt_, max_thrust_;
};

std::unique_ptr<Controller> make_sliding_mode(const ControllerConfig& c, const Params& nominal);
std::unique_ptr<Controller> make_pid(const ControllerConfig& c, const Params& nominal);

}  // namespace sunfleet::flight::detail
