#include "sunfleet/vehicle/geofence.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "sunfleet/field/polygon.hpp"

namespace sunfleet::vehicle {

namespace {

using nlohmann::json;

/// Distance within which a point counts as on an edge, m: a vehicle flown exactly along the
/// fence must not be refused for rounding.
constexpr double kEdgeTolerance = 1e-3;

std::string str(const Eigen::Vector2d& v) {
  std::ostringstream out;
  out << '[' << v.x() << ", " << v.y() << ']';
  return out.str();
}

[[noreturn]] void reject(const std::string& source, const std::string& key,
                         const std::string& what) {
  throw std::invalid_argument(source + ": key \"" + key + "\" " + what);
}

/// A pair of finite numbers, `shape` ("[x, y]", "[min, max]") as the error shows it.
Eigen::Vector2d read_pair(const json& v, const std::string& source, const std::string& key,
                          const std::string& shape = "[x, y]") {
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number()) {
    reject(source, key, "must be a " + shape + " pair of numbers in metres, got " + v.dump());
  }
  const Eigen::Vector2d p(v[0].get<double>(), v[1].get<double>());
  if (!p.allFinite()) reject(source, key, "must be finite, got " + v.dump());
  return p;
}

}  // namespace

Geofence::Geofence(std::vector<Eigen::Vector2d> vertices, AltitudeLimits altitude)
    : vertices_(std::move(vertices)), altitude_(altitude) {
  if (vertices_.size() < 3) {
    throw std::invalid_argument("geofence needs at least 3 vertices, got " +
                                std::to_string(vertices_.size()));
  }
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    if (!vertices_[i].allFinite()) {
      throw std::invalid_argument("geofence vertex " + std::to_string(i) +
                                  " is not finite: " + str(vertices_[i]));
    }
  }
  if (std::abs(field::signed_area(vertices_)) < 0.5e-9) {
    throw std::invalid_argument("geofence encloses no area (its vertices are collinear)");
  }
  if (!std::isfinite(altitude_.min_m) || !std::isfinite(altitude_.max_m) || altitude_.min_m < 0.0 ||
      altitude_.min_m >= altitude_.max_m) {
    throw std::invalid_argument("altitude limits must be finite with 0 <= min < max, got [" +
                                std::to_string(altitude_.min_m) + ", " +
                                std::to_string(altitude_.max_m) + "] m");
  }
}

bool Geofence::contains(const Eigen::Vector2d& xy) const {
  return vertices_.empty() || field::contains(vertices_, xy, kEdgeTolerance);
}

FieldLimits field_limits_from_json(const json& j, const std::string& source) {
  if (!j.is_object()) throw std::invalid_argument(source + ": a field file must be a JSON object");
  const auto fence = j.find("geofence");
  if (fence == j.end()) reject(source, "geofence", "is missing");
  if (!fence->is_array()) {
    reject(source, "geofence", "must be an array of [x, y] vertices, got " + fence->dump());
  }
  std::vector<Eigen::Vector2d> vertices;
  for (std::size_t i = 0; i < fence->size(); ++i) {
    vertices.push_back(read_pair((*fence)[i], source, "geofence[" + std::to_string(i) + "]"));
  }

  AltitudeLimits altitude;
  // The field format (common/field): {"min": m, "max": m}, either key optional.
  if (const auto limits = j.find("altitude_limits"); limits != j.end()) {
    if (!limits->is_object()) {
      reject(source, "altitude_limits", "must be an object {\"min\": m, \"max\": m}, got " + limits->dump());
    }
    for (const auto& [key, value] : limits->items()) {
      if (key != "min" && key != "max") reject(source, "altitude_limits." + key, "is not a known key (min, max)");
      if (!value.is_number()) reject(source, "altitude_limits." + key, "must be a number, got " + value.dump());
      (key == "min" ? altitude.min_m : altitude.max_m) = value.get<double>();
    }
  }

  FieldLimits field;
  try {
    field.geofence = Geofence(std::move(vertices), altitude);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  if (const auto home = j.find("home"); home != j.end()) {
    field.home = read_pair(*home, source, "home");
    if (!field.geofence.contains(*field.home)) {
      reject(source, "home", str(*field.home) + " is outside the geofence");
    }
  }
  return field;
}

FieldLimits load_field_limits(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument(file.string() + ": cannot open field file");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(file.string() + ": not valid JSON (" + e.what() + ")");
  }
  return field_limits_from_json(j, file.string());
}

}  // namespace sunfleet::vehicle
