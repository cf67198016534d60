#pragma once
// What the subcommands of sunfleet-station share: the programs' one table of exit codes
// (sunfleet::cli), and reading a whole file with an error that names it.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <sunfleet/cli/cli.hpp>

namespace sunfleet::station_app {

namespace exit_code = sunfleet::cli::exit_code;

/// The file's bytes; throws std::invalid_argument naming a file that cannot be read.
inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file.string() + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace sunfleet::station_app
