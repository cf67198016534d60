// The assignment as the store keeps it (ReportStore::save_plan's JSON).
#include <stdexcept>

#include "sunfleet/mission/mission.hpp"

namespace sunfleet::mission {

namespace {

using nlohmann::json;

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

}  // namespace

json write_assignment(const Assignment& a) {
  json sorties = json::array();
  for (const planner::Sortie& s : a.sorties) {
    json wps = json::array();
    for (const planner::Waypoint& w : s.waypoints) {
      wps.push_back({{"position", vec(w.position)},
                     {"yaw", w.yaw},
                     {"speed", w.speed_mps},
                     {"capture", w.capture},
                     {"line", w.line}});
    }
    sorties.push_back({{"lines", s.lines},
                       {"capture_spacing_m", s.capture_spacing_m},
                       {"start_s", s.start_s},
                       {"duration_s", s.duration_s},
                       {"energy_wh", s.energy_wh},
                       {"distance_m", s.distance_m},
                       {"captures", s.captures},
                       {"panels", s.panels},
                       {"waypoints", std::move(wps)}});
  }
  return {{"plan_id", a.plan_id},
          {"issue", a.issue},
          {"home", json::array({a.home.x(), a.home.y()})},
          {"sorties", std::move(sorties)}};
}

Assignment read_assignment(const report_store::VehiclePlan& record, const planner::Sweep& sweep) {
  const std::string where = "stored plan of " + record.vehicle_id + " in mission " + record.mission_id + ", version " +
                            std::to_string(record.version);
  try {
    const json& j = record.plan;
    Assignment a{.vehicle_id = record.vehicle_id,
                 .version = record.version,
                 .issue = j.at("issue").get<int>(),
                 .plan_id = j.at("plan_id").get<std::string>(),
                 .home = {j.at("home").at(0).get<double>(), j.at("home").at(1).get<double>()},
                 .sorties = {}};
    for (const json& s : j.at("sorties")) {
      planner::Sortie sortie{.lines = s.at("lines").get<std::vector<std::size_t>>(),
                             .waypoints = {},
                             .capture_spacing_m = s.at("capture_spacing_m").get<double>(),
                             .start_s = s.at("start_s").get<double>(),
                             .duration_s = s.at("duration_s").get<double>(),
                             .energy_wh = s.at("energy_wh").get<double>(),
                             .distance_m = s.at("distance_m").get<double>(),
                             .captures = s.at("captures").get<std::size_t>(),
                             .panels = s.at("panels").get<std::size_t>()};
      for (const std::size_t l : sortie.lines) {
        if (l >= sweep.lines.size()) {
          throw std::invalid_argument("line " + std::to_string(l) + " is not in the sweep of " +
                                      std::to_string(sweep.lines.size()) +
                                      " lines (was the mission planned with another field or options?)");
        }
      }
      for (const json& w : s.at("waypoints")) {
        const json& p = w.at("position");
        const long line = w.at("line").get<long>();
        if (line >= static_cast<long>(sweep.lines.size())) {
          throw std::invalid_argument("a waypoint flies line " + std::to_string(line) + ", which is not in the sweep");
        }
        sortie.waypoints.push_back({.position = {p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>()},
                                    .yaw = w.at("yaw").get<double>(),
                                    .speed_mps = w.at("speed").get<double>(),
                                    .capture = w.at("capture").get<bool>(),
                                    .line = line});
      }
      a.sorties.push_back(std::move(sortie));
    }
    if (a.sorties.empty() || a.sorties.front().waypoints.empty()) throw std::invalid_argument("no waypoint to fly");
    return a;
  } catch (const json::exception& e) {
    throw std::invalid_argument(where + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
}

}  // namespace sunfleet::mission
