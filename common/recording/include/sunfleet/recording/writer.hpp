#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include <sunfleet/recording/recording.hpp>

namespace sunfleet::recording {

struct WriterOptions {
  /// Samples are committed in batches at least this often: a process killed at any moment
  /// leaves a file that holds everything received up to about this long before.
  std::chrono::milliseconds commit_interval{200};
  /// Received samples waiting for the writer thread may take this much memory; beyond it new
  /// samples are refused and counted in WriterStats::dropped (never silently).
  std::size_t max_queued_bytes = std::size_t{1} << 30;
};

struct WriterStats {
  std::int64_t written = 0;        ///< samples committed to the file
  std::int64_t written_bytes = 0;  ///< their payload bytes
  std::int64_t queued = 0;         ///< samples waiting for the writer thread now
  std::int64_t dropped = 0;        ///< samples refused because the queue was full
  std::int64_t commits = 0;        ///< transactions committed
};

/// Writes a recording file. write() only queues the sample: a writer thread inserts the queue in
/// batched transactions, so that a burst of camera frames never holds up the DDS threads that
/// deliver telemetry. Thread-safe. Move-only; the destructor closes the file as close() does.
class Writer {
 public:
  /// Creates `file` (it must not exist yet) with the schema and `metadata` (start_ns 0: now).
  /// Throws std::runtime_error naming the file when it exists or cannot be created.
  Writer(const std::filesystem::path& file, Metadata metadata, WriterOptions options = {});
  ~Writer();
  Writer(Writer&&) noexcept;
  Writer& operator=(Writer&&) noexcept;

  /// The id of the topic `name` of `type`, whose instances are told apart by the field
  /// `key_name`; added to the file on first use.
  int topic(std::string_view name, std::string_view type, std::string_view key_name,
            std::string_view encoding = "cdr");

  /// Queues a sample of topic `sample.topic` (an id from topic()). A receive_ns of 0 is set to
  /// now; receive times are made non-decreasing in queue order. False when the queue is full
  /// (counted as dropped).
  bool write(Sample sample);

  /// Sets one metadata key (stored at the next commit); the known keys of Metadata are set
  /// through it too, e.g. set_metadata("mission_id", "m1").
  void set_metadata(std::string_view key, std::string_view value);

  WriterStats stats() const;

  /// Writes what is queued, stores the end time (marking the file closed cleanly), checkpoints
  /// the WAL into the file and closes it. Idempotent. Throws std::runtime_error naming the file
  /// when the disk refuses a write.
  void close();

  const std::filesystem::path& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sunfleet::recording
