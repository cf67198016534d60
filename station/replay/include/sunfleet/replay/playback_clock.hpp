#pragma once
// Maps recording time onto wall time for a replay: started at a recording time, at a speed
// factor, paused, resumed, sought. A value type without threads; Player drives it.

#include <chrono>
#include <optional>

#include <sunfleet/recording/recording.hpp>

namespace sunfleet::replay {

class PlaybackClock {
 public:
  using Steady = std::chrono::steady_clock;

  /// Slowest and fastest timed speed factors; "max" is speed 0: no waiting at all.
  static constexpr double min_speed = 0.1;
  static constexpr double max_speed = 100.0;

  /// Recording time `position` is now (wall time `now`), playing at `speed` (0: as fast as
  /// possible) unless `paused`. Throws std::invalid_argument for a speed outside
  /// [min_speed, max_speed] other than 0.
  PlaybackClock(recording::Nanoseconds position, Steady::time_point now, double speed, bool paused);

  /// When the sample of recording time `t` is due; nothing while paused. At speed 0 everything
  /// is due at once (`now`).
  std::optional<Steady::time_point> due(recording::Nanoseconds t, Steady::time_point now) const;

  /// Recording time at wall time `now`.
  recording::Nanoseconds position(Steady::time_point now) const;

  void pause(Steady::time_point now);
  void resume(Steady::time_point now);
  bool paused() const { return paused_; }
  /// Keeps the position; same range as the constructor.
  void set_speed(double speed, Steady::time_point now);
  double speed() const { return speed_; }
  /// Jumps to recording time `t`.
  void seek(recording::Nanoseconds t, Steady::time_point now);
  /// At speed 0 the position is where the player is, not a function of wall time.
  void advance_to(recording::Nanoseconds t);

 private:
  recording::Nanoseconds anchor_position_;
  Steady::time_point anchor_wall_;
  double speed_;
  bool paused_;
};

}  // namespace sunfleet::replay
