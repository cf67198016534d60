#pragma once
// What sunfleet-station prints on stdout: one readable line, or with --json one JSON object a line
// (each with a "type": vehicle, event, dispatch, command, result), per vehicle, event or result.

#include <string_view>

#include <sunfleet/station/commands.hpp>
#include <sunfleet/station/dispatcher.hpp>
#include <sunfleet/station/fleet.hpp>

namespace sunfleet::station::app {

class Output {
 public:
  explicit Output(bool json) : json_(json) {}

  /// A vehicle of the fleet; its age is judged at `now`.
  void vehicle(const VehicleStatus& status, TimePoint now) const;
  void event(const FleetEvent& event) const;
  void dispatch(const DispatchResult& result) const;
  void command(const Command& command) const;
  /// The end of a run: what happened and the exit code that goes with it.
  void result(std::string_view outcome, std::string_view detail, int exit_code) const;

 private:
  bool json_;
};

}  // namespace sunfleet::station::app
