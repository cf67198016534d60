#pragma once
// A simulated fleet as child processes: N sunfleet-vehicle processes at distinct home points
// around the field's home, watched so that one that exits is reported, never restarted
// silently. What `sunfleet-station spawn`, `mission --spawn` and the GUI start fleets with.

#include <Eigen/Core>
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sunfleet/field/field.hpp"
#include "sunfleet/process/child.hpp"

namespace sunfleet::launcher {

struct FleetSpec {
  std::size_t drones = 1;
  int domain = 0;
  /// The field file the vehicles read (geofence, home); its home is where the homes spread from.
  std::filesystem::path field_file;
  double speed = 1.0;             ///< sim time per wall time
  std::string id_prefix = "uav";  ///< ids are <prefix><first_index> .. <prefix><first_index + N - 1>
  /// A fleet added to one started before (the GUI spawns more): its ids and homes carry on the
  /// earlier fleets' numbering and row of homes, so that no two drones share either.
  std::size_t first_index = 1;
  double home_spacing_m = 3.0;    ///< between neighbouring homes
  /// Each vehicle's output goes to <log_dir>/<id>.log; empty: this process's stdout and stderr.
  std::filesystem::path log_dir;
  /// The vehicle program; empty: sunfleet-vehicle next to this executable.
  std::filesystem::path program;
  std::vector<std::string> extra_args;  ///< appended to every vehicle's arguments
  /// The fleet PKI the vehicles authenticate with (`--secure`); empty: no DDS-Security.
  std::filesystem::path secure;
};

struct Vehicle {
  std::string id;
  Eigen::Vector2d home = Eigen::Vector2d::Zero();  ///< m
  std::filesystem::path log_file;                  ///< empty when it shares this process's output
};

/// A vehicle that ended while the fleet watched it.
struct Exit {
  std::string id;
  process::ExitStatus status;
};

class Fleet {
 public:
  /// Starts every vehicle. Throws std::invalid_argument for a spec that cannot be met (no
  /// drones, a speed that is not positive, homes that do not fit in the field) and
  /// std::runtime_error naming the program or log file that cannot be started or written; the
  /// vehicles already started are stopped then.
  Fleet(const FleetSpec& spec, const field::Field& field);
  /// Stops whatever still runs (stop()).
  ~Fleet();
  Fleet(const Fleet&) = delete;
  Fleet& operator=(const Fleet&) = delete;

  const std::vector<Vehicle>& vehicles() const { return vehicles_; }
  /// The vehicles that ended since the last call, each reported once.
  std::vector<Exit> poll();
  /// How many still run.
  std::size_t running();
  /// SIGTERM to every vehicle, SIGKILL after `grace`; the exits not yet reported.
  std::vector<Exit> stop(std::chrono::milliseconds grace = std::chrono::seconds(3));
  /// SIGTERM to one vehicle (the operator stops it); poll() reports it once it has ended, stop()
  /// SIGKILLs it if it has not. Throws std::invalid_argument for an id not running.
  void request_stop(const std::string& id);
  /// SIGKILLs one vehicle now (a test of recovery); it is then reported by poll().
  void kill(const std::string& id);

 private:
  std::vector<Vehicle> vehicles_;
  std::vector<std::optional<process::Child>> children_;  ///< empty once reported
};

}  // namespace sunfleet::launcher
