#include "schema.hpp"

#include <array>

#include <sunfleet/recording/recording.hpp>

namespace sunfleet::recording::detail {
namespace {

// Like rosbag2's sqlite3 storage: topics, messages, metadata. Instances (key values) and writers
// are tables of their own so that a message row holds small integers besides its payload.
// Times are *_ns, wall clock in nanoseconds since the Unix epoch. messages.id is the recorded
// order; receive_ns never decreases along it, so the time index also finds ids.
constexpr std::string_view kV1 = R"sql(
CREATE TABLE schema_version (
  version     INTEGER PRIMARY KEY,
  description TEXT NOT NULL,
  applied_ms  INTEGER NOT NULL
);
CREATE TABLE metadata (
  key   TEXT PRIMARY KEY NOT NULL,
  value TEXT NOT NULL
);
CREATE TABLE topics (
  id                   INTEGER PRIMARY KEY,
  name                 TEXT NOT NULL UNIQUE,
  type                 TEXT NOT NULL,
  serialization_format TEXT NOT NULL,
  key_name             TEXT NOT NULL
);
CREATE TABLE instances (
  id       INTEGER PRIMARY KEY,
  topic_id INTEGER NOT NULL REFERENCES topics (id),
  key      TEXT NOT NULL,
  handle   BLOB NOT NULL,
  UNIQUE (topic_id, handle)
);
CREATE TABLE writers (
  id       INTEGER PRIMARY KEY,
  topic_id INTEGER NOT NULL REFERENCES topics (id),
  guid     BLOB NOT NULL,
  UNIQUE (topic_id, guid)
);
CREATE TABLE writer_instances (
  writer_id   INTEGER NOT NULL REFERENCES writers (id),
  instance_id INTEGER NOT NULL REFERENCES instances (id),
  PRIMARY KEY (writer_id, instance_id)
) WITHOUT ROWID;
CREATE TABLE messages (
  id          INTEGER PRIMARY KEY,
  topic_id    INTEGER NOT NULL,
  instance_id INTEGER NOT NULL,
  writer_id   INTEGER NOT NULL,
  sequence    INTEGER NOT NULL,
  source_ns   INTEGER NOT NULL,
  receive_ns  INTEGER NOT NULL,
  kind        INTEGER NOT NULL CHECK (kind IN (0, 1, 2)),
  data        BLOB NOT NULL
);
CREATE INDEX messages_time ON messages (receive_ns);
CREATE INDEX messages_instance_time ON messages (instance_id, receive_ns);
)sql";

constexpr std::array kMigrations{
    sqlite::Migration{1, "topics, instances, writers, messages with time indexes, metadata", kV1},
};
static_assert(kMigrations.back().version == kSchemaVersion);

}  // namespace

std::span<const sqlite::Migration> migrations() { return kMigrations; }

}  // namespace sunfleet::recording::detail
