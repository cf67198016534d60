#pragma once
// What every test that talks DDS or waits on another process needs: its own domain, and
// waits that always end.

#include <chrono>
#include <random>
#include <thread>

namespace sunfleet::test {

/// A DDS domain id of its own for a test, so parallel ctest runs never see each other.
inline int random_domain() {
  std::random_device device;
  return std::uniform_int_distribution<int>(10, 230)(device);
}

/// Polls `done` every 5 ms until it holds or `timeout` passes; returns its last value.
template <class Predicate>
bool eventually(Predicate done, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace sunfleet::test
