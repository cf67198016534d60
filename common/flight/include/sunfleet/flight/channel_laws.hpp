#pragma once
// The per-channel laws of the controllers: each turns one channel's tracking error e
// and error rate ė into the error acceleration ë it asks for (m/s² or rad/s²). The
// cascade (model inversion) around them is shared; see DERIVATION.md.

#include "sunfleet/flight/gains.hpp"

namespace sunfleet::flight {

/// sign(S) or, with a boundary layer Φ > 0, sat(S/Φ).
struct Switching {
  double inv_phi = 0.0;  ///< 1/Φ; 0 selects sign(S)
  static Switching from_boundary_layer(double phi) { return {phi > 0 ? 1.0 / phi : 0.0}; }
  double operator()(double s) const {
    if (inv_phi == 0.0) return s > 0 ? 1.0 : (s < 0 ? -1.0 : 0.0);
    const double v = s * inv_phi;
    return v > 1.0 ? 1.0 : (v < -1.0 ? -1.0 : v);
  }
};

/// Nonsingular terminal sliding mode: S = e + λ sign(ė)|ė|^γ,
/// ë = −sign(ė)|ė|^(2−γ)/(λγ) − k sw(S).
///
/// With a boundary layer (Φ > 0) the law is made continuous at both of its rough points:
/// sign(S) becomes sat(S/Φ), and |ė|^(2−γ), whose slope is infinite at ė = 0, becomes
/// linear for |ė| < ε, where ε is the rate at which the term's gain reaches half the
/// sampling rate (ε^(1−γ)/(λγ) = 1/(2 dt)). Below that band a sampled loop cannot follow
/// the term and it only chatters; above it the law is the paper's.
class NtsmcLaw {
 public:
  explicit NtsmcLaw(const SlidingModeGains& g);
  double accel(int channel, double e, double de, double dt);
  /// The sliding variable S of a channel, in units of its error.
  double surface(int channel, double e, double de) const;
  void reset() {}

 private:
  /// |ė|^(1/q), the one root the law needs.
  double root(double a) const;

  ChannelVector k_, lambda_, inv_lambda_gamma_;
  int p_, q_, two_q_minus_p_;
  double gamma_;
  Switching switching_;
  bool regularise_;
  double cached_dt_ = -1;
  ChannelVector band_ = ChannelVector::Zero();       ///< ε per channel
  ChannelVector band_slope_ = ChannelVector::Zero(); ///< ε^(1−γ)/(λγ), the slope inside it
};

/// Classical sliding mode: S = ė + c e, ë = −c ė − k sw(S).
class SmcLaw {
 public:
  explicit SmcLaw(const SlidingModeGains& g);
  double accel(int channel, double e, double de, double dt) const;
  double surface(int channel, double e, double de) const { return de + c_[channel] * e; }
  void reset() {}

 private:
  ChannelVector k_, c_;
  Switching switching_;
};

/// PID with a clamped integral: ë = −kp e − ki ∫e − kd ė.
class PidLaw {
 public:
  explicit PidLaw(const PidGains& g) : g_(g) {}
  double accel(int channel, double e, double de, double dt);
  void reset() { integral_.setZero(); }

 private:
  PidGains g_;
  ChannelVector integral_ = ChannelVector::Zero();
};

/// a^(1/q) for a ≥ 0 and a small odd q, to ~1e-14 relative, several times cheaper than
/// libm's pow.
double root_nonnegative(double a, int q);
double cbrt_nonnegative(double a);  ///< root_nonnegative(a, 3)

}  // namespace sunfleet::flight
