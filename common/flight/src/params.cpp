#include "sunfleet/flight/params.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include <nlohmann/json.hpp>

#include <sunfleet/bounded_json/parse.hpp>

namespace sunfleet::flight {

namespace {

using nlohmann::json;

enum class Bound { positive, non_negative };

struct ScalarKey {
  std::string_view name;
  double Params::*member;
  Bound bound;
};

struct VectorKey {
  std::string_view name;
  Eigen::Vector3d Params::*member;
  Bound bound;
};

// The file format, in one place: reading, writing and the unknown-key check all use it.
constexpr std::array<ScalarKey, 7> kScalarKeys{{
    {"mass", &Params::mass, Bound::positive},
    {"rotor_inertia", &Params::rotor_inertia, Bound::non_negative},
    {"arm_length", &Params::arm_length, Bound::positive},
    {"thrust_factor", &Params::thrust_factor, Bound::positive},
    {"drag_factor", &Params::drag_factor, Bound::positive},
    {"gravity", &Params::gravity, Bound::positive},
    {"rotor_speed_max", &Params::rotor_speed_max, Bound::positive},
}};

constexpr std::array<VectorKey, 3> kVectorKeys{{
    {"inertia", &Params::inertia, Bound::positive},
    {"translational_friction", &Params::translational_friction, Bound::non_negative},
    {"rotational_drag", &Params::rotational_drag, Bound::non_negative},
}};

std::string str(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

bool within(const json& v, Bound bound) {
  if (!v.is_number()) return false;
  const double x = v.get<double>();
  return std::isfinite(x) && (bound == Bound::positive ? x > 0.0 : x >= 0.0);
}

std::string_view describe(Bound bound) {
  return bound == Bound::positive ? "positive" : "non-negative";
}

[[noreturn]] void reject(const std::string& source, std::string_view key, const std::string& what) {
  throw std::invalid_argument(source + ": key \"" + std::string(key) + "\" must be " + what);
}

double read_scalar(const json& v, const ScalarKey& key, const std::string& source) {
  if (!within(v, key.bound)) {
    reject(source, key.name,
           "a " + std::string(describe(key.bound)) + " finite number, got " + v.dump());
  }
  return v.get<double>();
}

Eigen::Vector3d read_vector(const json& v, const VectorKey& key, const std::string& source) {
  const bool ok = v.is_array() && v.size() == 3 &&
                  std::all_of(v.begin(), v.end(), [&](const json& e) { return within(e, key.bound); });
  if (!ok) {
    reject(source, key.name,
           "an array of 3 " + std::string(describe(key.bound)) + " finite numbers, got " + v.dump());
  }
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

std::string known_keys() {
  std::string list;
  for (const auto& k : kScalarKeys) list += (list.empty() ? "" : ", ") + std::string(k.name);
  for (const auto& k : kVectorKeys) list += ", " + std::string(k.name);
  return list;
}

void check_known(const json& j, const std::string& source) {
  for (const auto& item : j.items()) {
    const std::string& key = item.key();  // a plain reference: clang 14 lambdas cannot capture bindings
    const auto is_key = [&](const auto& k) { return k.name == key; };
    if (std::none_of(kScalarKeys.begin(), kScalarKeys.end(), is_key) &&
        std::none_of(kVectorKeys.begin(), kVectorKeys.end(), is_key)) {
      throw std::invalid_argument(source + ": unknown key \"" + key + "\" (known keys: " +
                                  known_keys() + ")");
    }
  }
}

void check_hover(const Params& p, const std::string& source) {
  const double max_thrust = 4.0 * p.thrust_factor * p.rotor_speed_max * p.rotor_speed_max;
  const double weight = p.mass * p.gravity;
  if (!(max_thrust > weight)) {
    throw std::invalid_argument(
        source + ": hover is impossible: the maximum thrust 4·thrust_factor·rotor_speed_max² = " +
        str(max_thrust) + " N must exceed the weight mass·gravity = " + str(weight) + " N");
  }
}

}  // namespace

Params params_from_json(const json& j, const std::string& source) {
  if (!j.is_object()) {
    throw std::invalid_argument(source + ": parameters must be a JSON object, got " +
                                std::string(j.type_name()));
  }
  check_known(j, source);
  Params p;
  for (const auto& key : kScalarKeys) {
    if (const auto it = j.find(key.name); it != j.end()) p.*key.member = read_scalar(*it, key, source);
  }
  for (const auto& key : kVectorKeys) {
    if (const auto it = j.find(key.name); it != j.end()) p.*key.member = read_vector(*it, key, source);
  }
  check_hover(p, source);
  return p;
}

Params load_params(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) {
    throw std::runtime_error("cannot open parameter file " + file.string() + ": " +
                             std::error_code(errno, std::generic_category()).message());
  }
  return params_from_json(bounded_json::read_file(file), file.string());
}

json to_json(const Params& p) {
  json j = json::object();
  for (const auto& key : kScalarKeys) j[std::string(key.name)] = p.*key.member;
  for (const auto& key : kVectorKeys) {
    const Eigen::Vector3d& v = p.*key.member;
    j[std::string(key.name)] = {v.x(), v.y(), v.z()};
  }
  return j;
}

Params apply(const Params& nominal, const Mismatch& mismatch) {
  const auto check = [](double scale, std::string_view name) {
    if (!(std::isfinite(scale) && scale > 0.0)) {
      throw std::invalid_argument("mismatch: " + std::string(name) +
                                  " must be a positive finite number, got " + str(scale));
    }
  };
  check(mismatch.mass_scale, "mass_scale");
  check(mismatch.inertia_scale, "inertia_scale");
  Params p = nominal;
  p.mass *= mismatch.mass_scale;
  p.inertia *= mismatch.inertia_scale;
  return p;
}

}  // namespace sunfleet::flight
