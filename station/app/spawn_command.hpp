#pragma once
// `sunfleet-station spawn`: a simulated fleet of sunfleet-vehicle processes, supervised until
// SIGINT or SIGTERM.

#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace sunfleet::station_app {

/// What `spawn` and `mission --spawn` start their drones with.
struct VehicleOptions {
  int domain = 0;
  std::string secure;  ///< fleet PKI directory the vehicles authenticate with; empty: none
  std::string field;   ///< empty: the shipped default field
  double speed = 1.0;
  std::string truth;   ///< empty: the shipped default truth when the field is the default one, else none
  std::string camera;  ///< empty: the shipped default_camera.json
  double battery_capacity_wh = 24.0;  ///< planner::VehicleModel's and the vehicle's default
  double battery_swap_s = 120.0;      ///< the vehicle's default, the planner's turnaround
};

/// Adds the options of VehicleOptions to `command`, bound to `v` (the domain's default from
/// $SUNFLEET_DOMAIN).
void add_vehicle_options(CLI::App& command, VehicleOptions& v);

struct SpawnCommand : VehicleOptions {
  CLI::App* command = nullptr;
  int drones = 3;
  std::string log_dir;
  /// Starts the fleet and watches it until interrupted; 0, or 1 when a vehicle could not start,
  /// 2 for a bad field.
  int run() const;
};
/// Adds `spawn` to `cli`, its options bound to `s`.
void add_spawn_command(CLI::App& cli, SpawnCommand& s);

/// The sunfleet-vehicle arguments of the options `spawn` and `mission --spawn` share: the truth
/// its camera renders (none when empty), its camera file (the default when empty), its pack and
/// its battery swap.
std::vector<std::string> vehicle_arguments(const std::filesystem::path& truth, const std::filesystem::path& camera,
                                           double battery_capacity_wh, double battery_swap_s);

}  // namespace sunfleet::station_app
