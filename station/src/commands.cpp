#include "sunfleet/station/commands.hpp"

#include <array>
#include <stdexcept>

namespace sunfleet::station {
namespace {

constexpr std::array all_kinds{CommandKind::takeoff, CommandKind::land,   CommandKind::return_home,
                               CommandKind::pause,   CommandKind::resume, CommandKind::abort};

}  // namespace

std::string_view to_string(CommandKind kind) {
  switch (kind) {
    case CommandKind::takeoff: return "takeoff";
    case CommandKind::land: return "land";
    case CommandKind::return_home: return "return_home";
    case CommandKind::pause: return "pause";
    case CommandKind::resume: return "resume";
    case CommandKind::abort: return "abort";
  }
  return "unknown";
}

CommandKind parse_command_kind(std::string_view name) {
  if (name == "return-home") return CommandKind::return_home;
  std::string valid;
  for (const CommandKind kind : all_kinds) {
    if (name == to_string(kind)) return kind;
    valid += (valid.empty() ? "" : ", ") + std::string(to_string(kind));
  }
  throw std::invalid_argument("unknown command '" + std::string(name) + "' (valid: " + valid + ")");
}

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
