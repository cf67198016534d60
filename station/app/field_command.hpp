#pragma once
// `sunfleet-station field generate | validate`: making and checking field files.

#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

namespace sunfleet::station_app {

/// The `field` subcommand group and the options it parsed.
struct FieldCommands {
  CLI::App* group = nullptr;
  /// Runs whichever subcommand was parsed; the exit code is 0, or 2 for a file with problems.
  int run() const;

  CLI::App* generate = nullptr;
  CLI::App* validate = nullptr;
  int rows = 4, panels = 12, anomalies = 10;
  std::uint64_t seed = 1;
  std::string family;  ///< "dev", "eval" or empty: field::generate_varied's family, or field::generate
  std::string out_dir, file, truth;
};
/// Adds the group to `cli`, its options bound to `f`.
void add_field_commands(CLI::App& cli, FieldCommands& f);

}  // namespace sunfleet::station_app
