#include "sunfleet/sqlite/sqlite.hpp"

#include <fmt/format.h>

#include <cstring>
#include <stdexcept>
#include <utility>

namespace sunfleet::sqlite {
namespace {

constexpr int kBusyTimeoutMs = 5000;

}  // namespace

Query::Query(Connection& connection, sqlite3_stmt* statement, std::string operation)
    : connection_(connection), statement_(statement), operation_(std::move(operation)) {}

Query::~Query() {
  // reset() repeats the last step's error, which step() has already reported.
  sqlite3_reset(statement_);
  sqlite3_clear_bindings(statement_);
}

Query& Query::bind(int index, double value) {
  if (sqlite3_bind_double(statement_, index, value) != SQLITE_OK) connection_.fail(operation_);
  return *this;
}

Query& Query::bind(int index, std::int64_t value) {
  if (sqlite3_bind_int64(statement_, index, value) != SQLITE_OK) connection_.fail(operation_);
  return *this;
}

Query& Query::bind(int index, std::string_view text) {
  if (sqlite3_bind_text64(statement_, index, text.data(), text.size(), SQLITE_TRANSIENT, SQLITE_UTF8) != SQLITE_OK)
    connection_.fail(operation_);
  return *this;
}

namespace {

/// An empty blob is bound as a zero-length blob: sqlite3_bind_blob64 turns the null pointer of an
/// empty span into SQL NULL, which a NOT NULL column (a key-only DDS sample's payload) refuses.
int bind_blob(sqlite3_stmt* statement, int index, std::span<const std::uint8_t> blob, sqlite3_destructor_type d) {
  if (blob.empty()) return sqlite3_bind_zeroblob64(statement, index, 0);
  return sqlite3_bind_blob64(statement, index, blob.data(), blob.size(), d);
}

}  // namespace

Query& Query::bind(int index, std::span<const std::uint8_t> blob) {
  if (bind_blob(statement_, index, blob, SQLITE_TRANSIENT) != SQLITE_OK) connection_.fail(operation_);
  return *this;
}

Query& Query::bind_unowned(int index, std::span<const std::uint8_t> blob) {
  if (bind_blob(statement_, index, blob, SQLITE_STATIC) != SQLITE_OK) connection_.fail(operation_);
  return *this;
}

Query& Query::bind_null(int index) {
  if (sqlite3_bind_null(statement_, index) != SQLITE_OK) connection_.fail(operation_);
  return *this;
}

bool Query::step() {
  switch (sqlite3_step(statement_)) {
    case SQLITE_ROW:
      return true;
    case SQLITE_DONE:
      return false;
    default:
      connection_.fail(operation_);
  }
}

void Query::run() {
  if (step())
    throw std::logic_error(fmt::format("{}: {}: the statement returned rows", connection_.path().string(), operation_));
}

bool Query::is_null(int column) const { return sqlite3_column_type(statement_, column) == SQLITE_NULL; }

double Query::real(int column) const { return sqlite3_column_double(statement_, column); }

std::int64_t Query::integer(int column) const { return sqlite3_column_int64(statement_, column); }

std::string Query::text(int column) const {
  const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(statement_, column));
  return text ? std::string(text, static_cast<std::size_t>(sqlite3_column_bytes(statement_, column))) : std::string();
}

std::vector<std::uint8_t> Query::blob(int column) const {
  const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(statement_, column));
  return data ? std::vector<std::uint8_t>(data, data + sqlite3_column_bytes(statement_, column))
              : std::vector<std::uint8_t>();
}

Connection::Connection(std::filesystem::path file, bool read_only, std::string_view what)
    : file_(std::move(file)) {
  const int flags = read_only ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  const int rc = sqlite3_open_v2(file_.c_str(), &db_, flags, nullptr);
  if (rc != SQLITE_OK) {
    std::string message = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    // sqlite's "unable to open database file" does not say why; the OS does.
    if (db_ && sqlite3_system_errno(db_) != 0)
      message += fmt::format(" ({})", std::strerror(sqlite3_system_errno(db_)));
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error(fmt::format("{}: open {}: {}", file_.string(), what, message));
  }
  sqlite3_extended_result_codes(db_, 1);
  sqlite3_busy_timeout(db_, kBusyTimeoutMs);
  try {
    exec("PRAGMA foreign_keys = ON", "turn foreign keys on");
  } catch (...) {
    sqlite3_close(db_);
    throw;
  }
}

Connection::~Connection() {
  for (auto& [sql, statement] : statements_) sqlite3_finalize(statement);
  sqlite3_close(db_);
}

Query Connection::query(std::string_view sql, std::string operation) {
  auto it = statements_.find(sql);
  if (it == statements_.end()) {
    sqlite3_stmt* statement = nullptr;
    if (sqlite3_prepare_v3(db_, sql.data(), static_cast<int>(sql.size()), SQLITE_PREPARE_PERSISTENT, &statement,
                           nullptr) != SQLITE_OK)
      fail(operation);
    it = statements_.emplace(std::string(sql), statement).first;
  }
  return Query(*this, it->second, std::move(operation));
}

void Connection::exec(std::string_view sql, std::string_view operation) {
  if (sqlite3_exec(db_, std::string(sql).c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) fail(operation);
}

int Connection::last_error() const { return sqlite3_extended_errcode(db_); }

int Connection::changes() const { return sqlite3_changes(db_); }

bool Connection::in_transaction() const { return sqlite3_get_autocommit(db_) == 0; }

void Connection::fail(std::string_view operation) const {
  throw std::runtime_error(fmt::format("{}: {}: {}", file_.string(), operation, sqlite3_errmsg(db_)));
}

}  // namespace sunfleet::sqlite
