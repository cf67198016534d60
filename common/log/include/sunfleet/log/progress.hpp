#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>
#include <string_view>

namespace sunfleet::log {

/// How a ProgressBar draws itself.
enum class ProgressStyle {
  automatic,    ///< interactive when the output is a terminal, plain otherwise
  interactive,  ///< one line redrawn in place with '\r', at most 10 times per second
  plain,        ///< a line at every 10 % step and one at finish; no control characters
};

/// Progress of a long job (a PSO run, a batch of simulations) on a text stream.
///
/// Interactive output: `label [#########---------------------]  30% 300/1000 elapsed 00:12 eta
/// 00:28 | status`, redrawn in place. Plain output (CI logs, pipes) gets the same text without
/// the bar, once per 10 % step, so a log stays short however often update() is called. finish()
/// always writes a final line ending in '\n'; the destructor calls it if nobody did.
class ProgressBar {
 public:
  /// `total` work items (0 is a job with nothing to do: it counts as complete). `out` is not
  /// owned and must outlive the bar.
  ProgressBar(std::string label, std::size_t total, std::FILE* out = stderr,
              ProgressStyle style = ProgressStyle::automatic);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// Reports `done` items finished (values beyond total are clamped; the largest value reported
  /// so far wins, so workers may report out of order). Thread-safe; a call that draws nothing
  /// takes no lock. Ignored after finish().
  void update(std::size_t done, std::string_view status = {});

  /// Writes the final line with the items done so far and the total elapsed time. Thread-safe;
  /// only the first call writes.
  void finish(std::string_view status = {});

 private:
  std::string line(std::size_t done, std::string_view status, bool final) const;
  void write(const std::string& text, bool final);

  std::string label_;
  std::size_t total_;
  std::FILE* out_;
  bool interactive_;
  std::chrono::steady_clock::time_point start_;

  std::atomic<std::size_t> done_{0};
  /// Interactive: earliest next redraw, in ns since start_.
  std::atomic<std::int64_t> next_redraw_ns_{0};
  /// Plain: the last 10 % step written (0 = none yet).
  std::atomic<std::size_t> written_step_{0};

  std::mutex mutex_;  ///< guards the stream and the fields below
  std::size_t drawn_width_ = 0;
  bool finished_ = false;
};

}  // namespace sunfleet::log
