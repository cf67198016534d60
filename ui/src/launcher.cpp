#include "sunfleet/gui/launcher.hpp"

#include <sstream>
#include <stdexcept>

#include <sunfleet/field/polygon.hpp>

namespace sunfleet::gui {
namespace {

std::string number(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

}  // namespace

std::vector<Eigen::Vector2d> fleet_homes(const field::Field& field, int count, double spacing,
                                         const Eigen::Vector2d& first) {
  std::vector<Eigen::Vector2d> homes;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector2d h = first + Eigen::Vector2d(spacing * i, 0.0);
    const std::string where = "drone " + std::to_string(i + 1) + "'s home (" + number(h.x()) + ", " +
                              number(h.y()) + ")";
    if (!field.geofence.empty() && !field::contains(field.geofence, h)) {
      throw std::invalid_argument(where + " lies outside the geofence of field '" + field.name +
                                  "': use fewer drones or a smaller spacing");
    }
    for (std::size_t z = 0; z < field.no_fly_zones.size(); ++z) {
      if (field::contains(field.no_fly_zones[z], h)) {
        throw std::invalid_argument(where + " lies in no-fly zone " + std::to_string(z + 1));
      }
    }
    homes.push_back(h);
  }
  return homes;
}

VehicleLauncher::VehicleLauncher(std::filesystem::path log_dir, std::filesystem::path program)
    : log_dir_(std::move(log_dir)),
      program_(program.empty() ? process::sibling_program("sunfleet-vehicle") : std::move(program)) {
  std::filesystem::create_directories(log_dir_);
}

void VehicleLauncher::start(const LaunchSpec& spec) {
  if (const auto it = children_.find(spec.id); it != children_.end()) {
    if (it->second.child.running()) throw std::invalid_argument("vehicle " + spec.id + " is already running");
    children_.erase(it);
  }
  std::vector<std::string> args{"--id",   spec.id,           "--domain", std::to_string(spec.domain),
                                "--speed", number(spec.speed), "--home", number(spec.home.x()) + "," + number(spec.home.y())};
  if (!spec.field.empty()) args.insert(args.end(), {"--field", spec.field.string()});
  if (!spec.gains.empty()) args.insert(args.end(), {"--gains", spec.gains.string()});
  const auto log = log_dir_ / (spec.id + ".log");
  children_.emplace(spec.id, Entry{process::Child(program_, {.args = args, .env = {}, .log_file = log}), log, {}});
}

void VehicleLauncher::stop(const std::string& id) {
  const auto it = children_.find(id);
  if (it == children_.end() || it->second.ended) return;
  it->second.ended = it->second.child.terminate();
}

void VehicleLauncher::stop_all() {
  for (auto& [id, entry] : children_) {
    if (!entry.ended) entry.ended = entry.child.terminate();
  }
}

std::vector<LaunchedVehicle> VehicleLauncher::vehicles() {
  std::vector<LaunchedVehicle> out;
  for (auto& [id, entry] : children_) {
    if (!entry.ended && !entry.child.running()) entry.ended = entry.child.wait_for(std::chrono::milliseconds(0));
    out.push_back({.id = id,
                   .pid = entry.child.pid(),
                   .running = !entry.ended,
                   .ended = entry.ended ? entry.ended->describe() : std::string(),
                   .log_file = entry.log_file});
  }
  return out;
}

std::string VehicleLauncher::next_id() const {
  for (int n = 1;; ++n) {
    std::string id = "sim" + std::to_string(n);
    if (!children_.contains(id)) return id;
  }
}

}  // namespace sunfleet::gui
