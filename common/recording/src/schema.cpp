#include "schema.hpp"

#include <array>

#include <sunfleet/recording/recording.hpp>

namespace sunfleet::recording::detail {
namespace {

// Like rosbag2's sqlite3 storage: topics, messages, metadata. Instances (key values) and writers
// are tables of their own so that a message row holds small integers besides its payload.
// Times are *_ns, wall clock in nanoseconds since the Unix epoch. messages.id is the recorded
// order; receive_ns never decreases along it, so a time is found by bisecting the ids.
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

// Version 2: no index is kept up per sample, and messages has no constraints. The two time
// indexes cost every insert two more b-trees and the NOT NULL / CHECK constraints another fifth
// of a plain insert's time (the writer reached half a plain insert loop's rate); the Writer
// writes valid rows and the Reader checks each kind it reads. A time is found by bisecting the
// ids; an instance's last sample before a time through its marks, one per instance and commit
// (the instance's last id in the batch, at the batch's last receive time), and one per commit
// in `batches`. A migrated file gets them per second of its samples.
constexpr std::string_view kV2 = R"sql(
DROP INDEX IF EXISTS messages_time;
DROP INDEX IF EXISTS messages_instance_time;
CREATE TABLE messages_v2 (
  id          INTEGER PRIMARY KEY,
  topic_id    INTEGER,
  instance_id INTEGER,
  writer_id   INTEGER,
  sequence    INTEGER,
  source_ns   INTEGER,
  receive_ns  INTEGER,
  kind        INTEGER,
  data        BLOB
);
INSERT INTO messages_v2 SELECT id, topic_id, instance_id, writer_id, sequence, source_ns, receive_ns, kind, data
  FROM messages;
DROP TABLE messages;
ALTER TABLE messages_v2 RENAME TO messages;
CREATE TABLE batches (
  end_ns  INTEGER PRIMARY KEY,
  last_id INTEGER NOT NULL
);
CREATE TABLE instance_marks (
  instance_id INTEGER NOT NULL,
  end_ns      INTEGER NOT NULL,
  last_id     INTEGER NOT NULL,
  PRIMARY KEY (instance_id, end_ns)
) WITHOUT ROWID;
INSERT OR REPLACE INTO batches (end_ns, last_id)
  SELECT max(receive_ns), max(id) FROM messages GROUP BY receive_ns / 1000000000;
INSERT OR REPLACE INTO instance_marks (instance_id, end_ns, last_id)
  SELECT instance_id, max(receive_ns), max(id) FROM messages GROUP BY instance_id, receive_ns / 1000000000;
)sql";

constexpr std::array kMigrations{
    sqlite::Migration{1, "topics, instances, writers, messages with time indexes, metadata", kV1},
    sqlite::Migration{2, "messages without indexes or constraints: ids bisected by time, instance marks per commit", kV2},
};
static_assert(kMigrations.back().version == kSchemaVersion);

}  // namespace

std::span<const sqlite::Migration> migrations() { return kMigrations; }

}  // namespace sunfleet::recording::detail
