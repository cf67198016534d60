#pragma once
// `sunfleet-station spawn`: a simulated fleet of sunfleet-vehicle processes, supervised until
// SIGINT or SIGTERM.

#include <string>

#include <CLI/CLI.hpp>

namespace sunfleet::station_app {

struct SpawnCommand {
  CLI::App* command = nullptr;
  int drones = 3;
  int domain = 0;
  std::string secure;  ///< fleet PKI directory the vehicles authenticate with; empty: none
  std::string field;  ///< empty: the shipped default field
  double speed = 1.0;
  std::string log_dir;
  /// Starts the fleet and watches it until interrupted; 0, or 1 when a vehicle could not start,
  /// 2 for a bad field.
  int run() const;
};
/// Adds `spawn` to `cli`, its options bound to `s`.
void add_spawn_command(CLI::App& cli, SpawnCommand& s);

}  // namespace sunfleet::station_app
