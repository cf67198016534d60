#pragma once
// One-way latency of samples sent and received in one process: the latency benchmarks of the
// DDS layer (plain against raw Fast DDS, secure against plain) ping through it.

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <initializer_list>
#include <mutex>
#include <vector>

namespace sunfleet::test {

/// The value below which `fraction` of `values` lie (nearest rank); 0 for none.
inline double percentile(std::vector<double> values, double fraction) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(fraction * static_cast<double>(values.size() - 1))];
}

/// Steady-clock time in the sample's stamp: sender and receiver share this process's clock.
inline double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// One-way latencies of pings, handed from the reader's thread to the pinging one.
class PingLog {
 public:
  void arrived(double stamp_s) {
    {
      const std::lock_guard lock(mutex_);
      latencies_us_.push_back((now_s() - stamp_s) * 1e6);
    }
    cv_.notify_all();
  }
  /// Writes with `write` and waits for its arrival; false when it was lost (100 ms).
  template <class Write>
  bool ping(Write write) {
    std::unique_lock lock(mutex_);
    const std::size_t before = latencies_us_.size();
    lock.unlock();
    write(now_s());
    lock.lock();
    return cv_.wait_for(lock, std::chrono::milliseconds(100), [&] { return latencies_us_.size() > before; });
  }
  std::vector<double> latencies_us() const {
    const std::lock_guard lock(mutex_);
    return latencies_us_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<double> latencies_us_;
};

/// One way of sending a ping: the log its arrivals go to and how a stamp is written.
struct PingPath {
  PingLog& log;
  std::function<void(double stamp_s)> write;
};

/// `pings` rounds of one ping through each path in turn, so that every path sees the same load
/// of a shared machine; returns how many pings were lost.
inline int ping_in_turn(int pings, std::initializer_list<PingPath> paths) {
  int lost = 0;
  for (int i = 0; i < pings; ++i) {
    for (const PingPath& p : paths) lost += !p.log.ping(p.write);
  }
  return lost;
}

}  // namespace sunfleet::test
