#include "sunfleet/vehicle/pacer.hpp"

#include <algorithm>
#include <stdexcept>

namespace sunfleet::vehicle {

Pacer::Pacer(double dt, double speed, Clock::time_point start, long max_batch)
    : wall_step_(dt / speed), origin_(start), max_batch_(max_batch) {
  if (!(dt > 0.0) || !(speed > 0.0) || max_batch <= 0) {
    throw std::invalid_argument("pacer: dt, speed and max_batch must be > 0");
  }
}

long Pacer::due(Clock::time_point now) {
  long due = static_cast<long>((now - origin_) / wall_step_);
  behind_ = due - done_ > max_batch_;
  if (behind_) {
    origin_ += std::chrono::duration_cast<Clock::duration>((due - done_ - max_batch_) * wall_step_);
    due = done_ + max_batch_;
  }
  const long steps = std::max(0L, due - done_);
  done_ += steps;
  return steps;
}

Pacer::Clock::time_point Pacer::next_wake(Clock::time_point now, Clock::duration min_tick) const {
  const auto next_step = origin_ + std::chrono::duration_cast<Clock::duration>(static_cast<double>(done_ + 1) * wall_step_);
  return std::max(next_step, now + min_tick);
}

}  // namespace sunfleet::vehicle
