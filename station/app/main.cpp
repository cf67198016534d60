// sunfleet-station: the headless station. Sees the fleet on a DDS domain, hands plans from
// waypoint files to vehicles, commands them and follows their missions, turns their camera
// frames into anomaly reports and scores reports against a ground truth.
#include <chrono>
#include <iostream>
#include <optional>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include <sunfleet/cli/cli.hpp>

#include <sunfleet/dds/participant.hpp>
#include <sunfleet/station/station_node.hpp>

#include "field_command.hpp"
#include "inspect_command.hpp"
#include "mission_command.hpp"
#include "spawn_command.hpp"
#include "output.hpp"
#include "cli.hpp"

namespace {

using namespace sunfleet::station;
using namespace std::chrono_literals;

namespace exit_code = sunfleet::station_app::exit_code;

constexpr const char* output_help =
    "Output: readable lines on stdout, or one JSON object a line with --json; logs on stderr.\n";

/// Commands are volatile and the DDS layer cannot wait for their acknowledgement: a process that
/// wrote one stays this long so that a lost packet is repaired before it exits.
constexpr auto delivery_grace = 1s;

struct Common {
  int domain = 0;
  bool json = false;
  std::string secure;               ///< fleet PKI directory; empty: no DDS-Security
  std::string identity = "station";  ///< the station's identity in it
  std::string profile;               ///< participant profile; empty: the localhost default

  std::optional<sunfleet::dds_io::Security> security() const {
    return sunfleet::dds_io::security_from(secure, identity);
  }
};

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

/// Waits until `vehicle_id` is online and a second vehicle under its id would be seen
/// (StationNode::settle_identities), or `deadline` passes, showing its events when `out` is given.
bool wait_for_vehicle(StationNode& node, const std::string& vehicle_id, TimePoint deadline,
                      const app::Output* out) {
  for (;;) {
    for (const FleetEvent& e : node.fleet().wait_events(100ms)) {
      if (out && e.vehicle_id == vehicle_id) out->event(e);
    }
    const auto v = node.fleet().find(vehicle_id);
    if (v && v->link == Link::online) {
      node.settle_identities(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()));
      return true;
    }
    if (Clock::now() >= deadline) return false;
  }
}

/// The result line of a vehicle id two live vehicles share.
int duplicate(const app::Output& out, const std::string& vehicle_id) {
  out.result("duplicate id", DuplicateVehicle(vehicle_id).what(), exit_code::duplicate);
  return exit_code::duplicate;
}

int status(const Common& common, double wait_s) {
  const app::Output out(common.json);
  StationNode node({.domain = common.domain, .profile = common.profile, .security = common.security()});
  std::this_thread::sleep_for(seconds(wait_s));
  const auto fleet = node.fleet().snapshot();
  const TimePoint now = Clock::now();
  for (const VehicleStatus& v : fleet) out.vehicle(v, now);
  if (const RefusedSamples refused = node.refused(); refused.count > 0) {
    std::cerr << "sunfleet-station status: " << refused.count << " telemetry sample(s) refused, the last of '"
              << refused.last_vehicle << "': " << refused.last_reason << "\n";
  }
  if (fleet.empty()) {
    out.result("no vehicle", "none seen on domain " + std::to_string(common.domain),
               exit_code::not_seen);
    return exit_code::not_seen;
  }
  for (const VehicleStatus& v : fleet) {
    if (v.duplicate) return duplicate(out, v.telemetry.vehicle_id);
  }
  return exit_code::ok;
}

struct FlyOptions {
  std::string plan_file;
  std::string vehicle;
  bool takeoff = false;
  /// Commanded once the plan is flown (the vehicle holds at its last waypoint otherwise).
  std::string then;
  bool wait_landed = false;
  double timeout_s = 600.0;
  double ack_timeout_s = 2.0;
  int attempts = 3;
};

int fly(const Common& common, const FlyOptions& o) {
  const app::Output out(common.json);
  const Plan plan = load_plan(o.plan_file);

  const TimePoint deadline = Clock::now() + seconds(o.timeout_s);
  StationNode node(
      {.domain = common.domain,
       .profile = common.profile,
       .dispatch = {.ack_timeout = std::chrono::duration_cast<std::chrono::milliseconds>(
                        seconds(o.ack_timeout_s)),
                    .attempts = o.attempts},
       .security = common.security()});
  if (!wait_for_vehicle(node, o.vehicle, deadline, &out)) {
    out.result("not seen", o.vehicle + " not seen on domain " + std::to_string(common.domain),
               exit_code::not_seen);
    return exit_code::not_seen;
  }
  if (node.fleet().find(o.vehicle)->duplicate) return duplicate(out, o.vehicle);
  const DispatchResult answer = node.dispatch(o.vehicle, plan);
  out.dispatch(answer);
  if (answer.outcome == DispatchOutcome::rejected) {
    out.result("rejected", answer.reason, exit_code::rejected);
    return exit_code::rejected;
  }
  if (answer.outcome == DispatchOutcome::timed_out) {
    out.result("no answer", o.vehicle + " did not answer plan " + plan.plan_id,
               exit_code::no_answer);
    return exit_code::no_answer;
  }
  if (o.takeoff) out.command(node.command(o.vehicle, CommandKind::takeoff));

  bool plan_done = false;
  for (;;) {
    for (const FleetEvent& e : node.fleet().wait_events(100ms)) {
      if (e.vehicle_id == o.vehicle) out.event(e);
    }
    const auto v = node.fleet().find(o.vehicle);
    if (v && v->duplicate) return duplicate(out, o.vehicle);
    if (!v || v->link == Link::lost) {
      out.result("lost", v ? v->link_reason : o.vehicle + " vanished", exit_code::lost);
      return exit_code::lost;
    }
    if (!plan_done && v->progress.plan_id == plan.plan_id && v->progress.complete) {
      plan_done = true;
      if (!o.then.empty()) out.command(node.command(o.vehicle, parse_command_kind(o.then)));
    }
    if (plan_done && (!o.wait_landed || v->telemetry.state == FlightState::landed)) {
      out.result("done", "plan " + plan.plan_id + (o.wait_landed ? " flown, landed" : " flown"),
                 exit_code::ok);
      if (!o.then.empty() && !o.wait_landed) std::this_thread::sleep_for(delivery_grace);
      return exit_code::ok;
    }
    if (Clock::now() >= deadline) {
      out.result("timed out",
                 "plan " + plan.plan_id + (plan_done ? " flown, not landed" : " not finished"),
                 exit_code::timed_out);
      return exit_code::timed_out;
    }
  }
}

struct CommandOptions {
  std::string kind;
  std::string vehicle;
  bool all = false;
  std::optional<double> wait_s;
};

int command(const Common& common, const CommandOptions& o) {
  const app::Output out(common.json);
  const CommandKind kind = parse_command_kind(o.kind);
  StationNode node({.domain = common.domain, .profile = common.profile, .security = common.security()});
  std::vector<Command> sent;
  if (o.all) {
    std::this_thread::sleep_for(seconds(o.wait_s.value_or(2.0)));
    node.wait_for_endpoints(2s);
    sent = node.command_all(kind);
  } else if (wait_for_vehicle(node, o.vehicle, Clock::now() + seconds(o.wait_s.value_or(5.0)),
                              nullptr)) {
    if (node.fleet().find(o.vehicle)->duplicate) return duplicate(out, o.vehicle);
    node.wait_for_endpoints(2s);
    sent.push_back(node.command(o.vehicle, kind));
  }
  if (sent.empty()) {
    out.result("not seen",
               (o.all ? std::string("no vehicle seen") : o.vehicle + " not seen") + " on domain " +
                   std::to_string(common.domain),
               exit_code::not_seen);
    return exit_code::not_seen;
  }
  for (const Command& c : sent) out.command(c);
  std::this_thread::sleep_for(delivery_grace);
  return exit_code::ok;
}

int run(int argc, char** argv) {
  CLI::App cli{"sunfleet-station: the headless ground station of a sunfleet fleet"};
  cli.footer(sunfleet::cli::exit_codes_help() + output_help);
  cli.require_subcommand(1);
  Common common;
  common.domain = sunfleet::dds_io::domain_from_env_or(0);
  const auto add_common = [&](CLI::App* sub) {
    sub->add_option("--domain", common.domain, "DDS domain id (default: $SUNFLEET_DOMAIN or 0)")
        ->check(sunfleet::cli::between(0, sunfleet::dds_io::max_domain));
    sub->add_flag("--json", common.json, "one JSON object a line instead of readable lines");
    sub->add_option("--secure", common.secure,
                    "DDS-Security with this fleet PKI (scripts/fleet-pki)")
        ->check(CLI::ExistingDirectory);
    sub->add_option("--identity", common.identity,
                    "the station's identity in the --secure PKI (default: station)");
    sub->add_option("--profile", common.profile,
                    "participant profile of the QoS file (sunfleet_lan, sunfleet_discovery_client, ...)");
  };

  double status_wait_s = 2.0;
  auto* status_cmd = cli.add_subcommand(
      "status", "list the vehicles seen (id, state, battery, position, last seen)");
  add_common(status_cmd);
  status_cmd->add_option("--wait", status_wait_s, "seconds to listen before listing")
      ->check(sunfleet::cli::non_negative());

  FlyOptions fly_options;
  auto* fly_cmd =
      cli.add_subcommand("fly", "send a waypoint file to a vehicle and follow the mission");
  add_common(fly_cmd);
  fly_cmd->add_option("--plan", fly_options.plan_file, "waypoint file (JSON)")
      ->required()
      ->check(CLI::ExistingFile);
  fly_cmd->add_option("--vehicle", fly_options.vehicle, "vehicle id")->required()->check(sunfleet::cli::vehicle_id());
  fly_cmd->add_flag("--takeoff", fly_options.takeoff, "command takeoff once the plan is accepted");
  fly_cmd
      ->add_option("--then", fly_options.then,
                   "command once the plan is flown: land or return_home")
      ->check(CLI::IsMember({"land", "return_home", "return-home"}));
  fly_cmd->add_flag("--wait-landed", fly_options.wait_landed,
                    "after the plan, wait until the vehicle has landed");
  fly_cmd->add_option("--timeout", fly_options.timeout_s, "seconds for the whole mission")
      ->check(sunfleet::cli::positive());
  fly_cmd
      ->add_option("--ack-timeout", fly_options.ack_timeout_s,
                   "seconds to wait for the plan's answer")
      ->check(sunfleet::cli::positive());
  fly_cmd->add_option("--attempts", fly_options.attempts, "writes of the plan before giving up")
      ->check(CLI::Range(1, 100));

  CommandOptions command_options;
  auto* command_cmd = cli.add_subcommand("command", "command one vehicle or all");
  add_common(command_cmd);
  command_cmd
      ->add_option("kind", command_options.kind,
                   "takeoff, land, return_home, pause, resume or abort")
      ->required();
  auto* vehicle_opt =
      command_cmd->add_option("--vehicle", command_options.vehicle, "vehicle id")->check(sunfleet::cli::vehicle_id());
  auto* all_opt = command_cmd->add_flag("--all", command_options.all, "every vehicle seen");
  vehicle_opt->excludes(all_opt);
  command_cmd
      ->add_option("--wait", command_options.wait_s,
                   "seconds to look for the vehicle (default 5), or to listen for all (default 2)")
      ->check(sunfleet::cli::non_negative());

  sunfleet::station_app::FieldCommands field_commands;
  sunfleet::station_app::add_field_commands(cli, field_commands);
  sunfleet::station_app::InspectCommands inspect_commands;
  sunfleet::station_app::add_inspect_commands(cli, inspect_commands, add_common);
  sunfleet::station_app::SpawnCommand spawn_command;
  sunfleet::station_app::add_spawn_command(cli, spawn_command);
  sunfleet::station_app::MissionCommand mission_command;
  sunfleet::station_app::add_mission_command(cli, mission_command);

  if (const auto done = sunfleet::cli::parse(cli, argc, argv)) return *done;
  if (command_cmd->parsed() && command_options.vehicle.empty() && !command_options.all) {
    std::cerr << "sunfleet-station command: give --vehicle ID or --all\n";
    return exit_code::usage;
  }
  if (field_commands.group->parsed()) return field_commands.run();
  if (spawn_command.command->parsed()) return spawn_command.run();
  if (mission_command.command->parsed()) return mission_command.run();
  if (inspect_commands.inspect->parsed() || inspect_commands.score->parsed()) {
    return inspect_commands.run(common.domain, common.json, common.profile, common.security());
  }
  if (status_cmd->parsed()) return status(common, status_wait_s);
  if (fly_cmd->parsed()) return fly(common, fly_options);
  return command(common, command_options);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const sunfleet::station::DuplicateVehicle& e) {
    std::cerr << "sunfleet-station: " << e.what() << '\n';
    return exit_code::duplicate;
  } catch (const std::invalid_argument& e) {
    std::cerr << "sunfleet-station: " << e.what() << '\n';
    return exit_code::usage;
  } catch (const std::exception& e) {
    std::cerr << "sunfleet-station: " << e.what() << '\n';
    return exit_code::failure;
  }
}
