#pragma once
// What a mission needs of the station's link to the fleet: hand a vehicle its plan, command it,
// and see the fleet. StationNode is the link on DDS; a test gives a fake one.

#include <stdexcept>
#include <string>
#include <vector>

#include <sunfleet/station/commands.hpp>
#include <sunfleet/station/dispatcher.hpp>
#include <sunfleet/station/fleet.hpp>
#include <sunfleet/station/plan.hpp>

namespace sunfleet::station {

/// A command for a vehicle id that two live vehicles publish under: it would reach both.
class DuplicateVehicle : public std::runtime_error {
 public:
  explicit DuplicateVehicle(const std::string& vehicle_id)
      : std::runtime_error("two live vehicles publish telemetry as " + vehicle_id +
                           ": not commanded until only one is left") {}
};

class FleetLink {
 public:
  virtual ~FleetLink() = default;

  /// The registry the link feeds: snapshots of the fleet and its events.
  virtual FleetRegistry& fleet() = 0;
  /// Hands `plan` to `vehicle_id` and blocks until it answers or the attempts are spent.
  virtual DispatchResult dispatch(const std::string& vehicle_id, const Plan& plan) = 0;
  /// One command to one vehicle, with its sequence number; throws DuplicateVehicle for an id
  /// two live vehicles share.
  virtual Command command(const std::string& vehicle_id, CommandKind kind) = 0;
  /// The command to every vehicle online or degraded now and not a duplicate id, in id order.
  virtual std::vector<Command> command_all(CommandKind kind) = 0;

 protected:
  FleetLink() = default;
  FleetLink(const FleetLink&) = default;
  FleetLink& operator=(const FleetLink&) = default;
};

}  // namespace sunfleet::station
