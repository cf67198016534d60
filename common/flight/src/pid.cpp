// A cascaded PID with acceleration feed-forward, the baseline real autopilots fly, as a
// channel law of the shared cascade.

#include <algorithm>

#include "cascade.hpp"
#include "sunfleet/flight/channel_laws.hpp"

namespace sunfleet::flight {

double PidLaw::accel(int i, double e, double de, double dt, double& s) {
  s = 0.0;
  integral_[i] = std::clamp(integral_[i] + e * dt, -g_.integral_limit, g_.integral_limit);
  return -g_.kp[i] * e - g_.ki[i] * integral_[i] - g_.kd[i] * de;
}

namespace detail {

std::unique_ptr<Controller> make_pid(const ControllerConfig& c, const Params& nominal) {
  return std::make_unique<Cascade<PidLaw>>("pid", PidLaw(c.pid), c, nominal);
}

}  // namespace detail
}  // namespace sunfleet::flight
