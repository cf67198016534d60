#include "sunfleet/sqlite/schema.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdint>
#include <stdexcept>

namespace sunfleet::sqlite {

int stored_version(Connection& c, std::string_view what) {
  auto tables =
      c.query("SELECT count(*), coalesce(sum(name = 'schema_version'), 0) FROM sqlite_master WHERE type = 'table'",
              "read the schema");
  tables.step();
  const auto count = tables.integer(0);
  if (tables.integer(1) == 0) {
    if (count > 0)
      throw std::runtime_error(
          fmt::format("{}: not {} ({} tables, no schema_version table)", c.path().string(), what, count));
    return 0;
  }
  auto version = c.query("SELECT coalesce(max(version), 0) FROM schema_version", "read the schema version");
  version.step();
  return static_cast<int>(version.integer(0));
}

void refuse_newer(int version, int latest, const std::filesystem::path& file) {
  if (version > latest)
    throw std::runtime_error(fmt::format(
        "{}: schema version {} is newer than version {}, the newest this sunfleet knows; open it with a newer sunfleet",
        file.string(), version, latest));
}

void use_wal(Connection& c) {
  {
    auto mode = c.query("PRAGMA journal_mode = WAL", "switch to the WAL journal");
    mode.step();
    if (const auto got = mode.text(0); got != "wal")
      throw std::runtime_error(
          fmt::format("{}: the file system does not allow WAL journal mode (still '{}')", c.path().string(), got));
  }
  c.exec("PRAGMA synchronous = NORMAL", "set synchronous mode");
}

int migrate(Connection& c, std::span<const Migration> migrations, std::string_view what) {
  const int latest = migrations.empty() ? 0 : migrations.back().version;
  c.exec("BEGIN IMMEDIATE", "start the schema migration");
  try {
    // Another process may have migrated before this one got the write lock.
    const int from = stored_version(c, what);
    refuse_newer(from, latest, c.path());
    for (const Migration& m : migrations) {
      if (m.version <= from) continue;
      c.exec(m.sql, fmt::format("apply schema migration {} ({})", m.version, m.description));
      c.query("INSERT INTO schema_version (version, description, applied_ms) VALUES (?1, ?2, ?3)",
              "record the schema version")
          .bind(1, m.version)
          .bind(2, m.description)
          .bind(3, static_cast<std::int64_t>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                                 std::chrono::system_clock::now().time_since_epoch())
                                                 .count()))
          .run();
    }
    c.exec("COMMIT", "commit the schema migration");
    return from;
  } catch (...) {
    if (c.in_transaction()) sqlite3_exec(c.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

}  // namespace sunfleet::sqlite
