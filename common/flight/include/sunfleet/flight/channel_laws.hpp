#pragma once
// The per-channel laws of the controllers: each turns one channel's tracking error e
// and error rate ė into the error acceleration ë it asks for (m/s² or rad/s²). The
// cascade (model inversion) around them is shared; see DERIVATION.md.

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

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

/// b^n for n ≥ 0 by repeated squaring, in an order fixed by n alone so that every caller
/// rounds alike. Inline, so that where n is a constant (a law with a compile-time γ) it
/// unrolls into a few multiplications and no branch, the squarings beside the products:
/// b⁷ waits on three multiplications, not six.
inline double ipow(double b, int n) {
  double r = 1.0;
  for (;;) {
    if (n & 1) r *= b;
    n >>= 1;
    if (n == 0) return r;
    b *= b;
  }
}

/// a ↦ a^(1/q) for a ≥ 0 and a fixed odd q, within 3 ulp (test: < 7e-16 relative against
/// long-double powl), several times cheaper than libm's pow and with no division: a = m·2^E
/// is split into its mantissa m ∈ [1, 2) and exponent; m^(1/q) is a quartic on the 1/256 of
/// [1, 2) that holds m, and 2^(E/q) comes from a table indexed by the exponent's bits.
/// NTSMC evaluates it on both ends of the step's longest chain of dependent operations
/// (the z channel before the thrust, the attitude channels after the desired angles), where
/// a Newton or Halley refinement would wait on a division.
class OddRoot {
 public:
  explicit OddRoot(int q);
  double operator()(double a) const {
    // Zero, subnormals, infinity and NaN all fail the one test of the common case; the
    // exponent split needs a normal number, so those go to libm.
    if (!(a >= std::numeric_limits<double>::min() && a <= std::numeric_limits<double>::max())) [[unlikely]]
      return a == 0.0 ? 0.0 : std::pow(a, inv_q_);
    constexpr std::uint64_t mantissa_bits = 0x000FFFFFFFFFFFFFull;
    constexpr std::uint64_t one = 0x3FF0000000000000ull;  // the bits of 1.0
    constexpr int piece_shift = 52 - std::countr_zero(static_cast<unsigned>(kPieces));
    const auto bits = std::bit_cast<std::uint64_t>(a);
    const Piece& c = table_->pieces[(bits >> piece_shift) & (kPieces - 1)];
    const double t = std::bit_cast<double>((bits & mantissa_bits) | one) - c.centre;
    // Estrin's scheme: half the dependent steps of Horner's for the same terms.
    const double t2 = t * t;
    const double m_root = (c.c[0] + c.c[1] * t) + t2 * ((c.c[2] + c.c[3] * t) + c.c[4] * t2);
    return m_root * table_->exponent_scale[bits >> 52];
  }
  int q() const { return q_; }

  static constexpr int kPieces = 256;
  struct Piece {
    double centre;
    std::array<double, 5> c;  ///< m^(1/q) ≈ Σ c_i tⁱ, t = m − centre
  };
  struct Table {
    std::array<Piece, kPieces> pieces;
    std::array<double, 2048> exponent_scale;  ///< 2^((e − 1023)/q), correctly rounded, for each biased exponent e
  };

 private:
  int q_;
  double inv_q_;
  const Table* table_;  ///< one per q for the whole process, built on first use
};

/// Nonsingular terminal sliding mode: S = e + λ sign(ė)|ė|^γ,
/// ë = −sign(ė)|ė|^(2−γ)/(λγ) − k sw(S).
///
/// With a boundary layer (Φ > 0) the law is made continuous at both of its rough points:
/// sign(S) becomes sat(S/Φ), and |ė|^(2−γ), whose slope is infinite at ė = 0, becomes
/// linear for |ė| < ε, where ε is the rate at which the term's gain reaches half the
/// sampling rate (ε^(1−γ)/(λγ) = 1/(2 dt)). Below that band a sampled loop cannot follow
/// the term and it only chatters; above it the law is the paper's.
///
/// γ = P/Q: fixed at compile time when P, Q > 0, which the gains must then carry (the
/// shipped γ have such a law, see make_controller, and its powers are a few
/// multiplications with no branch); P = Q = 0 takes γ from the gains at run time. Both
/// compute the same numbers in the same order.
template <int P = 0, int Q = 0>
class NtsmcLaw {
 public:
  /// `rate_gain_limit` (1/s per channel) caps the slope of the equivalent term further
  /// where something slower than the sampling limits the loop (see make_controller).
  explicit NtsmcLaw(const SlidingModeGains& g,
                    const ChannelVector& rate_gain_limit = ChannelVector::Constant(std::numeric_limits<double>::infinity()));
  /// The error acceleration channel `channel` asks for; its sliding variable goes to `s`.
  double accel(int channel, double e, double de, double dt, double& s);
  /// The sliding variable S of a channel, in units of its error.
  double surface(int channel, double e, double de) const;
  void reset() {}

 private:
  int p() const { return P > 0 ? P : p_; }
  int q() const { return Q > 0 ? Q : q_; }
  /// The bands for a new step size, out of the per-step path.
  void set_step(double dt);

  OddRoot root_;  ///< |ė|^(1/q), the one root the law needs
  ChannelVector k_, lambda_, inv_lambda_gamma_;
  int p_, q_;
  double gamma_;
  Switching switching_;
  bool regularise_;
  double cached_dt_ = -1;
  ChannelVector band_ = ChannelVector::Zero();       ///< ε per channel
  ChannelVector band_slope_ = ChannelVector::Zero(); ///< ε^(1−γ)/(λγ), the slope inside it
  ChannelVector rate_gain_limit_;
};

/// Classical sliding mode: S = ė + c e, ë = −c ė − k sw(S).
class SmcLaw {
 public:
  explicit SmcLaw(const SlidingModeGains& g);
  double accel(int channel, double e, double de, double dt, double& s) const;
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
  /// `s` is set to 0: PID has no sliding variable.
  double accel(int channel, double e, double de, double dt, double& s);
  void reset() { integral_.setZero(); }

 private:
  PidGains g_;
  ChannelVector integral_ = ChannelVector::Zero();
};

/// OddRoot(q)(a), for one-off use.
double root_nonnegative(double a, int q);
double cbrt_nonnegative(double a);  ///< root_nonnegative(a, 3)

}  // namespace sunfleet::flight
