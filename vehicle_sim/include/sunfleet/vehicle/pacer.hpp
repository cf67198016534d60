#pragma once
// The vehicle process's sim clock against the wall clock: which of the fixed sim steps are due
// at a wall time, and when to wake for the next one.

#include <chrono>

namespace sunfleet::vehicle {

/// Paces sim steps of `dt` seconds to run `speed` times faster than real time from `start`.
/// Pure: the wall times are given to it.
class Pacer {
 public:
  using Clock = std::chrono::steady_clock;

  /// `max_batch`: the most steps one call to due() hands out, and how far (in steps) the sim
  /// may lag the wall clock before the pacer stops trying to catch up. Throws
  /// std::invalid_argument unless dt, speed and max_batch are positive.
  Pacer(double dt, double speed, Clock::time_point start, long max_batch);

  /// Steps to run now; the caller runs them, then asks again. When more than max_batch are due
  /// the sim cannot keep up: the lag beyond max_batch is let go (behind() says so) rather than
  /// caught up later in a burst.
  long due(Clock::time_point now);
  /// The last due() let lag go.
  bool behind() const { return behind_; }
  /// Steps handed out so far.
  long done() const { return done_; }
  /// When the next step is due, but no sooner than `min_tick` after `now`: at high speeds several
  /// steps run per wake instead of one sleep per step, which the timer cannot resolve.
  Clock::time_point next_wake(Clock::time_point now, Clock::duration min_tick) const;

 private:
  std::chrono::duration<double> wall_step_;
  Clock::time_point origin_;  ///< wall time at which step 0 was due, moved on by lag let go
  long max_batch_;
  long done_ = 0;
  bool behind_ = false;
};

}  // namespace sunfleet::vehicle
