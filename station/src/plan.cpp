#include "sunfleet/station/plan.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include <sunfleet/bounded_json/keys.hpp>
#include <sunfleet/bounded_json/parse.hpp>

namespace sunfleet::station {
namespace {

using bounded_json::Keys;
using bounded_json::Range;

Waypoint parse_waypoint(const Keys& file, std::size_t i) {
  const Keys w = file.element("waypoints", i, {"position", "yaw", "speed", "capture", "hold"});
  w.require({"position"});
  Waypoint out;
  const std::vector<double> p = w.numbers("position", {0.0, 0.0, 0.0}, Range::any());
  out.position_m = {p[0], p[1], p[2]};
  out.yaw_rad = w.number("yaw", out.yaw_rad, Range::any());
  out.speed_mps = w.number("speed", out.speed_mps, Range::positive());
  out.capture = w.boolean("capture", out.capture);
  out.hold_s = w.number("hold", out.hold_s, Range::non_negative());
  return out;
}

}  // namespace

Plan parse_plan(std::string_view text, const std::string& source) {
  const nlohmann::json j = bounded_json::parse(text, source);
  const Keys file(j, source, "", "the waypoint file", {"plan_id", "capture_spacing", "waypoints"});
  file.require({"plan_id", "waypoints"});
  Plan plan{.plan_id = file.text("plan_id", ""), .waypoints = {}};
  if (plan.plan_id.empty()) file.fail("plan_id", "must be a non-empty string");
  plan.capture_spacing_m = file.number("capture_spacing", plan.capture_spacing_m, Range::non_negative());
  const nlohmann::json& waypoints = file.array("waypoints");
  if (waypoints.empty()) file.fail("waypoints", "must be a non-empty array");
  for (std::size_t i = 0; i < waypoints.size(); ++i) plan.waypoints.push_back(parse_waypoint(file, i));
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
