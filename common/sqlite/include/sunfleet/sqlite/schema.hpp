#pragma once
// A database's schema as ordered migrations. A file records the migrations applied to it in its
// schema_version table (version, description, applied_ms); opening it for writing applies the
// missing ones in order, in one transaction. A released migration is never edited: a change of
// schema is a new migration at the end.

#include <filesystem>
#include <span>
#include <string_view>

#include "sunfleet/sqlite/sqlite.hpp"

namespace sunfleet::sqlite {

struct Migration {
  int version;  ///< 1, 2, ... in order
  std::string_view description;
  std::string_view sql;  ///< statements, separated by ';'
};

/// The newest version recorded in the file's schema_version table; 0 for a file without tables.
/// Throws std::runtime_error "<file>: not <what> (...)" for a file with other tables only.
int stored_version(Connection& c, std::string_view what);

/// Throws std::runtime_error naming the file when `version` is newer than `latest`.
void refuse_newer(int version, int latest, const std::filesystem::path& file);

/// WAL journal with synchronous NORMAL: a killed process loses no committed transaction (only a
/// power loss can), and commits spare an fsync. Throws when the file system refuses WAL.
void use_wal(Connection& c);

/// Applies the migrations newer than the file's version, in one write transaction; returns the
/// version the file had. The last migration's version is the one this build knows.
int migrate(Connection& c, std::span<const Migration> migrations, std::string_view what);

}  // namespace sunfleet::sqlite
