// sunfleet-vehicle: one simulated quadrotor on DDS. The command line and the wall clock around
// vehicle::VehicleNode (the DDS shell) and vehicle::VehicleSim (the vehicle): it reads the
// options and files, then paces the 1 kHz sim steps to the wall clock until SIGINT / SIGTERM.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <sunfleet/cli/cli.hpp>
#include <sunfleet/dds/participant.hpp>

#include "sunfleet/field/io.hpp"
#include "sunfleet/field/truth.hpp"
#include "sunfleet/flight/gains.hpp"
#include "sunfleet/flight/params.hpp"
#include "sunfleet/install/paths.hpp"
#include "sunfleet/log/log.hpp"
#include "sunfleet/process/stop_signal.hpp"
#include "sunfleet/renderer/renderer.hpp"
#include "sunfleet/vehicle/camera_config.hpp"
#include "sunfleet/vehicle/pacer.hpp"
#include "sunfleet/vehicle/vehicle_node.hpp"
#include "sunfleet/vehicle/vehicle_sim.hpp"

namespace {

namespace sd = sunfleet::dds_io;
namespace vh = sunfleet::vehicle;
namespace field = sunfleet::field;
namespace renderer = sunfleet::renderer;
using Clock = std::chrono::steady_clock;

/// Most steps one loop iteration runs before it looks at its inbox again; also how far (in
/// steps) the sim may lag the wall clock before it stops trying to catch up (Pacer).
constexpr long kMaxBatch = 100;
/// Wall time between two iterations: the steps due in it run in one batch. Nothing outside sees
/// the sim between two telemetry samples, so waking once per sample (but at least every
/// kMaxTick, which bounds how late a plan, a command or a capture is handled, and at most every
/// kMinTick, which the timer resolves) costs a quarter of the CPU of waking every 1 ms step: this
/// is what lets 50 vehicles run at real time on two cores.
constexpr auto kMinTick = std::chrono::milliseconds(1);
constexpr auto kMaxTick = std::chrono::milliseconds(10);

Clock::duration wake_tick(double telemetry_rate_hz, double speed) {
  const auto sample = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / (telemetry_rate_hz * speed)));
  return std::clamp<Clock::duration>(sample, kMinTick, kMaxTick);
}

struct Options {
  std::string id;
  std::optional<int> domain;
  std::string field;
  std::string truth;
  std::string camera;
  std::string params;
  std::string gains;
  double speed = 1.0;
  std::vector<double> home;
  double telemetry_rate_hz = 50.0;
  double link_timeout_s = 5.0;
  double battery_swap_s = 120.0;
  std::optional<double> battery_capacity_wh;
  std::string profile{sd::default_profile};
  std::string secure;  ///< fleet PKI directory; empty: no DDS-Security
};

std::string text(const Eigen::Vector2d& v) {
  std::ostringstream out;
  out << '(' << v.x() << ", " << v.y() << ')';
  return out.str();
}

/// The vehicle the options describe; throws naming the option or file that is wrong.
vh::VehicleConfig configure(const Options& o, const std::optional<field::Field>& field, spdlog::logger& log) {
  vh::VehicleConfig c = vh::shipped_config();
  if (!o.params.empty()) c.params = sunfleet::flight::load_params(o.params);
  if (!o.gains.empty()) c.controller = sunfleet::flight::load_controller_config(o.gains);
  if (!field) {
    log.warn(
        "{}: no --field given: no geofence, plans may go anywhere within the altitude "
        "limits",
        o.id);
  } else {
    const vh::FieldLimits limits = vh::field_limits(*field);
    c.geofence = limits.geofence;
    c.mission.home = limits.home;
    c.mission.router = std::make_shared<const sunfleet::route::Router>(*field);
  }
  if (!o.home.empty()) {
    c.mission.home = {o.home[0], o.home[1]};
    if (!c.mission.home.allFinite() || !c.geofence.contains(c.mission.home)) {
      throw std::invalid_argument("--home " + text(c.mission.home) + " is outside the geofence" +
                                  (o.field.empty() ? "" : " of " + o.field));
    }
  }
  c.mission.link_timeout_s = o.link_timeout_s;
  c.battery_swap_s = o.battery_swap_s;
  if (o.battery_capacity_wh) {
    c.battery.capacity_wh = *o.battery_capacity_wh;
    vh::validate(c.battery, "--battery-capacity");
  }
  return c;
}

/// The camera the options describe and the scene it sees.
struct CameraSetup {
  vh::CameraConfig config;
  renderer::Renderer renderer;
};

CameraSetup configure_camera(const Options& o, const std::optional<field::Field>& field) {
  vh::CameraConfig config =
      vh::load_camera_config(o.camera.empty() ? sunfleet::install::share_file("default_camera.json")
                                               : std::filesystem::path(o.camera));
  // Each vehicle's noise and navigation error of its own, the same in every run.
  config.render.seed ^= std::hash<std::string>{}(o.id);
  field::Truth truth;
  if (!o.truth.empty()) {
    if (!field) throw std::invalid_argument("--truth " + o.truth + " needs the --field it belongs to");
    truth = field::load_truth(o.truth, *field);
  }
  renderer::Renderer scene(field.value_or(field::Field{}), std::move(truth), config.render);
  return {.config = std::move(config), .renderer = std::move(scene)};
}

/// Runs the vehicle until SIGINT / SIGTERM, pacing its sim steps to the wall clock.
void run(const Options& o, vh::VehicleSim sim, CameraSetup camera_setup, spdlog::logger& log) {
  vh::VehicleNode node({.id = o.id,
                        .domain = *o.domain,
                        .profile = o.profile,
                        .secure = o.secure,
                        .telemetry_rate_hz = o.telemetry_rate_hz,
                        .camera = std::move(camera_setup.config)},
                       std::move(sim), std::move(camera_setup.renderer), log);
  const vh::VehicleSim& s = node.sim();
  log.info("{}: on domain {} (profile {}), home {}, {}, speed x{}, telemetry {} Hz", o.id, *o.domain, node.profile(),
           text(s.status().position_m.head<2>()),
           s.validator().geofence().bounded()
               ? std::to_string(s.validator().geofence().vertices().size()) + "-vertex geofence"
               : std::string("no geofence"),
           o.speed, o.telemetry_rate_hz);

  const auto wall_start = Clock::now();
  vh::Pacer pacer(s.dt(), o.speed, wall_start, kMaxBatch);
  const Clock::duration tick = wake_tick(o.telemetry_rate_hz, o.speed);
  bool warned_behind = false;
  while (!sunfleet::process::stop_requested()) {
    const auto wake = Clock::now();
    node.serve();
    const long steps = pacer.due(wake);
    if (pacer.behind() && !warned_behind) {
      log.warn("{}: cannot keep up with --speed {}: running as fast as it can", o.id, o.speed);
      warned_behind = true;
    }
    for (long k = 0; k < steps; ++k) node.step();
    if (!pacer.behind()) std::this_thread::sleep_until(pacer.next_wake(wake, tick));
  }
  const double wall = std::chrono::duration<double>(Clock::now() - wall_start).count();
  log.info("{}: stopping after {:.3f} s of sim time in {:.3f} s (x{:.2f} real time)", o.id, s.time(), wall,
           wall > 0.0 ? s.time() / wall : 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  const auto log = sunfleet::log::get("vehicle");
  Options o;
  CLI::App app{"sunfleet-vehicle: one simulated quadrotor flying the NTSMC on DDS"};
  app.add_option("--id", o.id, "vehicle id, the key of its samples")
      ->required()
      ->check(sunfleet::cli::vehicle_id());
  app.add_option("--domain", o.domain, "DDS domain id (default: $SUNFLEET_DOMAIN, else 0)")
      ->check(CLI::Range(0, sd::max_domain));
  app.add_option("--field", o.field,
                 "field JSON file: its geofence, no-fly zones, home and altitude limits, and the panels the "
                 "camera sees")
      ->check(CLI::ExistingFile);
  app.add_option("--truth", o.truth, "ground-truth anomalies of the field, which the camera renders (default: none)")
      ->check(CLI::ExistingFile);
  app.add_option("--camera", o.camera, "camera parameters JSON (default: shipped default_camera.json)")
      ->check(CLI::ExistingFile);
  app.add_option("--params", o.params, "vehicle parameters JSON (default: shipped)")
      ->check(CLI::ExistingFile);
  app.add_option("--gains", o.gains, "controller gains JSON (default: shipped NTSMC)")
      ->check(CLI::ExistingFile);
  app.add_option("--speed", o.speed, "sim time per wall time")->check(sunfleet::cli::positive());
  app.add_option("--home", o.home, "home x,y in metres (default: the field's, else 0,0)")
      ->delimiter(',')
      ->expected(2);
  app.add_option("--telemetry-rate", o.telemetry_rate_hz, "telemetry samples per sim second")
      ->check(CLI::Range(1e-3, 1000.0));
  app.add_option("--link-timeout", o.link_timeout_s,
                 "seconds without a station before the failsafe hold")
      ->check(sunfleet::cli::positive());
  app.add_option("--battery-swap", o.battery_swap_s,
                 "sim seconds landed on the home pad before the pack is swapped for a full one")
      ->check(sunfleet::cli::non_negative());
  app.add_option("--battery-capacity", o.battery_capacity_wh, "usable energy of a full pack, Wh (default: shipped)")
      ->check(sunfleet::cli::positive());
  app.add_option("--profile", o.profile, "participant profile of the QoS file");
  app.add_option("--secure", o.secure,
                 "DDS-Security with this fleet PKI (scripts/fleet-pki), as identity --id")
      ->check(CLI::ExistingDirectory);
  app.footer(sunfleet::cli::exit_codes_help());
  if (const auto code = sunfleet::cli::parse(app, argc, argv)) return *code;

  std::optional<vh::VehicleSim> sim;
  std::optional<CameraSetup> camera_setup;
  try {
    if (!o.domain) o.domain = sd::domain_from_env_or(0);
    std::optional<field::Field> field;
    if (!o.field.empty()) field = field::load_field(o.field);
    sim.emplace(configure(o, field, *log));
    camera_setup.emplace(configure_camera(o, field));
  } catch (const std::exception& e) {
    log->error("{}: {}", o.id, e.what());
    return 2;
  }

  sunfleet::process::catch_stop_signals();
  try {
    run(o, std::move(*sim), std::move(*camera_setup), *log);
  } catch (const std::invalid_argument& e) {
    log->error("{}: {}", o.id, e.what());
    return 2;
  } catch (const std::exception& e) {
    log->error("{}: {}", o.id, e.what());
    return 1;
  }
  return 0;
}
