// NTSMC (the paper's equations (6)–(9), corrected) and classical SMC as channel laws of
// the shared cascade. DERIVATION.md derives both.

#include <bit>
#include <cmath>
#include <cstdint>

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

OddRoot::OddRoot(int q) : q_(q), inv_q_(1.0 / q) {
  // The cubic through m^(1/q) at the four Chebyshev nodes of [1, 2], which keeps the
  // interpolation error within a few times its minimax value.
  Eigen::Matrix4d v;
  Eigen::Vector4d f;
  for (int i = 0; i < 4; ++i) {
    const double t = 0.5 * std::cos((2 * i + 1) * M_PI / 8.0);
    for (int j = 0; j < 4; ++j) v(i, j) = std::pow(t, j);
    f[i] = std::pow(1.5 + t, inv_q_);
  }
  const Eigen::Vector4d c = v.partialPivLu().solve(f);
  for (int j = 0; j < 4; ++j) cubic_[static_cast<std::size_t>(j)] = c[j];
  for (int r = 0; r < q; ++r) scale_.push_back(std::exp2(r * inv_q_));
}

double OddRoot::operator()(double a) const {
  if (a == 0.0) return 0.0;
  // The exponent split needs a normal number; the rare others go to libm.
  if (!std::isnormal(a)) return std::pow(a, inv_q_);
  constexpr std::uint64_t mantissa_bits = 0x000FFFFFFFFFFFFFull;
  constexpr std::uint64_t one = 0x3FF0000000000000ull;  // the bits of 1.0
  const auto bits = std::bit_cast<std::uint64_t>(a);
  const int exponent = static_cast<int>(bits >> 52) - 1023;
  const double t = std::bit_cast<double>((bits & mantissa_bits) | one) - 1.5;
  // E = kq + r with 0 ≤ r < q. Shifted positive so that truncation is floor (std::floor is
  // a libm call on baseline x86-64); the ½ keeps it off the exact multiples of 1/q.
  constexpr int shift = 2048;
  const int k = static_cast<int>((exponent + shift * q_ + 0.5) * inv_q_) - shift;
  const int r = exponent - k * q_;
  const double two_k = std::bit_cast<double>(static_cast<std::uint64_t>(k + 1023) << 52);
  double y = ((cubic_[3] * t + cubic_[2]) * t + cubic_[1]) * t + cubic_[0];
  y *= scale_[static_cast<std::size_t>(r)] * two_k;
  const double qm1 = q_ - 1, qp1 = q_ + 1;
  for (int i = 0; i < 2; ++i) {
    const double yq = ipow(y, q_);
    y *= (qm1 * yq + qp1 * a) / (qp1 * yq + qm1 * a);
  }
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
  if (regularise_ && dt != cached_dt_) {
    for (int c = 0; c < kChannels; ++c) {
      const double slope = std::min(1.0 / (2.0 * dt), rate_gain_limit_[c]);
      band_[c] = std::pow(inv_lambda_gamma_[c] / slope, 1.0 / (gamma_ - 1.0));
      band_slope_[c] = std::pow(band_[c], 1.0 - gamma_) * inv_lambda_gamma_[c];
    }
    cached_dt_ = dt;
  }
  // |ė|^(1/q) once, then integer powers: |ė|^γ = r^p and |ė|^(2−γ) = r^(2q−p).
  const double a = std::abs(de);
  const double r = root_(a);
  const double sgn = sign(de);
  s = e + lambda_[i] * sgn * ipow(r, p_);
  const double equivalent =
      a < band_[i] ? de * band_slope_[i] : sgn * ipow(r, two_q_minus_p_) * inv_lambda_gamma_[i];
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
