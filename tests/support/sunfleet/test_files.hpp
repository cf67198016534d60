#pragma once
// Files the tests read back (a process's log, an export) or start afresh (a station database).

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace sunfleet::test {

/// Removes the station database `file` with everything the store keeps beside it (its
/// write-ahead log, shared memory and commit count), so a test starts from no database even
/// after a run that left one.
inline void remove_database(const std::filesystem::path& file) {
  for (const char* suffix : {"", "-wal", "-shm", ".commits"}) std::filesystem::remove(file.string() + suffix);
}

/// The whole file's bytes; empty when it cannot be read (a log a process never wrote).
inline std::string read_all(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The lines of a log that hold a JSON object (a program's result lines), parsed; a line that
/// does not parse is a discarded value.
inline std::vector<nlohmann::json> json_lines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.starts_with('{')) out.push_back(nlohmann::json::parse(line, nullptr, false));
  }
  return out;
}

}  // namespace sunfleet::test
