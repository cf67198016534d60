#include "sunfleet/launcher/launcher.hpp"

#include <csignal>
#include <cmath>
#include <stdexcept>

#include <sunfleet/bounded_json/message.hpp>

#include "sunfleet/fleet/contract.hpp"
#include "sunfleet/log/log.hpp"
#include "sunfleet/planner/fleet.hpp"

namespace sunfleet::launcher {

using bounded_json::num;

Fleet::Fleet(const FleetSpec& spec, const field::Field& field) {
  if (spec.drones == 0) throw std::invalid_argument("fleet: at least one drone is needed");
  if (!(spec.speed > 0.0) || !std::isfinite(spec.speed)) {
    throw std::invalid_argument("fleet: speed must be positive, got " + num(spec.speed));
  }
  if (spec.first_index == 0) throw std::invalid_argument("fleet: first_index counts from 1");
  const std::size_t before = spec.first_index - 1;
  // The last id is the longest: refused up front, before any vehicle starts.
  if (const std::string problem = fleet::vehicle_id_problem(spec.id_prefix + std::to_string(before + spec.drones));
      !problem.empty()) {
    throw std::invalid_argument("fleet: " + problem);
  }
  const std::vector<Eigen::Vector2d> homes = planner::spread_homes(field, before + spec.drones, spec.home_spacing_m);
  const std::filesystem::path program =
      spec.program.empty() ? process::sibling_program("sunfleet-vehicle") : spec.program;
  if (!spec.log_dir.empty()) std::filesystem::create_directories(spec.log_dir);
  const auto log = sunfleet::log::get("launcher");
  for (std::size_t i = 0; i < spec.drones; ++i) {
    Vehicle v{.id = spec.id_prefix + std::to_string(spec.first_index + i), .home = homes[before + i], .log_file = {}};
    if (!spec.log_dir.empty()) v.log_file = spec.log_dir / (v.id + ".log");
    std::vector<std::string> args{"--id",     v.id,
                                  "--domain", std::to_string(spec.domain),
                                  "--speed",  num(spec.speed),
                                  "--home",   num(v.home.x()) + "," + num(v.home.y())};
    if (!spec.field_file.empty()) {
      args.push_back("--field");
      args.push_back(spec.field_file.string());
    }
    if (!spec.secure.empty()) {
      args.push_back("--secure");
      args.push_back(spec.secure.string());
    }
    args.insert(args.end(), spec.extra_args.begin(), spec.extra_args.end());
    children_.emplace_back(
        process::Child(program, {.args = std::move(args), .env = {}, .log_file = v.log_file}));
    log->info("{}: started (pid {}) at home ({}, {}) on domain {}", v.id, children_.back()->pid(), v.home.x(),
              v.home.y(), spec.domain);
    vehicles_.push_back(std::move(v));
  }
}

Fleet::~Fleet() { stop(std::chrono::seconds(2)); }

std::vector<Exit> Fleet::poll() {
  std::vector<Exit> out;
  for (std::size_t i = 0; i < children_.size(); ++i) {
    auto& child = children_[i];
    if (!child || child->running()) continue;
    const auto status = child->wait_for(std::chrono::milliseconds(0));
    out.push_back({.id = vehicles_[i].id, .status = status.value_or(process::ExitStatus{})});
    child.reset();
  }
  return out;
}

std::size_t Fleet::running() {
  std::size_t n = 0;
  for (auto& child : children_) n += child && child->running() ? 1 : 0;
  return n;
}

std::vector<Exit> Fleet::stop(std::chrono::milliseconds grace) {
  std::vector<Exit> out = poll();
  for (auto& child : children_) {
    if (child && child->running()) ::kill(child->pid(), SIGTERM);
  }
  for (std::size_t i = 0; i < children_.size(); ++i) {
    if (!children_[i]) continue;
    out.push_back({.id = vehicles_[i].id, .status = children_[i]->terminate(grace)});
    children_[i].reset();
  }
  return out;
}

void Fleet::request_stop(const std::string& id) {
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    if (vehicles_[i].id == id && children_[i]) {
      ::kill(children_[i]->pid(), SIGTERM);
      return;
    }
  }
  throw std::invalid_argument("fleet: no running vehicle " + id);
}

void Fleet::kill(const std::string& id) {
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    if (vehicles_[i].id == id && children_[i]) {
      children_[i]->kill();
      return;
    }
  }
  throw std::invalid_argument("fleet: no running vehicle " + id);
}

}  // namespace sunfleet::launcher
