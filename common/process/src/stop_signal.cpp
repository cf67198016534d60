#include "sunfleet/process/stop_signal.hpp"

#include <atomic>
#include <csignal>

namespace sunfleet::process {

namespace {

// A signal handler can only reach a global, and only a lock-free atomic is safe to touch from it.
std::atomic<bool> requested{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_stop_signal(int) { requested.store(true); }

}  // namespace

void catch_stop_signals() {
  for (const int signal : {SIGINT, SIGTERM}) {
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    sigemptyset(&action.sa_mask);
    sigaction(signal, &action, nullptr);
  }
}

bool stop_requested() { return requested.load(); }

}  // namespace sunfleet::process
