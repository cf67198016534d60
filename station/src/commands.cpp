#include "sunfleet/station/commands.hpp"

#include <stdexcept>

namespace sunfleet::station {

Command CommandSequencer::next(const std::string& vehicle_id, CommandKind kind) {
  if (vehicle_id.empty()) throw std::invalid_argument("command without a vehicle id");
  const auto it = next_.try_emplace(vehicle_id, first_).first;
  return {.vehicle_id = vehicle_id, .seq = it->second++, .kind = kind};
}

std::uint64_t first_sequence_at(std::chrono::system_clock::time_point now) {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::microseconds>(now.time_since_epoch()).count());
}

}  // namespace sunfleet::station
