#include "sunfleet/inspection/inspection_node.hpp"

#include <atomic>
#include <climits>
#include <cmath>
#include <mutex>
#include <optional>
#include <stop_token>
#include <thread>

#include <sunfleet/dds/participant.hpp>
#include <sunfleet/log/log.hpp>

#include "sunfleet/inspection/frame_queue.hpp"

namespace sunfleet::inspection {

namespace {

namespace sd = dds_io;

Eigen::Vector3d vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

int pixels(std::uint32_t n) { return static_cast<int>(std::min<std::uint32_t>(n, INT_MAX)); }

msg::AnomalyClass to_msg(field::AnomalyClass c) {
  switch (c) {
    case field::AnomalyClass::soiling: return msg::ANOMALY_CLASS_SOILING;
    case field::AnomalyClass::crack: return msg::ANOMALY_CLASS_CRACK;
    case field::AnomalyClass::bird: return msg::ANOMALY_CLASS_BIRD;
    case field::AnomalyClass::hot_spot: return msg::ANOMALY_CLASS_HOT_SPOT;
    case field::AnomalyClass::other: return msg::ANOMALY_CLASS_OTHER;
  }
  return msg::ANOMALY_CLASS_OTHER;
}

}  // namespace

Frame from_msg(const msg::CameraFrame& m) {
  const msg::CameraIntrinsics& in = m.intrinsics();
  return {.vehicle_id = m.vehicle_id().to_string(),
          .frame_seq = m.frame_seq(),
          .stamp_s = m.stamp_s(),
          .pose = {.position = vec(m.position_m()), .attitude = vec(m.attitude_rad())},
          .intrinsics = {.fx = in.fx_px(),
                         .fy = in.fy_px(),
                         .cx = in.cx_px(),
                         .cy = in.cy_px(),
                         .width = pixels(in.width_px()),
                         .height = pixels(in.height_px())},
          .encoding = m.encoding(),
          .data = m.data(),
          .thermal_encoding = m.thermal_encoding(),
          .thermal_data = m.thermal_data(),
          .thermal_min_c = m.thermal_min_c(),
          .thermal_max_c = m.thermal_max_c()};
}

report_store::Report from_msg(const msg::AnomalyReport& m, const std::string& mission_id) {
  const std::optional<field::PanelId> panel = field::parse_panel_id(m.panel_id());
  if (!panel) throw std::invalid_argument("report " + m.report_id() + ": panel id '" + m.panel_id() + "' is not one");
  field::AnomalyClass c = field::AnomalyClass::other;
  switch (m.anomaly_class()) {
    case msg::ANOMALY_CLASS_SOILING: c = field::AnomalyClass::soiling; break;
    case msg::ANOMALY_CLASS_CRACK: c = field::AnomalyClass::crack; break;
    case msg::ANOMALY_CLASS_BIRD: c = field::AnomalyClass::bird; break;
    case msg::ANOMALY_CLASS_HOT_SPOT: c = field::AnomalyClass::hot_spot; break;
    case msg::ANOMALY_CLASS_OTHER: c = field::AnomalyClass::other; break;
  }
  return {.id = m.report_id(),
          .mission_id = mission_id,
          .anomaly_class = c,
          .panel = *panel,
          .position = vec(m.position_m()),
          .panel_uv = Eigen::Vector2d::Zero(),
          .confidence = m.confidence(),
          .observations = static_cast<int>(std::min<std::uint32_t>(m.observations(), INT_MAX)),
          .first_seen_s = m.stamp_s(),
          .last_seen_s = m.stamp_s(),
          .first_vehicle = m.vehicle_id(),
          .thumbnail = std::nullopt,
          .extent_m = 0.0,
          .delta_t_c = std::isfinite(m.delta_t_c()) && m.delta_t_c() > 0.0 ? std::optional(m.delta_t_c())
                                                                            : std::nullopt};
}

msg::AnomalyReport to_msg(const report_store::Report& r) {
  msg::AnomalyReport m;
  m.report_id(r.id);
  m.anomaly_class(to_msg(r.anomaly_class));
  m.panel_id(field::to_string(r.panel));
  m.position_m({r.position.x(), r.position.y(), r.position.z()});
  m.confidence(r.confidence);
  m.observations(static_cast<std::uint32_t>(std::max(r.observations, 0)));
  m.vehicle_id(r.first_vehicle);
  m.stamp_s(r.first_seen_s);
  m.delta_t_c(r.delta_t_c.value_or(0.0));
  return m;
}

struct InspectionNode::Impl {
  explicit Impl(InspectionNodeConfig c)
      : config(std::move(c)),
        log(log::get("inspection")),
        store(config.store),
        inspector(config.field, config.mission_id, store, config.inspector),
        queue(config.frames_per_vehicle),
        participant(sd::ParticipantConfig{
            .domain = config.domain,
            .profile = config.profile.empty() ? std::string(sd::default_profile) : config.profile,
            .qos_file = {},
            .name = "sunfleet-station-inspection",
            .on_peer = {},
            .security = config.security}),
        reports(participant.writer<msg::AnomalyReport>()) {
    const auto restored = inspector.reports();
    publish(restored);
    stats.reports = restored.size();
    worker = std::jthread([this](const std::stop_token& stop) { run(stop); });
    frames.emplace(participant.reader<msg::CameraFrame>(
        {.on_sample = [this](const msg::CameraFrame& f, const sd::SampleInfo&) { on_frame(f); }}));
    log->info("inspecting camera frames on domain {} for mission {} into {}", config.domain, config.mission_id,
              config.store.string());
  }

  /// On a Fast DDS thread: convert and queue, nothing more.
  void on_frame(const msg::CameraFrame& sample) {
    const bool dropped = queue.push(from_msg(sample));
    std::uint64_t drops = 0;
    {
      const std::lock_guard lock(stats_mutex);
      ++stats.received;
      if (dropped) drops = ++stats.dropped;
    }
    if (dropped) {
      log->warn("{}: inspection is behind, dropped its oldest waiting frame to queue frame {} ({} dropped so far)",
                sample.vehicle_id().to_string(), sample.frame_seq(), drops);
    }
  }

  void run(const std::stop_token& stop) {
    auto next_flush = std::chrono::steady_clock::now() + config.flush_period;
    for (;;) {
      const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(next_flush - std::chrono::steady_clock::now());
      const auto frame = queue.pop(std::max(wait, std::chrono::milliseconds(1)));
      if (frame) inspect(*frame);
      if (!frame && (stopping || stop.stop_requested())) break;
      if (std::chrono::steady_clock::now() >= next_flush) {
        write_batch();
        next_flush = std::chrono::steady_clock::now() + config.flush_period;
      }
    }
    write_batch(Frames::ended);
  }

  void inspect(const Frame& frame) {
    FrameOutcome out;
    // What the inspector saw, kept for the live view (a cv::Mat copy shares its pixels).
    cv::Mat visible;
    std::vector<detector::Detection> detections;
    const FrameSeen keep = [&](const detector::Image& image, const std::vector<detector::Detection>& found) {
      visible = image.visible;
      detections = found;
    };
    try {
      out = inspector.ingest(frame, config.on_frame ? keep : FrameSeen{});
    } catch (const std::exception& e) {
      // A detector or geometry failure on one frame must not end the inspection of the others.
      out = {.used = false, .problem = e.what()};
      log->error("frame {} of {} failed: {}", frame.frame_seq, frame.vehicle_id, e.what());
    }
    {
      const std::lock_guard lock(stats_mutex);
      ++(out.used ? stats.used : stats.skipped);
      stats.detections += out.detections;
      stats.sightings += out.sightings;
    }
    if (out.used && config.on_frame) show(frame, visible, detections);
  }

  /// The frame with its detections to the live view; its failures are the viewer's, not the
  /// inspection's.
  void show(const Frame& frame, const cv::Mat& visible, const std::vector<detector::Detection>& detections) {
    try {
      config.on_frame({.vehicle_id = frame.vehicle_id,
                       .frame_seq = frame.frame_seq,
                       .visible = visible,
                       .detections = detections});
    } catch (const std::exception& e) {
      log->warn("frame {} of {} could not be shown: {}", frame.frame_seq, frame.vehicle_id, e.what());
    }
  }

  void write_batch(Frames frames = Frames::more_to_come) {
    std::vector<report_store::Report> changed;
    try {
      changed = inspector.flush(frames);
    } catch (const std::exception& e) {
      const std::lock_guard lock(stats_mutex);
      ++stats.store_failures;
      log->error("writing to {} failed, the batch is kept for the next attempt: {}", config.store.string(), e.what());
      return;
    }
    if (changed.empty()) return;
    publish(changed);
    {
      const std::lock_guard lock(stats_mutex);
      stats.reports = inspector.report_count();
    }
    if (config.on_reports) config.on_reports(changed);
  }

  void publish(const std::vector<report_store::Report>& changed) {
    for (const auto& r : changed) {
      try {
        reports.write(to_msg(r));
      } catch (const std::exception& e) {
        log->error("publishing report {} failed (it is stored): {}", r.id, e.what());
      }
    }
  }

  void stop() {
    std::call_once(stopped, [this] {
      frames.reset();
      stopping = true;
      queue.close();
      if (worker.joinable()) worker.join();
      const InspectionStats s = snapshot();
      log->info("inspection of mission {} stopped: {} frames received, {} inspected, {} skipped, {} dropped, {} reports",
                config.mission_id, s.received, s.used, s.skipped, s.dropped, s.reports);
      for (const auto& [vehicle, n] : queue.dropped()) log->info("{}: {} frames dropped", vehicle, n);
    });
  }

  InspectionStats snapshot() const {
    const std::lock_guard lock(stats_mutex);
    return stats;
  }

  InspectionNodeConfig config;
  std::shared_ptr<spdlog::logger> log;
  report_store::ReportStore store;
  Inspector inspector;
  FrameQueue queue;
  sd::Participant participant;
  sd::Writer<msg::AnomalyReport> reports;
  mutable std::mutex stats_mutex;
  InspectionStats stats;
  std::atomic<bool> stopping{false};
  std::once_flag stopped;
  std::jthread worker;
  std::optional<sd::Reader<msg::CameraFrame>> frames;
};

InspectionNode::InspectionNode(InspectionNodeConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {}

InspectionNode::~InspectionNode() { impl_->stop(); }

void InspectionNode::stop() { impl_->stop(); }

InspectionStats InspectionNode::stats() const { return impl_->snapshot(); }

int InspectionNode::domain() const { return impl_->config.domain; }

}  // namespace sunfleet::inspection
