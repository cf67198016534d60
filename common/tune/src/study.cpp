#include "sunfleet/tune/study.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>

namespace sunfleet::tune {
namespace {

using flight::ControllerConfig;
using flight::Metrics;
using flight::Scenario;

/// Uniform doubles in [lo, hi) from the top 53 bits of a 64-bit Mersenne twister:
/// std::uniform_real_distribution may differ between standard libraries.
class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : rng_(seed) {}
  double operator()(double lo, double hi) { return lo + (hi - lo) * static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
  std::uint64_t bits() { return rng_(); }

 private:
  std::mt19937_64 rng_;
};

double phi_of(const ControllerConfig& c) {
  if (c.type == flight::ControllerType::pid || !(c.sliding.boundary_layer > 0))
    throw std::invalid_argument("the boundary-layer study needs a sliding-mode controller with a boundary layer > 0");
  return c.sliding.boundary_layer;
}

}  // namespace

void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& job) {
  const int count = std::max(1, std::min<int>(threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency()),
                                              static_cast<int>(std::max<std::size_t>(n, 1))));
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const auto work = [&] {
    for (std::size_t i = next.fetch_add(1); i < n; i = next.fetch_add(1)) {
      try {
        job(i);
      } catch (...) {
        std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  {
    std::vector<std::jthread> workers;
    for (int t = 1; t < count; ++t) workers.emplace_back(work);
    work();
  }
  if (failure) std::rethrow_exception(failure);
}

LayerOccupancy layer_occupancy(const ControllerConfig& c, const flight::Params& nominal, const Scenario& s) {
  const double phi = phi_of(c);
  const auto controller = flight::make_controller(c, nominal);
  LayerOccupancy out;
  long steps = 0;
  double inside_p = 0, inside_a = 0;
  out.metrics = flight::simulate(nominal, *controller, s, [&](const flight::Sample& k) {
    const auto ratio = k.command.surface.cwiseAbs() / phi;
    inside_p += static_cast<double>((ratio.head<3>().array() < 1.0).count());
    inside_a += static_cast<double>((ratio.tail<3>().array() < 1.0).count());
    out.max_ratio = std::max(out.max_ratio, ratio.maxCoeff());
    ++steps;
  });
  const double n = static_cast<double>(std::max<long>(steps, 1));
  out.inside_position = inside_p / (3 * n);
  out.inside_attitude = inside_a / (3 * n);
  out.inside = (inside_p + inside_a) / (6 * n);
  return out;
}

std::vector<Reaching> reaching(const ControllerConfig& c, const flight::Params& nominal, const Scenario& s,
                               const std::vector<double>& bands) {
  constexpr int channels[] = {0, 1, 2, 5};  // x, y, z, ψ
  constexpr int state_index[] = {flight::idx::x, flight::idx::y, flight::idx::z, flight::idx::psi};
  if (bands.size() != 4) throw std::invalid_argument("reaching: needs 4 settling bands (x, y, z, psi)");
  const double phi = c.type == flight::ControllerType::pid ? 0.0 : c.sliding.boundary_layer;
  const auto controller = flight::make_controller(c, nominal);
  std::vector<Reaching> out(4);
  std::vector<double> threshold(4, -1.0);
  std::vector<double> last_outside(4, 0.0);
  std::vector<bool> ever_inside(4, false);
  flight::simulate(nominal, *controller, s, [&](const flight::Sample& k) {
    for (int j = 0; j < 4; ++j) {
      const double sj = std::abs(k.command.surface[channels[j]]);
      if (threshold[static_cast<std::size_t>(j)] < 0)
        threshold[static_cast<std::size_t>(j)] = std::max(phi, 1e-3 * sj);
      if (out[static_cast<std::size_t>(j)].reach < 0 && sj <= threshold[static_cast<std::size_t>(j)])
        out[static_cast<std::size_t>(j)].reach = k.t;
      const double ref = j < 3 ? k.r.position[j] : k.r.yaw;
      const double e = k.x[state_index[j]] - ref;
      if (std::abs(e) > bands[static_cast<std::size_t>(j)]) {
        last_outside[static_cast<std::size_t>(j)] = k.t;
        ever_inside[static_cast<std::size_t>(j)] = false;
      } else {
        ever_inside[static_cast<std::size_t>(j)] = true;
      }
    }
  });
  for (std::size_t j = 0; j < 4; ++j) out[j].settle = ever_inside[j] ? last_outside[j] : -1.0;
  return out;
}

std::vector<PhiPoint> phi_sweep(const ControllerConfig& c, const flight::Params& nominal, const Scenario& s,
                                const std::vector<double>& phis, int threads) {
  std::vector<PhiPoint> out(phis.size());
  parallel_for(phis.size(), threads, [&](std::size_t i) {
    ControllerConfig ci = c;
    ci.sliding.boundary_layer = phis[i];
    out[i].phi = phis[i];
    if (phis[i] > 0) {
      out[i].run = layer_occupancy(ci, nominal, s);
    } else {
      const auto controller = flight::make_controller(ci, nominal);
      out[i].run.metrics = flight::simulate(nominal, *controller, s);
    }
  });
  return out;
}

std::vector<Draw> monte_carlo_draws(const MonteCarloConfig& c) {
  if (c.draws < 1) throw std::invalid_argument("Monte-Carlo: draws must be >= 1");
  Uniform u(c.seed);
  std::vector<Draw> out;
  out.reserve(static_cast<std::size_t>(c.draws));
  for (int d = 0; d < c.draws; ++d) {
    Draw draw;
    const double speed = u(0.0, c.max_wind), heading = u(0.0, 2.0 * M_PI);
    draw.wind.mean = Eigen::Vector3d(speed * std::cos(heading), speed * std::sin(heading), 0.0);
    draw.wind.gust_sigma = u(0.0, c.max_gust);
    draw.wind.gust_time_constant = u(1.0, 4.0);
    draw.wind.seed = u.bits();
    draw.mismatch.mass_scale = u(c.mass_lo, c.mass_hi);
    draw.mismatch.inertia_scale = u(c.inertia_lo, c.inertia_hi);
    // Drawn whether used or not, so the wind and mismatch of draw d are the same with
    // and without realism.
    const double tau = u(c.motor_lo, c.motor_hi);
    const double pos = u(0.005, c.position_sigma_hi);
    const double att = u(0.05 * M_PI / 180, c.attitude_sigma_hi);
    const double latency = u(0.0, c.latency_hi);
    const std::uint64_t noise_seed = u.bits();
    if (c.realism) {
      draw.realism = flight::default_realism();
      draw.realism.motor_time_constant = tau;
      draw.realism.sensors.position_sigma = pos;
      draw.realism.sensors.velocity_sigma = 2.0 * pos;
      draw.realism.sensors.attitude_sigma = att;
      draw.realism.sensors.rate_sigma = 5.0 * att;
      draw.realism.sensors.latency = latency;
      draw.realism.sensors.seed = noise_seed;
    }
    out.push_back(draw);
  }
  return out;
}

std::vector<std::vector<Metrics>> monte_carlo(const std::vector<Candidate>& candidates, const flight::Params& nominal,
                                              const Scenario& base, const std::vector<Draw>& draws, int threads,
                                              const StudyProgress& progress) {
  std::vector<std::vector<Metrics>> out(candidates.size(), std::vector<Metrics>(draws.size()));
  const std::size_t total = candidates.size() * draws.size();
  std::atomic<std::size_t> done{0};
  parallel_for(total, threads, [&](std::size_t job) {
    const std::size_t i = job / draws.size(), d = job % draws.size();
    Scenario s = base;
    s.wind = draws[d].wind;
    s.mismatch = draws[d].mismatch;
    s.realism = draws[d].realism;
    const auto controller = flight::make_controller(candidates[i].config, nominal);
    out[i][d] = flight::simulate(nominal, *controller, s);
    if (progress) progress(done.fetch_add(1) + 1, total);
  });
  return out;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(pos);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  if (std::isinf(v[hi])) return pos == static_cast<double>(lo) ? v[lo] : v[hi];
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

MonteCarloSummary summarise(const std::vector<Metrics>& runs) {
  MonteCarloSummary s;
  std::vector<double> rms, je, ju, chatter;
  double within = 0, diverged = 0;
  for (const Metrics& m : runs) {
    // A run that diverged has no finite error to rank: it sorts above every run that flew.
    rms.push_back(m.diverged ? std::numeric_limits<double>::infinity() : m.rms_position_error);
    diverged += m.diverged;
    within += !m.diverged && m.rms_position_error <= 0.05;
    if (m.diverged) continue;
    je.push_back(m.je);
    ju.push_back(m.ju);
    chatter.push_back(m.chattering);
  }
  const double n = static_cast<double>(std::max<std::size_t>(runs.size(), 1));
  s.median_rms = quantile(rms, 0.5);
  s.p95_rms = quantile(rms, 0.95);
  s.within_5cm = within / n;
  s.diverged = diverged / n;
  s.median_je = quantile(je, 0.5);
  s.median_ju = quantile(ju, 0.5);
  s.median_chattering = quantile(chatter, 0.5);
  return s;
}

}  // namespace sunfleet::tune
