#include "sunfleet/fleet/contract.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace sunfleet::fleet {
namespace {

constexpr std::array kAllKinds{CommandKind::takeoff, CommandKind::land,   CommandKind::return_home,
                               CommandKind::pause,   CommandKind::resume, CommandKind::abort};

std::string spaced(std::string_view name) {
  std::string out(name);
  std::replace(out.begin(), out.end(), '_', ' ');
  return out;
}

}  // namespace

std::string vehicle_id_problem(std::string_view id) {
  if (id.empty()) return "the vehicle id is empty";
  if (id.size() <= kMaxVehicleIdLength) return {};
  return "vehicle id '" + std::string(id) + "' has " + std::to_string(id.size()) + " characters, at most " +
         std::to_string(kMaxVehicleIdLength) + " fit the key";
}

std::string_view to_string(FlightState state) {
  switch (state) {
    case FlightState::idle: return "idle";
    case FlightState::taking_off: return "taking_off";
    case FlightState::flying_plan: return "flying_plan";
    case FlightState::holding: return "holding";
    case FlightState::returning_home: return "returning_home";
    case FlightState::landing: return "landing";
    case FlightState::landed: return "landed";
    case FlightState::failsafe: return "failsafe";
  }
  return "unknown";
}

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

std::string words(FlightState state) { return spaced(to_string(state)); }
std::string words(CommandKind kind) { return spaced(to_string(kind)); }

CommandKind parse_command_kind(std::string_view name) {
  if (name == "return-home") return CommandKind::return_home;
  std::string valid;
  for (const CommandKind kind : kAllKinds) {
    if (name == to_string(kind)) return kind;
    valid += (valid.empty() ? "" : ", ") + std::string(to_string(kind));
  }
  throw std::invalid_argument("unknown command '" + std::string(name) + "' (valid: " + valid + ")");
}

}  // namespace sunfleet::fleet
