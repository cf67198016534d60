#pragma once
// Plays a recording back onto a DDS domain: every sample's payload republished unchanged, on its
// topic, by one writer per original writer (so that a vehicle lost in the recording is lost in
// the replay too), with the recorded gaps between samples scaled by the speed. One thread
// publishes in recorded order, so the order across topics is the recorded one at every speed.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <sunfleet/recording/reader.hpp>

namespace sunfleet::replay {

struct PlayProgress {
  recording::Nanoseconds position = 0;  ///< recording time reached
  recording::Nanoseconds from = 0;      ///< start of the played range
  recording::Nanoseconds to = 0;        ///< end of the played range
  double speed = 1.0;                   ///< 0: max
  bool paused = false;
  std::int64_t published = 0;
  int loop = 0;
};

struct PlayOptions {
  int domain = 0;
  /// Participant profile; empty: sunfleet_udp_only, localhost over one transport, which keeps the
  /// recorded order across topics at every speed (a profile with two transports may not).
  std::string profile{};
  std::filesystem::path qos_file{};  ///< empty: dds_io::default_qos_file()
  double speed = 1.0;               ///< 0.1 .. 100, or 0 for as fast as possible
  /// Played range, as offsets from the recording's first sample.
  std::optional<std::chrono::nanoseconds> from{};
  std::optional<std::chrono::nanoseconds> to{};
  std::vector<std::string> topics{};    ///< empty: every topic
  std::vector<std::string> vehicles{};  ///< empty: every vehicle (report topics are not filtered)
  bool loop = false;
  bool paused = false;
  /// How long to wait for the readers of the domain to match before the first sample.
  std::chrono::milliseconds discovery{1500};
  /// Called on the playing thread about every 100 ms and at the end.
  std::function<void(const PlayProgress&)> on_progress{};
  /// Called on the playing thread for every sample published (tests, benchmarks).
  std::function<void(const recording::Sample&)> on_published{};
};

struct PlayStats {
  std::int64_t published = 0;
  std::int64_t skipped = 0;  ///< unknown type or undeserializable payload (logged, named)
  int loops = 0;
  double wall_s = 0.0;
  recording::Nanoseconds played_ns = 0;  ///< recording time covered
  std::vector<std::string> problems{};     ///< what was skipped and why, naming the file
  /// What played but differs from the recording, naming the file and topic (reports of a file
  /// recorded before delta_t_c, republished in this build's layout without a ΔT).
  std::vector<std::string> warnings{};
};

/// Controls are thread-safe (a keyboard thread calls them while run() plays).
class Player {
 public:
  /// Throws std::invalid_argument for a bad speed or range, std::runtime_error when DDS fails.
  Player(const recording::Reader& recording, PlayOptions options);
  ~Player();
  Player(const Player&) = delete;
  Player& operator=(const Player&) = delete;

  /// Plays until the end of the range (with loop: until stop()); returns what it did.
  PlayStats run();

  void toggle_pause();
  void pause();
  void resume();
  /// Moves the play position by `delta` (negative: back), clamped to the range.
  void seek_by(std::chrono::nanoseconds delta);
  /// Doubles (`faster` true) or halves the speed within [0.1, 100]; from max, back to 100.
  void change_speed(bool faster);
  void stop();

  PlayProgress progress() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sunfleet::replay
