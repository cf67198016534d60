#pragma once
// What every test that talks DDS or waits on another process needs: its own domain, and
// waits that always end.

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <random>
#include <string>
#include <thread>

namespace sunfleet::test {

/// A DDS domain id of its own for a test, so parallel ctest runs never see each other. Random,
/// and reserved for the life of this process by an exclusive lock on a file named after it:
/// two test processes running at once never get the same domain (with ~220 domains and ctest -j,
/// a purely random pick would now and then put two fleets with the same vehicle ids together).
inline int random_domain() {
  std::random_device device;
  std::uniform_int_distribution<int> pick(10, 230);
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const int domain = pick(device);
    const std::string lock = "/tmp/sunfleet-test-domain-" + std::to_string(domain) + ".lock";
    const int fd = ::open(lock.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    // The descriptor stays open on success: the kernel drops the lock when the process ends.
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return domain;
    ::close(fd);
  }
  return pick(device);
}

/// How much slower than a plain build this one runs: SUNFLEET_TEST_TIME_SCALE from the environment
/// (the sanitizer builds of `./scripts/run sanitize` set it), 1 when unset. For how long a test
/// waits before it gives up, and for the wall-time bounds of tests that time sunfleet's own code;
/// a bound on what the code decides (a deadline it keeps, a latency it reports) stays as it is.
inline double time_scale() {
  const char* text = std::getenv("SUNFLEET_TEST_TIME_SCALE");
  if (text == nullptr) return 1.0;
  char* end = nullptr;
  const double scale = std::strtod(text, &end);
  return end != text && scale >= 1.0 ? scale : 1.0;
}

/// `timeout` stretched by time_scale().
template <class Rep, class Period>
std::chrono::milliseconds scaled(std::chrono::duration<Rep, Period> timeout) {
  return std::chrono::milliseconds(static_cast<std::chrono::milliseconds::rep>(
      std::chrono::duration<double, std::milli>(timeout).count() * time_scale()));
}

/// Polls `done` every 5 ms until it holds or `timeout` (scaled()) passes; returns its last value.
template <class Predicate>
bool eventually(Predicate done, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + scaled(timeout);
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace sunfleet::test
