#pragma once
// The controller study a reviewer asks for beyond the paper's single runs: where the
// sliding variable actually is against the boundary layer, how fast each law reaches its
// surface, the boundary layer as a design variable, and a seeded Monte-Carlo of wind,
// gusts, model mismatch, motor lag and sensor errors. Pure computations; the report
// (tables, plots) is written by sunfleet-tune.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sunfleet/flight/gains.hpp"
#include "sunfleet/flight/simulation.hpp"

namespace sunfleet::tune {

/// A controller under study: a label for tables and its configuration.
struct Candidate {
  std::string label;
  flight::ControllerConfig config;
};

/// Called after each finished simulation with (done, total); from worker threads.
using StudyProgress = std::function<void(std::size_t, std::size_t)>;

/// Where |S| sat relative to the boundary layer Φ over one run.
struct LayerOccupancy {
  double inside = 0;           ///< share of (step, channel) samples with |S| < Φ, all six channels
  double inside_position = 0;  ///< the same over x, y, z
  double inside_attitude = 0;  ///< the same over φ, θ, ψ
  double max_ratio = 0;        ///< max |S|/Φ over the run and the channels
  flight::Metrics metrics;
};
/// Flies a sliding-mode `c` (Φ > 0) over `s` and records its layer occupancy.
LayerOccupancy layer_occupancy(const flight::ControllerConfig& c, const flight::Params& nominal,
                               const flight::Scenario& s);

/// Reaching and settling of one channel from an offset start.
struct Reaching {
  double reach = -1;   ///< s until |S| first ≤ max(Φ, 1e-3 · |S(0)|); −1 = never
  double settle = -1;  ///< s after which |e| stays within `band`; −1 = never settled
};
/// Reaching and settling of channels x, y, z and ψ (in that order) of `c` flown over
/// `s` (normally "offset"). `bands` are the settling bands of those channels (m, m, m,
/// rad).
std::vector<Reaching> reaching(const flight::ControllerConfig& c, const flight::Params& nominal,
                               const flight::Scenario& s, const std::vector<double>& bands);

/// One point of a boundary-layer sweep.
struct PhiPoint {
  double phi = 0;
  LayerOccupancy run;
};
/// `c` flown over `s` with each Φ of `phis`, in parallel on `threads` threads.
std::vector<PhiPoint> phi_sweep(const flight::ControllerConfig& c, const flight::Params& nominal,
                                const flight::Scenario& s, const std::vector<double>& phis, int threads);

/// What one Monte-Carlo draw changes.
struct Draw {
  flight::WindConfig wind;
  flight::Mismatch mismatch;
  flight::Realism realism;
};

/// Ranges the draws are taken from, uniformly.
struct MonteCarloConfig {
  int draws = 200;
  std::uint64_t seed = 1;
  double max_wind = 6.0;                       ///< m/s, mean wind speed in [0, max], any direction
  double max_gust = 1.5;                       ///< m/s, gust σ in [0, max]
  double mass_lo = 0.8, mass_hi = 1.25;        ///< true mass / believed mass
  double inertia_lo = 0.8, inertia_hi = 1.25;  ///< true inertia / believed inertia
  double motor_lo = 0.02, motor_hi = 0.05;     ///< s, motor time constant
  double position_sigma_hi = 0.02;             ///< m, GNSS/RTK noise σ in [0.005, max]
  double attitude_sigma_hi = 0.2 * M_PI / 180; ///< rad, attitude noise σ in [0.05°, max]
  double latency_hi = 0.01;                    ///< s, latency in [0, max]
  bool realism = true;  ///< false: only wind, gusts and mismatch vary (the ideal plant's sensors and motors)
  int threads = 0;      ///< 0 = every core
};
/// The seeded draws: the same config gives the same draws on any machine.
std::vector<Draw> monte_carlo_draws(const MonteCarloConfig& c);

/// Every candidate flown over `base` (the sweep) under every draw. result[i][d] is
/// candidate i in draw d; the outcome does not depend on the thread count.
std::vector<std::vector<flight::Metrics>> monte_carlo(const std::vector<Candidate>& candidates,
                                                      const flight::Params& nominal, const flight::Scenario& base,
                                                      const std::vector<Draw>& draws, int threads,
                                                      const StudyProgress& progress = {});

/// Summary of one candidate's Monte-Carlo runs.
struct MonteCarloSummary {
  double median_rms = 0, p95_rms = 0;  ///< m, over every draw (a diverged run counts as its error when stopped)
  double within_5cm = 0;               ///< share of draws with RMS error ≤ 5 cm and not diverged
  double diverged = 0;                 ///< share of draws that diverged
  double median_je = 0, median_ju = 0; ///< Table 2's J(e), J(u), medians over the draws that flew
  double median_chattering = 0;
};
MonteCarloSummary summarise(const std::vector<flight::Metrics>& runs);

/// The q-quantile (0 ≤ q ≤ 1) of `v` by linear interpolation between order statistics.
double quantile(std::vector<double> v, double q);

/// Runs `job(i)` for i in [0, n) on `threads` threads (0 = every core); each i exactly once.
void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& job);

}  // namespace sunfleet::tune
