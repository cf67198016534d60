#pragma once
// The closed loop: a controller flying the model over a scenario, with metrics.

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "sunfleet/flight/controller.hpp"
#include "sunfleet/flight/disturbance.hpp"
#include "sunfleet/flight/metrics.hpp"
#include "sunfleet/flight/model.hpp"
#include "sunfleet/flight/trajectory.hpp"

namespace sunfleet::flight {

/// Errors on the state the controller sees, as a navigation filter would deliver it. All
/// zero (the default) is a perfect, instantaneous state.
struct SensorNoise {
  double position_sigma = 0.0;  ///< m per axis, white, held between position fixes
  double velocity_sigma = 0.0;  ///< m/s per axis, white, held like position
  double position_rate = 10.0;  ///< position/velocity fixes per second (GNSS/RTK: 5–20 Hz)
  double attitude_sigma = 0.0;  ///< rad on φ, θ, ψ, white, new at every step (IMU rate)
  double rate_sigma = 0.0;      ///< rad/s on φ̇, θ̇, ψ̇, white, every step
  double latency = 0.0;         ///< s by which the whole measured state lags, rounded to steps
  std::uint64_t seed = 1;
  bool any() const {
    return position_sigma > 0 || velocity_sigma > 0 || attitude_sigma > 0 || rate_sigma > 0 || latency > 0;
  }
};

/// What makes the simulated vehicle less kind than equation (1). Everything is off by
/// default, which is the paper's plant; the robust and Monte-Carlo studies turn it on.
struct Realism {
  /// First-order lag of each rotor speed towards the mixer's command, s; 0 = instant.
  double motor_time_constant = 0.0;
  /// ½ρCdA airframe drag in still air too (with wind the Wind's own drag applies), kg/m;
  /// 0 = none. ½ · 1.225 · 0.02 is the WindConfig default.
  double still_air_drag = 0.0;
  SensorNoise sensors;
  bool any() const { return motor_time_constant > 0 || still_air_drag > 0 || sensors.any(); }
};

/// The realism the robust and Monte-Carlo studies fly by default: 30 ms motors, RTK-class
/// position (1 cm, 2 cm/s at 10 Hz), IMU-class attitude (0.1°, 0.5°/s), 5 ms latency and
/// the airframe's drag.
Realism default_realism();

struct Scenario {
  std::string name;
  std::shared_ptr<const Trajectory> trajectory;
  double duration = 20.0;                 ///< s of flight
  State initial_offset = State::Zero();   ///< added to the trajectory's start state
  std::optional<WindConfig> wind;         ///< still air when empty
  Mismatch mismatch;                      ///< the plant that flies = apply(nominal, mismatch)
  double dt = 1e-3;                       ///< control and integration step, s
  Realism realism;                        ///< motors, sensors, drag; off by default
};

/// One closed-loop step, as the observer of a run sees it.
struct Sample {
  double t;
  const State& x;
  const Reference& r;
  const Command& command;
  const RotorSpeeds& omega;  ///< achieved rotor speeds after saturation
  const Inputs& achieved;    ///< u1..u4 those rotor speeds produce
};
using Observer = std::function<void(const Sample&)>;

/// A controller flying the plant, one step at a time: what a scenario run and a vehicle
/// process both drive. The controller believes the plant is `nominal`; the plant that
/// flies is `apply(nominal, mismatch)` in the given wind.
class ClosedLoop {
 public:
  ClosedLoop(const Params& nominal, Controller& controller, const Mismatch& mismatch = {},
             const std::optional<WindConfig>& wind = std::nullopt, const Realism& realism = {});
  /// Places the vehicle at `x` with its rotors at hover speed and resets the controller.
  void reset(const State& x);
  /// One control and integration step of dt seconds towards reference r at time t; the
  /// returned sample describes the state at the start of the step and what was applied, and
  /// refers to `r` and to the loop, so it is valid while both are.
  Sample step(double t, const Reference& r, double dt);
  const State& state() const { return x_; }
  /// The state the controller saw at the last step (the true one without sensor errors).
  const State& measured() const { return measured_; }
  const RotorSpeeds& rotor_speeds() const { return omega_; }
  /// What the rotors' speeds of the last step achieve (u1 N, u2..u4 N m).
  Inputs inputs() const { return plant_.mixer().inputs(omega_); }
  const Params& plant() const { return plant_.params(); }

 private:
  /// The true state as the sensors deliver it: delayed, then with noise.
  const State& measure(const State& x, double dt);

  Quadrotor plant_;
  Controller& controller_;
  std::optional<Wind> wind_;
  Realism realism_;
  bool sensor_errors_;  ///< realism_.sensors.any(), asked at every step
  State x_ = State::Zero(), x_prev_ = State::Zero(), measured_ = State::Zero();
  RotorSpeeds omega_ = RotorSpeeds::Zero();
  Inputs achieved_ = Inputs::Zero();
  AttitudeTrig trig_;  ///< attitude_trig(x_)
  long steps_since_anchor_ = 0;
  Command c_;
  double motor_dt_ = -1.0;   ///< the step motor_gain_ is for
  double motor_gain_ = 0.0;  ///< 1 − e^(−dt/τ) of the motor lag
  // Sensor model state.
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::vector<State> history_;  ///< ring of past true states for the latency
  std::size_t history_next_ = 0;
  double delay_dt_ = -1.0;  ///< the step delay_ was rounded for
  std::size_t delay_ = 0;   ///< latency in steps of delay_dt_
  long steps_ = 0;
  double next_fix_ = 0.0;
  Eigen::Matrix<double, 6, 1> fix_noise_ = Eigen::Matrix<double, 6, 1>::Zero();  ///< held position/velocity error
};

/// Flies `controller` (which believes the plant is `nominal`) over the scenario. The
/// run stops early, marked diverged, when the state turns non-finite, the position
/// error passes 20 m or the tilt passes 80°.
Metrics simulate(const Params& nominal, Controller& controller, const Scenario& s,
                 const Observer& observer = {});

/// The same run as simulate() for what the tuning cost needs and nothing more: the Metrics
/// it returns carry j1, j2 (so cost(alpha)), duration, diverged and abandoned, exactly as
/// simulate() would compute them; the other figures stay zero and cost nothing. J = α J1 +
/// (1 − α) J2 only grows along a run, so once it has reached `abandon_at` the run stops,
/// marked abandoned, with j1 and j2 averaged over the whole run's steps: a lower bound of
/// the J it would have finished with, and at least `abandon_at`. A tuner passes the best
/// cost it already has and needs no figure above it.
Metrics simulate_cost(const Params& nominal, Controller& controller, const Scenario& s, double alpha,
                      double abandon_at = std::numeric_limits<double>::infinity());

/// The named scenarios the tools and tests share.
/// `sweep`: the inspection sweep from rest on its start; `offset`: the same sweep from
/// 0.5 m / 0.3 rad off its start (the tuning cost's set); `helix`; `robust`: the sweep
/// in 5 m/s wind with 1 m/s gusts on a plant 20 % heavier in mass and inertia, with
/// default_realism(); `robust_ideal`: the same without it (the issue-2 scenario);
/// `offset_realistic`: `offset` with default_realism(), a tuning cost for the real vehicle.
/// The trajectory comes tabulated at the scenario's dt (SampledTrajectory).
Scenario make_scenario(const std::string& name);
/// Names make_scenario accepts.
const std::vector<std::string>& scenario_names();

}  // namespace sunfleet::flight
