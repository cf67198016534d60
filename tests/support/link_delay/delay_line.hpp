#pragma once
// What link_delay decides, apart from the netfilter queue it reads: when each held packet may go,
// and whether the link is dark at that moment.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <stdexcept>
#include <vector>

namespace sunfleet::link_delay {

using Clock = std::chrono::steady_clock;

/// A link that goes dark for `length` once every `period`, the first time `first` after the start;
/// a zero period or length never goes dark.
struct Blackouts {
  std::chrono::milliseconds first{0};
  std::chrono::milliseconds period{0};
  std::chrono::milliseconds length{0};

  bool enabled() const { return period.count() > 0 && length.count() > 0; }
  /// Whether the link is dark `since_start` after the start.
  bool dark(std::chrono::milliseconds since_start) const {
    if (!enabled() || since_start < first) return false;
    return (since_start - first) % period < length;
  }
  /// How many blackouts have begun by `since_start`.
  long begun(std::chrono::milliseconds since_start) const {
    if (!enabled() || since_start < first) return 0;
    return (since_start - first) / period + 1;
  }
};

/// Packets held for one fixed delay and let go in the order they came, at most `capacity` at once.
class DelayLine {
 public:
  DelayLine(std::chrono::milliseconds delay, std::size_t capacity) : delay_(delay), capacity_(capacity) {
    if (delay.count() < 0) throw std::invalid_argument("delay line: negative delay");
    if (capacity == 0) throw std::invalid_argument("delay line: capacity 0");
  }

  /// Holds packet `id`, which arrived at `arrived`; false when the line is full (the caller drops it).
  bool push(std::uint32_t id, Clock::time_point arrived) {
    if (held_.size() >= capacity_) return false;
    // One delay for all keeps the release times in arrival order, so the front is always next.
    held_.push_back({id, arrived + delay_});
    return true;
  }
  /// The packets whose time has come by `now`, oldest first, no longer held.
  std::vector<std::uint32_t> due(Clock::time_point now) {
    std::vector<std::uint32_t> out;
    while (!held_.empty() && held_.front().release <= now) {
      out.push_back(held_.front().id);
      held_.pop_front();
    }
    return out;
  }
  /// When the next held packet may go; none when nothing is held.
  std::optional<Clock::time_point> next_release() const {
    if (held_.empty()) return std::nullopt;
    return held_.front().release;
  }
  std::size_t size() const { return held_.size(); }

 private:
  struct Held {
    std::uint32_t id;
    Clock::time_point release;
  };
  std::chrono::milliseconds delay_;
  std::size_t capacity_;
  std::deque<Held> held_;
};

}  // namespace sunfleet::link_delay
