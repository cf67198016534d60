// The recording format on real SQLite files: round trip, recorded order, seeking by time, the
// latest sample per instance, metadata, and damaged or foreign files read as far as they go.
#include <gtest/gtest.h>

#include <sqlite3.h>

#include <chrono>
#include <fstream>
#include <map>
#include <random>
#include <thread>

#include <sunfleet/recording/reader.hpp>
#include <sunfleet/recording/writer.hpp>

namespace {

namespace rec = sunfleet::recording;
namespace fs = std::filesystem;

fs::path temp_file(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("sunfleet-recording-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / name;
  fs::remove(file);
  fs::remove(file.string() + "-wal");
  fs::remove(file.string() + "-shm");
  return file;
}

rec::Handle handle(std::uint8_t n) {
  rec::Handle h{};
  h.fill(n);
  return h;
}

rec::Sample sample(int topic, const std::string& key, std::uint8_t instance, std::int64_t seq, rec::Nanoseconds t,
                   std::size_t bytes) {
  rec::Sample s;
  s.topic = topic;
  s.key = key;
  s.instance = handle(instance);
  s.writer = handle(static_cast<std::uint8_t>(100 + instance));
  s.sequence = seq;
  s.source_ns = t - 1000;
  s.receive_ns = t;
  s.payload.assign(bytes, static_cast<std::uint8_t>(seq));
  return s;
}

constexpr rec::Nanoseconds kT0 = 1'700'000'000'000'000'000;
constexpr rec::Nanoseconds kMs = 1'000'000;

/// Two vehicles' telemetry at 50 Hz for `seconds`, plus a frame of one of them every second.
fs::path write_fleet(const std::string& name, int seconds) {
  const fs::path file = temp_file(name);
  rec::Writer w(file, {.mission_id = "m1", .field_name = "f.json", .field_json = "{}", .fleet = {"uav1", "uav2"}});
  const int telemetry = w.topic("sunfleet/telemetry", "sunfleet::msg::Telemetry", "vehicle_id");
  const int camera = w.topic("sunfleet/camera", "sunfleet::msg::CameraFrame", "vehicle_id");
  std::int64_t seq = 0;
  for (int i = 0; i < seconds * 50; ++i) {
    const rec::Nanoseconds t = kT0 + i * 20 * kMs;
    EXPECT_TRUE(w.write(sample(telemetry, "uav1", 1, ++seq, t, 200)));
    EXPECT_TRUE(w.write(sample(telemetry, "uav2", 2, seq, t + kMs, 200)));
    if (i % 50 == 0) {
      EXPECT_TRUE(w.write(sample(camera, "uav1", 3, i / 50 + 1, t + 2 * kMs, 50'000)));
    }
  }
  w.close();
  return file;
}

TEST(Recording, RoundTripKeepsEverySampleInRecordedOrder) {
  const fs::path file = write_fleet("round_trip.sfrec", 4);
  const rec::Reader r(file);
  EXPECT_EQ(r.schema_version(), rec::kSchemaVersion);
  EXPECT_EQ(r.metadata().mission_id, "m1");
  EXPECT_EQ(r.metadata().fleet, (std::vector<std::string>{"uav1", "uav2"}));
  EXPECT_TRUE(r.metadata().end_ns.has_value());
  ASSERT_EQ(r.topics().size(), 2U);
  EXPECT_EQ(r.topic("sunfleet/camera")->type, "sunfleet::msg::CameraFrame");
  auto c = r.cursor();
  std::int64_t count = 0;
  rec::Nanoseconds last = 0;
  std::int64_t last_id = 0;
  while (auto s = c.next()) {
    ++count;
    EXPECT_GE(s->receive_ns, last);
    EXPECT_EQ(s->id, last_id + 1);
    last = s->receive_ns;
    last_id = s->id;
    if (s->topic == r.topic("sunfleet/camera")->id) {
      EXPECT_EQ(s->payload.size(), 50'000U);
      EXPECT_EQ(s->key, "uav1");
      EXPECT_EQ(s->instance, handle(3));
    }
  }
  EXPECT_EQ(count, 4 * 50 * 2 + 4);
  const rec::Summary sum = r.summary();
  EXPECT_TRUE(sum.closed_cleanly);
  EXPECT_EQ(sum.samples, count);
  EXPECT_EQ(sum.vehicles, (std::vector<std::string>{"uav1", "uav2"}));
  EXPECT_TRUE(r.problems().empty());
}

TEST(Recording, FiltersByTopicKeyAndTime) {
  const fs::path file = write_fleet("filter.sfrec", 2);
  const rec::Reader r(file);
  auto c = r.cursor({.topics = {"sunfleet/telemetry"},
                     .keys = {"uav2"},
                     .from = kT0 + 500 * kMs,
                     .to = kT0 + 1000 * kMs,
                     .payload = false});
  int n = 0;
  while (auto s = c.next()) {
    ++n;
    EXPECT_EQ(s->key, "uav2");
    EXPECT_TRUE(s->payload.empty());
    EXPECT_GE(s->receive_ns, kT0 + 500 * kMs);
    EXPECT_LE(s->receive_ns, kT0 + 1000 * kMs);
  }
  // uav2 at t0 + 20 ms i + 1 ms, i = 25 .. 49.
  EXPECT_EQ(n, 25);
}

TEST(Recording, SeekGoesBackAndForthByTime) {
  const fs::path file = write_fleet("seek.sfrec", 3);
  const rec::Reader r(file);
  auto c = r.cursor();
  c.seek(kT0 + 2000 * kMs);
  auto s = c.next();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->receive_ns, kT0 + 2000 * kMs);
  c.seek(kT0 + 10 * kMs);
  s = c.next();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->receive_ns, kT0 + 20 * kMs);
  c.seek(kT0 + 3600LL * 1000 * kMs);
  EXPECT_FALSE(c.next());
}

TEST(Recording, LatestGivesEachInstanceAtAMoment) {
  const fs::path file = write_fleet("latest.sfrec", 2);
  const rec::Reader r(file);
  const auto at = r.latest("sunfleet/telemetry", kT0 + 1000 * kMs + 500'000);
  ASSERT_EQ(at.size(), 2U);
  EXPECT_EQ(at[0].key, "uav1");
  EXPECT_EQ(at[0].receive_ns, kT0 + 1000 * kMs);
  EXPECT_EQ(at[1].key, "uav2");
  EXPECT_EQ(at[1].receive_ns, kT0 + 980 * kMs + kMs);
  EXPECT_TRUE(r.latest("sunfleet/nothing", kT0).empty());
}

TEST(Recording, WriterMakesReceiveTimesNonDecreasingAndRefusesAnExistingFile) {
  const fs::path file = temp_file("order.sfrec");
  {
    rec::Writer w(file, {});
    const int t = w.topic("a", "sunfleet::msg::Command", "vehicle_id");
    w.write(sample(t, "v", 1, 1, kT0 + 10, 4));
    w.write(sample(t, "v", 1, 2, kT0 + 5, 4));
    w.write(sample(t, "v", 1, 3, 0, 4));
    w.close();
    EXPECT_EQ(w.stats().written, 3);
  }
  const rec::Reader r(file);
  auto c = r.cursor();
  EXPECT_EQ(c.next()->receive_ns, kT0 + 10);
  EXPECT_EQ(c.next()->receive_ns, kT0 + 10);
  EXPECT_GT(c.next()->receive_ns, kT0 + 10);
  EXPECT_THROW(rec::Writer(file, {}), std::runtime_error);
}

TEST(Recording, QueueLimitCountsRefusedSamples) {
  const fs::path file = temp_file("full.sfrec");
  rec::Writer w(file, {}, {.commit_interval = std::chrono::milliseconds(10'000), .max_queued_bytes = 300'000});
  const int t = w.topic("sunfleet/camera", "sunfleet::msg::CameraFrame", "vehicle_id");
  int refused = 0;
  for (int i = 0; i < 10; ++i) refused += w.write(sample(t, "v", 1, i, kT0 + i, 100'000)) ? 0 : 1;
  EXPECT_GT(refused, 0);
  EXPECT_EQ(w.stats().dropped, refused);
  w.close();
  EXPECT_EQ(w.stats().written, 10 - refused);
}

void exec(const fs::path& file, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  sqlite3_close(db);
}

/// The last sample of every instance of `topic` by `t`, by reading the whole file in order.
std::map<std::string, rec::Nanoseconds> latest_by_scan(const rec::Reader& r, const std::string& topic,
                                                       rec::Nanoseconds t) {
  std::map<std::string, rec::Nanoseconds> out;
  for (auto c = r.cursor({.topics = {topic}, .payload = false}); auto s = c.next();)
    if (s->receive_ns <= t) out[s->key] = s->receive_ns;
  return out;
}

std::map<std::string, rec::Nanoseconds> as_map(const std::vector<rec::Sample>& samples) {
  std::map<std::string, rec::Nanoseconds> out;
  for (const rec::Sample& s : samples) out[s.key] = s.receive_ns;
  return out;
}

// Many small commits: an instance that stops early, one that starts late, samples sharing a
// batch's end time. Reader::latest goes by the per-commit marks; a version-1 file (per-sample
// indexes, no marks) is migrated on open and answers the same.
TEST(Recording, LatestAgreesWithAWholeScanAtEveryMomentAcrossCommitsAndAfterMigration) {
  const fs::path file = temp_file("latest_commits.sfrec");
  {
    rec::Writer w(file, {}, {.commit_interval = std::chrono::milliseconds(1)});
    const int t = w.topic("sunfleet/telemetry", "sunfleet::msg::Telemetry", "vehicle_id");
    for (int i = 0; i < 300; ++i) {
      const rec::Nanoseconds at = kT0 + i * 10 * kMs;
      if (i < 100) {
        EXPECT_TRUE(w.write(sample(t, "early", 1, i + 1, at, 20)));
      }
      if (i >= 200) {
        EXPECT_TRUE(w.write(sample(t, "late", 2, i + 1, at + kMs, 20)));
      }
      if (i % 3 == 0) {
        EXPECT_TRUE(w.write(sample(t, "steady", 3, i + 1, at + 2 * kMs, 20)));
      }
      if (i % 25 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(3));
    }
    w.close();
  }
  const auto check = [&](const char* what) {
    const rec::Reader r(file);
    EXPECT_EQ(r.schema_version(), rec::kSchemaVersion) << what;
    for (rec::Nanoseconds t = kT0 - kMs; t <= kT0 + 3010 * kMs; t += 7 * kMs) {
      ASSERT_EQ(as_map(r.latest("sunfleet/telemetry", t, false)), latest_by_scan(r, "sunfleet/telemetry", t))
          << what << " at +" << (t - kT0) / kMs << " ms";
    }
  };
  check("as written");
  exec(file,
       "DROP TABLE batches; DROP TABLE instance_marks; DELETE FROM schema_version WHERE version = 2;"
       "CREATE INDEX messages_time ON messages (receive_ns);"
       "CREATE INDEX messages_instance_time ON messages (instance_id, receive_ns);");
  check("migrated from version 1");
}


TEST(RecordingBadInput, MissingForeignAndNewerFilesAreNamed) {
  const auto message = [](const fs::path& f) {
    try {
      rec::Reader r(f);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("opened");
  };
  const fs::path missing = temp_file("missing.sfrec");
  EXPECT_NE(message(missing).find(missing.string() + ": no such recording file"), std::string::npos);

  const fs::path text = temp_file("text.sfrec");
  std::ofstream(text) << "hello, this is not a database at all, just some text that is long enough";
  EXPECT_NE(message(text).find("not a SQLite file"), std::string::npos) << message(text);

  const fs::path other = temp_file("other.db");
  exec(other, "CREATE TABLE t (x)");
  EXPECT_NE(message(other).find("not a sunfleet recording"), std::string::npos) << message(other);

  const fs::path newer = write_fleet("newer.sfrec", 1);
  exec(newer, "INSERT INTO schema_version VALUES (99, 'from the future', 0)");
  EXPECT_NE(message(newer).find("schema version 99 is newer"), std::string::npos) << message(newer);
}

/// Overwrites `bytes` bytes at `offset` with noise.
void scribble(const fs::path& file, std::uintmax_t offset, std::size_t bytes) {
  std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(static_cast<std::streamoff>(offset));
  std::mt19937 noise(7);
  for (std::size_t i = 0; i < bytes; ++i) f.put(static_cast<char>(noise()));
}

TEST(RecordingBadInput, ACorruptPageIsSkippedAndNamedTheRestIsRead) {
  const fs::path file = write_fleet("corrupt.sfrec", 20);
  // A leaf page in the middle of the messages table (16 KiB pages), as SQLite's dbstat lists it.
  std::int64_t page = 0;
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
    sqlite3_stmt* q = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(db,
                                 "SELECT pageno FROM dbstat WHERE name = 'messages' AND pagetype = 'leaf' "
                                 "ORDER BY pageno LIMIT 1 OFFSET (SELECT count(*) / 2 FROM dbstat "
                                 "WHERE name = 'messages' AND pagetype = 'leaf')",
                                 -1, &q, nullptr),
              SQLITE_OK)
        << sqlite3_errmsg(db);
    ASSERT_EQ(sqlite3_step(q), SQLITE_ROW);
    page = sqlite3_column_int64(q, 0);
    sqlite3_finalize(q);
    sqlite3_close(db);
  }
  scribble(file, static_cast<std::uintmax_t>(page - 1) * 16384, 16384);
  const rec::Reader r(file);
  auto c = r.cursor();
  std::int64_t read = 0;
  while (auto s = c.next()) ++read;
  const std::int64_t total = 20 * 50 * 2 + 20;
  EXPECT_GT(read, total / 3);
  EXPECT_LT(read, total);
  ASSERT_FALSE(r.problems().empty());
  EXPECT_NE(r.problems().front().find(file.string()), std::string::npos) << r.problems().front();
}

TEST(RecordingBadInput, ASampleOfAnUnknownKindIsSkippedAndNamed) {
  const fs::path file = write_fleet("kind.sfrec", 2);
  exec(file, "UPDATE messages SET kind = 7 WHERE id = 5");
  const rec::Reader r(file);
  std::int64_t read = 0;
  for (auto c = r.cursor(); auto s = c.next();) ++read;
  EXPECT_EQ(read, 2 * 50 * 2 + 2 - 1);
  ASSERT_FALSE(r.problems().empty());
  EXPECT_NE(r.problems().front().find("sample 5 has kind 7"), std::string::npos) << r.problems().front();
}

TEST(RecordingBadInput, ATruncatedFileGivesWhatItHolds) {
  const fs::path file = write_fleet("truncated.sfrec", 20);
  fs::resize_file(file, fs::file_size(file) * 2 / 3);
  const rec::Reader r(file);
  auto c = r.cursor();
  std::int64_t read = 0;
  while (auto s = c.next()) ++read;
  EXPECT_GT(read, 0);
  EXPECT_LT(read, 20 * 50 * 2 + 20);
  EXPECT_FALSE(r.problems().empty());
  // The summary of a damaged file counts what can be read instead of failing.
  EXPECT_GT(r.summary().samples, 0);
}

}  // namespace
