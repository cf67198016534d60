#include "sunfleet/flight/gains.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include <sunfleet/bounded_json/parse.hpp>

#include "cascade.hpp"

namespace sunfleet::flight {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw std::invalid_argument(source + ": " + what);
}

void reject_unknown(const json& j, const std::set<std::string>& allowed, const std::string& source,
                    const std::string& where) {
  for (const auto& [key, value] : j.items()) {
    if (!allowed.contains(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(source, "unknown key \"" + where + key + "\" (expected one of: " + list + ")");
    }
  }
}

double number(const json& j, const std::string& key, const std::string& source) {
  if (!j.is_number()) fail(source, "key \"" + key + "\" must be a number, got " + j.dump());
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(source, "key \"" + key + "\" must be finite");
  return v;
}

ChannelVector channels(const json& j, const std::string& key, const std::string& source) {
  if (!j.is_object()) fail(source, "key \"" + key + "\" must be an object with keys x, y, z, phi, theta, psi");
  reject_unknown(j, {kChannelNames, kChannelNames + kChannels}, source, key + ".");
  ChannelVector v;
  for (int i = 0; i < kChannels; ++i) {
    const std::string name = kChannelNames[i];
    if (!j.contains(name)) fail(source, "key \"" + key + "." + name + "\" is missing");
    v[i] = number(j[name], key + "." + name, source);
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

/// No channel of this plant needs a gain near this (the PSO searches up to 3000): far beyond it
/// a gain only saturates the rotors and overflows the cost (k = 1e300 flew to J(u) = inf).
constexpr double kMaxGain = 1e6;

void check_channels(const ChannelVector& v, const std::string& key, bool strictly_positive,
                    const std::string& source) {
  for (int i = 0; i < kChannels; ++i) {
    const bool ok = std::isfinite(v[i]) && (strictly_positive ? v[i] > 0 : v[i] >= 0) && v[i] <= kMaxGain;
    if (!ok) {
      std::ostringstream s;
      s << "gain \"" << key << "." << kChannelNames[i] << "\" must be " << (strictly_positive ? "> 0" : ">= 0")
        << " and at most " << kMaxGain << ", got " << v[i];
      fail(source, s.str());
    }
  }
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
  if (c.type == ControllerType::pid) {
    check_channels(c.pid.kp, "kp", false, source);
    check_channels(c.pid.ki, "ki", false, source);
    check_channels(c.pid.kd, "kd", false, source);
    if (!(c.pid.integral_limit > 0) || !std::isfinite(c.pid.integral_limit))
      fail(source, "\"integral_limit\" must be a positive number");
  } else {
    check_channels(c.sliding.k, "k", false, source);
    check_channels(c.sliding.lambda, c.type == ControllerType::smc ? "c" : "lambda", true, source);
    if (!(c.sliding.boundary_layer >= 0) || !std::isfinite(c.sliding.boundary_layer))
      fail(source, "\"boundary_layer\" must be >= 0 (0 keeps sign(S))");
    if (c.type == ControllerType::ntsmc) {
      const int p = c.sliding.p, q = c.sliding.q;
      if (p <= 0 || q <= 0 || p % 2 == 0 || q % 2 == 0)
        fail(source, "\"gamma\" needs positive odd p and q, got p = " + std::to_string(p) + ", q = " + std::to_string(q));
      if (!(p > q && p < 2 * q))
        fail(source, "\"gamma\" = p/q = " + std::to_string(p) + "/" + std::to_string(q) + " must lie in (1, 2)");
    }
  }
  const auto& f = c.attitude_reference;
  if (!(f.natural_frequency > 0) || !std::isfinite(f.natural_frequency))
    fail(source, "\"attitude_reference.natural_frequency\" must be > 0 rad/s");
  if (!(f.damping > 0) || !std::isfinite(f.damping)) fail(source, "\"attitude_reference.damping\" must be > 0");
  if (!(c.max_tilt > 0 && c.max_tilt < M_PI / 2)) fail(source, "\"max_tilt\" must lie in (0, pi/2) rad");
}

ControllerConfig controller_config_from_json(const json& j, const std::string& source) {
  if (!j.is_object()) fail(source, "a gains file holds one JSON object");
  reject_unknown(j, {"controller", "gains", "gamma", "boundary_layer", "attitude_reference", "max_tilt",
                     "integral_limit", "description"},
                 source, "");
  ControllerConfig c;
  if (!j.contains("controller") || !j["controller"].is_string())
    fail(source, "key \"controller\" must name the controller (ntsmc, smc or pid)");
  try {
    c.type = controller_type_from_string(j["controller"].get<std::string>());
  } catch (const std::invalid_argument& e) {
    fail(source, e.what());
  }
  if (!j.contains("gains")) fail(source, "key \"gains\" is missing");
  const json& g = j["gains"];
  if (!g.is_object()) fail(source, "key \"gains\" must be an object");
  if (c.type == ControllerType::pid) {
    reject_unknown(g, {"kp", "ki", "kd"}, source, "gains.");
    for (const char* key : {"kp", "ki", "kd"})
      if (!g.contains(key)) fail(source, std::string("key \"gains.") + key + "\" is missing");
    c.pid.kp = channels(g["kp"], "gains.kp", source);
    c.pid.ki = channels(g["ki"], "gains.ki", source);
    c.pid.kd = channels(g["kd"], "gains.kd", source);
    if (j.contains("integral_limit")) c.pid.integral_limit = number(j["integral_limit"], "integral_limit", source);
  } else {
    const std::string second = c.type == ControllerType::smc ? "c" : "lambda";
    reject_unknown(g, {"k", second}, source, "gains.");
    for (const std::string& key : {std::string("k"), second})
      if (!g.contains(key)) fail(source, "key \"gains." + key + "\" is missing");
    c.sliding.k = channels(g["k"], "gains.k", source);
    c.sliding.lambda = channels(g[second], "gains." + second, source);
    if (j.contains("gamma")) {
      const json& gm = j["gamma"];
      if (c.type != ControllerType::ntsmc) fail(source, "key \"gamma\" belongs to ntsmc only");
      if (!gm.is_object()) fail(source, "key \"gamma\" must be an object {\"p\": odd, \"q\": odd}");
      reject_unknown(gm, {"p", "q"}, source, "gamma.");
      for (const char* key : {"p", "q"})
        if (!gm.contains(key) || !gm[key].is_number_integer())
          fail(source, std::string("key \"gamma.") + key + "\" must be an integer");
      c.sliding.p = gm["p"].get<int>();
      c.sliding.q = gm["q"].get<int>();
    }
    if (j.contains("boundary_layer")) c.sliding.boundary_layer = number(j["boundary_layer"], "boundary_layer", source);
  }
  if (j.contains("attitude_reference")) {
    const json& f = j["attitude_reference"];
    if (!f.is_object()) fail(source, "key \"attitude_reference\" must be an object");
    reject_unknown(f, {"mode", "natural_frequency", "damping"}, source, "attitude_reference.");
    if (f.contains("mode")) {
      const std::string m = f["mode"].is_string() ? f["mode"].get<std::string>() : f["mode"].dump();
      if (m == "filter") c.attitude_reference.mode = ReferenceDerivatives::filter;
      else if (m == "finite_difference") c.attitude_reference.mode = ReferenceDerivatives::finite_difference;
      else if (m == "zero") c.attitude_reference.mode = ReferenceDerivatives::zero;
      else fail(source, "key \"attitude_reference.mode\" must be filter, finite_difference or zero, got " + m);
    }
    if (f.contains("natural_frequency"))
      c.attitude_reference.natural_frequency = number(f["natural_frequency"], "attitude_reference.natural_frequency", source);
    if (f.contains("damping")) c.attitude_reference.damping = number(f["damping"], "attitude_reference.damping", source);
  }
  if (j.contains("max_tilt")) c.max_tilt = number(j["max_tilt"], "max_tilt", source);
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
