#include <sunfleet/replay/playback_clock.hpp>

#include <stdexcept>
#include <string>

namespace sunfleet::replay {

namespace {

double checked(double speed) {
  if (speed != 0.0 && !(speed >= PlaybackClock::min_speed && speed <= PlaybackClock::max_speed)) {
    throw std::invalid_argument("replay speed " + std::to_string(speed) + " is outside [0.1, 100] (or max)");
  }
  return speed;
}

}  // namespace

PlaybackClock::PlaybackClock(recording::Nanoseconds position, Steady::time_point now, double speed, bool paused)
    : anchor_position_(position), anchor_wall_(now), speed_(checked(speed)), paused_(paused) {}

std::optional<PlaybackClock::Steady::time_point> PlaybackClock::due(recording::Nanoseconds t,
                                                                    Steady::time_point now) const {
  if (paused_) return std::nullopt;
  if (speed_ == 0.0) return now;
  const double wall_ns = static_cast<double>(t - anchor_position_) / speed_;
  return anchor_wall_ + std::chrono::duration_cast<Steady::duration>(std::chrono::duration<double, std::nano>(wall_ns));
}

recording::Nanoseconds PlaybackClock::position(Steady::time_point now) const {
  if (paused_ || speed_ == 0.0) return anchor_position_;
  const double elapsed_ns = std::chrono::duration<double, std::nano>(now - anchor_wall_).count();
  return anchor_position_ + static_cast<recording::Nanoseconds>(elapsed_ns * speed_);
}

void PlaybackClock::pause(Steady::time_point now) {
  if (paused_) return;
  anchor_position_ = position(now);
  anchor_wall_ = now;
  paused_ = true;
}

void PlaybackClock::resume(Steady::time_point now) {
  if (!paused_) return;
  anchor_wall_ = now;
  paused_ = false;
}

void PlaybackClock::set_speed(double speed, Steady::time_point now) {
  checked(speed);
  anchor_position_ = position(now);
  anchor_wall_ = now;
  speed_ = speed;
}

void PlaybackClock::seek(recording::Nanoseconds t, Steady::time_point now) {
  anchor_position_ = t;
  anchor_wall_ = now;
}

void PlaybackClock::advance_to(recording::Nanoseconds t) {
  if (speed_ == 0.0) anchor_position_ = t;
}

}  // namespace sunfleet::replay
