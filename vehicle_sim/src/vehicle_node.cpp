#include "sunfleet/vehicle/vehicle_node.hpp"

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <variant>
#include <vector>

#include <spdlog/logger.h>
#include <sunfleet/dds/contract.hpp>
#include <sunfleet/dds/participant.hpp>

#include "sunfleet/vehicle/capture_trigger.hpp"
#include "sunfleet/vehicle/command_filter.hpp"
#include "sunfleet/vehicle/frame_encoding.hpp"
#include "sunfleet/vehicle/navigation_error.hpp"

namespace sunfleet::vehicle {
namespace {

namespace sd = sunfleet::dds_io;
namespace msg = sunfleet::msg;
namespace vh = sunfleet::vehicle;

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

/// How long the dispose of the telemetry instance leads the participant's removal.
constexpr auto kDisposeLead = std::chrono::milliseconds(100);

/// VehicleNode's body; see vehicle_node.hpp.
class Node {
 public:
  Node(NodeConfig c, vh::VehicleSim sim, renderer::Renderer scene, spdlog::logger& log)
      : id_(c.id),
        log_(log),
        sim_(std::move(sim)),
        participant_({.domain = c.domain,
                      .profile = c.profile,
                      .qos_file = {},
                      .name = c.id,
                      .on_peer = {},
                      .security = sd::security_from(c.secure, c.id)}),
        telemetry_(participant_.writer<msg::Telemetry>()),
        acks_(participant_.writer<msg::MissionAck>()),
        mount_(c.camera.spec.mount),
        trigger_(c.camera.spec.max_frame_rate_hz),
        navigation_(c.camera.navigation, c.camera.render.seed),
        camera_thread_(c.id, c.camera, std::move(scene), participant_.writer<msg::CameraFrame>(), log),
        telemetry_period_(1.0 / c.telemetry_rate_hz),
        state_(sim_.status().state),
        swaps_(sim_.battery_swaps()),
        plans_(participant_.reader<msg::MissionPlan>(queued<msg::MissionPlan>(plan_writers_))),
        commands_(participant_.reader<msg::Command>(queued<msg::Command>(command_writers_))) {}
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;
  /// Disposes the vehicle's telemetry instance: the station sees it leave rather than fall silent.
  ~Node() {
    msg::Telemetry gone;
    gone.vehicle_id(id_);
    telemetry_.dispose(gone);
    // The dispose travels on the user-data channel, the participant's removal that follows on
    // the discovery channel, and a reader's two receive threads may take them in either order:
    // when the removal comes first the reader sees an instance without writers and drops the
    // dispose, and the station takes a vehicle that left for one that fell silent (seen in
    // test_vehicle_node). A moment's wait lets the dispose arrive first.
    std::this_thread::sleep_for(kDisposeLead);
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

}  // namespace

struct VehicleNode::Impl {
  Node node;
};

VehicleNode::VehicleNode(NodeConfig config, VehicleSim sim, renderer::Renderer scene, spdlog::logger& log)
    : impl_(new Impl{.node = Node(std::move(config), std::move(sim), std::move(scene), log)}) {}
VehicleNode::~VehicleNode() = default;
const VehicleSim& VehicleNode::sim() const { return impl_->node.sim(); }
const std::string& VehicleNode::profile() const { return impl_->node.profile(); }
void VehicleNode::serve() { impl_->node.serve(); }
void VehicleNode::step() { impl_->node.step(); }

}  // namespace sunfleet::vehicle
