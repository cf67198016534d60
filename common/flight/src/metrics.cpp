#include "sunfleet/flight/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sunfleet/flight/trajectory.hpp"

namespace sunfleet::flight {

MetricsAccumulator::MetricsAccumulator(const Params& p, double settle_threshold)
    : mixer_(p), mg_(p.mass * p.gravity), drag_factor_(p.drag_factor), threshold_(settle_threshold) {
  if (!std::isfinite(settle_threshold) || settle_threshold <= 0.0) {
    throw std::invalid_argument(
        "MetricsAccumulator: settle_threshold must be a positive number, got " +
        std::to_string(settle_threshold));
  }
}

void MetricsAccumulator::add(double t, double dt, const State& x, const Reference& r,
                             const Command& c, const RotorSpeeds& achieved) {
  add(t, dt, x, r, c, achieved, mixer_.inputs(achieved));
}

void MetricsAccumulator::add(double t, double dt, const State& x, const Reference& r,
                             const Command& c, const RotorSpeeds& achieved, const Inputs& achieved_inputs) {
  const Eigen::Matrix<double, kChannels, 1> e = tracking_error(x, r, c);
  const double e2 = e.squaredNorm();
  const double u2 = input_square(c, achieved_inputs);
  // Squared, so the step needs no square root: the largest error is the root of the largest
  // square, taken in finish().
  const double sq_position_error = e.head<3>().squaredNorm();
  const bool over = sq_position_error >= threshold_ * threshold_;

  m_.je += e2 * dt;
  m_.ju += u2 * dt;
  m_.j1 += t * e2;
  m_.j2 += u2;
  sq_position_error_ += sq_position_error * dt;
  max_sq_position_error_ = std::max(max_sq_position_error_, sq_position_error);
  // The sample stands for [t, t + dt): an error over the threshold here is over until t + dt.
  last_unsettled_ = over ? t + dt : last_unsettled_;
  m_.settled = !over;
  m_.energy += drag_factor_ * achieved.array().cube().sum() * dt;
  m_.chattering += static_cast<double>(have_last_) * (c.u - last_u_).cwiseAbs().sum();
  last_u_ = c.u;
  have_last_ = true;
  m_.duration += dt;
  ++samples_;
}

Metrics MetricsAccumulator::finish() const {
  Metrics m = m_;
  // An empty run reports zeros rather than dividing by zero.
  const double k = static_cast<double>(std::max<std::size_t>(samples_, 1));
  const double per_second = m.duration > 0.0 ? 1.0 / m.duration : 0.0;
  m.j1 /= k;
  m.j2 /= k;
  m.rms_position_error = std::sqrt(sq_position_error_ * per_second);
  m.max_position_error = std::sqrt(max_sq_position_error_);
  m.settling_time = last_unsettled_;
  m.chattering *= per_second;
  m.ju_floor = mg_ * mg_ * m.duration;
  m.j2_floor = mg_ * mg_;
  m.diverged = diverged_;
  return m;
}

}  // namespace sunfleet::flight
