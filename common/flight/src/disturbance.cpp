#include "sunfleet/flight/disturbance.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace sunfleet::flight {

namespace {

template <typename Value>
void require(bool ok, const char* field, const char* what, const Value& value) {
  if (!ok) {
    std::ostringstream msg;
    msg << "wind: " << field << " must be " << what << ", got " << value;
    throw std::invalid_argument(msg.str());
  }
}

const WindConfig& validated(const WindConfig& c) {
  require(c.mean.allFinite(), "mean", "a finite vector", c.mean.transpose());
  require(std::isfinite(c.gust_sigma) && c.gust_sigma >= 0.0, "gust_sigma",
          "a non-negative finite number", c.gust_sigma);
  require(std::isfinite(c.gust_time_constant) && c.gust_time_constant > 0.0,
          "gust_time_constant", "a positive finite number", c.gust_time_constant);
  require(std::isfinite(c.drag_area) && c.drag_area >= 0.0, "drag_area",
          "a non-negative finite number", c.drag_area);
  require(std::isfinite(c.air_density) && c.air_density > 0.0, "air_density",
          "a positive finite number", c.air_density);
  return c;
}

}  // namespace

Wind::Wind(const WindConfig& c) : c_(validated(c)), rng_(c.seed) {}

Air Wind::advance(double dt) {
  require(std::isfinite(dt) && dt >= 0.0, "advance dt", "a non-negative finite number", dt);
  // Exact discretisation of dg = −g/τ dt + σ√(2/τ) dW: the stationary standard deviation
  // stays σ for any step, unlike an Euler step. expm1 keeps 1 − e^(−2dt/τ) accurate for
  // dt ≪ τ.
  // Two libm calls that depend on dt alone, once per step size rather than per step.
  if (dt != cached_dt_) {
    decay_ = std::exp(-dt / c_.gust_time_constant);
    kick_ = c_.gust_sigma * std::sqrt(-std::expm1(-2.0 * dt / c_.gust_time_constant));
    cached_dt_ = dt;
  }
  for (int i = 0; i < 3; ++i) gust_[i] = decay_ * gust_[i] + kick_ * normal_(rng_);
  return Air{c_.mean + gust_, 0.5 * c_.air_density * c_.drag_area};
}

void Wind::reset() {
  rng_.seed(c_.seed);
  // normal_distribution caches the second value of each pair it draws; without this the
  // replayed sequence would start one sample off.
  normal_.reset();
  gust_.setZero();
}

}  // namespace sunfleet::flight
