#include "keyboard.hpp"

#include <poll.h>
#include <unistd.h>

#include <array>

namespace sunfleet::replay_app {

Keyboard::Keyboard(std::function<void(Key)> on_key) : on_key_(std::move(on_key)) {
  if (::tcgetattr(STDIN_FILENO, &saved_) == 0) {
    termios raw = saved_;
    raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
    raw.c_cc[VMIN] = 1;
    raw.c_cc[VTIME] = 0;
    ::tcsetattr(STDIN_FILENO, TCSANOW, &raw);
  } else {
    restored_ = true;
  }
  thread_ = std::thread([this] { run(); });
}

Keyboard::~Keyboard() {
  stop_ = true;
  thread_.join();
  if (!restored_) ::tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
}

void Keyboard::run() {
  // Escape sequences of the arrow keys: ESC [ C (right), ESC [ D (left).
  int escape = 0;
  while (!stop_) {
    pollfd p{STDIN_FILENO, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    char c = 0;
    if (::read(STDIN_FILENO, &c, 1) != 1) return;
    if (escape == 1) {
      escape = c == '[' ? 2 : 0;
      continue;
    }
    if (escape == 2) {
      escape = 0;
      if (c == 'C') on_key_(Key::right);
      if (c == 'D') on_key_(Key::left);
      continue;
    }
    switch (c) {
      case '\033': escape = 1; break;
      case ' ': on_key_(Key::space); break;
      case '+':
      case '=': on_key_(Key::plus); break;
      case '-':
      case '_': on_key_(Key::minus); break;
      case 'q': on_key_(Key::quit); break;
      default: break;
    }
  }
}

}  // namespace sunfleet::replay_app
