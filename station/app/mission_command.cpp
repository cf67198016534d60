#include "mission_command.hpp"
#include "spawn_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <sunfleet/dds/participant.hpp>
#include <sunfleet/field/io.hpp>
#include <sunfleet/fleet/contract.hpp>
#include <sunfleet/launcher/launcher.hpp>
#include <sunfleet/log/log.hpp>
#include <sunfleet/log/progress.hpp>
#include <sunfleet/install/paths.hpp>
#include <sunfleet/planner/estimate.hpp>
#include <sunfleet/session/session.hpp>
#include <sunfleet/station/station_node.hpp>
#include <sunfleet/process/stop_signal.hpp>
#include <sunfleet/cli/cli.hpp>
#include "cli.hpp"

namespace sunfleet::station_app {

namespace {

namespace fs = std::filesystem;
namespace rs = report_store;
namespace st = station;
using nlohmann::json;
using namespace std::chrono_literals;

constexpr const char* mission_exit_codes =
    "Exit codes:\n"
    "  0  every panel seen at the required resolution\n"
    "  1  the station could not run (DDS failure)\n"
    "  2  bad arguments or a bad file (field, truth, camera, station database, mission setup)\n"
    "  3  the drones were not all seen within --wait-fleet\n"
    "  7  --timeout passed before the mission ended\n"
    "  8  the mission ended with panels not seen (drones lost, lines given up)\n"
    "  9  interrupted (SIGINT/SIGTERM): every drone was sent home\n"
    " 12  every panel the drones can reach was seen; the others (under or beside a no-fly zone, in no\n"
    "     view from outside it) were listed as unreachable in the estimate, the result and the summary\n";


/// Waits until the vehicles `ids` (or, without ids, any `count`) are online; their statuses by id.
std::optional<std::vector<st::VehicleStatus>> wait_fleet(st::StationNode& node, const std::vector<std::string>& ids,
                                                         std::size_t count, st::TimePoint deadline) {
  for (;;) {
    std::vector<st::VehicleStatus> online;
    for (const st::VehicleStatus& v : node.fleet().snapshot()) {
      const bool wanted = ids.empty() || std::find(ids.begin(), ids.end(), v.telemetry.vehicle_id) != ids.end();
      if (wanted && v.link == st::Link::online) online.push_back(v);
    }
    if (online.size() >= (ids.empty() ? count : ids.size())) {
      online.resize(ids.empty() ? count : ids.size());
      return online;
    }
    if (process::stop_requested() || st::Clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(50ms);
  }
}

json unreachable_json(const std::vector<planner::Unreachable>& unreachable) {
  json out = json::array();
  for (const planner::Unreachable& u : unreachable) {
    out.push_back({{"panel_id", field::to_string(u.panel)}, {"zone", u.zone}, {"reason", planner::reason(u)}});
  }
  return out;
}

double max_stamp(const std::vector<st::VehicleStatus>& fleet) {
  double t = 0.0;
  for (const auto& v : fleet) t = std::max(t, v.telemetry.stamp_s);
  return t;
}

}  // namespace

void add_mission_command(CLI::App& cli, MissionCommand& m) {
  m.command = cli.add_subcommand(
      "mission", "plan the sweep of a field for N drones, fly it with recovery, inspect the frames and write the "
                 "reports, the coverage and the summary page into --out");
  m.command->footer(mission_exit_codes);
  m.command->add_option("--drones", m.drones, "drones flying the mission")->required()->check(CLI::Range(1, sunfleet::fleet::kMaxFleetSize));
  m.command->add_option("--out", m.out, "folder of the station database and the exports")->required();
  m.command->add_flag("--spawn", m.spawn, "start the drones (sunfleet-vehicle uav1..uavN) at spread homes");
  add_vehicle_options(*m.command, m);
  m.command->add_flag("--json", m.json_lines, "JSON lines instead of a progress bar and tables");
  m.command->add_option("--identity", m.identity, "the station's identity in the --secure PKI (default: station)");
  m.command->add_option("--profile", m.profile, "the station's participant profile (sunfleet_lan, sunfleet_discovery_client, ...)");
  m.command->add_option("--gsd", m.gsd_m, "coarsest ground resolution a panel must be seen at, m/px")
      ->capture_default_str()
      ->check(sunfleet::cli::positive());
  m.command->add_option("--overlap", m.forward_overlap, "forward overlap of consecutive frames, 0..1")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.95));
  m.command->add_option("--side-overlap", m.side_overlap, "image width kept as side margin, 0..1")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.9));
  m.command->add_option("--line-speed", m.line_speed_mps, "speed along the sweep lines, m/s")
      ->capture_default_str()
      ->check(sunfleet::cli::positive());
  m.command->add_flag_function("--no-record", [&m](std::int64_t) { m.record = false; },
                      "do not record the domain's topics into DIR/mission.sfrec (recorded by default)");
  m.command->add_option("--mission-id", m.mission_id, "the mission's id in the station database")->capture_default_str();
  m.command->add_flag("--resume", m.resume,
                      "carry on the mission of --out (after a station restart): its stored plans, coverage and "
                      "reports; the drones keep flying their plans");
  m.command->add_option("--timeout", m.timeout_s, "wall seconds for the whole mission")
      ->capture_default_str()
      ->check(sunfleet::cli::positive());
  m.command->add_option("--link-loss", m.link_loss_s,
                        "wall seconds a drone is not heard before it is lost and its lines go to others; late "
                        "telemetry before that only shows it degraded")
      ->capture_default_str()
      ->check(CLI::Range(1.5, 3600.0));
  m.command->add_option("--wait-fleet", m.wait_fleet_s, "wall seconds to wait for the drones to be seen")
      ->capture_default_str()
      ->check(sunfleet::cli::positive());
}

int MissionCommand::run() const {
  const auto log = sunfleet::log::get("mission");
  const fs::path dir = out;
  const fs::path setup_file = dir / "mission.json";
  const session::SessionConfig session_config{.mission_id = mission_id,
                                              .out = dir,
                                              .store = {},
                                              .resume = resume,
                                              .record = record,
                                              .on_reports = [this](const std::vector<rs::Report>& changed) {
                                                if (!json_lines) return;
                                                for (const rs::Report& r : changed) {
                                                  std::cout << json{{"type", "report"},
                                                                    {"report_id", r.id},
                                                                    {"class", field::to_string(r.anomaly_class)},
                                                                    {"panel_id", field::to_string(r.panel)},
                                                                    {"observations", r.observations},
                                                                    {"confidence", r.confidence}}
                                                                   .dump()
                                                            << std::endl;
                                                }
                                              },
                                              .on_frame = {},
                                              .on_event = [this](const mission::RunnerEvent& e) {
                                                if (!json_lines) return;
                                                std::cout << json{{"type", mission::to_string(e.kind)},
                                                                  {"vehicle", e.vehicle_id},
                                                                  {"text", e.text}}
                                                                 .dump()
                                                          << std::endl;
                                              }};
  const fs::path store_file = session::store_file(session_config);
  const auto start_wall = st::Clock::now();
  const auto deadline = start_wall + std::chrono::duration_cast<st::Clock::duration>(std::chrono::duration<double>(timeout_s));

  // The setup: from the options, or as the first run stored it.
  session::Setup setup;
  if (resume) {
    if (!fs::exists(setup_file)) {
      throw std::invalid_argument("--resume: " + setup_file.string() + " does not exist (no mission was started in " +
                                  dir.string() + ")");
    }
    setup = session::Setup::read(setup_file);
  } else {
    setup = {.field = field.empty() ? sunfleet::install::share_file("default_field.json") : fs::path(field),
             .camera = camera.empty() ? sunfleet::install::share_file("default_camera.json") : fs::path(camera),
             .gsd_m = gsd_m,
             .height_m = {},
             .forward_overlap = forward_overlap,
             .side_overlap = side_overlap,
             .line_speed_mps = line_speed_mps,
             .battery_capacity_wh = battery_capacity_wh,
             .turnaround_s = battery_swap_s,
             .drones = {}};
  }
  const field::Field f = field::load_field(setup.field);
  // A camera file the planner cannot use is bad input, found before any drone is started.
  session::sweep_request(setup);
  const fs::path truth_file = !truth.empty()          ? fs::path(truth)
                              : field.empty() && !resume ? sunfleet::install::share_file("default_truth.json")
                                                         : fs::path();

  fs::create_directories(dir);
  // Checked here, before any drone is started, and not again by the session.
  const session::CheckedStore checked_store = session::check_store(store_file, mission_id, resume);
  process::catch_stop_signals();

  std::optional<launcher::Fleet> fleet;
  std::vector<std::string> ids;
  if (resume) {
    for (const auto& d : setup.drones) ids.push_back(d.id);
  }
  if (spawn) {
    launcher::FleetSpec spec;
    spec.drones = static_cast<std::size_t>(drones);
    spec.domain = domain;
    spec.field_file = setup.field;
    spec.speed = speed;
    spec.log_dir = dir / "vehicles";
    spec.secure = secure;
    spec.extra_args = vehicle_arguments(truth_file, camera.empty() ? fs::path() : setup.camera,
                                        setup.battery_capacity_wh, setup.turnaround_s);
    fleet.emplace(spec, f);
    ids.clear();
    for (const launcher::Vehicle& v : fleet->vehicles()) {
      ids.push_back(v.id);
      if (!resume) setup.drones.push_back({.id = v.id, .home = v.home});
    }
  }

  st::StationNode node({.domain = domain,
                        .profile = profile,
                        .registry = {.lost_after = std::chrono::duration_cast<std::chrono::milliseconds>(
                                         std::chrono::duration<double>(link_loss_s))},
                        .security = dds_io::security_from(secure, identity)});
  const auto seen = wait_fleet(node, ids, static_cast<std::size_t>(drones),
                               std::min(deadline, st::Clock::now() + std::chrono::duration_cast<st::Clock::duration>(
                                                                         std::chrono::duration<double>(wait_fleet_s))));
  if (!seen) {
    std::cerr << "sunfleet-station mission: not every drone was seen on domain " << domain << " within "
              << wait_fleet_s << " s\n";
    return process::stop_requested() ? exit_code::interrupted : exit_code::not_seen;
  }
  if (!resume && !spawn) {
    for (const st::VehicleStatus& v : *seen) {
      setup.drones.push_back({.id = v.telemetry.vehicle_id, .home = v.telemetry.position_m.head<2>()});
    }
  }
  std::vector<planner::DroneSpec> specs = setup.drones;
  for (planner::DroneSpec& s : specs) {
    for (const st::VehicleStatus& v : *seen) {
      if (v.telemetry.vehicle_id == s.id) s.charge_percent = std::clamp(v.telemetry.battery_percent, 0.0, 100.0);
    }
  }

  session::MissionSession mission(node, f, setup, specs, session_config, checked_store);
  if (json_lines) {
    std::cout << json{{"type", "estimate"}, {"estimate", planner::estimate_json(mission.plan())}}.dump() << std::endl;
  } else {
    std::cout << planner::estimate_table(mission.plan()) << std::flush;
  }
  std::unique_ptr<sunfleet::log::ProgressBar> bar;
  const bool terminal = !json_lines && isatty(STDOUT_FILENO);
  mission.start();
  const double sim_start = max_stamp(node.fleet().snapshot());

  int code = exit_code::ok;
  auto next_report = st::Clock::now();
  while (!mission.finished()) {
    if (process::stop_requested()) {
      mission.abort();
      code = exit_code::interrupted;
      break;
    }
    if (st::Clock::now() >= deadline) {
      code = exit_code::timed_out;
      break;
    }
    mission.step();
    if (fleet) {
      for (const launcher::Exit& e : fleet->poll()) log->warn("{} exited ({}); not restarted", e.id, e.status.describe());
    }
    const mission::Progress p = mission.progress();
    if (terminal) {
      if (!bar) bar = std::make_unique<sunfleet::log::ProgressBar>("panels seen", p.panels, stdout);
      bar->update(p.panels_seen, fmt::format("{} of {} lines, ~{:.0f} s sim left", p.lines_done, p.lines, p.time_left_s));
    } else if (st::Clock::now() >= next_report) {
      next_report = st::Clock::now() + 1s;
      json drones_json = json::array();
      for (const auto& d : p.drones) {
        drones_json.push_back({{"id", d.vehicle_id}, {"stage", mission::to_string(d.stage)}, {"plan_id", d.plan_id},
                               {"lines_left", d.lines_left}, {"time_left_s", d.time_left_s}});
      }
      const json line{{"type", "progress"},   {"panels_seen", p.panels_seen}, {"panels", p.panels},
                      {"lines_done", p.lines_done}, {"lines", p.lines},     {"time_left_s", p.time_left_s},
                      {"drones", drones_json}};
      if (json_lines) {
        std::cout << line.dump() << std::endl;
      } else {
        std::cout << fmt::format("{} of {} panels seen, {} of {} lines, ~{:.0f} s sim left", p.panels_seen, p.panels,
                                 p.lines_done, p.lines, p.time_left_s)
                  << std::endl;
      }
    }
    std::this_thread::sleep_for(100ms);
  }
  const double sim_s = max_stamp(node.fleet().snapshot()) - sim_start;
  const double wall_s = std::chrono::duration<double>(st::Clock::now() - start_wall).count();
  if (bar) bar->finish();
  if (code == exit_code::interrupted) std::this_thread::sleep_for(1s);  // the abort commands reach the drones
  const session::SessionResult& result = mission.finish();
  const inspection::Coverage& coverage = result.coverage;
  // The store's coverage counts every panel a frame showed; the mission also holds back panels
  // whose sightings lost frames left undecided, so a mission is complete only when both agree.
  // The planner's unreachable panels are never seen; every other missing panel is a failure.
  const std::vector<planner::Unreachable>& unreachable = mission.plan().sweep.unreachable;
  std::set<field::PanelId> out_of_reach;
  for (const planner::Unreachable& u : unreachable) out_of_reach.insert(u.panel);
  const bool reachable_seen = std::all_of(coverage.missing.begin(), coverage.missing.end(),
                                          [&](const field::PanelId& p) { return out_of_reach.contains(p); });
  if (code == exit_code::ok && (!reachable_seen || !mission.complete())) code = exit_code::incomplete;
  if (code == exit_code::ok && !unreachable.empty()) code = exit_code::unreachable;
  if (const std::vector<field::PanelId> doubtful = mission.unconfirmed(); !doubtful.empty()) {
    std::string panels;
    for (const field::PanelId& p : doubtful) panels += (panels.empty() ? "" : ", ") + field::to_string(p);
    log->warn("{} panel(s) hold a sighting seen too few times to report or dismiss, and count as not seen: {}",
              doubtful.size(), panels);
  }

  std::string latencies;
  for (const double l : mission.replan_latencies_s()) latencies += (latencies.empty() ? "" : ", ") + fmt::format("{:.0f} ms", 1000.0 * l);
  const std::string outcome = code == exit_code::ok            ? "complete"
                              : code == exit_code::unreachable ? "complete but for the unreachable panels"
                              : code == exit_code::timed_out   ? "timed out"
                              : code == exit_code::interrupted ? "interrupted"
                                                               : "incomplete";
  if (json_lines) {
    std::cout << json{{"type", "result"},
                      {"outcome", outcome},
                      {"mission", mission_id},
                      {"panels_seen", coverage.seen.size()},
                      {"panels", coverage.panels},
                      {"unreachable", unreachable_json(unreachable)},
                      {"reports", result.reports},
                      {"recording", result.recording.string()},
                      {"sim_s", sim_s},
                      {"wall_s", wall_s},
                      {"replan_latencies_s", mission.replan_latencies_s()},
                      {"out", dir.string()},
                      {"exit_code", code}}
                     .dump()
              << std::endl;
  } else {
    const std::string summary = planner::unreachable_summary(unreachable);
    std::cout << fmt::format("{}: mission {}: {} of {} panels seen{}, {} reports; {:.1f} s sim, {:.1f} s wall{}; "
                             "reports, coverage and summary in {}{}",
                             outcome, mission_id, coverage.seen.size(), coverage.panels,
                             summary.empty() ? "" : ", " + summary, result.reports, sim_s,
                             wall_s, latencies.empty() ? "" : "; re-plans dispatched in " + latencies, dir.string(),
                             result.recording.empty() ? std::string()
                                                      : "; recording " + result.recording.string() + " (" +
                                                            result.recording_stats + ")")
              << std::endl;
  }
  if (const inspection::InspectionStats stats = mission.inspection(); stats.used > 0 && result.reports == 0) {
    // Said plainly: a mission that saw its panels and found nothing is either a clean field or
    // cameras that render none (drones started without --truth).
    std::cout << fmt::format("note: {} frames were inspected and nothing was found ({} detections); if anomalies "
                             "were expected, check that the drones render them (sunfleet-vehicle --truth)",
                             stats.used, stats.detections)
              << std::endl;
    log->warn("{} frames inspected, no report", stats.used);
  }
  if (fleet) fleet->stop();
  return code;
}

}  // namespace sunfleet::station_app
