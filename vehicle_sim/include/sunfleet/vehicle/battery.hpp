#pragma once
// The flight battery, drained by the power the rotors turn.

#include <string>

#include "sunfleet/flight/state.hpp"

namespace sunfleet::vehicle {

struct BatteryConfig {
  double capacity_wh = 24.0;       ///< usable energy when full, Wh (3S 2200 mAh ≈ 24 Wh)
  double efficiency = 0.7;         ///< motors and ESCs: shaft power / electrical power
  double full_voltage_v = 12.6;    ///< open-circuit voltage at 100 % (3S at 4.2 V a cell)
  double empty_voltage_v = 10.5;   ///< open-circuit voltage at 0 % (3S at 3.5 V a cell)
  double low_percent = 25.0;       ///< below this the vehicle returns home by itself
  double critical_percent = 10.0;  ///< below this it lands where it is
};

/// Throws std::invalid_argument naming `source` and the field unless capacity > 0,
/// 0 < efficiency ≤ 1, full > empty > 0 V and 0 ≤ critical < low ≤ 100 %.
void validate(const BatteryConfig& c, const std::string& source);

enum class BatteryLevel { normal, low, critical };

/// Energy bookkeeping of one pack. The rotors' shaft power is Σ d ωi³ (drag torque d ωi²
/// times ωi, the paper's J2 spends it); the pack delivers that over the efficiency.
/// Voltage is the open-circuit value, linear in the state of charge: no sag under load.
class Battery {
 public:
  /// `drag_factor` is the rotor drag constant d, N m s²; `percent` the initial charge.
  Battery(const BatteryConfig& config, double drag_factor, double percent = 100.0);

  /// Electrical power the pack delivers for rotor speeds ω (rad/s), W.
  double power_w(const flight::RotorSpeeds& omega) const;
  /// Draws power_w(ω) for `dt` seconds; the energy never goes below 0.
  void draw(const flight::RotorSpeeds& omega, double dt);
  /// A full pack in place of this one.
  void swap() { energy_j_ = capacity_j_; }

  double energy_wh() const { return energy_j_ / 3600.0; }
  double percent() const { return 100.0 * energy_j_ / capacity_j_; }
  double voltage_v() const;
  BatteryLevel level() const;
  const BatteryConfig& config() const { return config_; }

 private:
  BatteryConfig config_;
  double drag_factor_;
  double capacity_j_;
  double energy_j_;
};

}  // namespace sunfleet::vehicle
