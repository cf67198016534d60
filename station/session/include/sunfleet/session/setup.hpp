#pragma once
// What a mission is planned from, in one value: the field and camera files, the ground resolution
// (or a fixed height), the overlaps, the line speed, the drones' pack and turnaround, and the
// drones. `sunfleet-station mission` and the GUI plan through the same functions, so a mission
// planned in one is the mission the other would fly. Kept as mission.json beside the station
// database, so that a resumed mission plans again exactly as the first run did.

#include <filesystem>
#include <optional>
#include <span>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include <sunfleet/field/field.hpp>
#include <sunfleet/planner/fleet.hpp>
#include <sunfleet/planner/sweep.hpp>

namespace sunfleet::session {

struct Setup {
  std::filesystem::path field;
  std::filesystem::path camera;  ///< the drones' camera file (camera::CameraSpec)
  double gsd_m = 0.03;           ///< coarsest ground resolution on the panels, m/px
  /// Flies at this height above the panels, m, instead of the one gsd_m allows.
  std::optional<double> height_m{};
  double forward_overlap = 0.5;  ///< of consecutive frames along a line, 0..0.95
  double side_overlap = 0.2;     ///< image width kept as side margin, 0..0.9
  double line_speed_mps = 3.0;
  /// The drones' pack and their time on the home pad between sorties (the vehicle's battery swap).
  double battery_capacity_wh = planner::VehicleModel{}.capacity_wh;
  double turnaround_s = planner::VehicleModel{}.turnaround_s;
  std::vector<planner::DroneSpec> drones;  ///< ids and homes

  nlohmann::json to_json() const;
  /// Throws std::invalid_argument naming `file` and the key for a file that is not a setup.
  static Setup read(const std::filesystem::path& file);
};

/// The planner's request: the camera of `setup.camera` (its intrinsics and mount) with the
/// setup's resolution or height, overlaps and speed. Throws std::invalid_argument naming the
/// camera file and the key for a camera file camera::load_camera_spec refuses.
planner::SweepRequest sweep_request(const Setup& setup);

/// The vehicle model the setup's sorties are cut for (pack, turnaround).
planner::VehicleModel vehicle_model(const Setup& setup);

/// planner::plan_fleet of `field` for the setup over `drones` (ids, homes and their charge now).
planner::FleetPlan plan(const field::Field& field, const Setup& setup, std::span<const planner::DroneSpec> drones);

}  // namespace sunfleet::session
