#include "sunfleet/station/plan.hpp"

#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include <sunfleet/bounded_json/parse.hpp>

namespace sunfleet::station {
namespace {

using nlohmann::json;

/// Errors of one object of the file, prefixed with where it is.
class Where {
 public:
  explicit Where(std::string prefix) : prefix_(std::move(prefix)) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw std::invalid_argument(prefix_ + ": " + what);
  }

  void only_keys(const json& object, const std::set<std::string>& allowed) const {
    for (const auto& [key, value] : object.items()) {
      if (!allowed.contains(key)) fail("unknown key '" + key + "'");
    }
  }

  /// JSON has no NaN or infinity and the parser rejects overflowing numbers, so every number
  /// read here is finite.
  double number(const json& value, const std::string& key) const {
    if (!value.is_number()) fail("'" + key + "' must be a number, got " + value.dump());
    return value.get<double>();
  }

 private:
  std::string prefix_;
};

Waypoint parse_waypoint(const json& j, const Where& where) {
  if (!j.is_object()) where.fail("must be an object, got " + j.dump());
  where.only_keys(j, {"position", "yaw", "speed", "capture", "hold"});
  Waypoint w;
  if (!j.contains("position")) where.fail("missing 'position' [x, y, z] in metres");
  const json& p = j.at("position");
  if (!p.is_array() || p.size() != 3) where.fail("'position' must be [x, y, z], got " + p.dump());
  for (int i = 0; i < 3; ++i)
    w.position_m(i) = where.number(p.at(static_cast<std::size_t>(i)), "position");
  if (j.contains("yaw")) w.yaw_rad = where.number(j.at("yaw"), "yaw");
  if (j.contains("speed")) w.speed_mps = where.number(j.at("speed"), "speed");
  if (w.speed_mps <= 0.0)
    where.fail("'speed' must be positive, got " + std::to_string(w.speed_mps));
  if (j.contains("capture")) {
    if (!j.at("capture").is_boolean())
      where.fail("'capture' must be true or false, got " + j.at("capture").dump());
    w.capture = j.at("capture").get<bool>();
  }
  if (j.contains("hold")) w.hold_s = where.number(j.at("hold"), "hold");
  if (w.hold_s < 0.0) where.fail("'hold' must not be negative, got " + std::to_string(w.hold_s));
  return w;
}

}  // namespace

Plan parse_plan(std::string_view text, const std::string& source) {
  const Where file(source);
  const json j = bounded_json::parse(text, source);
  if (!j.is_object()) file.fail("must be a JSON object with 'plan_id' and 'waypoints'");
  file.only_keys(j, {"plan_id", "capture_spacing", "waypoints"});
  if (!j.contains("plan_id") || !j.at("plan_id").is_string() ||
      j.at("plan_id").get<std::string>().empty()) {
    file.fail("'plan_id' must be a non-empty string");
  }
  if (!j.contains("waypoints") || !j.at("waypoints").is_array() || j.at("waypoints").empty()) {
    file.fail("'waypoints' must be a non-empty array");
  }
  Plan plan{.plan_id = j.at("plan_id").get<std::string>(), .waypoints = {}};
  if (j.contains("capture_spacing")) {
    plan.capture_spacing_m = file.number(j.at("capture_spacing"), "capture_spacing");
    if (plan.capture_spacing_m < 0.0) {
      file.fail("'capture_spacing' must not be negative, got " + std::to_string(plan.capture_spacing_m));
    }
  }
  const json& waypoints = j.at("waypoints");
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    plan.waypoints.push_back(
        parse_waypoint(waypoints[i], Where(source + ": waypoint " + std::to_string(i))));
  }
  return plan;
}

Plan load_plan(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument(file.string() + ": cannot read the waypoint file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_plan(text.str(), file.string());
}

}  // namespace sunfleet::station
