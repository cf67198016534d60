#include "spawn_command.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <thread>

#include <sunfleet/dds/participant.hpp>
#include <sunfleet/field/io.hpp>
#include <sunfleet/fleet/contract.hpp>
#include <sunfleet/field/truth.hpp>
#include <fmt/format.h>
#include <sunfleet/launcher/launcher.hpp>
#include <sunfleet/log/log.hpp>
#include <sunfleet/install/paths.hpp>
#include <sunfleet/process/stop_signal.hpp>
#include <sunfleet/cli/cli.hpp>

namespace sunfleet::station_app {

void add_vehicle_options(CLI::App& command, VehicleOptions& v) {
  v.domain = dds_io::domain_from_env_or(0);
  command.add_option("--field", v.field, "field file (default: the shipped default field)")->check(CLI::ExistingFile);
  command.add_option("--speed", v.speed, "sim time per wall time of the spawned drones")->check(sunfleet::cli::positive());
  command
      .add_option("--truth", v.truth,
                  "ground truth the spawned drones' cameras render (default: the shipped one with the default field, "
                  "none otherwise)")
      ->check(CLI::ExistingFile);
  command.add_option("--camera", v.camera, "the drones' camera file (default: the shipped default_camera.json)")
      ->check(CLI::ExistingFile);
  command.add_option("--domain", v.domain, "DDS domain id (default: $SUNFLEET_DOMAIN or 0)")
      ->check(CLI::Range(0, dds_io::max_domain));
  command.add_option("--secure", v.secure, "DDS-Security with this fleet PKI (scripts/fleet-pki), for the spawned drones too")
      ->check(CLI::ExistingDirectory);
  command
      .add_option("--battery-capacity", v.battery_capacity_wh,
                  "usable energy of the drones' full pack, Wh: the planner's sorties (and the spawned drones')")
      ->capture_default_str()
      ->check(sunfleet::cli::positive());
  command
      .add_option("--battery-swap", v.battery_swap_s,
                  "sim seconds a drone stays on its home pad between sorties for a fresh pack (the spawned drones' "
                  "--battery-swap)")
      ->capture_default_str()
      ->check(sunfleet::cli::non_negative());
}

void add_spawn_command(CLI::App& cli, SpawnCommand& s) {
  s.command = cli.add_subcommand(
      "spawn", "start N simulated vehicles (sunfleet-vehicle) and supervise them until interrupted");
  s.command->add_option("--drones", s.drones, "vehicles to start, ids uav1..uavN")->check(CLI::Range(1, sunfleet::fleet::kMaxFleetSize));
  add_vehicle_options(*s.command, s);
  s.command->add_option("--log-dir", s.log_dir, "write each vehicle's output to DIR/<id>.log");
}

std::vector<std::string> vehicle_arguments(const std::filesystem::path& truth, const std::filesystem::path& camera,
                                           double battery_capacity_wh, double battery_swap_s) {
  std::vector<std::string> args;
  if (!truth.empty()) args.insert(args.end(), {"--truth", truth.string()});
  if (!camera.empty()) args.insert(args.end(), {"--camera", camera.string()});
  args.insert(args.end(), {"--battery-capacity", fmt::format("{}", battery_capacity_wh), "--battery-swap",
                           fmt::format("{}", battery_swap_s)});
  return args;
}

int SpawnCommand::run() const {
  const auto log = sunfleet::log::get("spawn");
  const std::filesystem::path field_file =
      field.empty() ? sunfleet::install::share_file("default_field.json") : std::filesystem::path(field);
  const field::Field f = field::load_field(field_file);
  process::catch_stop_signals();
  launcher::FleetSpec spec;
  spec.drones = static_cast<std::size_t>(drones);
  spec.domain = domain;
  spec.secure = secure;
  spec.field_file = field_file;
  spec.speed = speed;
  spec.log_dir = log_dir;
  const std::filesystem::path truth_file =
      !truth.empty() ? std::filesystem::path(truth)
                     : field.empty() ? sunfleet::install::share_file("default_truth.json") : std::filesystem::path();
  if (truth_file.empty()) {
    log->warn("no --truth: the drones' cameras render a field without anomalies");
  } else {
    field::load_truth(truth_file, f);  // a bad truth is named here, not in every vehicle's log
  }
  spec.extra_args = vehicle_arguments(truth_file, camera, battery_capacity_wh, battery_swap_s);
  launcher::Fleet fleet(spec, f);
  for (const launcher::Vehicle& v : fleet.vehicles()) {
    std::cout << v.id << " home " << v.home.x() << "," << v.home.y() << " domain " << domain << std::endl;
  }
  while (!process::stop_requested()) {
    for (const launcher::Exit& e : fleet.poll()) {
      log->warn("{} exited ({}); not restarted", e.id, e.status.describe());
      std::cout << e.id << " exited: " << e.status.describe() << std::endl;
    }
    if (fleet.running() == 0) {
      log->warn("every vehicle has exited");
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  log->info("stopping {} vehicles", fleet.running());
  for (const launcher::Exit& e : fleet.stop()) log->info("{} stopped ({})", e.id, e.status.describe());
  return 0;
}

}  // namespace sunfleet::station_app
