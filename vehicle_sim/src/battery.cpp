#include "sunfleet/vehicle/battery.hpp"

#include "sunfleet/flight/model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sunfleet::vehicle {

namespace {

void require(bool ok, const std::string& source, const std::string& what) {
  if (!ok) throw std::invalid_argument(source + ": " + what);
}

bool finite(double v) { return std::isfinite(v); }

}  // namespace

void validate(const BatteryConfig& c, const std::string& source) {
  require(finite(c.capacity_wh) && c.capacity_wh > 0.0, source,
          "capacity_wh must be positive, got " + std::to_string(c.capacity_wh));
  require(finite(c.efficiency) && c.efficiency > 0.0 && c.efficiency <= 1.0, source,
          "efficiency must be in (0, 1], got " + std::to_string(c.efficiency));
  require(finite(c.full_voltage_v) && finite(c.empty_voltage_v) && c.empty_voltage_v > 0.0 &&
              c.full_voltage_v > c.empty_voltage_v,
          source,
          "voltages must satisfy full_voltage_v > empty_voltage_v > 0, got " +
              std::to_string(c.full_voltage_v) + " and " + std::to_string(c.empty_voltage_v));
  require(finite(c.low_percent) && finite(c.critical_percent) && c.critical_percent >= 0.0 &&
              c.low_percent > c.critical_percent && c.low_percent <= 100.0,
          source,
          "thresholds must satisfy 0 <= critical_percent < low_percent <= 100, got " +
              std::to_string(c.critical_percent) + " and " + std::to_string(c.low_percent));
}

Battery::Battery(const BatteryConfig& config, double drag_factor, double percent)
    : config_(config), drag_factor_(drag_factor), capacity_j_(config.capacity_wh * 3600.0) {
  validate(config_, "battery");
  if (!finite(drag_factor) || drag_factor <= 0.0) {
    throw std::invalid_argument("battery: the rotor drag factor must be positive, got " +
                                std::to_string(drag_factor));
  }
  if (!finite(percent) || percent < 0.0 || percent > 100.0) {
    throw std::invalid_argument("battery: the initial charge must be in [0, 100] %, got " +
                                std::to_string(percent));
  }
  energy_j_ = capacity_j_ * percent / 100.0;
}

double Battery::power_w(const flight::RotorSpeeds& omega) const {
  return flight::shaft_power(drag_factor_, omega) / config_.efficiency;
}

void Battery::draw(const flight::RotorSpeeds& omega, double dt) {
  energy_j_ = std::max(energy_j_ - power_w(omega) * dt, 0.0);
}

double Battery::voltage_v() const {
  return config_.empty_voltage_v +
         (config_.full_voltage_v - config_.empty_voltage_v) * percent() / 100.0;
}

BatteryLevel Battery::level() const {
  const double p = percent();
  if (p < config_.critical_percent) return BatteryLevel::critical;
  if (p < config_.low_percent) return BatteryLevel::low;
  return BatteryLevel::normal;
}

}  // namespace sunfleet::vehicle
