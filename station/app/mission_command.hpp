#pragma once
// `sunfleet-station mission`: plans the sweep of a field for N drones, optionally starts them,
// flies the mission with recovery, inspects the frames into DIR/station.db and writes the
// reports, the coverage and the summary page into DIR.

#include <string>

#include <CLI/CLI.hpp>

namespace sunfleet::station_app {

struct MissionCommand {
  CLI::App* command = nullptr;
  std::string field;  ///< empty: the shipped default field
  std::string truth;  ///< empty: the shipped default truth with the default field, else none
  std::string camera;  ///< empty: the shipped default_camera.json
  std::string out;
  std::string mission_id = "mission";
  int drones = 3;
  bool spawn = false;
  bool resume = false;
  bool json_lines = false;
  bool record = true;  ///< --no-record turns it off
  int domain = 0;
  std::string secure;               ///< fleet PKI directory; empty: no DDS-Security
  std::string identity = "station";  ///< the station's identity in it
  std::string profile;               ///< participant profile of the station; empty: localhost
  double speed = 1.0;
  double gsd_m = 0.03;
  double forward_overlap = 0.5;
  double side_overlap = 0.2;
  double line_speed_mps = 3.0;
  double battery_capacity_wh = 24.0;  ///< planner::VehicleModel's and the vehicle's default
  double battery_swap_s = 120.0;      ///< the vehicle's default, the planner's turnaround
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
