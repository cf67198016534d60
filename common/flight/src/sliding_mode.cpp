// NTSMC (the paper's equations (6)–(9), corrected) and classical SMC as channel laws of
// the shared cascade. DERIVATION.md derives both.

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/LU>

#include "cascade.hpp"
#include "sunfleet/flight/channel_laws.hpp"

namespace sunfleet::flight {
namespace {

/// b^n for the small exponents γ = p/q brings (n ≤ 2q). A switch rather than a loop: n
/// is fixed for a controller, so the branch is always predicted and each case is a
/// couple of multiplications.
double ipow(double b, int n) {
  const double b2 = b * b;
  switch (n) {
    case 0: return 1.0;
    case 1: return b;
    case 2: return b2;
    case 3: return b2 * b;
    case 4: return b2 * b2;
    case 5: return b2 * b2 * b;
    case 6: return b2 * b2 * b2;
    case 7: return b2 * b2 * b2 * b;
    default: {
      double r = b2 * b2 * b2 * b2;
      for (int i = 8; i < n; ++i) r *= b;
      return r;
    }
  }
}

double sign(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }

}  // namespace

OddRoot::OddRoot(int q) : q_(q), inv_q_(1.0 / q), q_minus_1_(q - 1), q_plus_1_(q + 1) {
  // Each quadratic interpolates m^(1/q) at the three Chebyshev nodes of its piece, which
  // keeps the error within a few times its minimax value: |f'''| w³/24 ≤ 6e-8 for the
  // half-width w = 1/64, so that the one Halley step lands below 1e-21.
  constexpr double half_width = 0.5 / kPieces;
  for (int j = 0; j < kPieces; ++j) {
    const double centre = 1.0 + (j + 0.5) / kPieces;
    Eigen::Matrix3d v;
    Eigen::Vector3d f;
    for (int i = 0; i < 3; ++i) {
      const double t = half_width * std::cos((2 * i + 1) * M_PI / 6.0);
      v.row(i) << 1.0, t, t * t;
      f[i] = std::pow(centre + t, inv_q_);
    }
    const Eigen::Vector3d c = v.partialPivLu().solve(f);
    pieces_[static_cast<std::size_t>(j)] = {centre, c[0], c[1], c[2]};
  }
  // By repeated multiplication rather than 2048 exp2 calls: the thousand roundings leave
  // the guess within 1e-13, which the Halley step does not notice.
  exponent_scale_.assign(2048, 1.0);
  const double step = std::exp2(inv_q_), inv_step = std::exp2(-inv_q_);
  for (std::size_t e = 1024; e < exponent_scale_.size(); ++e) exponent_scale_[e] = exponent_scale_[e - 1] * step;
  for (std::size_t e = 1023; e-- > 0;) exponent_scale_[e] = exponent_scale_[e + 1] * inv_step;
}

double OddRoot::operator()(double a) const {
  // Zero, subnormals, infinity and NaN all fail the one test of the common case; the
  // exponent split needs a normal number, so those go to libm.
  if (!(a >= std::numeric_limits<double>::min() && a <= std::numeric_limits<double>::max()))
    return a == 0.0 ? 0.0 : std::pow(a, inv_q_);
  constexpr std::uint64_t mantissa_bits = 0x000FFFFFFFFFFFFFull;
  constexpr std::uint64_t one = 0x3FF0000000000000ull;  // the bits of 1.0
  constexpr int piece_shift = 52 - std::countr_zero(static_cast<unsigned>(kPieces));
  const auto bits = std::bit_cast<std::uint64_t>(a);
  const Piece& c = pieces_[(bits >> piece_shift) & (kPieces - 1)];
  const double t = std::bit_cast<double>((bits & mantissa_bits) | one) - c.centre;
  double y = (c.c0 + t * (c.c1 + t * c.c2)) * exponent_scale_[bits >> 52];
  const double yq = ipow(y, q_);
  y *= (q_minus_1_ * yq + q_plus_1_ * a) / (q_plus_1_ * yq + q_minus_1_ * a);
  return y;
}

double root_nonnegative(double a, int q) { return OddRoot(q)(a); }

double cbrt_nonnegative(double a) { return root_nonnegative(a, 3); }

NtsmcLaw::NtsmcLaw(const SlidingModeGains& g, const ChannelVector& rate_gain_limit)
    : root_(g.q), k_(g.k), lambda_(g.lambda), p_(g.p), q_(g.q), two_q_minus_p_(2 * g.q - g.p),
      gamma_(static_cast<double>(g.p) / g.q), switching_(Switching::from_boundary_layer(g.boundary_layer)),
      regularise_(g.boundary_layer > 0), rate_gain_limit_(rate_gain_limit) {
  inv_lambda_gamma_ = (lambda_ * gamma_).cwiseInverse();
}

double NtsmcLaw::surface(int i, double e, double de) const {
  return e + lambda_[i] * sign(de) * ipow(root_(std::abs(de)), p_);
}

double NtsmcLaw::accel(int i, double e, double de, double dt, double& s) {
  if (dt != cached_dt_) {
    if (regularise_) {
      for (int c = 0; c < kChannels; ++c) {
        const double slope = std::min(1.0 / (2.0 * dt), rate_gain_limit_[c]);
        band_[c] = std::pow(inv_lambda_gamma_[c] / slope, 1.0 / (gamma_ - 1.0));
        band_slope_[c] = std::pow(band_[c], 1.0 - gamma_) * inv_lambda_gamma_[c];
      }
    }
    cached_dt_ = dt;
  }
  // |ė|^(1/q) once, then integer powers: |ė|^γ = r^p and |ė|^(2−γ) = r^(2q−p). The sign of
  // ė goes on by copysign, exact like a multiplication by ±1, and at ė = 0 the powers are 0.
  const double a = std::abs(de);
  const double r = root_(a);
  s = e + std::copysign(lambda_[i] * ipow(r, p_), de);
  const double equivalent =
      a < band_[i] ? de * band_slope_[i] : std::copysign(ipow(r, two_q_minus_p_) * inv_lambda_gamma_[i], de);
  return -equivalent - k_[i] * switching_(s);
}

SmcLaw::SmcLaw(const SlidingModeGains& g)
    : k_(g.k), c_(g.lambda), switching_(Switching::from_boundary_layer(g.boundary_layer)) {}

double SmcLaw::accel(int i, double e, double de, double /*dt*/, double& s) const {
  s = de + c_[i] * e;
  return -c_[i] * de - k_[i] * switching_(s);
}

namespace detail {

std::unique_ptr<Controller> make_sliding_mode(const ControllerConfig& c, const Params& nominal) {
  if (c.type == ControllerType::ntsmc) {
    // x and y act through the attitude loop, whose references pass the command filter: a
    // damping slope above half its bandwidth excites a limit cycle there (DERIVATION.md).
    ChannelVector limit = ChannelVector::Constant(std::numeric_limits<double>::infinity());
    limit[0] = limit[1] = 0.5 * c.attitude_reference.natural_frequency;
    return std::make_unique<Cascade<NtsmcLaw>>("ntsmc", NtsmcLaw(c.sliding, limit), c, nominal);
  }
  return std::make_unique<Cascade<SmcLaw>>("smc", SmcLaw(c.sliding), c, nominal);
}

}  // namespace detail
}  // namespace sunfleet::flight
