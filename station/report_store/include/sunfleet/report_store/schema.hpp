#pragma once
// The report store's schema, as the ordered migrations that build it. A file records the
// migrations applied to it in its schema_version table (version, description, applied_ms);
// opening it applies the missing ones in order, in one transaction. A released migration is
// never edited: a change of schema is a new migration at the end.

#include <span>
#include <string_view>

#include "sunfleet/sqlite/schema.hpp"

namespace sunfleet::report_store {

using Migration = sqlite::Migration;

/// Every migration, in order; the last one's version is kSchemaVersion.
std::span<const Migration> migrations();

/// The schema this build reads and writes.
inline constexpr int kSchemaVersion = 6;

}  // namespace sunfleet::report_store
