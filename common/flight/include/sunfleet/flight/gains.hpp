#pragma once
// Controller configurations (type, gains, reference filter) and the JSON files that
// hold them, in the shape of the paper's Table 1.

#include <filesystem>
#include <memory>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include "sunfleet/flight/controller.hpp"
#include "sunfleet/flight/params.hpp"

namespace sunfleet::flight {

/// One value per channel, in Channel order (x, y, z, φ, θ, ψ).
using ChannelVector = Eigen::Matrix<double, kChannels, 1>;

enum class ControllerType { ntsmc, smc, pid };

/// Where the inner loop's φ̇d, φ̈d, θ̇d, θ̈d come from. The paper is silent; `filter` is
/// the one that flies (see DERIVATION.md), the other two are kept to show why.
enum class ReferenceDerivatives { filter, finite_difference, zero };

struct ReferenceFilterConfig {
  ReferenceDerivatives mode = ReferenceDerivatives::filter;
  double natural_frequency = 25.0;  ///< ωn of the second-order command filter, rad/s
  double damping = 1.0;             ///< ζ; 1 is critically damped
};

/// Gains of the sliding-mode controllers, six channels each (the paper's k1..k6 and
/// λ1, λ3, …, λ11).
struct SlidingModeGains {
  /// Switching gain k, in acceleration units of its channel (m/s², rad/s²).
  ChannelVector k = ChannelVector::Ones();
  /// NTSMC: λ of S = e + λ sign(ė)|ė|^γ. SMC: c of S = ė + c e (1/s).
  ChannelVector lambda = ChannelVector::Ones();
  int p = 5, q = 3;  ///< γ = p/q, p > q odd, 1 < γ < 2 (NTSMC only)
  /// Φ of sat(S/Φ) in place of sign(S), in units of S; 0 keeps sign(S) as in the paper.
  double boundary_layer = 0.0;
};

/// A cascaded PID with acceleration feed-forward: each channel asks for the error
/// acceleration −kp e − ki ∫e − kd ė (1/s², 1/s³, 1/s).
struct PidGains {
  ChannelVector kp = ChannelVector::Ones();
  ChannelVector ki = ChannelVector::Zero();
  ChannelVector kd = ChannelVector::Ones();
  double integral_limit = 1.0;  ///< |∫e| clamp per channel (m s, rad s), anti wind-up
};

struct ControllerConfig {
  ControllerType type = ControllerType::ntsmc;
  SlidingModeGains sliding;  ///< used by ntsmc and smc
  PidGains pid;              ///< used by pid
  ReferenceFilterConfig attitude_reference;
  double max_tilt = 0.6;  ///< limit on the desired roll and pitch, rad
};

/// Parses and validates a gains object; errors name `source` and the key.
ControllerConfig controller_config_from_json(const nlohmann::json& j, const std::string& source);
/// Loads a gains file; errors name the file and the key (or the JSON parse error).
ControllerConfig load_controller_config(const std::filesystem::path& file);
nlohmann::json to_json(const ControllerConfig& c);
/// Checks every invariant of a config (finite and positive gains, γ's p and q odd with
/// 1 < p/q < 2, Φ ≥ 0, …); throws std::invalid_argument naming `source` and the field.
void validate(const ControllerConfig& c, const std::string& source);

std::string_view to_string(ControllerType t);
ControllerType controller_type_from_string(std::string_view s);  ///< throws on unknown names

/// The 12 tuned parameters in PSO order: [k_x, k_y, k_z, k_φ, k_θ, k_ψ, λ_x, …, λ_ψ].
using GainVector = Eigen::Matrix<double, 2 * kChannels, 1>;
GainVector pack(const SlidingModeGains& g);
SlidingModeGains unpack(const GainVector& v, const SlidingModeGains& shape);

/// A controller of the configured type that believes the plant is `nominal`.
std::unique_ptr<Controller> make_controller(const ControllerConfig& c, const Params& nominal);

}  // namespace sunfleet::flight
