#pragma once
// Files the tests read back: a process's log, an export.

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace sunfleet::test {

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
