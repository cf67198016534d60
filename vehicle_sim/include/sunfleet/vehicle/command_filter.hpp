#pragma once
// The vehicle's side of the station's CommandSequencer: each command is applied once, however
// often it arrives.

#include <cstdint>
#include <optional>

namespace sunfleet::vehicle {

/// Tells a repeat from a new command by its sequence number: the station numbers every command
/// to a vehicle anew, and a repeat (the same sample again) carries the number of the last one.
class CommandFilter {
 public:
  /// True for a command to apply; false for a repeat of the last one, which is dropped.
  bool fresh(std::uint64_t seq) {
    if (last_ == seq) return false;
    last_ = seq;
    return true;
  }

 private:
  std::optional<std::uint64_t> last_;
};

}  // namespace sunfleet::vehicle
