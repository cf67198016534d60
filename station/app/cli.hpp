#pragma once
// What the subcommands of sunfleet-station share: one table of exit codes, so that a code means
// the same for every subcommand, and reading a whole file with an error that names it.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace sunfleet::station_app {

namespace exit_code {
constexpr int ok = 0;
constexpr int failure = 1;      ///< the station could not run (DDS)
constexpr int usage = 2;        ///< bad arguments or a bad file
constexpr int not_seen = 3;     ///< a vehicle was not seen
constexpr int rejected = 4;     ///< a vehicle rejected the plan
constexpr int no_answer = 5;    ///< a vehicle did not answer the plan
constexpr int lost = 6;         ///< a vehicle was lost
constexpr int timed_out = 7;
constexpr int incomplete = 8;   ///< a mission ended with panels not seen
constexpr int interrupted = 9;  ///< SIGINT / SIGTERM
constexpr int duplicate = 10;   ///< two live vehicles share the id: neither was commanded
}  // namespace exit_code

/// The file's bytes; throws std::invalid_argument naming a file that cannot be read.
inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file.string() + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace sunfleet::station_app
