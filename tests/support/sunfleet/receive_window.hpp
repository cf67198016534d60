#pragma once
// The station side of an ingest benchmark: a publisher process sends for a while and this
// process receives, and what it costs this process is measured over the steady part.

#include <sys/resource.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <sunfleet/process/child.hpp>

namespace sunfleet::test {

/// CPU seconds this process has used, user and system.
inline double process_cpu_s() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

struct ReceiveWindow {
  bool ok = false;       ///< the publisher ended well and said how many samples it sent
  long sent = 0;
  double cpu_pct = 0.0;  ///< this process's CPU over the steady part of the window, % of a core
};

/// Waits up to `first` for `received()` to count a sample, measures this process's CPU over all
/// but the last second of the publisher's `seconds`, then waits up to `end` for `publisher` to
/// end and reads the "sent N" it printed into `log` (removed when it said so).
template <class Received>
ReceiveWindow receive_window(process::Child& publisher, const std::filesystem::path& log, Received received,
                             double seconds, std::chrono::seconds first, std::chrono::seconds end) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + first;
  while (received() == 0 && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const auto t0 = Clock::now();
  const double cpu0 = process_cpu_s();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds - 1.0));
  const double cpu = process_cpu_s() - cpu0;
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const auto status = publisher.wait_for(end);
  std::ifstream in(log);
  std::string word;
  ReceiveWindow w;
  in >> word >> w.sent;
  w.ok = status && status->success() && word == "sent";
  w.cpu_pct = 100.0 * cpu / wall;
  if (w.ok) std::filesystem::remove(log);
  return w;
}

}  // namespace sunfleet::test
