#include "sunfleet/flight/reference_filter.hpp"

#include <unsupported/Eigen/MatrixFunctions>

namespace sunfleet::flight {

ReferenceFilter::ReferenceFilter(const ReferenceFilterConfig& c) : c_(c) {}

Filtered ReferenceFilter::update_rarely(double input, double dt) {
  if (!primed_) {
    primed_ = true;
    x_ = input;
    v_ = 0;
    last_input_ = input;
    last_rate_ = 0;
    return {input, 0, 0};
  }
  switch (c_.mode) {
    case ReferenceDerivatives::zero:
      return {input, 0, 0};
    case ReferenceDerivatives::finite_difference: {
      const double rate = (input - last_input_) / dt;
      const double accel = (rate - last_rate_) / dt;
      last_input_ = input;
      last_rate_ = rate;
      return {input, rate, accel};
    }
    case ReferenceDerivatives::filter:
      break;
  }
  const double wn = c_.natural_frequency, z = c_.damping;
  if (dt != cached_dt_) {
    // Exact zero-order-hold discretisation: the filter stays stable and critically
    // damped at any step, where explicit Euler would not for ωn·dt near 1.
    Eigen::Matrix2d a;
    a << 0, 1, -wn * wn, -2 * z * wn;
    phi_ = (a * dt).exp();
    gamma_ = a.inverse() * (phi_ - Eigen::Matrix2d::Identity()) * Eigen::Vector2d(0, wn * wn);
    cached_dt_ = dt;
  }
  return advance(input);
}

}  // namespace sunfleet::flight
