#include "sunfleet/vehicle/capture_trigger.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace sunfleet::vehicle {

CaptureTrigger::CaptureTrigger(double max_rate_hz, double arrival_radius_m)
    : min_interval_s_(1.0 / max_rate_hz), arrival_radius_m_(arrival_radius_m) {
  if (!(std::isfinite(max_rate_hz) && max_rate_hz > 0.0)) {
    throw std::invalid_argument("capture trigger: max_rate_hz must be positive, got " + std::to_string(max_rate_hz));
  }
  if (!(std::isfinite(arrival_radius_m) && arrival_radius_m > 0.0)) {
    throw std::invalid_argument("capture trigger: arrival_radius_m must be positive, got " +
                                std::to_string(arrival_radius_m));
  }
}

void CaptureTrigger::start(const Plan& plan) {
  plan_ = plan;
  leg_ = -1;
  flown_m_ = 0.0;
  arrived_.assign(plan.waypoints.size(), false);
  pending_ = false;
  held_ = false;
}

bool CaptureTrigger::capture_leg(long i) const {
  return plan_ && i >= 0 && i < static_cast<long>(plan_->waypoints.size()) &&
         plan_->waypoints[static_cast<std::size_t>(i)].capture;
}

bool CaptureTrigger::update(double t, const Eigen::Vector3d& position, const Plan* plan, long waypoint, bool flying) {
  if (!plan || !flying) {
    last_position_.reset();
    if (!plan) plan_.reset();
    return false;
  }
  if (!plan_ || plan_->plan_id != plan->plan_id || plan_->waypoints != plan->waypoints) start(*plan);

  if (waypoint != leg_) {
    // Flown past a capture waypoint without coming close: its arrival shot is due now.
    if (capture_leg(leg_) && !arrived_[static_cast<std::size_t>(leg_)]) {
      arrived_[static_cast<std::size_t>(leg_)] = true;
      pending_ = true;
    }
    leg_ = waypoint;
    flown_m_ = 0.0;
  } else if (last_position_ && capture_leg(leg_)) {
    flown_m_ += (position - *last_position_).norm();
  }
  last_position_ = position;

  if (capture_leg(leg_)) {
    const auto i = static_cast<std::size_t>(leg_);
    if (!arrived_[i] && (position - plan_->waypoints[i].position_m).norm() <= arrival_radius_m_) {
      arrived_[i] = true;
      pending_ = true;
    }
  }
  const double spacing = plan_->capture_spacing_m;
  const bool spaced = capture_leg(leg_) && spacing > 0.0 && flown_m_ >= spacing;
  if (!pending_ && !spaced) return false;
  if (last_shot_ && t - *last_shot_ < min_interval_s_ - 1e-9) {
    if (!held_) ++delayed_;
    held_ = true;
    return false;
  }
  last_shot_ = t;
  pending_ = false;
  held_ = false;
  if (spaced) flown_m_ = 0.0;
  return true;
}

}  // namespace sunfleet::vehicle
