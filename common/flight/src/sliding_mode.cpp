// NTSMC (the paper's equations (6)–(9), corrected) and classical SMC as channel laws of
// the shared cascade. DERIVATION.md derives both.

#include <bit>
#include <cmath>
#include <cstdint>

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

// A bit guess (the exponent divided by q, within ~10 %) refined by Halley steps on
// y^q = a, each of which cubes the relative error. libm's cbrt and pow cost more than
// the rest of the NTSMC law together, and the law runs six times per step of the PSO
// protocol.
double root_nonnegative(double a, int q) {
  if (a == 0.0) return 0.0;
  // The bit guess needs a normal number; the rare others go to libm.
  if (!std::isnormal(a)) return std::pow(a, 1.0 / q);
  constexpr std::uint64_t one = 0x3FF0000000000000ull;  // the bits of 1.0
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(a);
  // Signed arithmetic on (bits − one) keeps numbers below 1 right.
  double y = std::bit_cast<double>(static_cast<std::uint64_t>(
      static_cast<std::int64_t>(one) + (static_cast<std::int64_t>(bits) - static_cast<std::int64_t>(one)) / q));
  const double qm1 = q - 1, qp1 = q + 1;
  for (int i = 0; i < 3; ++i) {
    const double yq = ipow(y, q);
    y *= (qm1 * yq + qp1 * a) / (qp1 * yq + qm1 * a);
  }
  return y;
}

double cbrt_nonnegative(double a) { return root_nonnegative(a, 3); }

NtsmcLaw::NtsmcLaw(const SlidingModeGains& g)
    : k_(g.k), lambda_(g.lambda), p_(g.p), q_(g.q), two_q_minus_p_(2 * g.q - g.p),
      gamma_(static_cast<double>(g.p) / g.q), switching_(Switching::from_boundary_layer(g.boundary_layer)),
      regularise_(g.boundary_layer > 0) {
  inv_lambda_gamma_ = (lambda_ * gamma_).cwiseInverse();
}

double NtsmcLaw::root(double a) const { return root_nonnegative(a, q_); }

double NtsmcLaw::surface(int i, double e, double de) const {
  return e + lambda_[i] * sign(de) * ipow(root(std::abs(de)), p_);
}

double NtsmcLaw::accel(int i, double e, double de, double dt) {
  if (regularise_ && dt != cached_dt_) {
    for (int c = 0; c < kChannels; ++c) {
      band_[c] = std::pow(2.0 * dt * inv_lambda_gamma_[c], 1.0 / (gamma_ - 1.0));
      band_slope_[c] = std::pow(band_[c], 1.0 - gamma_) * inv_lambda_gamma_[c];
    }
    cached_dt_ = dt;
  }
  // |ė|^(1/q) once, then integer powers: |ė|^γ = r^p and |ė|^(2−γ) = r^(2q−p).
  const double a = std::abs(de);
  const double r = root(a);
  const double sgn = sign(de);
  const double s = e + lambda_[i] * sgn * ipow(r, p_);
  const double equivalent =
      a < band_[i] ? de * band_slope_[i] : sgn * ipow(r, two_q_minus_p_) * inv_lambda_gamma_[i];
  return -equivalent - k_[i] * switching_(s);
}

SmcLaw::SmcLaw(const SlidingModeGains& g)
    : k_(g.k), c_(g.lambda), switching_(Switching::from_boundary_layer(g.boundary_layer)) {}

double SmcLaw::accel(int i, double e, double de, double /*dt*/) const {
  return -c_[i] * de - k_[i] * switching_(de + c_[i] * e);
}

namespace detail {

std::unique_ptr<Controller> make_sliding_mode(const ControllerConfig& c, const Params& nominal) {
  if (c.type == ControllerType::ntsmc)
    return std::make_unique<Cascade<NtsmcLaw>>("ntsmc", NtsmcLaw(c.sliding), c, nominal);
  return std::make_unique<Cascade<SmcLaw>>("smc", SmcLaw(c.sliding), c, nominal);
}

}  // namespace detail
}  // namespace sunfleet::flight
