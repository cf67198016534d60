#pragma once
// Internal: the recording's tables as migrations, and the metadata's key / value form.

#include <map>
#include <span>
#include <string>

#include <sunfleet/recording/recording.hpp>
#include <sunfleet/sqlite/schema.hpp>

namespace sunfleet::recording::detail {

/// Names the file kind in errors: "<file>: not a sunfleet recording (...)".
inline constexpr std::string_view kWhat = "a sunfleet recording";

std::span<const sqlite::Migration> migrations();

/// The metadata as the rows of the metadata table, and back. Unknown keys go to / come from
/// Metadata::extra; a value that does not parse is kept there too, under its key.
std::map<std::string, std::string> to_rows(const Metadata& metadata);
Metadata from_rows(std::map<std::string, std::string> rows);

}  // namespace sunfleet::recording::detail
