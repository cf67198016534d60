#pragma once
// Physical parameters of the quadrotor of equation (1), loaded from JSON and validated.

#include <filesystem>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

namespace sunfleet::flight {

/// Defaults are a small quadrotor of the paper's model class.
struct Params {
  double mass = 0.486;                                           ///< m, kg
  Eigen::Vector3d inertia{4.856e-3, 4.856e-3, 8.801e-3};         ///< Ix, Iy, Iz, kg m²
  double rotor_inertia = 3.357e-5;                               ///< Jr, kg m²
  double arm_length = 0.25;                                      ///< l, m
  double thrust_factor = 2.98e-6;                                ///< b, N s²
  double drag_factor = 1.14e-7;                                  ///< d, N m s²
  Eigen::Vector3d translational_friction{5.567e-4, 5.567e-4, 5.567e-4};  ///< Kftx..z, N s/m
  Eigen::Vector3d rotational_drag{5.567e-4, 5.567e-4, 5.567e-4};         ///< Kfax..z, N m s²
  double gravity = 9.81;                                         ///< g, m/s²
  double rotor_speed_max = 1000.0;                               ///< ω_max, rad/s
};

/// Reads and validates a parameter object. Every key is optional (defaults above) but
/// unknown keys, non-finite or non-positive values are rejected with a
/// std::invalid_argument whose message names `source` and the key.
Params params_from_json(const nlohmann::json& j, const std::string& source);
/// Loads a JSON parameter file; errors name the file and the key (or the parse error).
Params load_params(const std::filesystem::path& file);
nlohmann::json to_json(const Params& p);

/// The plant a robustness test flies: the nominal parameters with mass and inertia
/// scaled (1.2 = the real vehicle is 20 % heavier than the controller believes).
struct Mismatch {
  double mass_scale = 1.0;
  double inertia_scale = 1.0;
};
Params apply(const Params& nominal, const Mismatch& mismatch);

}  // namespace sunfleet::flight
