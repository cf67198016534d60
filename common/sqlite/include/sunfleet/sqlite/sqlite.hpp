#pragma once
// A thin C++ face on the sqlite3 C API: one connection with its prepared statements cached
// by SQL text, and queries that turn every sqlite error into an exception naming the
// operation, the file and sqlite's message.

#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sunfleet::sqlite {

class Connection;

/// A cached statement in use: bind, step, read columns. Reset and unbound when it goes, so
/// the cache can hand the statement out again.
class Query {
 public:
  Query(Connection& connection, sqlite3_stmt* statement, std::string operation);
  Query(const Query&) = delete;
  Query& operator=(const Query&) = delete;
  ~Query();

  /// Parameters are numbered from 1, as in SQL's ?1.
  Query& bind(int index, double value);
  Query& bind(int index, std::int64_t value);
  Query& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
  Query& bind(int index, std::string_view text);
  Query& bind(int index, std::span<const std::uint8_t> blob);
  /// Binds the bytes without copying them: they must stay valid until the statement has stepped.
  Query& bind_unowned(int index, std::span<const std::uint8_t> blob);
  Query& bind_null(int index);
  template <class T>
  Query& bind(int index, const std::optional<T>& value) {
    return value ? bind(index, *value) : bind_null(index);
  }

  /// True when a row is ready to read, false when the statement is done.
  bool step();
  /// Steps a statement that returns no rows.
  void run();

  /// Columns are numbered from 0.
  bool is_null(int column) const;
  double real(int column) const;
  std::int64_t integer(int column) const;
  std::string text(int column) const;
  std::vector<std::uint8_t> blob(int column) const;

 private:
  Connection& connection_;
  sqlite3_stmt* statement_;
  std::string operation_;
};

class Connection {
 public:
  /// Opens (read-write: creating) the file with foreign keys on and a 5 s busy timeout;
  /// `what` names the database in the error when it cannot be opened ("the report store").
  Connection(std::filesystem::path file, bool read_only, std::string_view what);
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;
  ~Connection();

  /// The statement of `sql`, prepared on first use. `operation` names what it does in
  /// errors ("upsert report 'R7'").
  Query query(std::string_view sql, std::string operation);
  /// Runs statements that return nothing, separated by ';' (not cached).
  void exec(std::string_view sql, std::string_view operation);

  /// Rows changed by the last INSERT, UPDATE or DELETE.
  int changes() const;
  bool in_transaction() const;
  const std::filesystem::path& path() const { return file_; }

  /// Throws std::runtime_error "<file>: <operation>: <sqlite message>".
  [[noreturn]] void fail(std::string_view operation) const;

  /// The extended result code of the last failed call (e.g. SQLITE_CORRUPT), for callers that
  /// recover from some errors.
  int last_error() const;

  sqlite3* handle() const { return db_; }
 private:
  std::filesystem::path file_;
  sqlite3* db_ = nullptr;
  std::map<std::string, sqlite3_stmt*, std::less<>> statements_;
};

}  // namespace sunfleet::sqlite
