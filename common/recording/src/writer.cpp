#include <sunfleet/recording/writer.hpp>

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <exception>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <utility>

#include <fmt/format.h>

#include <sunfleet/log/log.hpp>
#include <sunfleet/sqlite/schema.hpp>
#include <sunfleet/sqlite/sqlite.hpp>

#include "schema.hpp"

namespace sunfleet::recording {

namespace {

/// The writer thread also commits early when this much waits, and no transaction holds more, so
/// that a burst of camera frames becomes several moderate transactions rather than one huge one
/// (SQLite's commits of a few MiB were the fastest measured).
constexpr std::size_t kEarlyCommitBytes = std::size_t{4} << 20;
/// No transaction spans more receive time than this, even when samples arrive faster than real
/// time (a file written offline): Reader::latest reads at most one transaction's samples.
constexpr Nanoseconds kMaxBatchSpanNs = 1'000'000'000;

/// Payload bytes plus a row's fixed part, for the queue's memory bound.
std::size_t footprint(const Sample& s) { return s.payload.size() + s.key.size() + sizeof(Sample); }

struct PendingTopic {
  int id;
  std::string name, type, encoding, key_name;
};

}  // namespace

struct Writer::Impl {
  std::filesystem::path file;
  WriterOptions options;
  std::unique_ptr<sqlite::Connection> db;

  mutable std::mutex mutex;
  std::condition_variable wake;
  std::deque<Sample> queue;
  std::size_t queued_bytes = 0;
  Nanoseconds last_receive_ns = 0;
  std::map<std::string, int, std::less<>> topic_ids;
  std::vector<PendingTopic> new_topics;
  std::map<std::string, std::string> new_metadata;
  bool stopping = false;
  bool closed = false;
  /// Set when the writer thread could not write; later samples are refused (counted as dropped).
  std::string failure;
  WriterStats stats;
  std::thread thread;

  // The writer thread's own: ids of rows already in the file.
  std::map<std::pair<int, Handle>, std::int64_t> instance_ids;
  std::map<std::pair<int, Handle>, std::int64_t> writer_ids;
  std::set<std::pair<std::int64_t, std::int64_t>> writer_instances;

  void run();
  void write_batch(std::vector<PendingTopic>& topics, std::map<std::string, std::string>& metadata,
                   std::deque<Sample>& samples);
  std::int64_t instance_id(const Sample& s);
  std::int64_t writer_id(const Sample& s);
};

void Writer::Impl::run() {
  auto next_commit = std::chrono::steady_clock::now() + options.commit_interval;
  bool backlog = false;
  for (;;) {
    std::vector<PendingTopic> topics;
    std::map<std::string, std::string> metadata;
    std::deque<Sample> samples;
    bool last = false;
    {
      std::unique_lock lock(mutex);
      wake.wait_until(lock, next_commit,
                      [&] { return backlog || stopping || queued_bytes >= kEarlyCommitBytes; });
      topics.swap(new_topics);
      metadata.swap(new_metadata);
      std::size_t bytes = 0;
      while (!queue.empty() && (samples.empty() || (bytes + footprint(queue.front()) <= kEarlyCommitBytes &&
                                                    queue.front().receive_ns - samples.front().receive_ns <=
                                                        kMaxBatchSpanNs))) {
        bytes += footprint(queue.front());
        samples.push_back(std::move(queue.front()));
        queue.pop_front();
      }
      queued_bytes -= bytes;
      // What is left goes into the next transaction at once.
      backlog = !queue.empty();
      last = stopping && !backlog;
    }
    next_commit = std::chrono::steady_clock::now() + options.commit_interval;
    if (!topics.empty() || !metadata.empty() || !samples.empty()) {
      const auto count = static_cast<std::int64_t>(samples.size());
      std::int64_t bytes = 0;
      for (const Sample& s : samples) bytes += static_cast<std::int64_t>(s.payload.size());
      try {
        write_batch(topics, metadata, samples);
        const std::lock_guard lock(mutex);
        stats.written += count;
        stats.written_bytes += bytes;
        ++stats.commits;
        stats.queued = static_cast<std::int64_t>(queue.size());
      } catch (const std::exception& e) {
        const std::lock_guard lock(mutex);
        const auto waiting = static_cast<std::int64_t>(queue.size());
        log::get("recording")->error("{} (the recording stops here; {} samples not written)", e.what(),
                                     count + waiting);
        failure = e.what();
        stats.dropped += count + waiting;
        queue.clear();
        queued_bytes = 0;
        return;
      }
    }
    if (last) return;
  }
}

void Writer::Impl::write_batch(std::vector<PendingTopic>& topics, std::map<std::string, std::string>& metadata,
                               std::deque<Sample>& samples) {
  sqlite::Connection& c = *db;
  std::map<std::int64_t, std::int64_t> last_ids;  ///< per instance row id, its last message id
  std::int64_t batch_last_id = 0;
  c.exec("BEGIN IMMEDIATE", "start a batch of samples");
  try {
    for (const PendingTopic& t : topics) {
      c.query("INSERT INTO topics (id, name, type, serialization_format, key_name) VALUES (?1, ?2, ?3, ?4, ?5)",
              "add topic " + t.name)
          .bind(1, t.id)
          .bind(2, t.name)
          .bind(3, t.type)
          .bind(4, t.encoding)
          .bind(5, t.key_name)
          .run();
    }
    for (const auto& [key, value] : metadata) {
      c.query("INSERT INTO metadata (key, value) VALUES (?1, ?2) ON CONFLICT (key) DO UPDATE SET value = ?2",
              "set metadata " + key)
          .bind(1, key)
          .bind(2, value)
          .run();
    }
    for (const Sample& s : samples) {
      const std::int64_t instance = instance_id(s);
      const std::int64_t writer = writer_id(s);
      if (writer_instances.emplace(writer, instance).second) {
        c.query("INSERT OR IGNORE INTO writer_instances (writer_id, instance_id) VALUES (?1, ?2)",
                "add a writer's instance")
            .bind(1, writer)
            .bind(2, instance)
            .run();
      }
      c.query("INSERT INTO messages (topic_id, instance_id, writer_id, sequence, source_ns, receive_ns, kind, data) "
              "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
              "add a sample")
          .bind(1, s.topic)
          .bind(2, instance)
          .bind(3, writer)
          .bind(4, s.sequence)
          .bind(5, s.source_ns)
          .bind(6, s.receive_ns)
          .bind(7, static_cast<int>(s.kind))
          .bind_unowned(8, s.payload)
          .run();
      batch_last_id = sqlite3_last_insert_rowid(c.handle());
      last_ids[instance] = batch_last_id;
    }
    if (!samples.empty()) {
      // Where each instance stands at the batch's end: what Reader::latest starts from.
      const Nanoseconds end_ns = samples.back().receive_ns;
      for (const auto& [instance, last] : last_ids) {
        c.query("INSERT OR REPLACE INTO instance_marks (instance_id, end_ns, last_id) VALUES (?1, ?2, ?3)",
                "mark an instance")
            .bind(1, instance)
            .bind(2, end_ns)
            .bind(3, last)
            .run();
      }
      c.query("INSERT OR REPLACE INTO batches (end_ns, last_id) VALUES (?1, ?2)", "mark a batch")
          .bind(1, end_ns)
          .bind(2, batch_last_id)
          .run();
    }
    c.exec("COMMIT", "commit a batch of samples");
  } catch (...) {
    if (c.in_transaction()) sqlite3_exec(c.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
    // The rows of this batch are gone: forget the ids handed out in it.
    instance_ids.clear();
    writer_ids.clear();
    writer_instances.clear();
    throw;
  }
}

std::int64_t Writer::Impl::instance_id(const Sample& s) {
  const auto at = std::pair(s.topic, s.instance);
  if (const auto it = instance_ids.find(at); it != instance_ids.end()) return it->second;
  sqlite::Connection& c = *db;
  // An instance first seen without a decodable key gets it from a later sample.
  c.query("INSERT INTO instances (topic_id, key, handle) VALUES (?1, ?2, ?3) "
          "ON CONFLICT (topic_id, handle) DO UPDATE SET key = ?2 WHERE key = ''",
          "add an instance")
      .bind(1, s.topic)
      .bind(2, s.key)
      .bind(3, std::span<const std::uint8_t>(s.instance))
      .run();
  auto q = c.query("SELECT id FROM instances WHERE topic_id = ?1 AND handle = ?2", "find an instance");
  q.bind(1, s.topic).bind(2, std::span<const std::uint8_t>(s.instance));
  q.step();
  const std::int64_t id = q.integer(0);
  // Keep asking the file until the key is known.
  if (!s.key.empty()) instance_ids.emplace(at, id);
  return id;
}

std::int64_t Writer::Impl::writer_id(const Sample& s) {
  const auto at = std::pair(s.topic, s.writer);
  if (const auto it = writer_ids.find(at); it != writer_ids.end()) return it->second;
  sqlite::Connection& c = *db;
  c.query("INSERT OR IGNORE INTO writers (topic_id, guid) VALUES (?1, ?2)", "add a writer")
      .bind(1, s.topic)
      .bind(2, std::span<const std::uint8_t>(s.writer))
      .run();
  auto q = c.query("SELECT id FROM writers WHERE topic_id = ?1 AND guid = ?2", "find a writer");
  q.bind(1, s.topic).bind(2, std::span<const std::uint8_t>(s.writer));
  q.step();
  return writer_ids.emplace(at, q.integer(0)).first->second;
}

Writer::Writer(const std::filesystem::path& file, Metadata metadata, WriterOptions options)
    : impl_(std::make_unique<Impl>()) {
  impl_->file = file;
  impl_->options = options;
  if (std::error_code ec; std::filesystem::exists(file, ec)) {
    throw std::runtime_error(fmt::format("{}: already exists; a recording is never overwritten", file.string()));
  }
  if (!file.parent_path().empty()) {
    std::error_code ec;
    std::filesystem::create_directories(file.parent_path(), ec);
    if (ec) throw std::runtime_error(fmt::format("{}: cannot create its folder: {}", file.string(), ec.message()));
  }
  impl_->db = std::make_unique<sqlite::Connection>(file, false, "a new recording");
  sqlite::Connection& c = *impl_->db;
  // Large pages: camera frames take fewer overflow pages; WAL before the first table.
  c.exec("PRAGMA page_size = 16384", "set the page size");
  c.exec("PRAGMA cache_size = -65536", "set the cache size");
  sqlite::use_wal(c);
  sqlite::migrate(c, detail::migrations(), detail::kWhat);
  if (metadata.start_ns == 0) metadata.start_ns = now_ns();
  impl_->new_metadata = detail::to_rows(metadata);
  impl_->thread = std::thread([impl = impl_.get()] { impl->run(); });
}

Writer::~Writer() {
  if (!impl_) return;
  try {
    close();
  } catch (const std::exception& e) {
    log::get("recording")->error("{}", e.what());
  }
}

Writer::Writer(Writer&&) noexcept = default;
Writer& Writer::operator=(Writer&& other) noexcept {
  if (this != &other) {
    if (impl_) {
      try {
        close();
      } catch (const std::exception& e) {
        log::get("recording")->error("{}", e.what());
      }
    }
    impl_ = std::move(other.impl_);
  }
  return *this;
}

int Writer::topic(std::string_view name, std::string_view type, std::string_view key_name,
                  std::string_view encoding) {
  const std::lock_guard lock(impl_->mutex);
  if (const auto it = impl_->topic_ids.find(name); it != impl_->topic_ids.end()) return it->second;
  const int id = static_cast<int>(impl_->topic_ids.size()) + 1;
  impl_->topic_ids.emplace(std::string(name), id);
  impl_->new_topics.push_back(
      {id, std::string(name), std::string(type), std::string(encoding), std::string(key_name)});
  return id;
}

bool Writer::write(Sample sample) {
  Impl& w = *impl_;
  const std::size_t bytes = footprint(sample);
  bool flush_now = false;
  {
    const std::lock_guard lock(w.mutex);
    if (w.closed || !w.failure.empty() || w.queued_bytes + bytes > w.options.max_queued_bytes) {
      ++w.stats.dropped;
      return false;
    }
    if (sample.receive_ns == 0) sample.receive_ns = now_ns();
    sample.receive_ns = std::max(sample.receive_ns, w.last_receive_ns);
    w.last_receive_ns = sample.receive_ns;
    w.queue.push_back(std::move(sample));
    w.queued_bytes += bytes;
    w.stats.queued = static_cast<std::int64_t>(w.queue.size());
    flush_now = w.queued_bytes >= kEarlyCommitBytes;
  }
  if (flush_now) w.wake.notify_one();
  return true;
}

void Writer::set_metadata(std::string_view key, std::string_view value) {
  const std::lock_guard lock(impl_->mutex);
  impl_->new_metadata[std::string(key)] = std::string(value);
}

WriterStats Writer::stats() const {
  const std::lock_guard lock(impl_->mutex);
  return impl_->stats;
}

void Writer::close() {
  Impl& w = *impl_;
  {
    const std::lock_guard lock(w.mutex);
    if (w.closed) return;
    w.closed = true;
    w.stopping = true;
    w.new_metadata["end_ns"] = std::to_string(now_ns());
  }
  w.wake.notify_one();
  if (w.thread.joinable()) w.thread.join();
  const std::string failure = [&] {
    const std::lock_guard lock(w.mutex);
    return w.failure;
  }();
  try {
    w.db->exec("PRAGMA wal_checkpoint(TRUNCATE)", "move the journal into the file");
  } catch (const std::exception& e) {
    log::get("recording")->warn("{}", e.what());
  }
  w.db.reset();
  if (!failure.empty()) throw std::runtime_error(failure);
}

const std::filesystem::path& Writer::path() const { return impl_->file; }

}  // namespace sunfleet::recording
