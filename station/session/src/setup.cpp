#include "sunfleet/session/setup.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include <sunfleet/camera/spec.hpp>

namespace sunfleet::session {

namespace fs = std::filesystem;
using nlohmann::json;

json Setup::to_json() const {
  json d = json::array();
  for (const auto& s : drones) d.push_back({{"id", s.id}, {"home", {s.home.x(), s.home.y()}}});
  json j{{"field", fs::absolute(field).string()},
         {"camera", fs::absolute(camera).string()},
         {"gsd_m", gsd_m},
         {"forward_overlap", forward_overlap},
         {"side_overlap", side_overlap},
         {"line_speed_mps", line_speed_mps},
         {"battery_capacity_wh", battery_capacity_wh},
         {"turnaround_s", turnaround_s},
         {"drones", d}};
  if (height_m) j["height_m"] = *height_m;
  return j;
}

Setup Setup::read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file.string() + ": cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  try {
    const json j = json::parse(text.str());
    Setup s{.field = j.at("field").get<std::string>(),
            .camera = j.at("camera").get<std::string>(),
            .gsd_m = j.at("gsd_m").get<double>(),
            .height_m = j.contains("height_m") ? std::optional(j.at("height_m").get<double>()) : std::nullopt,
            .forward_overlap = j.at("forward_overlap").get<double>(),
            .side_overlap = j.at("side_overlap").get<double>(),
            .line_speed_mps = j.at("line_speed_mps").get<double>(),
            // Setups written before these existed flew the defaults.
            .battery_capacity_wh = j.value("battery_capacity_wh", planner::VehicleModel{}.capacity_wh),
            .turnaround_s = j.value("turnaround_s", planner::VehicleModel{}.turnaround_s),
            .drones = {}};
    for (const json& d : j.at("drones")) {
      s.drones.push_back({.id = d.at("id").get<std::string>(),
                          .home = {d.at("home").at(0).get<double>(), d.at("home").at(1).get<double>()}});
    }
    return s;
  } catch (const json::exception& e) {
    throw std::invalid_argument(file.string() + ": not a mission setup (" + e.what() + ")");
  }
}

planner::SweepRequest sweep_request(const Setup& setup) {
  const camera::CameraSpec camera = camera::load_camera_spec(setup.camera);
  planner::SweepRequest r;
  r.camera = camera.intrinsics;
  r.mount = camera.mount;
  r.gsd_m_per_px = setup.gsd_m;
  r.height_m = setup.height_m;
  r.forward_overlap = setup.forward_overlap;
  r.side_overlap = setup.side_overlap;
  r.speed_mps = setup.line_speed_mps;
  return r;
}

planner::VehicleModel vehicle_model(const Setup& setup) {
  planner::VehicleModel model;
  model.capacity_wh = setup.battery_capacity_wh;
  model.turnaround_s = setup.turnaround_s;
  return model;
}

planner::FleetPlan plan(const field::Field& field, const Setup& setup, std::span<const planner::DroneSpec> drones) {
  return planner::plan_fleet(field, sweep_request(setup), drones, vehicle_model(setup));
}

}  // namespace sunfleet::session
