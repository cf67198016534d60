#include "sunfleet/flight/params.hpp"

#include <array>
#include <cerrno>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>

#include <sunfleet/bounded_json/keys.hpp>
#include <sunfleet/bounded_json/parse.hpp>

namespace sunfleet::flight {

namespace {

using nlohmann::json;
using bounded_json::num;
using bounded_json::Range;

struct ScalarKey {
  const char* name;
  double Params::*member;
  bool positive;  ///< else non-negative
};

struct VectorKey {
  const char* name;
  Eigen::Vector3d Params::*member;
  bool positive;
};

// The file format, in one place: reading, writing and the unknown-key check all use it.
constexpr std::array<ScalarKey, 7> kScalarKeys{{
    {"mass", &Params::mass, true},
    {"rotor_inertia", &Params::rotor_inertia, false},
    {"arm_length", &Params::arm_length, true},
    {"thrust_factor", &Params::thrust_factor, true},
    {"drag_factor", &Params::drag_factor, true},
    {"gravity", &Params::gravity, true},
    {"rotor_speed_max", &Params::rotor_speed_max, true},
}};

constexpr std::array<VectorKey, 3> kVectorKeys{{
    {"inertia", &Params::inertia, true},
    {"translational_friction", &Params::translational_friction, false},
    {"rotational_drag", &Params::rotational_drag, false},
}};

Range bound(bool positive) { return positive ? Range::positive() : Range::non_negative(); }

std::vector<std::string_view> known_keys() {
  std::vector<std::string_view> keys;
  for (const auto& k : kScalarKeys) keys.emplace_back(k.name);
  for (const auto& k : kVectorKeys) keys.emplace_back(k.name);
  return keys;
}

void check_hover(const Params& p, const bounded_json::Keys& file) {
  const double max_thrust = 4.0 * p.thrust_factor * p.rotor_speed_max * p.rotor_speed_max;
  const double weight = p.mass * p.gravity;
  if (!(max_thrust > weight)) {
    file.fail("", "describes a vehicle that cannot hover: the maximum thrust 4·thrust_factor·rotor_speed_max² = " +
                      num(max_thrust) + " N must exceed the weight mass·gravity = " + num(weight) + " N");
  }
}

}  // namespace

Params params_from_json(const json& j, const std::string& source) {
  const bounded_json::Keys file(j, source, "", "the parameter file", known_keys());
  Params p;
  for (const auto& key : kScalarKeys) p.*key.member = file.number(key.name, p.*key.member, bound(key.positive));
  for (const auto& key : kVectorKeys) {
    Eigen::Vector3d& v = p.*key.member;
    const std::vector<double> read = file.numbers(key.name, {v.x(), v.y(), v.z()}, bound(key.positive));
    v = {read[0], read[1], read[2]};
  }
  check_hover(p, file);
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
  for (const auto& key : kScalarKeys) j[key.name] = p.*key.member;
  for (const auto& key : kVectorKeys) {
    const Eigen::Vector3d& v = p.*key.member;
    j[key.name] = {v.x(), v.y(), v.z()};
  }
  return j;
}

Params apply(const Params& nominal, const Mismatch& mismatch) {
  bounded_json::check("mismatch", "mass_scale", mismatch.mass_scale, Range::positive());
  bounded_json::check("mismatch", "inertia_scale", mismatch.inertia_scale, Range::positive());
  Params p = nominal;
  p.mass *= mismatch.mass_scale;
  p.inertia *= mismatch.inertia_scale;
  return p;
}

}  // namespace sunfleet::flight
