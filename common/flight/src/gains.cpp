#include "sunfleet/flight/gains.hpp"

#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include <sunfleet/bounded_json/keys.hpp>
#include <sunfleet/bounded_json/parse.hpp>

#include "cascade.hpp"

namespace sunfleet::flight {
namespace {

using bounded_json::Keys;
using bounded_json::Range;
using nlohmann::json;

/// No channel of this plant needs a gain near this (the PSO searches up to 3000): far beyond it
/// a gain only saturates the rotors and overflows the cost (k = 1e300 flew to J(u) = inf).
constexpr double kMaxGain = 1e6;

const std::vector<std::string_view> kChannelKeys(std::begin(kChannelNames), std::end(kChannelNames));

ChannelVector channels(const Keys& gains, const char* key) {
  const Keys channel = gains.object(key, kChannelKeys);
  ChannelVector v;
  for (int i = 0; i < kChannels; ++i) {
    channel.require({kChannelNames[i]});
    v[i] = channel.number(kChannelNames[i], 0.0, Range::any());
  }
  return v;
}

json channels_json(const ChannelVector& v) {
  json j = json::object();
  for (int i = 0; i < kChannels; ++i) j[kChannelNames[i]] = v[i];
  return j;
}

std::string_view to_string(ReferenceDerivatives m) {
  switch (m) {
    case ReferenceDerivatives::filter: return "filter";
    case ReferenceDerivatives::finite_difference: return "finite_difference";
    case ReferenceDerivatives::zero: return "zero";
  }
  return "filter";
}

ReferenceDerivatives reference_derivatives_from_string(std::string_view s) {
  if (s == "finite_difference") return ReferenceDerivatives::finite_difference;
  if (s == "zero") return ReferenceDerivatives::zero;
  return ReferenceDerivatives::filter;
}

void check_channels(const ChannelVector& v, const std::string& key, const Range& range, const std::string& source) {
  for (int i = 0; i < kChannels; ++i) bounded_json::check(source, key + "." + kChannelNames[i], v[i], range);
}

void read_pid(const Keys& file, ControllerConfig& c) {
  const Keys gains = file.object("gains", {"kp", "ki", "kd"});
  gains.require({"kp", "ki", "kd"});
  c.pid.kp = channels(gains, "kp");
  c.pid.ki = channels(gains, "ki");
  c.pid.kd = channels(gains, "kd");
  c.pid.integral_limit = file.number("integral_limit", c.pid.integral_limit, Range::any());
}

void read_sliding_mode(const Keys& file, ControllerConfig& c) {
  const char* second = c.type == ControllerType::smc ? "c" : "lambda";
  const Keys gains = file.object("gains", {"k", second});
  gains.require({"k", second});
  c.sliding.k = channels(gains, "k");
  c.sliding.lambda = channels(gains, second);
  if (file.find("gamma")) {
    if (c.type != ControllerType::ntsmc) file.fail("gamma", "belongs to ntsmc only");
    const Keys gamma = file.object("gamma", {"p", "q"});
    gamma.require({"p", "q"});
    constexpr int lo = std::numeric_limits<int>::min(), hi = std::numeric_limits<int>::max();
    c.sliding.p = gamma.integer("p", c.sliding.p, lo, hi);
    c.sliding.q = gamma.integer("q", c.sliding.q, lo, hi);
  }
  c.sliding.boundary_layer = file.number("boundary_layer", c.sliding.boundary_layer, Range::any());
}

void read_attitude_reference(const Keys& file, ReferenceFilterConfig& f) {
  const Keys reference = file.object("attitude_reference", {"mode", "natural_frequency", "damping"});
  f.mode = reference_derivatives_from_string(
      reference.choice("mode", std::string(to_string(f.mode)), {"filter", "finite_difference", "zero"}));
  f.natural_frequency = reference.number("natural_frequency", f.natural_frequency, Range::any());
  f.damping = reference.number("damping", f.damping, Range::any());
}

}  // namespace

std::string_view to_string(ControllerType t) {
  switch (t) {
    case ControllerType::ntsmc: return "ntsmc";
    case ControllerType::smc: return "smc";
    case ControllerType::pid: return "pid";
  }
  return "ntsmc";
}

ControllerType controller_type_from_string(std::string_view s) {
  if (s == "ntsmc") return ControllerType::ntsmc;
  if (s == "smc") return ControllerType::smc;
  if (s == "pid") return ControllerType::pid;
  throw std::invalid_argument("unknown controller \"" + std::string(s) + "\" (expected ntsmc, smc or pid)");
}

void validate(const ControllerConfig& c, const std::string& source) {
  const Range gain = Range::between(0.0, kMaxGain);
  if (c.type == ControllerType::pid) {
    check_channels(c.pid.kp, "gains.kp", gain, source);
    check_channels(c.pid.ki, "gains.ki", gain, source);
    check_channels(c.pid.kd, "gains.kd", gain, source);
    bounded_json::check(source, "integral_limit", c.pid.integral_limit, Range::positive());
  } else {
    check_channels(c.sliding.k, "gains.k", gain, source);
    check_channels(c.sliding.lambda, c.type == ControllerType::smc ? "gains.c" : "gains.lambda",
                   {.lo = 0.0, .hi = kMaxGain, .lo_open = true}, source);
    // 0 keeps sign(S), as in the paper.
    bounded_json::check(source, "boundary_layer", c.sliding.boundary_layer, Range::non_negative());
    if (c.type == ControllerType::ntsmc) {
      const int p = c.sliding.p, q = c.sliding.q;
      if (p <= 0 || q <= 0 || p % 2 == 0 || q % 2 == 0)
        bounded_json::fail_key(source, "gamma",
                               "needs positive odd p and q, got p = " + std::to_string(p) + ", q = " + std::to_string(q));
      if (!(p > q && p < 2 * q))
        bounded_json::fail_key(source, "gamma",
                               "p/q = " + std::to_string(p) + "/" + std::to_string(q) + " must lie in (1, 2)");
    }
  }
  bounded_json::check(source, "attitude_reference.natural_frequency", c.attitude_reference.natural_frequency,
                      Range::positive());
  bounded_json::check(source, "attitude_reference.damping", c.attitude_reference.damping, Range::positive());
  bounded_json::check(source, "max_tilt", c.max_tilt, {.lo = 0.0, .hi = M_PI / 2, .lo_open = true, .hi_open = true});
}

ControllerConfig controller_config_from_json(const json& j, const std::string& source) {
  const Keys file(j, source, "", "the gains file",
                  {"controller", "gains", "gamma", "boundary_layer", "attitude_reference", "max_tilt", "integral_limit",
                   "description"});
  file.require({"controller", "gains"});
  ControllerConfig c;
  c.type = controller_type_from_string(file.choice("controller", "", {"ntsmc", "smc", "pid"}));
  if (c.type == ControllerType::pid) {
    read_pid(file, c);
  } else {
    read_sliding_mode(file, c);
  }
  read_attitude_reference(file, c.attitude_reference);
  c.max_tilt = file.number("max_tilt", c.max_tilt, Range::any());
  validate(c, source);
  return c;
}

ControllerConfig load_controller_config(const std::filesystem::path& file) {
  return controller_config_from_json(bounded_json::read_file(file), file.string());
}

json to_json(const ControllerConfig& c) {
  json j;
  j["controller"] = std::string(to_string(c.type));
  if (c.type == ControllerType::pid) {
    j["gains"] = {{"kp", channels_json(c.pid.kp)}, {"ki", channels_json(c.pid.ki)}, {"kd", channels_json(c.pid.kd)}};
    j["integral_limit"] = c.pid.integral_limit;
  } else {
    const char* second = c.type == ControllerType::smc ? "c" : "lambda";
    j["gains"] = {{"k", channels_json(c.sliding.k)}, {second, channels_json(c.sliding.lambda)}};
    if (c.type == ControllerType::ntsmc) j["gamma"] = {{"p", c.sliding.p}, {"q", c.sliding.q}};
    j["boundary_layer"] = c.sliding.boundary_layer;
  }
  j["attitude_reference"] = {{"mode", std::string(to_string(c.attitude_reference.mode))},
                             {"natural_frequency", c.attitude_reference.natural_frequency},
                             {"damping", c.attitude_reference.damping}};
  j["max_tilt"] = c.max_tilt;
  return j;
}

GainVector pack(const SlidingModeGains& g) {
  GainVector v;
  v << g.k, g.lambda;
  return v;
}

SlidingModeGains unpack(const GainVector& v, const SlidingModeGains& shape) {
  SlidingModeGains g = shape;
  g.k = v.head<kChannels>();
  g.lambda = v.tail<kChannels>();
  return g;
}

std::unique_ptr<Controller> make_controller(const ControllerConfig& c, const Params& nominal) {
  validate(c, "controller config");
  if (c.type == ControllerType::pid) return detail::make_pid(c, nominal);
  return detail::make_sliding_mode(c, nominal);
}

}  // namespace sunfleet::flight
