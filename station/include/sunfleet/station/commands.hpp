#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include <sunfleet/fleet/contract.hpp>

namespace sunfleet::station {

using fleet::CommandKind;
using fleet::parse_command_kind;
using fleet::to_string;

struct Command {
  std::string vehicle_id;
  std::uint64_t seq = 0;  ///< command_seq: increases with every command to the vehicle
  CommandKind kind = CommandKind::takeoff;
};

/// Numbers the commands of one station, per vehicle, so that a vehicle can tell a repeat from a
/// new command.
class CommandSequencer {
 public:
  /// `first` is the number of each vehicle's first command.
  explicit CommandSequencer(std::uint64_t first = 1) : first_(first) {}

  /// The next command to `vehicle_id`. Throws std::invalid_argument for an empty id.
  Command next(const std::string& vehicle_id, CommandKind kind);

 private:
  std::uint64_t first_;
  std::map<std::string, std::uint64_t> next_;
};

/// A first sequence number above those of every station started earlier on this host, so that a
/// vehicle that dismisses old sequence numbers still obeys each new `sunfleet-station command`
/// run: microseconds of `now` since the epoch.
std::uint64_t first_sequence_at(std::chrono::system_clock::time_point now);

}  // namespace sunfleet::station
