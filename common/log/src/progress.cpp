#include "sunfleet/log/progress.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <unistd.h>

#include <fmt/format.h>

namespace sunfleet::log {
namespace {

constexpr std::size_t kBarWidth = 30;
constexpr std::size_t kPlainSteps = 10;
constexpr std::chrono::nanoseconds kRedrawPeriod = std::chrono::milliseconds(100);

/// `seconds` as mm:ss, or h:mm:ss from one hour on.
std::string clock_text(double seconds) {
  const auto s = static_cast<long long>(std::llround(std::max(seconds, 0.0)));
  if (s >= 3600) return fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60);
  return fmt::format("{:02}:{:02}", s / 60, s % 60);
}

}  // namespace

ProgressBar::ProgressBar(std::string label, std::size_t total, std::FILE* out, ProgressStyle style)
    : label_(std::move(label)),
      total_(total),
      out_(out),
      interactive_(style == ProgressStyle::interactive ||
                   (style == ProgressStyle::automatic && isatty(fileno(out)) != 0)),
      start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(std::size_t done, std::string_view status) {
  done = std::min(done, total_);
  std::size_t seen = done_.load(std::memory_order_relaxed);
  while (seen < done && !done_.compare_exchange_weak(seen, done, std::memory_order_relaxed)) {
  }
  done = std::max(seen, done);

  if (interactive_) {
    const std::int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                 std::chrono::steady_clock::now() - start_)
                                 .count();
    if (now < next_redraw_ns_.load(std::memory_order_relaxed)) return;
    const std::lock_guard lock(mutex_);
    if (finished_ || now < next_redraw_ns_.load(std::memory_order_relaxed)) return;
    next_redraw_ns_.store(now + kRedrawPeriod.count(), std::memory_order_relaxed);
    write(line(done_.load(std::memory_order_relaxed), status, false), false);
    return;
  }

  // The last step (100 %) is left to finish() so that a complete job gets one final line.
  const std::size_t step =
      total_ == 0 ? kPlainSteps - 1 : std::min(done * kPlainSteps / total_, kPlainSteps - 1);
  if (step <= written_step_.load(std::memory_order_relaxed)) return;
  const std::lock_guard lock(mutex_);
  if (finished_ || step <= written_step_.load(std::memory_order_relaxed)) return;
  written_step_.store(step, std::memory_order_relaxed);
  write(line(done, status, false), false);
}

void ProgressBar::finish(std::string_view status) {
  const std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  write(line(done_.load(std::memory_order_relaxed), status, true), true);
}

std::string ProgressBar::line(std::size_t done, std::string_view status, bool final) const {
  const double fraction =
      total_ == 0 ? 1.0 : static_cast<double>(done) / static_cast<double>(total_);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();

  std::string text = label_;
  if (interactive_) {
    const auto filled = static_cast<std::size_t>(fraction * kBarWidth);
    text += fmt::format(" [{}{}]", std::string(filled, '#'), std::string(kBarWidth - filled, '-'));
  }
  // Floor, so that 99.9 % never reads as 100 %.
  text += fmt::format(" {:3}% {}/{}", static_cast<int>(fraction * 100.0), done, total_);
  if (final) {
    text += " in " + clock_text(elapsed);
  } else {
    const std::string eta = done == 0 ? "--:--" : clock_text(elapsed * (1.0 - fraction) / fraction);
    text += fmt::format(" elapsed {} eta {}", clock_text(elapsed), eta);
  }
  if (!status.empty()) text += fmt::format(" | {}", status);
  return text;
}

void ProgressBar::write(const std::string& text, bool final) {
  if (interactive_) {
    // Blank out what is left of a longer previous line instead of using escape codes.
    const std::size_t pad = drawn_width_ > text.size() ? drawn_width_ - text.size() : 0;
    fmt::print(out_, "\r{}{}{}", text, std::string(pad, ' '), final ? "\n" : "");
    drawn_width_ = text.size();
  } else {
    fmt::print(out_, "{}\n", text);
  }
  std::fflush(out_);
}

}  // namespace sunfleet::log
