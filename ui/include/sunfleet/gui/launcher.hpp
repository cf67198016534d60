#pragma once
// Simulated drones started from the GUI: sunfleet-vehicle processes, one log file each, stopped
// with the GUI (process::Child kills what still runs when the launcher goes).

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <sunfleet/field/field.hpp>
#include <sunfleet/process/child.hpp>

namespace sunfleet::gui {

struct LaunchSpec {
  std::string id;
  Eigen::Vector2d home = Eigen::Vector2d::Zero();  ///< m, field frame
  int domain = 0;
  double speed = 1.0;                 ///< sim time per wall time
  std::filesystem::path field{};      ///< the field file the vehicle checks plans against
  std::filesystem::path gains{};      ///< controller gains; empty: the shipped NTSMC
};

struct LaunchedVehicle {
  std::string id;
  int pid = 0;
  bool running = false;
  std::string ended;  ///< how it ended ("exit code 2"); empty while running
  std::filesystem::path log_file;
};

/// `count` home points for a fleet: the field's home, then `spacing` (m) apart eastwards; throws
/// std::invalid_argument naming the drone whose home would leave the geofence or enter a no-fly
/// zone.
std::vector<Eigen::Vector2d> fleet_homes(const field::Field& field, int count, double spacing,
                                         const Eigen::Vector2d& first);

class VehicleLauncher {
 public:
  /// Logs go to `log_dir` (created); `program` defaults to the sunfleet-vehicle next to this one.
  explicit VehicleLauncher(std::filesystem::path log_dir, std::filesystem::path program = {});

  /// Starts one vehicle; its stdout and stderr go to log_dir/<id>.log. Throws
  /// std::invalid_argument for an id already running, std::runtime_error when it cannot start.
  void start(const LaunchSpec& spec);
  /// SIGTERM, then SIGKILL after 2 s; the vehicle stays listed as ended. Unknown ids are ignored.
  void stop(const std::string& id);
  void stop_all();

  /// Every vehicle started, by id, with whether it still runs (reaping those that ended).
  std::vector<LaunchedVehicle> vehicles();
  /// The next free id "sim<N>".
  std::string next_id() const;

  const std::filesystem::path& log_dir() const { return log_dir_; }

 private:
  struct Entry {
    process::Child child;
    std::filesystem::path log_file;
    std::optional<process::ExitStatus> ended;
  };

  std::filesystem::path log_dir_;
  std::filesystem::path program_;
  std::map<std::string, Entry> children_;
};

}  // namespace sunfleet::gui
