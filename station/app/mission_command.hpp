#pragma once
// `sunfleet-station mission`: plans the sweep of a field for N drones, optionally starts them,
// flies the mission with recovery, inspects the frames into DIR/station.db and writes the
// reports, the coverage and the summary page into DIR.

#include <string>

#include <CLI/CLI.hpp>

#include "spawn_command.hpp"

namespace sunfleet::station_app {

/// The drones' options (VehicleOptions) are those of the spawned drones and the planner's.
struct MissionCommand : VehicleOptions {
  CLI::App* command = nullptr;
  std::string out;
  std::string mission_id = "mission";
  int drones = 3;
  bool spawn = false;
  bool resume = false;
  bool json_lines = false;
  bool record = true;  ///< --no-record turns it off
  std::string identity = "station";  ///< the station's identity in it
  std::string profile;               ///< participant profile of the station; empty: localhost
  double gsd_m = 0.03;
  double forward_overlap = 0.5;
  double side_overlap = 0.2;
  double line_speed_mps = 3.0;
  double timeout_s = 3600.0;
  double wait_fleet_s = 30.0;
  /// A drone not heard this long is lost and its lines re-planned (PX4's COM_DL_LOSS_T), s.
  double link_loss_s = 10.0;
  /// Flies the mission; the exit code (the subcommand's footer lists them).
  int run() const;
};

/// Adds `mission` to `cli`, its options bound to `m`.
void add_mission_command(CLI::App& cli, MissionCommand& m);

}  // namespace sunfleet::station_app
