#pragma once
// Files the tests read back: a process's log, an export.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace sunfleet::test {

/// The whole file's bytes; empty when it cannot be read (a log a process never wrote).
inline std::string read_all(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace sunfleet::test
