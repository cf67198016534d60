#include "sunfleet/planner/energy.hpp"

#include "sunfleet/flight/model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace sunfleet::planner {

double hover_power_w(const flight::Params& p, double efficiency) {
  if (!(efficiency > 0.0 && efficiency <= 1.0)) {
    throw std::invalid_argument("motor efficiency must be in (0, 1], got " + std::to_string(efficiency));
  }
  return flight::shaft_power(p.drag_factor, flight::hover_rotor_speeds(p)) / efficiency;
}

}  // namespace sunfleet::planner
