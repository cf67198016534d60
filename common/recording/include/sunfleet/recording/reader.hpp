#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <sunfleet/recording/recording.hpp>

namespace sunfleet::recording {

/// Which samples a Cursor yields; empty lists mean all.
struct Filter {
  std::vector<std::string> topics{};  ///< topic names
  std::vector<std::string> keys{};  ///< instance keys (vehicle ids, report ids)
  std::optional<Nanoseconds> from{};  ///< receive time, inclusive
  std::optional<Nanoseconds> to{};    ///< receive time, inclusive
  bool payload = true;              ///< false: samples come without their payload (faster)
};

struct TopicSummary {
  Topic topic{};
  std::int64_t samples = 0;
  std::int64_t bytes = 0;  ///< payload bytes
  Nanoseconds first_ns = 0;
  Nanoseconds last_ns = 0;
  std::vector<std::string> keys{};  ///< instance keys seen, sorted
};

/// What `sunfleet-replay info` prints.
struct Summary {
  std::int64_t samples = 0;
  Nanoseconds first_ns = 0;  ///< first sample's receive time (0: no sample)
  Nanoseconds last_ns = 0;
  std::vector<TopicSummary> topics{};
  std::vector<std::string> vehicles{};  ///< keys of the topics keyed by vehicle_id, sorted
  std::uintmax_t file_bytes = 0;      ///< the file with its WAL
  bool closed_cleanly = false;
  int schema_version = 0;
};

class Reader;

/// Walks a recording in recorded order. Reads a damaged file as far as it can: a region that
/// cannot be read is skipped and described in Reader::problems(). Created by Reader::cursor();
/// must not outlive it. Move-only.
class Cursor {
 public:
  ~Cursor();
  Cursor(Cursor&&) noexcept;
  Cursor& operator=(Cursor&&) noexcept;

  /// The next sample, or nothing at the end (or past Filter::to).
  std::optional<Sample> next();

  /// next() continues at the first sample received at or after `t` (of the filter's). Takes a
  /// lookup in the time index: milliseconds even in a long recording.
  void seek(Nanoseconds t);

 private:
  friend class Reader;
  struct Impl;
  explicit Cursor(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Opens a recording file for reading; several Cursors may walk it at once from one thread.
/// Move-only.
class Reader {
 public:
  /// Throws std::runtime_error naming the file and what is wrong: missing, not SQLite, not a
  /// sunfleet recording, a schema newer than kSchemaVersion, unreadable header tables.
  explicit Reader(const std::filesystem::path& file);
  ~Reader();
  Reader(Reader&&) noexcept;
  Reader& operator=(Reader&&) noexcept;

  const std::filesystem::path& path() const;
  int schema_version() const;
  const Metadata& metadata() const;
  const std::vector<Topic>& topics() const;
  /// The topic of `id`, nullptr when unknown.
  const Topic* topic(int id) const;
  /// The topic named `name`, nullptr when the recording has none.
  const Topic* topic(std::string_view name) const;

  /// The first and last receive times (0, 0 for an empty recording).
  Nanoseconds first_ns() const;
  Nanoseconds last_ns() const;

  Cursor cursor(Filter filter = {}) const;

  /// For each instance of `topic`, its last sample received at or before `t` (by key, sorted):
  /// e.g. where every vehicle was at that moment. Uses the (topic, instance, time) index.
  std::vector<Sample> latest(std::string_view topic, Nanoseconds t, bool payload = true) const;

  /// Every (topic name, writer GUID) that sent samples, in order of their first sample.
  struct WriterInfo {
    std::string topic{};
    Handle guid{};
    std::vector<std::string> keys{};  ///< instances it wrote
  };
  std::vector<WriterInfo> writers() const;

  Summary summary() const;

  /// What could not be read so far (damaged regions skipped, with the ids they cover); each
  /// message names the file. Also logged on the "recording" logger.
  std::vector<std::string> problems() const;

 private:
  friend class Cursor;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sunfleet::recording
