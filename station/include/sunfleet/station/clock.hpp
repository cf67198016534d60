#pragma once

#include <chrono>

namespace sunfleet::station {

/// The station's clock: ages, timeouts and staleness are judged by it, never by sim time, which
/// runs `--speed` times faster on each vehicle. Every algorithm takes its time points from the
/// caller, so that tests drive them with a fake clock.
using Clock = std::chrono::steady_clock;
using TimePoint = Clock::time_point;

}  // namespace sunfleet::station
