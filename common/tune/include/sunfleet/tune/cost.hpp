#pragma once
// The paper's tuning objective: J = α J1(e) + (1 − α) J2(u) of equation (12), flown over
// a scenario set, as a function of the 12 sliding-mode gains.

#include <vector>

#include "sunfleet/flight/gains.hpp"
#include "sunfleet/flight/simulation.hpp"
#include "sunfleet/tune/pso.hpp"

namespace sunfleet::tune {

struct CostConfig {
  flight::Params nominal;              ///< the plant the controller believes in
  flight::ControllerConfig base;       ///< type, γ, Φ, filter; the gains come from the particle
  std::vector<flight::Scenario> scenarios;  ///< flown one after the other, costs summed
  double alpha = 0.99;                 ///< weight of J1 against J2
};

/// The default set: the inspection sweep from an offset start (`offset`), so every gain
/// decides how an error is brought back and how the sweep is tracked. `base` supplies
/// everything the swarm does not tune (type, γ, Φ, filter, tilt limit, PID integral clamp).
CostConfig default_cost(const flight::ControllerConfig& base);

/// The parameters the swarm tunes, as one vector: for NTSMC and SMC the 12 gains in
/// flight::pack order; for PID the 18 gains [kp_x..kp_ψ, ki_x..ki_ψ, kd_x..kd_ψ].
Eigen::VectorXd tuned_parameters(const flight::ControllerConfig& c);
/// `base` with the tuned parameters replaced by `v` (sized as tuned_parameters(base)).
flight::ControllerConfig with_parameters(const flight::ControllerConfig& base, const Eigen::VectorXd& v);
/// The search box of tuned_parameters() for a controller type.
Bounds search_bounds(flight::ControllerType type);

/// What one evaluation found, for reports and tests.
struct Evaluation {
  double cost = 0;
  std::vector<flight::Metrics> metrics;  ///< one per scenario
};

/// Flies every scenario with the gains `g` and sums α J1 + (1 − α) J2. A run that
/// diverges costs kDivergedCost scaled up by the share of the run it did not fly, so
/// the swarm still tells a late failure from an early one. Thread-safe.
Evaluation evaluate(const CostConfig& c, const Eigen::VectorXd& parameters);
/// evaluate(c, parameters).cost for a tuner (a BoundedObjective): the same number to the bit
/// when it is under `bound`; otherwise some value ≥ bound, found by stopping the flights as
/// soon as that is certain, and with none of the figures evaluate() also gathers.
double bounded_cost(const CostConfig& c, const Eigen::VectorXd& parameters, double bound);
/// The sliding-mode gains of a NTSMC or SMC cost.
Evaluation evaluate(const CostConfig& c, const flight::GainVector& g);
inline constexpr double kDivergedCost = 1e6;

/// Search bounds of the 12 gains [k_x..k_ψ, λ_x..λ_ψ] for NTSMC or SMC.
struct GainBounds {
  flight::GainVector lower, upper;
};
GainBounds default_bounds(flight::ControllerType type);

}  // namespace sunfleet::tune
