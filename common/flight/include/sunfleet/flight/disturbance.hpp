#pragma once
// Atmospheric disturbances: a constant wind plus seeded gusts.

#include <cstdint>
#include <random>

#include "sunfleet/flight/model.hpp"

namespace sunfleet::flight {

struct WindConfig {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();  ///< constant wind, world frame, m/s
  double gust_sigma = 0.0;       ///< standard deviation of each gust component, m/s
  double gust_time_constant = 2.0;  ///< correlation time of the gusts, s
  double drag_area = 0.02;       ///< airframe Cd·A, m²
  double air_density = 1.225;    ///< ρ, kg/m³
  std::uint64_t seed = 1;
};

/// Gusts are a first-order Gauss–Markov process per axis (the shape of the Dryden
/// model's low-frequency part), advanced once per step; the same seed gives the same
/// wind history.
class Wind {
 public:
  explicit Wind(const WindConfig& c = {});
  /// Air for the step [t, t + dt); advances the gust state by dt seconds.
  Air advance(double dt);
  void reset();

 private:
  WindConfig c_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Vector3d gust_ = Eigen::Vector3d::Zero();
  double cached_dt_ = -1.0, decay_ = 0.0, kick_ = 0.0;  ///< the exact discretisation at cached_dt_
};

}  // namespace sunfleet::flight
