#include "sunfleet/tune/cost.hpp"

#include <stdexcept>

namespace sunfleet::tune {

using flight::ControllerType;
using flight::GainVector;

CostConfig default_cost(const flight::ControllerConfig& base) {
  if (base.type == ControllerType::pid)
    throw std::invalid_argument("PSO tunes the sliding-mode gains (ntsmc or smc), not pid");
  CostConfig c;
  c.base = base;
  c.scenarios.push_back(flight::make_scenario("offset"));
  return c;
}

Evaluation evaluate(const CostConfig& c, const GainVector& g) {
  flight::ControllerConfig cfg = c.base;
  cfg.sliding = flight::unpack(g, c.base.sliding);
  Evaluation out;
  for (const auto& s : c.scenarios) {
    const auto controller = flight::make_controller(cfg, c.nominal);
    const flight::Metrics m = flight::simulate(c.nominal, *controller, s);
    if (m.diverged) {
      out.cost += kDivergedCost * (2.0 - m.duration / s.duration);
    } else {
      out.cost += m.cost(c.alpha);
    }
    out.metrics.push_back(m);
  }
  return out;
}

GainBounds default_bounds(ControllerType type) {
  GainBounds b;
  // k in m/s² (position) and rad/s² (attitude); λ (NTSMC) or c (SMC, 1/s). Wide enough
  // to hold the paper's Table 1, narrow enough that a random particle mostly flies.
  if (type == ControllerType::smc) {
    b.lower << 0.1, 0.1, 0.1, 1, 1, 1, 0.2, 0.2, 0.2, 2, 2, 1;
    b.upper << 10, 10, 10, 200, 200, 100, 5, 5, 5, 60, 60, 30;
  } else {
    b.lower << 0.1, 0.1, 0.1, 1, 1, 1, 0.05, 0.05, 0.05, 0.005, 0.005, 0.01;
    b.upper << 10, 10, 10, 200, 200, 100, 5, 5, 5, 12, 12, 5;
  }
  return b;
}

}  // namespace sunfleet::tune
