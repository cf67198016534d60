#include "sunfleet/gui/fleet_history.hpp"

#include <algorithm>
#include <stdexcept>

namespace sunfleet::gui {

Sample sample_of(const station::Telemetry& t) {
  return {.stamp_s = t.stamp_s,
          .position_m = t.position_m,
          .tracking_error_m = t.tracking_error_m,
          .battery_percent = t.battery_percent,
          .waypoint_index = t.waypoint_index,
          .reference_m = t.reference_m,
          .inputs = t.inputs};
}

FleetHistory::FleetHistory(HistoryConfig config) : config_(config) {
  if (config_.max_samples == 0) throw std::invalid_argument("fleet history: max_samples must be positive");
  if (config_.trail_samples > config_.max_samples) {
    throw std::invalid_argument("fleet history: trail_samples (" + std::to_string(config_.trail_samples) +
                                ") exceeds max_samples (" + std::to_string(config_.max_samples) + ")");
  }
}

void FleetHistory::update(std::vector<station::VehicleStatus> snapshot) {
  for (const station::VehicleStatus& v : snapshot) {
    const station::Telemetry& t = v.telemetry;
    auto& samples = samples_[t.vehicle_id];
    if (!samples.empty() && t.stamp_s < samples.back().stamp_s) samples.clear();
    if (!samples.empty() && t.stamp_s == samples.back().stamp_s) continue;
    samples.push_back(sample_of(t));
    if (samples.size() > config_.max_samples) samples.pop_front();
  }
  vehicles_ = std::move(snapshot);
}

void FleetHistory::assign(std::vector<station::VehicleStatus> vehicles,
                          const std::map<std::string, std::vector<Sample>>& samples) {
  samples_.clear();
  for (const auto& [id, list] : samples) {
    const std::size_t skip = list.size() > config_.max_samples ? list.size() - config_.max_samples : 0;
    samples_[id].assign(list.begin() + static_cast<std::ptrdiff_t>(skip), list.end());
  }
  vehicles_ = std::move(vehicles);
}

const station::VehicleStatus* FleetHistory::find(const std::string& vehicle_id) const {
  const auto it = std::lower_bound(
      vehicles_.begin(), vehicles_.end(), vehicle_id,
      [](const station::VehicleStatus& v, const std::string& id) { return v.telemetry.vehicle_id < id; });
  return it != vehicles_.end() && it->telemetry.vehicle_id == vehicle_id ? &*it : nullptr;
}

const std::deque<Sample>& FleetHistory::samples(const std::string& vehicle_id) const {
  static const std::deque<Sample> none;
  const auto it = samples_.find(vehicle_id);
  return it == samples_.end() ? none : it->second;
}

std::size_t FleetHistory::trail_start(const std::string& vehicle_id) const {
  const std::size_t n = samples(vehicle_id).size();
  return n > config_.trail_samples ? n - config_.trail_samples : 0;
}

}  // namespace sunfleet::gui
