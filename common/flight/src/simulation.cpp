#include "sunfleet/flight/simulation.hpp"

#include <cmath>
#include <stdexcept>

#include "sunfleet/flight/model.hpp"

namespace sunfleet::flight {
namespace {

constexpr double kDivergedPositionError = 20.0;  // m
constexpr double kDivergedTilt = 80.0 * M_PI / 180.0;

State start_state(const Reference& r0, const State& offset) {
  State x = State::Zero();
  x[idx::x] = r0.position.x();
  x[idx::y] = r0.position.y();
  x[idx::z] = r0.position.z();
  x[idx::vx] = r0.velocity.x();
  x[idx::vy] = r0.velocity.y();
  x[idx::vz] = r0.velocity.z();
  x[idx::psi] = r0.yaw;
  x[idx::dpsi] = r0.yaw_rate;
  return x + offset;
}

}  // namespace

Realism default_realism() {
  Realism r;
  r.motor_time_constant = 0.03;
  r.still_air_drag = 0.5 * WindConfig{}.air_density * WindConfig{}.drag_area;
  r.sensors.position_sigma = 0.01;
  r.sensors.velocity_sigma = 0.02;
  r.sensors.position_rate = 10.0;
  r.sensors.attitude_sigma = 0.1 * M_PI / 180.0;
  r.sensors.rate_sigma = 0.5 * M_PI / 180.0;
  r.sensors.latency = 0.005;
  return r;
}

ClosedLoop::ClosedLoop(const Params& nominal, Controller& controller, const Mismatch& mismatch,
                       const std::optional<WindConfig>& wind, const Realism& realism)
    : plant_(apply(nominal, mismatch)), controller_(controller), realism_(realism), sensor_errors_(realism.sensors.any()) {
  const auto& n = realism.sensors;
  for (const double v : {realism.motor_time_constant, realism.still_air_drag, n.position_sigma, n.velocity_sigma,
                         n.attitude_sigma, n.rate_sigma, n.latency})
    if (!(v >= 0.0) || !std::isfinite(v))
      throw std::invalid_argument("realism: motor time constant, drag, noise levels and latency must be finite and >= 0");
  if (!(n.position_rate > 0.0) || !std::isfinite(n.position_rate))
    throw std::invalid_argument("realism: sensors.position_rate must be a positive number of fixes per second");
  if (wind) wind_.emplace(*wind);
}

void ClosedLoop::reset(const State& x) {
  x_ = x;
  measured_ = x;
  omega_ = hover_rotor_speeds(plant_.params());
  controller_.reset();
  if (wind_) wind_->reset();
  rng_.seed(realism_.sensors.seed);
  normal_.reset();
  history_.clear();
  history_next_ = 0;
  steps_ = 0;
  next_fix_ = 0.0;
  fix_noise_.setZero();
  steps_since_anchor_ = 0;
}

const State& ClosedLoop::measure(const State& x, double dt) {
  const SensorNoise& n = realism_.sensors;
  // Latency: the controller sees the true state of `delay` steps ago (the oldest one
  // there is while the ring fills).
  if (dt != delay_dt_) {
    delay_ = static_cast<std::size_t>(std::llround(n.latency / dt));
    delay_dt_ = dt;
  }
  const std::size_t delay = delay_;
  if (history_.size() != delay + 1) {
    history_.assign(delay + 1, x);
    history_next_ = 0;
  }
  history_[history_next_] = x;
  history_next_ = (history_next_ + 1) % history_.size();
  measured_ = history_[history_next_];
  const double t = static_cast<double>(steps_++) * dt;
  if (t >= next_fix_) {
    for (int i = 0; i < 3; ++i) {
      fix_noise_[2 * i] = n.position_sigma * normal_(rng_);
      fix_noise_[2 * i + 1] = n.velocity_sigma * normal_(rng_);
    }
    next_fix_ += 1.0 / n.position_rate;
  }
  measured_.head<6>() += fix_noise_;
  for (int i = 0; i < 3; ++i) {
    measured_[idx::phi + 2 * i] += n.attitude_sigma * normal_(rng_);
    measured_[idx::dphi + 2 * i] += n.rate_sigma * normal_(rng_);
  }
  return measured_;
}

Sample ClosedLoop::step(double t, const Reference& r, double dt) {
  // The attitude's sines and cosines follow the state by angle addition from one step to
  // the next, re-anchored on libm every kTrigAnchor steps so rounding cannot drift.
  constexpr long kTrigAnchor = 256;
  if (steps_since_anchor_ == 0) trig_ = attitude_trig(x_);
  steps_since_anchor_ = (steps_since_anchor_ + 1) % kTrigAnchor;
  const AttitudeTrig& trig = trig_;
  const double omega_r = gyro_speed(omega_);
  if (sensor_errors_) {
    const State& seen = measure(x_, dt);
    c_ = controller_.update(seen, r, omega_r, dt);
  } else {
    measured_ = x_;
    // The controller and the model both need the attitude's sines and cosines of x_.
    c_ = controller_.update(x_, trig, r, omega_r, dt);
  }
  if (realism_.motor_time_constant > 0.0) {
    // The exact step of ω̇ = (ω_cmd − ω)/τ with the command held; the model holds the
    // reached speed over the step.
    if (dt != motor_dt_) {
      motor_gain_ = -std::expm1(-dt / realism_.motor_time_constant);
      motor_dt_ = dt;
    }
    omega_ += motor_gain_ * (plant_.mixer().rotor_speeds(c_.u) - omega_);
    achieved_ = plant_.mixer().inputs(omega_);
  } else {
    const Mixer::Realised realised = plant_.mixer().realise(c_.u);
    omega_ = realised.omega;
    achieved_ = realised.achieved;
  }
  Air air = wind_ ? wind_->advance(dt) : Air{};
  if (!wind_) air.drag_coefficient = realism_.still_air_drag;
  x_prev_ = x_;
  x_ = plant_.step(x_, trig, achieved_, gyro_speed(omega_), dt, air);
  trig_ = attitude_trig_after(trig_, x_prev_, x_);
  return Sample{t, x_prev_, r, c_, omega_, achieved_};
}

namespace {

void check_scenario(const Scenario& s) {
  if (!s.trajectory) throw std::invalid_argument("scenario \"" + s.name + "\" has no trajectory");
  if (!(s.dt > 0) || !(s.duration > 0))
    throw std::invalid_argument("scenario \"" + s.name + "\": dt and duration must be positive");
}

enum class End { flown, diverged, stopped };

/// Flies the scenario's steps, handing each sample and its index to `take`, which stops the
/// run by returning false. A run also stops when the state runs away (see simulate).
template <class Take>
End fly(ClosedLoop& loop, const Scenario& s, long steps, Take&& take) {
  loop.reset(start_state(s.trajectory->at(0.0), s.initial_offset));
  const auto* sampled = dynamic_cast<const SampledTrajectory*>(s.trajectory.get());
  if (sampled && sampled->step() != s.dt) sampled = nullptr;
  Reference computed;
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * s.dt;
    const Reference* tabulated = sampled ? sampled->at_step(k) : nullptr;
    const Reference& r = tabulated ? *tabulated : (computed = s.trajectory->at(t));
    const Sample smp = loop.step(t, r, s.dt);
    if (!take(smp, k)) return End::stopped;
    const State& x = loop.state();
    const Eigen::Vector3d p(x[idx::x], x[idx::y], x[idx::z]);
    // One sum instead of twelve tests: a NaN or an infinity anywhere makes it NaN or
    // infinite, and so does a state so large that it overflows, which has run away too.
    if (!std::isfinite(x.sum()) || (p - r.position).squaredNorm() > kDivergedPositionError * kDivergedPositionError ||
        std::abs(x[idx::phi]) > kDivergedTilt || std::abs(x[idx::theta]) > kDivergedTilt)
      return End::diverged;
  }
  return End::flown;
}

long step_count(const Scenario& s) { return static_cast<long>(std::llround(s.duration / s.dt)); }

}  // namespace

Metrics simulate(const Params& nominal, Controller& controller, const Scenario& s, const Observer& observer) {
  check_scenario(s);
  ClosedLoop loop(nominal, controller, s.mismatch, s.wind, s.realism);
  MetricsAccumulator metrics(loop.plant());
  const End end = fly(loop, s, step_count(s), [&](const Sample& smp, long) {
    metrics.add(smp.t, s.dt, smp.x, smp.r, smp.command, smp.omega, smp.achieved);
    if (observer) observer(smp);
    return true;
  });
  if (end == End::diverged) metrics.mark_diverged();
  return metrics.finish();
}

Metrics simulate_cost(const Params& nominal, Controller& controller, const Scenario& s, double alpha,
                      double abandon_at) {
  check_scenario(s);
  ClosedLoop loop(nominal, controller, s.mismatch, s.wind, s.realism);
  CostAccumulator cost;
  const long steps = step_count(s);
  // Often enough that an abandoned run stops within a few per cent of where it could have,
  // rarely enough that the test costs nothing.
  constexpr long kCheckEvery = 128;
  long samples = 0;
  const End end = fly(loop, s, steps, [&](const Sample& smp, long k) {
    cost.add(smp.t, s.dt, smp.x, smp.r, smp.command, smp.achieved);
    samples = k + 1;
    return k % kCheckEvery != kCheckEvery - 1 || cost.cost_so_far(alpha, steps) < abandon_at;
  });
  Metrics m;
  m.diverged = end == End::diverged;
  m.abandoned = end == End::stopped;
  // A run that stopped early is averaged over the steps it would have flown: the lower bound
  // of its J. A diverged one over those it flew, as simulate() does.
  cost.finish(m, m.abandoned ? steps : samples);
  return m;
}

const std::vector<std::string>& scenario_names() {
  static const std::vector<std::string> names{"sweep", "offset", "helix", "robust", "robust_ideal", "offset_realistic"};
  return names;
}

namespace {

Scenario named_scenario(const std::string& name) {
  Scenario s;
  s.name = name;
  if (name == "helix") {
    s.trajectory = std::make_shared<Helix>(Eigen::Vector3d(0, 0, 2), 2.0, 0.6, 0.1, 20.0);
    s.duration = 20.0;
    return s;
  }
  const auto sweep = inspection_sweep();
  s.trajectory = sweep;
  s.duration = sweep->duration();
  if (name == "sweep") return s;
  if (name == "offset" || name == "offset_realistic") {
    // Starting on the reference only rewards switching gains of zero: an offset in
    // every channel makes each gain decide how the error is brought back.
    s.initial_offset[idx::x] = 0.5;
    s.initial_offset[idx::y] = -0.5;
    s.initial_offset[idx::z] = -0.5;
    s.initial_offset[idx::psi] = 0.3;
    if (name == "offset_realistic") s.realism = default_realism();
    return s;
  }
  if (name == "robust" || name == "robust_ideal") {
    WindConfig w;
    w.mean = Eigen::Vector3d(4.0, 3.0, 0.0);  // 5 m/s, across the sweep lines
    w.gust_sigma = 1.0;
    w.gust_time_constant = 2.0;
    w.seed = 7;
    s.wind = w;
    s.mismatch = Mismatch{1.2, 1.2};
    if (name == "robust") s.realism = default_realism();
    return s;
  }
  std::string list;
  for (const auto& n : scenario_names()) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown scenario \"" + name + "\" (expected one of: " + list + ")");
}

}  // namespace

Scenario make_scenario(const std::string& name) {
  Scenario s = named_scenario(name);
  // Scenarios are flown many times over (tuning, Monte-Carlo) at their own step.
  s.trajectory = std::make_shared<SampledTrajectory>(s.trajectory, s.dt, s.duration);
  return s;
}

}  // namespace sunfleet::flight
