#pragma once
// The closed loop: a controller flying the model over a scenario, with metrics.

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "sunfleet/flight/controller.hpp"
#include "sunfleet/flight/disturbance.hpp"
#include "sunfleet/flight/metrics.hpp"
#include "sunfleet/flight/trajectory.hpp"

namespace sunfleet::flight {

struct Scenario {
  std::string name;
  std::shared_ptr<const Trajectory> trajectory;
  double duration = 20.0;                 ///< s of flight
  State initial_offset = State::Zero();   ///< added to the trajectory's start state
  std::optional<WindConfig> wind;         ///< still air when empty
  Mismatch mismatch;                      ///< the plant that flies = apply(nominal, mismatch)
  double dt = 1e-3;                       ///< control and integration step, s
};

/// One closed-loop step, as the observer of a run sees it.
struct Sample {
  double t;
  const State& x;
  const Reference& r;
  const Command& command;
  const RotorSpeeds& omega;  ///< achieved rotor speeds after saturation
};
using Observer = std::function<void(const Sample&)>;

/// Flies `controller` (which believes the plant is `nominal`) over the scenario. The
/// run stops early, marked diverged, when the state turns non-finite, the position
/// error passes 20 m or the tilt passes 80°.
Metrics simulate(const Params& nominal, Controller& controller, const Scenario& s,
                 const Observer& observer = {});

/// The named scenarios the tools and tests share.
/// `sweep`: the inspection sweep from rest on its start; `offset`: the same sweep from
/// 0.5 m / 0.3 rad off its start (the tuning cost's set); `helix`; `robust`: the sweep
/// in 5 m/s wind with 1 m/s gusts on a plant 20 % heavier in mass and inertia.
Scenario make_scenario(const std::string& name);
/// Names make_scenario accepts.
const std::vector<std::string>& scenario_names();

}  // namespace sunfleet::flight
