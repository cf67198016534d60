// NTSMC (the paper's equations (6)–(9), corrected) and classical SMC as channel laws of
// the shared cascade. DERIVATION.md derives both.

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

#include "cascade.hpp"
#include "sunfleet/flight/channel_laws.hpp"

namespace sunfleet::flight {
namespace {

double sign(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }

}  // namespace

OddRoot::OddRoot(int q) : q_(q), inv_q_(1.0 / q) {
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

double root_nonnegative(double a, int q) { return OddRoot(q)(a); }

double cbrt_nonnegative(double a) { return root_nonnegative(a, 3); }

template <int P, int Q>
NtsmcLaw<P, Q>::NtsmcLaw(const SlidingModeGains& g, const ChannelVector& rate_gain_limit)
    : root_(g.q), k_(g.k), lambda_(g.lambda), p_(g.p), q_(g.q), gamma_(static_cast<double>(g.p) / g.q),
      switching_(Switching::from_boundary_layer(g.boundary_layer)), regularise_(g.boundary_layer > 0),
      rate_gain_limit_(rate_gain_limit) {
  if ((P > 0 && P != g.p) || (Q > 0 && Q != g.q))
    throw std::invalid_argument("NtsmcLaw<" + std::to_string(P) + ", " + std::to_string(Q) + "> given gamma = " +
                                std::to_string(g.p) + "/" + std::to_string(g.q));
  inv_lambda_gamma_ = (lambda_ * gamma_).cwiseInverse();
}

template <int P, int Q>
double NtsmcLaw<P, Q>::surface(int i, double e, double de) const {
  return e + lambda_[i] * sign(de) * ipow(root_.of(std::abs(de), q()), p());
}

template <int P, int Q>
void NtsmcLaw<P, Q>::set_step(double dt) {
  if (regularise_) {
    for (int c = 0; c < kChannels; ++c) {
      const double slope = std::min(1.0 / (2.0 * dt), rate_gain_limit_[c]);
      band_[c] = std::pow(inv_lambda_gamma_[c] / slope, 1.0 / (gamma_ - 1.0));
      band_slope_[c] = std::pow(band_[c], 1.0 - gamma_) * inv_lambda_gamma_[c];
    }
  }
  cached_dt_ = dt;
}

template <int P, int Q>
double NtsmcLaw<P, Q>::accel(int i, double e, double de, double dt, double& s) {
  if (dt != cached_dt_) [[unlikely]]
    set_step(dt);
  // |ė|^(1/q) once, then integer powers: |ė|^γ = r^p and |ė|^(2−γ) = r^(2q−p). The sign of
  // ė goes on by copysign, exact like a multiplication by ±1, and at ė = 0 the powers are 0.
  const double a = std::abs(de);
  const double r = root_.of(a, q());
  s = e + std::copysign(lambda_[i] * ipow(r, p()), de);
  const double equivalent =
      a < band_[i] ? de * band_slope_[i] : std::copysign(ipow(r, 2 * q() - p()) * inv_lambda_gamma_[i], de);
  return -equivalent - k_[i] * switching_(s);
}

// The γ of the paper (5/3) and of the shipped gains (7/5) at compile time; any other at run time.
template class NtsmcLaw<>;
template class NtsmcLaw<5, 3>;
template class NtsmcLaw<7, 5>;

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
    const auto make = [&]<int P, int Q>() -> std::unique_ptr<Controller> {
      return std::make_unique<Cascade<NtsmcLaw<P, Q>>>("ntsmc", NtsmcLaw<P, Q>(c.sliding, limit), c, nominal);
    };
    const int p = c.sliding.p, q = c.sliding.q;
    if (p == 5 && q == 3) return make.operator()<5, 3>();
    if (p == 7 && q == 5) return make.operator()<7, 5>();
    return make.operator()<0, 0>();
  }
  return std::make_unique<Cascade<SmcLaw>>("smc", SmcLaw(c.sliding), c, nominal);
}

}  // namespace detail
}  // namespace sunfleet::flight
