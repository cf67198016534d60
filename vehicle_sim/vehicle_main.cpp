// sunfleet-vehicle: one simulated quadrotor on DDS. A thin shell around vehicle::VehicleSim:
// it paces the 1 kHz sim to the wall clock, publishes Telemetry, answers MissionPlan samples
// with MissionAck and applies Command samples addressed to its id. When the CaptureTrigger fires,
// the loop hands a snapshot of the true state to a camera thread, which renders the frame,
// encodes it and publishes the CameraFrame: rendering never runs in the 1 kHz loop.
//
// A station counts as heard while any writer is matched on the plan or command topic (a
// station process is there, whether or not it talks), and whenever a plan or command sample
// for this vehicle arrives; only vehicles publish on neither topic.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sunfleet/cli/cli.hpp>
#include <sunfleet/dds/contract.hpp>
#include <sunfleet/dds/participant.hpp>
#include <thread>
#include <utility>
#include <variant>
#include <vector>

#include "sunfleet/field/io.hpp"
#include "sunfleet/field/truth.hpp"
#include "sunfleet/flight/gains.hpp"
#include "sunfleet/flight/params.hpp"
#include "sunfleet/log/log.hpp"
#include "sunfleet/process/stop_signal.hpp"
#include "sunfleet/install/paths.hpp"
#include "sunfleet/renderer/renderer.hpp"
#include "sunfleet/vehicle/camera_config.hpp"
#include "sunfleet/vehicle/capture_trigger.hpp"
#include "sunfleet/vehicle/command_filter.hpp"
#include "sunfleet/vehicle/frame_encoding.hpp"
#include "sunfleet/vehicle/navigation_error.hpp"
#include "sunfleet/vehicle/pacer.hpp"
#include "sunfleet/vehicle/vehicle_sim.hpp"

namespace {

namespace sd = sunfleet::dds_io;
namespace msg = sunfleet::msg;
namespace vh = sunfleet::vehicle;
namespace camera = sunfleet::camera;
namespace field = sunfleet::field;
namespace renderer = sunfleet::renderer;
using Clock = std::chrono::steady_clock;

/// Most steps one loop iteration runs before it looks at its inbox again; also how far (in
/// steps) the sim may lag the wall clock before it stops trying to catch up (Pacer).
constexpr long kMaxBatch = 100;
/// Wall time between two iterations: the steps due in it run in one batch. Nothing outside sees
/// the sim between two telemetry samples, so waking once per sample (but at least every
/// kMaxTick, which bounds how late a plan, a command or a capture is handled, and at most every
/// kMinTick, which the timer resolves) costs a third of the CPU of waking every 1 ms step: this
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

/// Plans and commands for this vehicle, handed from Fast DDS threads to the sim loop.
class Inbox {
 public:
  using Item = std::variant<msg::MissionPlan, msg::Command>;

  void push(Item item) {
    const std::lock_guard lock(mutex_);
    items_.push_back(std::move(item));
  }
  std::vector<Item> take() {
    const std::lock_guard lock(mutex_);
    return std::exchange(items_, {});
  }

 private:
  std::mutex mutex_;
  std::vector<Item> items_;
};

std::string text(const Eigen::Vector2d& v) {
  std::ostringstream out;
  out << '(' << v.x() << ", " << v.y() << ')';
  return out.str();
}

std::array<double, 3> array(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

msg::Telemetry to_msg(const std::string& id, const vh::VehicleStatus& s) {
  msg::Telemetry t;
  t.vehicle_id(id);
  t.stamp_s(s.stamp_s);
  t.state(sd::to_msg(s.state));
  t.position_m(array(s.position_m));
  t.velocity_mps(array(s.velocity_mps));
  t.attitude_rad(array(s.attitude_rad));
  t.body_rates_radps(array(s.body_rates_radps));
  t.battery_percent(s.battery_percent);
  t.battery_voltage_v(s.battery_voltage_v);
  t.battery_energy_wh(s.battery_energy_wh);
  t.plan_id(s.plan_id);
  t.waypoint_index(static_cast<std::int32_t>(s.waypoint_index));
  t.tracking_error_m(s.tracking_error_m);
  t.reference_m(array(s.reference_m));
  t.inputs({s.inputs[0], s.inputs[1], s.inputs[2], s.inputs[3]});
  return t;
}

/// The true state at a capture instant and the estimate the frame is stamped with.
struct Capture {
  double stamp_s = 0.0;  ///< sim time
  camera::Pose true_pose;
  camera::Pose estimated_pose;
  renderer::Motion motion;
};

/// Renders, encodes and publishes frames on a thread of its own. The sim loop only queues
/// captures; when the thread falls behind, captures beyond the queue's room are dropped and
/// counted, so the loop never waits for it.
class CameraThread {
 public:
  /// Captures that may wait for rendering; one more is dropped.
  static constexpr std::size_t kQueue = 4;

  CameraThread(std::string id, const vh::CameraConfig& config, renderer::Renderer renderer,
               sd::Writer<msg::CameraFrame> writer, spdlog::logger& log)
      : id_(std::move(id)), config_(config), renderer_(std::move(renderer)), writer_(std::move(writer)), log_(log),
        thread_([this] { run(); }) {}
  CameraThread(const CameraThread&) = delete;
  CameraThread& operator=(const CameraThread&) = delete;
  ~CameraThread() {
    {
      const std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_one();
    thread_.join();
    log_.info("{}: camera: {} frames published, {} captures dropped", id_, published_, dropped_);
  }

  /// Queues a capture; false (and counted) when the queue is full.
  bool push(Capture c) {
    {
      const std::lock_guard lock(mutex_);
      if (queue_.size() >= kQueue) {
        ++dropped_;
        if (dropped_ == 1 || dropped_ % 100 == 0) {
          log_.warn("{}: camera falls behind the captures: {} dropped so far", id_, dropped_);
        }
        return false;
      }
      queue_.push_back(std::move(c));
    }
    wake_.notify_one();
    return true;
  }

 private:
  void run() {
    for (;;) {
      Capture c;
      {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, [&] { return stop_ || !queue_.empty(); });
        if (queue_.empty()) return;
        c = std::move(queue_.front());
        queue_.pop_front();
      }
      try {
        writer_.write(frame(c));
        ++published_;
      } catch (const std::exception& e) {
        log_.error("{}: camera: a frame was not published: {}", id_, e.what());
      }
    }
  }

  msg::CameraFrame frame(const Capture& c) {
    const renderer::Frame image = renderer_.render(c.true_pose, c.motion, frames_);
    msg::CameraFrame m;
    m.vehicle_id(id_);
    m.stamp_s(c.stamp_s);
    m.frame_seq(first_seq_ + frames_++);
    m.position_m(array(c.estimated_pose.position));
    m.attitude_rad(array(c.estimated_pose.attitude));
    const camera::Intrinsics& in = renderer_.settings().intrinsics;
    msg::CameraIntrinsics intrinsics;
    intrinsics.fx_px(in.fx);
    intrinsics.fy_px(in.fy);
    intrinsics.cx_px(in.cx);
    intrinsics.cy_px(in.cy);
    intrinsics.width_px(static_cast<std::uint32_t>(in.width));
    intrinsics.height_px(static_cast<std::uint32_t>(in.height));
    m.intrinsics(intrinsics);
    vh::EncodedFrame encoded = vh::encode(image, config_.jpeg_quality, config_.thermal_encoding);
    m.encoding("jpeg");
    m.data(std::move(encoded.visible));
    if (!encoded.thermal_encoding.empty()) {
      m.thermal_encoding(encoded.thermal_encoding);
      m.thermal_data(std::move(encoded.thermal));
      m.thermal_min_c(image.thermal_min_c);
      m.thermal_max_c(image.thermal_max_c);
    }
    return m;
  }

  std::string id_;
  vh::CameraConfig config_;
  renderer::Renderer renderer_;
  sd::Writer<msg::CameraFrame> writer_;
  spdlog::logger& log_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Capture> queue_;
  bool stop_ = false;
  long dropped_ = 0;  ///< guarded by mutex_
  long published_ = 0;
  /// Frame numbers start at the process's start in microseconds since the epoch, so that the
  /// frames of a restarted vehicle never repeat the numbers of its earlier run, which the
  /// station's merger would drop as frames it already holds.
  std::uint64_t first_seq_ = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
  std::uint64_t frames_ = 0;  ///< rendered so far, the renderer's noise seed
  std::thread thread_;  ///< last: starts once everything it uses exists
};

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

/// The capture at `now`: the camera's true pose, the pose the navigation estimate stamps the
/// frame with, and the motion that blurs it (a gimbal leaves only the yaw rate).
Capture capture_of(const vh::VehicleStatus& now, vh::NavigationError& navigation, camera::MountKind mount) {
  const vh::NavigationError::Estimate estimate = navigation.estimate(now.stamp_s, now.position_m, now.attitude_rad);
  const bool gimbal = mount == camera::MountKind::gimbal;
  return {.stamp_s = now.stamp_s,
          .true_pose = camera::mount_pose(mount, now.position_m, now.attitude_rad),
          .estimated_pose = camera::mount_pose(mount, estimate.position, estimate.attitude),
          .motion = {.velocity_mps = now.velocity_mps,
                     .angular_rate_radps = gimbal ? Eigen::Vector3d(0.0, 0.0, now.body_rates_radps.z())
                                                  : now.body_rates_radps}};
}

/// The vehicle's DDS shell around its VehicleSim: the participant, the writers it publishes on
/// and the readers, whose callbacks only queue this vehicle's plans and commands for the sim
/// loop's thread (PX4's module shape: subscriptions as members, the algorithm in a pure class).
/// Telemetry goes out on the sim's own clock, one sample every 1 / --telemetry-rate sim seconds.
class VehicleNode {
 public:
  VehicleNode(const Options& o, vh::VehicleSim sim, CameraSetup camera, spdlog::logger& log)
      : id_(o.id),
        log_(log),
        sim_(std::move(sim)),
        participant_({.domain = *o.domain,
                      .profile = o.profile,
                      .qos_file = {},
                      .name = o.id,
                      .on_peer = {},
                      .security = sd::security_from(o.secure, o.id)}),
        telemetry_(participant_.writer<msg::Telemetry>()),
        acks_(participant_.writer<msg::MissionAck>()),
        mount_(camera.config.spec.mount),
        trigger_(camera.config.spec.max_frame_rate_hz),
        navigation_(camera.config.navigation, camera.config.render.seed),
        camera_thread_(o.id, camera.config, std::move(camera.renderer), participant_.writer<msg::CameraFrame>(), log),
        telemetry_period_(1.0 / o.telemetry_rate_hz),
        state_(sim_.status().state),
        swaps_(sim_.battery_swaps()),
        plans_(participant_.reader<msg::MissionPlan>(queued<msg::MissionPlan>(plan_writers_))),
        commands_(participant_.reader<msg::Command>(queued<msg::Command>(command_writers_))) {}
  VehicleNode(const VehicleNode&) = delete;
  VehicleNode& operator=(const VehicleNode&) = delete;
  /// Disposes the vehicle's telemetry instance: the station sees it leave rather than fall silent.
  ~VehicleNode() {
    msg::Telemetry gone;
    gone.vehicle_id(id_);
    telemetry_.dispose(gone);
  }

  const vh::VehicleSim& sim() const { return sim_; }
  const std::string& profile() const { return participant_.profile(); }

  /// Applies the plans and commands that arrived since the last call.
  void serve() {
    for (const auto& item : inbox_.take()) {
      if (const auto* m = std::get_if<msg::MissionPlan>(&item)) {
        answer_plan(*m);
      } else {
        apply_command(std::get<msg::Command>(item));
      }
    }
    if (plan_writers_.load() + command_writers_.load() > 0) sim_.heard_station();
  }

  /// One sim step, with the telemetry sample due before it and the capture its trigger asks for
  /// after it.
  void step() {
    // Half a step of slack: sim time and the schedule are sums of rounded steps, and without it
    // a sample due at 0.06 s could wait for the step after 0.0599999, one step late.
    if (sim_.time() >= next_telemetry_ - 0.5 * sim_.dt()) {
      telemetry_.write(to_msg(id_, sim_.status()));
      next_telemetry_ += telemetry_period_;
    }
    sim_.step();
    const vh::MissionExecutor& mission = sim_.mission();
    namespace ix = sunfleet::flight::idx;
    const Eigen::Vector3d position(sim_.state()[ix::x], sim_.state()[ix::y], sim_.state()[ix::z]);
    if (trigger_.update(sim_.time(), position, mission.plan() ? &*mission.plan() : nullptr, mission.waypoint_index(),
                        mission.state() == vh::FlightState::flying_plan)) {
      camera_thread_.push(capture_of(sim_.status(), navigation_, mount_));
    }
    log_changes();
  }

 private:
  /// Callbacks that queue the samples addressed to this vehicle and count the matched writers.
  template <typename T>
  sd::ReaderCallbacks<T> queued(std::atomic<int>& writers) {
    sd::ReaderCallbacks<T> callbacks;
    callbacks.on_sample = [this](const T& sample, const sd::SampleInfo&) {
      if (sample.vehicle_id() == id_) inbox_.push(sample);
    };
    callbacks.on_matched = [&writers](const sd::MatchEvent& e) { writers = e.current; };
    return callbacks;
  }

  void answer_plan(const msg::MissionPlan& m) {
    const vh::Verdict v = sim_.submit_plan(sd::from_msg(m));
    msg::MissionAck ack;
    ack.vehicle_id(id_);
    ack.plan_id(m.plan_id());
    ack.stamp_s(sim_.time());
    ack.accepted(v.accepted);
    ack.reason(v.reason);
    acks_.write(ack);
    if (v) {
      log_.info("{}: plan '{}' accepted ({} waypoints)", id_, m.plan_id(), m.waypoints().size());
    } else {
      log_.warn("{}: plan '{}' rejected: {}", id_, m.plan_id(), v.reason);
    }
  }

  /// Applies a command once: a repeat of one already seen is ignored.
  void apply_command(const msg::Command& c) {
    sim_.heard_station();
    if (!commands_seen_.fresh(c.command_seq())) {
      log_.debug("{}: command {} repeated, ignored", id_, c.command_seq());
      return;
    }
    const auto kind = sd::from_msg(c.kind());
    if (!kind) {
      log_.warn("{}: command {} has unknown kind {}, ignored", id_, c.command_seq(), static_cast<int>(c.kind()));
      return;
    }
    if (const vh::Verdict v = sim_.command(*kind); v) {
      log_.info("{}: command {} ({})", id_, sunfleet::fleet::words(*kind), c.command_seq());
    } else {
      log_.warn("{}: command {} ({}) refused: {}", id_, sunfleet::fleet::words(*kind), c.command_seq(), v.reason);
    }
  }

  void log_changes() {
    if (const auto now = sim_.mission().state(); now != state_) {
      log_.info("{}: {} -> {} ({})", id_, sunfleet::fleet::words(state_), sunfleet::fleet::words(now),
                sim_.mission().reason());
      state_ = now;
    }
    if (sim_.battery_swaps() != swaps_) {
      swaps_ = sim_.battery_swaps();
      log_.info("{}: battery swapped on the home pad (swap {})", id_, swaps_);
    }
  }

  std::string id_;
  spdlog::logger& log_;
  vh::VehicleSim sim_;
  Inbox inbox_;
  std::atomic<int> plan_writers_{0}, command_writers_{0};
  sd::Participant participant_;
  sd::Writer<msg::Telemetry> telemetry_;
  sd::Writer<msg::MissionAck> acks_;
  camera::MountKind mount_;
  vh::CaptureTrigger trigger_;
  vh::NavigationError navigation_;
  CameraThread camera_thread_;
  vh::CommandFilter commands_seen_;
  double telemetry_period_;
  double next_telemetry_ = 0.0;
  vh::FlightState state_;
  int swaps_;
  /// Last: their callbacks use everything above, so they go first.
  sd::Reader<msg::MissionPlan> plans_;
  sd::Reader<msg::Command> commands_;
};

/// Runs the vehicle until SIGINT / SIGTERM, pacing its sim steps to the wall clock.
void run(const Options& o, vh::VehicleSim sim, CameraSetup camera_setup, spdlog::logger& log) {
  VehicleNode node(o, std::move(sim), std::move(camera_setup), log);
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
