#pragma once
// The source of the attitude references' derivatives for the inner loop.

#include "sunfleet/flight/gains.hpp"

namespace sunfleet::flight {

/// A signal with its first two time derivatives (units of the signal per s, per s²).
struct Filtered {
  double value = 0, rate = 0, acceleration = 0;
};

/// Turns the outer loop's raw desired angle into a reference the inner loop can follow.
/// `filter`: ẍf = ωn²(u − xf) − 2ζωn ẋf, integrated exactly over each step, so the rate
/// and acceleration are smooth and bounded even where u is not; `finite_difference` and
/// `zero` are the two naïve alternatives.
class ReferenceFilter {
 public:
  explicit ReferenceFilter(const ReferenceFilterConfig& c = {});
  /// Restarts at rest on the next input.
  void reset() { primed_ = false; }
  Filtered update(double input, double dt) {
    // Inline for the one case every controller step takes; priming, the naïve modes and a
    // new step size go out of line.
    if (!primed_ || c_.mode != ReferenceDerivatives::filter || dt != cached_dt_) return update_rarely(input, dt);
    return advance(input);
  }

 private:
  Filtered update_rarely(double input, double dt);
  /// One step of the discretised filter towards `input`.
  Filtered advance(double input) {
    const double wn = c_.natural_frequency, z = c_.damping;
    const Eigen::Vector2d next = phi_ * Eigen::Vector2d(x_, v_) + gamma_ * input;
    x_ = next[0];
    v_ = next[1];
    return {x_, v_, wn * wn * (input - x_) - 2 * z * wn * v_};
  }

  ReferenceFilterConfig c_;
  bool primed_ = false;
  double x_ = 0, v_ = 0, last_input_ = 0, last_rate_ = 0;
  double cached_dt_ = -1;
  Eigen::Matrix2d phi_;    ///< state transition over one step
  Eigen::Vector2d gamma_;  ///< input response over one step
};

}  // namespace sunfleet::flight
