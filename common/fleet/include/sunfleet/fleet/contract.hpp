#pragma once
// The values station and vehicle exchange, as plain types: one definition for both sides.
// Field names, order and units are those of idl/sunfleet.idl; common/dds converts to and from
// the topic samples.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace sunfleet::fleet {

/// The longest vehicle id, in bytes: the bound of the key `string<11> vehicle_id` of
/// idl/sunfleet.idl (common/dds checks at compile time that the two agree). The generated types
/// would silently truncate a longer id, so every place an id comes in refuses it.
inline constexpr std::size_t kMaxVehicleIdLength = 11;

/// The most vehicles one station spawns and flies: with the station's own participants, a GUI
/// and a recorder they stay within the 120 participants per host that the default localhost
/// profile's discovery reaches (common/dds/profiles/sunfleet_qos.xml, checked in test_dds).
inline constexpr int kMaxFleetSize = 100;

/// Why `id` cannot be a vehicle id ("vehicle id 'uav-process-test' has 16 characters, at most 11
/// fit the key"), or empty when it can (1 to kMaxVehicleIdLength bytes).
std::string vehicle_id_problem(std::string_view id);

/// One waypoint of a plan (the MissionPlan topic's Waypoint).
struct Waypoint {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< world ENU, m
  double yaw_rad = 0.0;                                  ///< heading to hold at the waypoint, rad
  double speed_mps = 1.0;  ///< cruise speed on the leg towards it, m/s
  bool capture = false;    ///< the camera fires on the leg towards it and on arrival
  double hold_s = 0.0;     ///< hover time on arrival, s

  bool operator==(const Waypoint&) const = default;
};

/// A mission for one vehicle (the MissionPlan topic without its addressing).
struct Plan {
  std::string plan_id;
  std::vector<Waypoint> waypoints;
  /// On legs to capture waypoints the camera fires every this many metres flown, m; 0: on
  /// arrival only.
  double capture_spacing_m = 0.0;

  bool operator==(const Plan&) const = default;
};

/// The mission executor's state of a vehicle (the Telemetry topic's FlightState, same order).
enum class FlightState {
  idle,        ///< on the ground, not flown yet
  taking_off,  ///< climbing to the cruise altitude
  flying_plan,
  holding,         ///< hovering: paused, at the end of the plan, or airborne without a plan
  returning_home,  ///< flying to home at or above the cruise altitude (commanded, low battery)
  landing,         ///< descending where it is
  landed,          ///< on the ground after a flight
  failsafe,        ///< hovering because no station was heard; returns home if that lasts
};

/// The Command topic's kinds, in the same order.
enum class CommandKind { takeoff, land, return_home, pause, resume, abort };

/// The name as machines read it (JSON output, command lines): "idle", "taking_off", ...
std::string_view to_string(FlightState state);
/// "takeoff", "land", "return_home", "pause", "resume", "abort".
std::string_view to_string(CommandKind kind);

/// to_string() as a person reads it in a log or a reason: "taking off", "return home".
std::string words(FlightState state);
std::string words(CommandKind kind);

/// The kind named by to_string() (also "return-home"); throws std::invalid_argument listing the
/// valid names for anything else.
CommandKind parse_command_kind(std::string_view name);

}  // namespace sunfleet::fleet
