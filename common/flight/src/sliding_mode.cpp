// NTSMC (the paper's equations (6)–(9), corrected) and classical SMC as channel laws of
// the shared cascade. DERIVATION.md derives both.

#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

#include "cascade.hpp"
#include "sunfleet/flight/channel_laws.hpp"

namespace sunfleet::flight {
namespace {

double sign(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }

}  // namespace

namespace {

std::unique_ptr<const OddRoot::Table> build_table(int q) {
  auto table = std::make_unique<OddRoot::Table>();
  // Each quartic interpolates m^(1/q) at the five Chebyshev nodes of its piece, solved in
  // long double: within a few times its minimax error, |f⁽⁵⁾| w⁵/(2⁴ 5!) ≈ 5e-17 for the
  // half-width w = 1/512, a quarter of an ulp.
  constexpr long double half_width = 0.5L / OddRoot::kPieces;
  const long double inv_q = 1.0L / q;
  for (int j = 0; j < OddRoot::kPieces; ++j) {
    const long double centre = 1.0L + (j + 0.5L) / OddRoot::kPieces;
    Eigen::Matrix<long double, 5, 5> v;
    Eigen::Matrix<long double, 5, 1> f;
    for (int i = 0; i < 5; ++i) {
      const long double t = half_width * std::cos((2 * i + 1) * std::numbers::pi_v<long double> / 10.0L);
      for (int k = 0; k < 5; ++k) v(i, k) = std::pow(t, k);
      f[i] = std::pow(centre + t, inv_q);
    }
    const Eigen::Matrix<long double, 5, 1> c = v.partialPivLu().solve(f);
    OddRoot::Piece& piece = table->pieces[static_cast<std::size_t>(j)];
    piece.centre = static_cast<double>(centre);
    for (int k = 0; k < 5; ++k) piece.c[static_cast<std::size_t>(k)] = static_cast<double>(c[k]);
  }
  for (std::size_t e = 0; e < table->exponent_scale.size(); ++e)
    table->exponent_scale[e] = static_cast<double>(std::exp2((static_cast<long double>(e) - 1023.0L) * inv_q));
  return table;
}

/// The table of each q, built once per process: building one costs about a millisecond, and
/// the tuner makes a controller for every evaluation.
const OddRoot::Table& table_for(int q) {
  static std::mutex mutex;
  static std::map<int, std::unique_ptr<const OddRoot::Table>> tables;
  const std::lock_guard lock(mutex);
  auto& table = tables[q];
  if (!table) table = build_table(q);
  return *table;
}

}  // namespace

OddRoot::OddRoot(int q) : q_(q), inv_q_(1.0 / q), table_(&table_for(q)) {}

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
  return e + lambda_[i] * sign(de) * ipow(root_(std::abs(de)), p());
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
  const double r = root_(a);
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
