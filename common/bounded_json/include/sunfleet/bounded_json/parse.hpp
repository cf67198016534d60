#pragma once
// Every reader of outside JSON goes through here: the document's size and nesting are checked
// (in one linear pass over the text, before anything is built) and a parse error names the
// source, says whether the text ends early, and is a std::invalid_argument like every other bad
// input.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace sunfleet::bounded_json {

struct Limits {
  /// The largest document, bytes. A field of 250 000 panels (a 100 MW plant) is a few kB, since
  /// rows are described, not panels; a truth file of 100 000 anomalies about 20 MB.
  std::size_t max_bytes = std::size_t{64} << 20;
  /// The deepest nesting of arrays and objects. The deepest shipped file nests 4 levels.
  std::size_t max_depth = 64;
};

/// The first problem of `text` against `limits`, e.g. "nested deeper than 64 levels at byte
/// 1203"; empty when it is within them. Strings are skipped: brackets in them do not count.
std::string limit_problem(std::string_view text, const Limits& limits = {});

/// The document `text`, read from `source` (a file name, "stored plan of uav1", ...). Throws
/// std::invalid_argument starting with `source` for a document over the limits or not JSON.
nlohmann::json parse(std::string_view text, const std::string& source, const Limits& limits = {});

/// parse() of a file, whose size is checked before it is read. Throws std::invalid_argument
/// naming the file when it cannot be read, is over the limits or is not JSON.
nlohmann::json read_file(const std::filesystem::path& file, const Limits& limits = {});

}  // namespace sunfleet::bounded_json
