#pragma once
// The error of the vehicle's own estimate of where it is, as an RTK GNSS and an IMU make it:
// centimetre-level position error (white noise plus a slowly wandering first-order Gauss–Markov
// part, larger vertically) and a fraction of a degree in attitude. Camera frames carry the
// estimate, so geolocation meets the uncertainty a real system has.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <random>

namespace sunfleet::vehicle {

struct NavigationErrorConfig {
  double position_noise_m = 0.008;  ///< std. deviation of the white part, horizontal, m
  double position_drift_m = 0.012;  ///< steady-state std. deviation of the Gauss–Markov part, m
  double drift_time_s = 60.0;       ///< its correlation time, s
  double vertical_factor = 1.5;     ///< vertical errors are this many times the horizontal ones
  double attitude_noise_rad = 0.15 * 3.14159265358979323846 / 180.0;  ///< roll and pitch, rad; yaw twice
};

/// Throws std::invalid_argument naming the value that is negative or not finite.
void validate(const NavigationErrorConfig& config);

class NavigationError {
 public:
  struct Estimate {
    Eigen::Vector3d position;  ///< m, world ENU
    Eigen::Vector3d attitude;  ///< roll, pitch, yaw, rad
  };

  NavigationError(NavigationErrorConfig config, std::uint64_t seed);

  /// The estimate at time t (s; never decreasing between calls) of a vehicle truly at
  /// `position` (m) with `attitude` (rad).
  Estimate estimate(double t, const Eigen::Vector3d& position, const Eigen::Vector3d& attitude);

 private:
  NavigationErrorConfig config_;
  std::mt19937_64 engine_;
  std::normal_distribution<double> normal_;
  Eigen::Vector3d drift_ = Eigen::Vector3d::Zero();  ///< the Gauss–Markov state, m
  std::optional<double> last_t_;
};

}  // namespace sunfleet::vehicle
