#include <sunfleet/recording/reader.hpp>

#include <algorithm>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <unistd.h>
#include <utility>

#include <fmt/format.h>

#include <sunfleet/log/log.hpp>
#include <sunfleet/sqlite/schema.hpp>
#include <sunfleet/sqlite/sqlite.hpp>

#include "schema.hpp"

namespace sunfleet::recording {

namespace {

constexpr const char* kSelectMessage =
    "SELECT id, topic_id, instance_id, writer_id, sequence, source_ns, receive_ns, kind, {} FROM messages ";

Handle to_handle(const std::vector<std::uint8_t>& bytes) {
  Handle h{};
  std::copy_n(bytes.begin(), std::min(bytes.size(), h.size()), h.begin());
  return h;
}

struct Instance {
  int topic = 0;
  std::string key;
  Handle handle{};
};

/// A statement of its own (not the connection's cache): a cursor keeps it stepping while other
/// queries run on the same connection.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &statement_, nullptr) != SQLITE_OK) statement_ = nullptr;
  }
  ~Statement() { sqlite3_finalize(statement_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  sqlite3_stmt* get() const { return statement_; }

 private:
  sqlite3_stmt* statement_ = nullptr;
};

}  // namespace

struct Reader::Impl {
  std::filesystem::path file;
  std::unique_ptr<sqlite::Connection> db;
  int schema_version = 0;
  Metadata metadata;
  std::vector<Topic> topics;
  std::map<std::int64_t, Instance> instances;
  std::map<std::int64_t, Handle> writers;
  Nanoseconds first_ns = 0;
  Nanoseconds last_ns = 0;
  std::int64_t last_id = 0;
  mutable std::mutex problems_mutex;
  mutable std::vector<std::string> problems;

  void problem(std::string message) const {
    log::get("recording")->warn("{}", message);
    const std::lock_guard lock(problems_mutex);
    if (std::find(problems.begin(), problems.end(), message) == problems.end()) problems.push_back(std::move(message));
  }

  std::string error() const { return sqlite3_errmsg(db->handle()); }

  /// Runs `read` and turns a damaged file's error into a problem instead of an exception.
  template <class F>
  bool tolerate(std::string_view what, F&& read) const {
    try {
      read();
      return true;
    } catch (const std::runtime_error& e) {
      problem(fmt::format("{} cannot be read, left out: {}", what, e.what()));
      return false;
    }
  }

  void open();
  void read_header();
  Sample row(sqlite3_stmt* s, bool payload) const;
  /// The first id whose receive time is at or after `t` (last_id + 1: none).
  std::int64_t first_id_at(Nanoseconds t) const;
};

void Reader::Impl::open() {
  if (std::error_code ec; !std::filesystem::is_regular_file(file, ec)) {
    throw std::runtime_error(fmt::format("{}: no such recording file", file.string()));
  }
  // Read-write when allowed, so that SQLite can recover the journal a killed recorder left.
  const bool writable = ::access(file.c_str(), W_OK) == 0 &&
                        ::access(file.parent_path().empty() ? "." : file.parent_path().c_str(), W_OK) == 0;
  db = std::make_unique<sqlite::Connection>(file, !writable, "a recording");
  try {
    schema_version = sqlite::stored_version(*db, detail::kWhat);
  } catch (const std::runtime_error& e) {
    const int code = db->last_error() & 0xff;
    if (code == SQLITE_NOTADB) {
      throw std::runtime_error(fmt::format("{}: not a SQLite file, so not a sunfleet recording", file.string()));
    }
    if (code != SQLITE_CORRUPT) throw;
    // SQLite refuses a file shorter than its header says (a truncated copy) unless the schema is
    // "writable"; this reader never writes the schema, and then reads every page still there.
    const std::string first_error = error();
    db->exec("PRAGMA writable_schema = ON", "read a damaged file");
    try {
      schema_version = sqlite::stored_version(*db, detail::kWhat);
    } catch (const std::runtime_error&) {
      throw std::runtime_error(
          fmt::format("{}: the file's table list is damaged, nothing can be read ({})", file.string(), first_error));
    }
    problem(fmt::format("{}: damaged or truncated ({}); reading what is left", file.string(), first_error));
  }
  if (schema_version == 0) {
    throw std::runtime_error(fmt::format("{}: empty, not a sunfleet recording", file.string()));
  }
  sqlite::refuse_newer(schema_version, kSchemaVersion, file);
  if (schema_version < kSchemaVersion) {
    if (!writable) {
      throw std::runtime_error(fmt::format("{}: recording schema {} needs migrating to {}; make the file writable",
                                           file.string(), schema_version, kSchemaVersion));
    }
    sqlite::migrate(*db, detail::migrations(), detail::kWhat);
    schema_version = kSchemaVersion;
  }
  read_header();
}

void Reader::Impl::read_header() {
  sqlite::Connection& c = *db;
  const std::string name = file.string();
  tolerate(name + ": the metadata", [&] {
    std::map<std::string, std::string> rows;
    auto q = c.query("SELECT key, value FROM metadata", "read the metadata");
    while (q.step()) rows[q.text(0)] = q.text(1);
    metadata = detail::from_rows(std::move(rows));
  });
  if (!tolerate(name + ": the topic list", [&] {
        auto q = c.query("SELECT id, name, type, serialization_format, key_name FROM topics ORDER BY id",
                         "read the topics");
        while (q.step()) {
          topics.push_back({.id = static_cast<int>(q.integer(0)),
                            .name = q.text(1),
                            .type = q.text(2),
                            .encoding = q.text(3),
                            .key_name = q.text(4)});
        }
      })) {
    throw std::runtime_error(fmt::format("{}: the topic list is damaged, no sample can be told apart", name));
  }
  tolerate(name + ": the instance list (samples lose their keys)", [&] {
    auto q = c.query("SELECT id, topic_id, key, handle FROM instances", "read the instances");
    while (q.step()) {
      instances[q.integer(0)] = {static_cast<int>(q.integer(1)), q.text(2), to_handle(q.blob(3))};
    }
  });
  tolerate(name + ": the writer list", [&] {
    auto q = c.query("SELECT id, guid FROM writers", "read the writers");
    while (q.step()) writers[q.integer(0)] = to_handle(q.blob(1));
  });
  // Both ends through the ids, along which receive times never decrease.
  tolerate(name + ": the first sample", [&] {
    auto q = c.query("SELECT receive_ns FROM messages ORDER BY id LIMIT 1", "read the first sample");
    if (q.step()) first_ns = q.integer(0);
  });
  tolerate(name + ": the last sample", [&] {
    auto q = c.query("SELECT receive_ns, id FROM messages ORDER BY id DESC LIMIT 1", "read the last sample");
    if (q.step()) {
      last_ns = q.integer(0);
      last_id = q.integer(1);
    }
  });
}

Sample Reader::Impl::row(sqlite3_stmt* s, bool payload) const {
  Sample out;
  out.id = sqlite3_column_int64(s, 0);
  out.topic = sqlite3_column_int(s, 1);
  if (const auto it = instances.find(sqlite3_column_int64(s, 2)); it != instances.end()) {
    out.key = it->second.key;
    out.instance = it->second.handle;
  }
  if (const auto it = writers.find(sqlite3_column_int64(s, 3)); it != writers.end()) out.writer = it->second;
  out.sequence = sqlite3_column_int64(s, 4);
  out.source_ns = sqlite3_column_int64(s, 5);
  out.receive_ns = sqlite3_column_int64(s, 6);
  out.kind = static_cast<SampleKind>(sqlite3_column_int(s, 7));
  if (payload) {
    const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(s, 8));
    const int size = sqlite3_column_bytes(s, 8);
    if (data != nullptr && size > 0) out.payload.assign(data, data + size);
  }
  return out;
}

std::int64_t Reader::Impl::first_id_at(Nanoseconds t) const {
  // Receive times never decrease along the ids: the first id at or after `t` is a bisection.
  sqlite::Connection& c = *db;
  std::int64_t lo = 1;
  std::int64_t hi = last_id + 1;
  while (lo < hi) {
    const std::int64_t mid = lo + (hi - lo) / 2;
    std::optional<Nanoseconds> at;
    tolerate(file.string() + ": a sample's time", [&] {
      auto q = c.query("SELECT receive_ns FROM messages WHERE id >= ?1 ORDER BY id LIMIT 1", "read a sample's time");
      q.bind(1, mid);
      if (q.step()) at = q.integer(0);
    });
    if (at && *at < t) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo;
}

// --- Cursor -----------------------------------------------------------------------------------

struct Cursor::Impl {
  const Reader::Impl* reader = nullptr;
  Filter filter;
  std::unique_ptr<Statement> statement;
  bool active = false;
  bool done = false;
  std::int64_t next_id = 1;

  std::optional<Sample> next();
  void skip_damage();
};

void Cursor::Impl::skip_damage() {
  // Probe further and further ahead for a row that can be read again: as far as the last id the
  // index knows, or (index lost too) far beyond any recording's length.
  const std::int64_t bad = next_id;
  const std::string message = reader->error();
  const std::int64_t limit = reader->last_id > bad ? reader->last_id : bad + (std::int64_t{1} << 40);
  sqlite::Connection& c = *reader->db;
  std::optional<std::int64_t> resume;
  for (std::int64_t step = 1; bad + step <= limit && !resume; step *= 2) {
    try {
      auto q = c.query("SELECT id FROM messages WHERE id >= ?1 ORDER BY id LIMIT 1", "probe a row");
      q.bind(1, bad + step);
      if (!q.step()) break;
      resume = q.integer(0);
    } catch (const std::runtime_error&) {
    }
  }
  if (!resume) {
    reader->problem(fmt::format("{}: the samples from {} on cannot be read ({}); the file ends there for this reader",
                                reader->file.string(), bad, message));
    done = true;
    return;
  }
  reader->problem(fmt::format("{}: samples {} to {} cannot be read ({}); skipped", reader->file.string(), bad,
                              *resume - 1, message));
  next_id = *resume;
}

std::optional<Sample> Cursor::Impl::next() {
  while (!done) {
    sqlite3_stmt* s = statement->get();
    if (s == nullptr) {
      reader->problem(fmt::format("{}: the samples cannot be read: {}", reader->file.string(), reader->error()));
      done = true;
      break;
    }
    if (!active) {
      sqlite3_reset(s);
      sqlite3_bind_int64(s, 1, next_id);
      active = true;
    }
    const int rc = sqlite3_step(s);
    if (rc == SQLITE_DONE) {
      done = true;
      break;
    }
    if (rc != SQLITE_ROW) {
      sqlite3_reset(s);
      active = false;
      skip_damage();
      continue;
    }
    next_id = sqlite3_column_int64(s, 0) + 1;
    const Nanoseconds t = sqlite3_column_int64(s, 6);
    if (filter.to && t > *filter.to) {
      done = true;
      break;
    }
    if (filter.from && t < *filter.from) continue;
    if (const int kind = sqlite3_column_int(s, 7); kind < 0 || kind > 2) {
      reader->problem(fmt::format("{}: sample {} has kind {}, which is none of data, disposed, unregistered; "
                                  "skipped",
                                  reader->file.string(), next_id - 1, kind));
      continue;
    }
    // The payload's overflow pages were read by the step: a damaged one failed it above.
    return reader->row(s, filter.payload);
  }
  if (statement && statement->get()) sqlite3_reset(statement->get());
  active = false;
  return std::nullopt;
}

Cursor::Cursor(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Cursor::~Cursor() = default;
Cursor::Cursor(Cursor&&) noexcept = default;
Cursor& Cursor::operator=(Cursor&&) noexcept = default;

std::optional<Sample> Cursor::next() { return impl_->next(); }

void Cursor::seek(Nanoseconds t) {
  if (impl_->filter.from) t = std::max(t, *impl_->filter.from);
  if (impl_->statement && impl_->statement->get()) sqlite3_reset(impl_->statement->get());
  impl_->active = false;
  impl_->done = false;
  impl_->next_id = impl_->reader->first_id_at(t);
}

// --- Reader -----------------------------------------------------------------------------------

Reader::Reader(const std::filesystem::path& file) : impl_(std::make_unique<Impl>()) {
  impl_->file = file;
  impl_->open();
}

Reader::~Reader() = default;
Reader::Reader(Reader&&) noexcept = default;
Reader& Reader::operator=(Reader&&) noexcept = default;

const std::filesystem::path& Reader::path() const { return impl_->file; }
int Reader::schema_version() const { return impl_->schema_version; }
const Metadata& Reader::metadata() const { return impl_->metadata; }
const std::vector<Topic>& Reader::topics() const { return impl_->topics; }

const Topic* Reader::topic(int id) const {
  for (const Topic& t : impl_->topics)
    if (t.id == id) return &t;
  return nullptr;
}

const Topic* Reader::topic(std::string_view name) const {
  for (const Topic& t : impl_->topics)
    if (t.name == name) return &t;
  return nullptr;
}

Nanoseconds Reader::first_ns() const { return impl_->first_ns; }
Nanoseconds Reader::last_ns() const { return impl_->last_ns; }

Cursor Reader::cursor(Filter filter) const {
  auto c = std::make_unique<Cursor::Impl>();
  c->reader = impl_.get();
  const auto in_list = [](const auto& ids) {
    std::string out;
    for (const auto id : ids) out += fmt::format("{}{}", out.empty() ? "" : ", ", id);
    // Names that match nothing select nothing: they must not widen the filter to everything.
    return out.empty() ? std::string("-1") : out;
  };
  std::string where;
  std::set<int> topics;
  for (const std::string& name : filter.topics) {
    const Topic* t = topic(name);
    topics.insert(t ? t->id : -1);
  }
  if (!filter.topics.empty()) where += " AND topic_id IN (" + in_list(topics) + ")";
  std::set<std::int64_t> instances;
  if (!filter.keys.empty()) {
    for (const auto& [id, instance] : impl_->instances) {
      const bool topic_wanted = topics.empty() || topics.contains(instance.topic);
      if (topic_wanted && std::find(filter.keys.begin(), filter.keys.end(), instance.key) != filter.keys.end())
        instances.insert(id);
    }
    where += " AND instance_id IN (" + in_list(instances) + ")";
  }
  const std::string select = fmt::format(kSelectMessage, filter.payload ? "data" : "NULL");
  // Topic and instance are selected in the WHERE clause, so SQLite never reads the payload of a
  // row that is not wanted (a camera frame's overflow pages under a telemetry cursor).
  c->statement = std::make_unique<Statement>(impl_->db->handle(), select + "WHERE id >= ?1" + where + " ORDER BY id");
  c->filter = std::move(filter);
  if (c->filter.from) {
    c->next_id = impl_->first_id_at(*c->filter.from);
  }
  return Cursor(std::move(c));
}

std::vector<Sample> Reader::latest(std::string_view topic_name, Nanoseconds t, bool payload) const {
  std::vector<Sample> out;
  const Topic* t_info = topic(topic_name);
  if (t_info == nullptr) return out;
  std::set<std::int64_t> wanted;
  for (const auto& [id, instance] : impl_->instances)
    if (instance.topic == t_info->id) wanted.insert(id);
  if (wanted.empty()) return out;
  sqlite::Connection& c = *impl_->db;
  const std::string what = fmt::format("{}: the last samples of {}", impl_->file.string(), topic_name);
  std::map<std::int64_t, std::int64_t> last;  ///< instance -> its last id by t
  impl_->tolerate(what, [&] {
    // The commit that holds t: the rows after the last batch that ended by t, up to t.
    std::int64_t after = 0;
    auto batch = c.query("SELECT last_id FROM batches WHERE end_ns <= ?1 ORDER BY end_ns DESC LIMIT 1",
                         "find the batch before a time");
    batch.bind(1, t);
    if (batch.step()) after = batch.integer(0);
    const std::int64_t until = t == std::numeric_limits<Nanoseconds>::max() ? impl_->last_id
                                                                           : impl_->first_id_at(t + 1) - 1;
    auto rows = c.query("SELECT id, instance_id FROM messages WHERE id > ?1 AND id <= ?2 AND topic_id = ?3",
                        "read the samples of a batch");
    rows.bind(1, after).bind(2, until).bind(3, t_info->id);
    while (rows.step()) last[rows.integer(1)] = rows.integer(0);
    // The others stand where their mark of an earlier commit says.
    for (const std::int64_t instance : wanted) {
      if (last.contains(instance)) continue;
      auto mark = c.query(
          "SELECT last_id FROM instance_marks WHERE instance_id = ?1 AND end_ns <= ?2 ORDER BY end_ns DESC LIMIT 1",
          "find an instance's mark");
      mark.bind(1, instance).bind(2, t);
      if (mark.step()) last[instance] = mark.integer(0);
    }
  });
  const Statement by_id(c.handle(), fmt::format(kSelectMessage, payload ? "data" : "NULL") + "WHERE id = ?1");
  for (const auto& entry : last) {
    const std::int64_t id = entry.second;  // a plain variable: clang 14 lambdas cannot capture bindings
    impl_->tolerate(fmt::format("{} (sample {})", what, id), [&] {
      if (by_id.get() == nullptr) throw std::runtime_error(impl_->error());
      sqlite3_reset(by_id.get());
      sqlite3_bind_int64(by_id.get(), 1, id);
      const int rc = sqlite3_step(by_id.get());
      if (rc == SQLITE_ROW) {
        if (const int kind = sqlite3_column_int(by_id.get(), 7); kind < 0 || kind > 2)
          throw std::runtime_error(fmt::format("kind {} is none of data, disposed, unregistered", kind));
        out.push_back(impl_->row(by_id.get(), payload));
      } else if (rc != SQLITE_DONE) {
        throw std::runtime_error(impl_->error());
      }
    });
  }
  if (by_id.get() != nullptr) sqlite3_reset(by_id.get());
  std::sort(out.begin(), out.end(), [](const Sample& a, const Sample& b) { return a.key < b.key; });
  return out;
}

std::vector<Reader::WriterInfo> Reader::writers() const {
  std::vector<WriterInfo> out;
  impl_->tolerate(impl_->file.string() + ": the writer list", [&] {
    auto q = impl_->db->query(
        "SELECT w.id, t.name, w.guid, wi.instance_id FROM writers w JOIN topics t ON t.id = w.topic_id "
        "LEFT JOIN writer_instances wi ON wi.writer_id = w.id ORDER BY w.id",
        "read the writers");
    std::int64_t current = -1;
    while (q.step()) {
      if (q.integer(0) != current) {
        current = q.integer(0);
        out.push_back({.topic = q.text(1), .guid = to_handle(q.blob(2)), .keys = {}});
      }
      if (!q.is_null(3)) {
        if (const auto it = impl_->instances.find(q.integer(3)); it != impl_->instances.end())
          out.back().keys.push_back(it->second.key);
      }
    }
  });
  for (WriterInfo& w : out) std::sort(w.keys.begin(), w.keys.end());
  return out;
}

Summary Reader::summary() const {
  Summary s;
  s.schema_version = impl_->schema_version;
  s.closed_cleanly = impl_->metadata.end_ns.has_value();
  s.first_ns = impl_->first_ns;
  s.last_ns = impl_->last_ns;
  for (const char* suffix : {"", "-wal"}) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(impl_->file.string() + suffix, ec);
    if (!ec) s.file_bytes += size;
  }
  std::map<int, TopicSummary> by_topic;
  for (const Topic& t : impl_->topics) by_topic[t.id].topic = t;
  const bool counted = impl_->tolerate(impl_->file.string() + ": the sample counts", [&] {
    auto q = impl_->db->query(
        "SELECT topic_id, count(*), sum(length(data)), min(receive_ns), max(receive_ns) FROM messages "
        "GROUP BY topic_id",
        "count the samples");
    while (q.step()) {
      TopicSummary& t = by_topic[static_cast<int>(q.integer(0))];
      t.samples = q.integer(1);
      t.bytes = q.integer(2);
      t.first_ns = q.integer(3);
      t.last_ns = q.integer(4);
    }
  });
  if (!counted) {
    // A damaged file: count what a cursor can still read.
    for (auto& [id, t] : by_topic) t = TopicSummary{.topic = t.topic};
    Cursor all = cursor({.payload = false});
    while (auto sample = all.next()) {
      TopicSummary& t = by_topic[sample->topic];
      if (t.samples++ == 0) t.first_ns = sample->receive_ns;
      t.last_ns = sample->receive_ns;
    }
  }
  std::set<std::string> vehicles;
  for (const auto& [id, instance] : impl_->instances) {
    TopicSummary& t = by_topic[instance.topic];
    t.keys.push_back(instance.key);
    if (t.topic.key_name == "vehicle_id" && !instance.key.empty()) vehicles.insert(instance.key);
  }
  for (auto& [id, t] : by_topic) {
    std::sort(t.keys.begin(), t.keys.end());
    s.samples += t.samples;
    s.topics.push_back(std::move(t));
  }
  s.vehicles.assign(vehicles.begin(), vehicles.end());
  return s;
}

std::vector<std::string> Reader::problems() const {
  const std::lock_guard lock(impl_->problems_mutex);
  return impl_->problems;
}

}  // namespace sunfleet::recording
