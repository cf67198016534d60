#include "sunfleet/tune/cost.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace sunfleet::tune {

using flight::ControllerType;
using flight::GainVector;

CostConfig default_cost(const flight::ControllerConfig& base) {
  CostConfig c;
  c.base = base;
  c.scenarios.push_back(flight::make_scenario("offset"));
  return c;
}

Eigen::VectorXd tuned_parameters(const flight::ControllerConfig& c) {
  if (c.type != ControllerType::pid) return flight::pack(c.sliding);
  Eigen::VectorXd v(3 * flight::kChannels);
  v << c.pid.kp, c.pid.ki, c.pid.kd;
  return v;
}

flight::ControllerConfig with_parameters(const flight::ControllerConfig& base, const Eigen::VectorXd& v) {
  const Eigen::Index n = tuned_parameters(base).size();
  if (v.size() != n)
    throw std::invalid_argument("tuned parameters of " + std::string(flight::to_string(base.type)) + ": got " +
                                std::to_string(v.size()) + " values, expected " + std::to_string(n));
  flight::ControllerConfig cfg = base;
  if (base.type == ControllerType::pid) {
    cfg.pid.kp = v.segment<flight::kChannels>(0);
    cfg.pid.ki = v.segment<flight::kChannels>(flight::kChannels);
    cfg.pid.kd = v.segment<flight::kChannels>(2 * flight::kChannels);
  } else {
    cfg.sliding = flight::unpack(GainVector(v), base.sliding);
  }
  return cfg;
}

Bounds search_bounds(ControllerType type) {
  if (type != ControllerType::pid) {
    const GainBounds b = default_bounds(type);
    return {b.lower, b.upper};
  }
  // kp (1/s²), ki (1/s³), kd (1/s) of x, y, z, φ, θ, ψ: the position rows span what the
  // sliding modes' position loops reach (ωn up to ≈ 7 rad/s), the attitude rows their
  // inner loops; ki reaches far past the 20 %-mass deficit (2 m/s² at a 1 m s clamp).
  Bounds b{Eigen::VectorXd(18), Eigen::VectorXd(18)};
  b.lower << 0.1, 0.1, 0.1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0.1, 0.1, 0.1, 1, 1, 1;
  b.upper << 50, 50, 50, 3000, 3000, 1000, 20, 20, 20, 200, 200, 100, 20, 20, 20, 120, 120, 60;
  return b;
}

Evaluation evaluate(const CostConfig& c, const GainVector& g) { return evaluate(c, Eigen::VectorXd(g)); }

namespace {

double scenario_cost(const flight::Metrics& m, const flight::Scenario& s, double alpha) {
  return m.diverged ? kDivergedCost * (2.0 - m.duration / s.duration) : m.cost(alpha);
}

}  // namespace

Evaluation evaluate(const CostConfig& c, const Eigen::VectorXd& parameters) {
  const flight::ControllerConfig cfg = with_parameters(c.base, parameters);
  Evaluation out;
  for (const auto& s : c.scenarios) {
    const auto controller = flight::make_controller(cfg, c.nominal);
    const flight::Metrics m = flight::simulate(c.nominal, *controller, s);
    out.cost += scenario_cost(m, s, c.alpha);
    out.metrics.push_back(m);
  }
  return out;
}

double bounded_cost(const CostConfig& c, const Eigen::VectorXd& parameters, double bound) {
  const flight::ControllerConfig cfg = with_parameters(c.base, parameters);
  double total = 0.0;
  for (const auto& s : c.scenarios) {
    if (total >= bound) return total;
    // What this scenario must cost at least for the sum to reach the bound. The difference
    // may round below its exact value; one ulp up, total + abandon_at cannot fall short of
    // the bound, and a scenario stopped there leaves the exact sum at or above it.
    const double abandon_at = std::nextafter(bound - total, std::numeric_limits<double>::infinity());
    const auto controller = flight::make_controller(cfg, c.nominal);
    const flight::Metrics m = flight::simulate_cost(c.nominal, *controller, s, c.alpha, abandon_at);
    total += scenario_cost(m, s, c.alpha);
    if (m.abandoned) return std::max(total, bound);
  }
  return total;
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
