#pragma once
// Figures of merit over a closed-loop run: the paper's Table 2 and cost (12), plus the
// figures an engineer tuning a controller looks at.

#include <algorithm>
#include <cmath>

#include "sunfleet/flight/controller.hpp"
#include "sunfleet/flight/model.hpp"
#include "sunfleet/flight/params.hpp"
#include "sunfleet/flight/trajectory.hpp"

namespace sunfleet::flight {

struct Metrics {
  double je = 0;        ///< Table 2 J(e) = Σ over 6 channels of ∫e² dt (m² s, rad² s)
  /// Table 2 J(u) = Σ over u1..u4, ux, uy of ∫u² dt, with u1..u4 as the saturated rotors
  /// achieved them and ux, uy as commanded
  double ju = 0;
  double ju_floor = 0;  ///< the part of J(u) that hovering alone costs: (m g)² T
  double j1 = 0;        ///< (1/K) Σ_k t_k Σ_i e_i², time-weighted squared error, cost (12)
  double j2 = 0;        ///< (1/K) Σ_k Σ_i u_i², cost (12), the same inputs as ju
  double j2_floor = 0;  ///< (m g)², the hover-thrust floor of J2
  double rms_position_error = 0;  ///< m, over the run
  double max_position_error = 0;  ///< m
  double settling_time = 0;  ///< s, after which the position error stays under the threshold
  bool settled = false;      ///< false when the error never stayed under the threshold
  double energy = 0;         ///< J, rotor shaft energy Σ∫ d ωi³ dt
  double chattering = 0;     ///< total variation of u1..u4 per second of flight (N/s, N m/s)
  double duration = 0;       ///< s of flight actually simulated
  bool diverged = false;     ///< the run was stopped because the state ran away
  /// The run was stopped because its J had reached the bound it was flown against
  /// (simulate_cost): j1 and j2 are then what it had gathered, over the whole run's steps.
  bool abandoned = false;
  /// J = α J1 + (1 − α) J2 of equation (12).
  double cost(double alpha) const { return alpha * j1 + (1.0 - alpha) * j2; }
};

/// The tracking error of one sample, per channel x, y, z (m) and φ, θ, ψ (rad): position
/// against the reference, attitude against what the inner loop was asked to track.
inline Eigen::Matrix<double, kChannels, 1> tracking_error(const State& x, const Reference& r, const Command& c) {
  // wrap_angle's ceil is a libm call on baseline x86-64; a yaw error inside (−π, π) is
  // its own wrapped value.
  const double yaw_error = x[idx::psi] - c.attitude_ref.z();
  Eigen::Matrix<double, kChannels, 1> e;
  e << x[idx::x] - r.position.x(), x[idx::y] - r.position.y(), x[idx::z] - r.position.z(),
      x[idx::phi] - c.attitude_ref.x(), x[idx::theta] - c.attitude_ref.y(),
      std::abs(yaw_error) < M_PI ? yaw_error : wrap_angle(yaw_error);
  return e;
}

/// Σ u² of one sample as J(u) and J2 count it. The inputs the rotors delivered, not those
/// asked for: a command the motors cannot follow saturates them, and the energy it costs is
/// what J(u) is meant to count.
inline double input_square(const Command& c, const Inputs& achieved_inputs) {
  return achieved_inputs.squaredNorm() + c.virtual_xy.squaredNorm();
}

/// Only the sums of cost (12), J1 and J2, one sample at a time: what the PSO needs of a run,
/// at a fraction of MetricsAccumulator's work. The sums are MetricsAccumulator's to the bit.
class CostAccumulator {
 public:
  void add(double t, double dt, const State& x, const Reference& r, const Command& c, const Inputs& achieved_inputs) {
    j1_ += t * tracking_error(x, r, c).squaredNorm();
    j2_ += input_square(c, achieved_inputs);
    duration_ += dt;
  }
  /// α J1 + (1 − α) J2 as it would be if the run ended now after `steps` samples in all;
  /// it only grows as samples are added.
  double cost_so_far(double alpha, long steps) const {
    Metrics m;
    finish(m, steps);
    return m.cost(alpha);
  }
  /// j1 and j2 averaged over `steps` samples (at least 1), and the duration flown.
  void finish(Metrics& m, long steps) const {
    const double k = static_cast<double>(std::max(steps, 1L));
    m.j1 = j1_ / k;
    m.j2 = j2_ / k;
    m.duration = duration_;
  }

 private:
  double j1_ = 0, j2_ = 0, duration_ = 0;
};

/// Accumulates Metrics one sample at a time without storing the run.
class MetricsAccumulator {
 public:
  /// `settle_threshold` is the position error (m) under which the run counts as settled.
  explicit MetricsAccumulator(const Params& p, double settle_threshold = 0.05);
  /// One step of `dt` seconds at time t: state, reference, the controller's command, and
  /// the rotor speeds achieved (rad/s) after saturation.
  void add(double t, double dt, const State& x, const Reference& r, const Command& c,
           const RotorSpeeds& achieved);
  /// The same with the inputs those rotor speeds produce already known (what the closed
  /// loop hands the model), which saves the mixing on the hot path.
  void add(double t, double dt, const State& x, const Reference& r, const Command& c,
           const RotorSpeeds& achieved, const Inputs& achieved_inputs);
  void mark_diverged() { diverged_ = true; }
  Metrics finish() const;

 private:
  Mixer mixer_;
  double mg_, drag_factor_, threshold_;
  Metrics m_;
  std::size_t samples_ = 0;
  double sq_position_error_ = 0;      ///< ∫|e_p|² dt
  double max_sq_position_error_ = 0;  ///< max |e_p|²
  double last_unsettled_ = 0;
  bool have_last_ = false;
  Inputs last_u_ = Inputs::Zero();
  bool diverged_ = false;
};

}  // namespace sunfleet::flight
