#pragma once
// Single keys from a terminal without Enter, for play's controls: the terminal goes to
// non-canonical mode without echo while a Keyboard lives and is restored after.

#include <atomic>
#include <functional>
#include <thread>

#include <termios.h>

namespace sunfleet::replay_app {

enum class Key { space, left, right, plus, minus, quit };

class Keyboard {
 public:
  /// Calls `on_key` on its own thread for each key understood. stdin must be a terminal.
  explicit Keyboard(std::function<void(Key)> on_key);
  ~Keyboard();
  Keyboard(const Keyboard&) = delete;
  Keyboard& operator=(const Keyboard&) = delete;

 private:
  void run();

  std::function<void(Key)> on_key_;
  termios saved_{};
  bool restored_ = false;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace sunfleet::replay_app
