#pragma once
// The closed loop: a controller flying the model over a scenario, with metrics.

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "sunfleet/flight/controller.hpp"
#include "sunfleet/flight/disturbance.hpp"
#include "sunfleet/flight/metrics.hpp"
#include "sunfleet/flight/model.hpp"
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

/// A controller flying the plant, one step at a time: what a scenario run and a vehicle
/// process both drive. The controller believes the plant is `nominal`; the plant that
/// flies is `apply(nominal, mismatch)` in the given wind.
class ClosedLoop {
 public:
  ClosedLoop(const Params& nominal, Controller& controller, const Mismatch& mismatch = {},
             const std::optional<WindConfig>& wind = std::nullopt);
  /// Places the vehicle at `x` with its rotors at hover speed and resets the controller.
  void reset(const State& x);
  /// One control and integration step of dt seconds towards reference r at time t; the
  /// returned sample describes the state at the start of the step and what was applied.
  Sample step(double t, const Reference& r, double dt);
  const State& state() const { return x_; }
  const RotorSpeeds& rotor_speeds() const { return omega_; }
  /// What the rotors' speeds of the last step achieve (u1 N, u2..u4 N m).
  Inputs inputs() const { return plant_.mixer().inputs(omega_); }
  const Params& plant() const { return plant_.params(); }

 private:
  Quadrotor plant_;
  Controller& controller_;
  std::optional<Wind> wind_;
  State x_ = State::Zero(), x_prev_ = State::Zero();
  RotorSpeeds omega_ = RotorSpeeds::Zero();
  Reference r_;
  Command c_;
};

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
