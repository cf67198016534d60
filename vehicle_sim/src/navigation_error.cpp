#include "sunfleet/vehicle/navigation_error.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace sunfleet::vehicle {

void validate(const NavigationErrorConfig& c) {
  const std::pair<const char*, double> values[] = {{"position_noise_m", c.position_noise_m},
                                                   {"position_drift_m", c.position_drift_m},
                                                   {"vertical_factor", c.vertical_factor},
                                                   {"attitude_noise_rad", c.attitude_noise_rad}};
  for (const auto& [name, v] : values) {
    if (!(std::isfinite(v) && v >= 0.0)) {
      throw std::invalid_argument(std::string("navigation error: ") + name + " must be finite and not negative, got " +
                                  std::to_string(v));
    }
  }
  if (!(std::isfinite(c.drift_time_s) && c.drift_time_s > 0.0)) {
    throw std::invalid_argument("navigation error: drift_time_s must be positive, got " + std::to_string(c.drift_time_s));
  }
}

NavigationError::NavigationError(NavigationErrorConfig config, std::uint64_t seed)
    : config_(config), engine_(seed) {
  validate(config_);
}

NavigationError::Estimate NavigationError::estimate(double t, const Eigen::Vector3d& position,
                                                    const Eigen::Vector3d& attitude) {
  const Eigen::Vector3d axis_scale(1.0, 1.0, config_.vertical_factor);
  const auto draw = [&] { return Eigen::Vector3d(normal_(engine_), normal_(engine_), normal_(engine_)); };
  if (!last_t_) {
    drift_ = config_.position_drift_m * draw().cwiseProduct(axis_scale);  // from its steady state
  } else {
    // Exact discretisation of dx = −x/τ dt + σ √(2/τ) dW over the time since the last estimate.
    const double decay = std::exp(-(t - *last_t_) / config_.drift_time_s);
    drift_ = decay * drift_ +
             config_.position_drift_m * std::sqrt(1.0 - decay * decay) * draw().cwiseProduct(axis_scale);
  }
  last_t_ = t;
  const Eigen::Vector3d noise = config_.position_noise_m * draw().cwiseProduct(axis_scale);
  const Eigen::Vector3d tilt = config_.attitude_noise_rad * draw().cwiseProduct(Eigen::Vector3d(1.0, 1.0, 2.0));
  return {.position = position + drift_ + noise, .attitude = attitude + tilt};
}

}  // namespace sunfleet::vehicle
