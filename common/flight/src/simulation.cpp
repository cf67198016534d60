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

ClosedLoop::ClosedLoop(const Params& nominal, Controller& controller, const Mismatch& mismatch,
                       const std::optional<WindConfig>& wind)
    : plant_(apply(nominal, mismatch)), controller_(controller) {
  if (wind) wind_.emplace(*wind);
}

void ClosedLoop::reset(const State& x) {
  x_ = x;
  omega_ = hover_rotor_speeds(plant_.params());
  controller_.reset();
  if (wind_) wind_->reset();
}

Sample ClosedLoop::step(double t, const Reference& r, double dt) {
  r_ = r;
  c_ = controller_.update(x_, r_, gyro_speed(omega_), dt);
  omega_ = plant_.mixer().rotor_speeds(c_.u);
  x_prev_ = x_;
  x_ = plant_.step(x_, omega_, dt, wind_ ? wind_->advance(dt) : Air{});
  return Sample{t, x_prev_, r_, c_, omega_};
}

Metrics simulate(const Params& nominal, Controller& controller, const Scenario& s, const Observer& observer) {
  if (!s.trajectory) throw std::invalid_argument("scenario \"" + s.name + "\" has no trajectory");
  if (!(s.dt > 0) || !(s.duration > 0))
    throw std::invalid_argument("scenario \"" + s.name + "\": dt and duration must be positive");
  ClosedLoop loop(nominal, controller, s.mismatch, s.wind);
  MetricsAccumulator metrics(loop.plant());
  loop.reset(start_state(s.trajectory->at(0.0), s.initial_offset));
  const auto steps = static_cast<long>(std::llround(s.duration / s.dt));
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * s.dt;
    const Sample smp = loop.step(t, s.trajectory->at(t), s.dt);
    metrics.add(t, s.dt, smp.x, smp.r, smp.command, smp.omega);
    if (observer) observer(smp);
    const State& x = loop.state();
    const Eigen::Vector3d p(x[idx::x], x[idx::y], x[idx::z]);
    if (!x.allFinite() || (p - smp.r.position).norm() > kDivergedPositionError ||
        std::abs(x[idx::phi]) > kDivergedTilt || std::abs(x[idx::theta]) > kDivergedTilt) {
      metrics.mark_diverged();
      break;
    }
  }
  return metrics.finish();
}

const std::vector<std::string>& scenario_names() {
  static const std::vector<std::string> names{"sweep", "offset", "helix", "robust"};
  return names;
}

Scenario make_scenario(const std::string& name) {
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
  if (name == "offset") {
    // Starting on the reference only rewards switching gains of zero: an offset in
    // every channel makes each gain decide how the error is brought back.
    s.initial_offset[idx::x] = 0.5;
    s.initial_offset[idx::y] = -0.5;
    s.initial_offset[idx::z] = -0.5;
    s.initial_offset[idx::psi] = 0.3;
    return s;
  }
  if (name == "robust") {
    WindConfig w;
    w.mean = Eigen::Vector3d(4.0, 3.0, 0.0);  // 5 m/s, across the sweep lines
    w.gust_sigma = 1.0;
    w.gust_time_constant = 2.0;
    w.seed = 7;
    s.wind = w;
    s.mismatch = Mismatch{1.2, 1.2};
    return s;
  }
  std::string list;
  for (const auto& n : scenario_names()) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown scenario \"" + name + "\" (expected one of: " + list + ")");
}

}  // namespace sunfleet::flight
