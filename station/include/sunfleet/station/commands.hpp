#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>

namespace sunfleet::station {

enum class CommandKind { takeoff, land, return_home, pause, resume, abort };

/// "takeoff", "land", "return_home", "pause", "resume", "abort".
std::string_view to_string(CommandKind kind);
/// The kind named by to_string() (also "return-home"); throws std::invalid_argument listing the
/// valid names for anything else.
CommandKind parse_command_kind(std::string_view name);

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
