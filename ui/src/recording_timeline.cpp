#include "sunfleet/gui/recording_timeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include <sunfleet/dds/topics.hpp>
#include <sunfleet/field/io.hpp>
#include <sunfleet/inspection/coverage.hpp>
#include <sunfleet/inspection/inspection_node.hpp>
#include <sunfleet/replay/decode.hpp>
#include <sunfleet/reprocess/reprocess.hpp>
#include <sunfleet/station/from_msg.hpp>

namespace sunfleet::gui {
namespace {

template <class T>
std::string topic_name() {
  return std::string(dds_io::topic_of(std::type_identity<T>{}).name);
}

Nanoseconds seconds_ns(double s) { return static_cast<Nanoseconds>(std::llround(s * 1e9)); }

/// Problems kept for problems(): enough to name what is wrong, bounded for a badly damaged file.
constexpr std::size_t kMaxProblems = 100;

}  // namespace

RecordingTimeline::RecordingTimeline(const std::filesystem::path& file, TimelineConfig config)
    : reader_(file), config_(config) {
  const recording::Metadata& meta = reader_.metadata();
  if (!meta.field_json.empty()) {
    try {
      field_ = field::field_from_json(nlohmann::json::parse(meta.field_json), file.string() + " (embedded field)");
    } catch (const nlohmann::json::exception& e) {
      throw std::invalid_argument(file.string() + ": the embedded field is not JSON (" + e.what() + ")");
    }
  }
  for (const replay::ReportsLackingDeltaT& old : replay::report_topics_lacking_delta_t(reader_)) {
    warnings_.push_back(old.warning);
  }
  if (field_) {
    try {
      unreachable_ = reprocess::recorded_unreachable(reader_, *field_, warnings_);
    } catch (const std::invalid_argument& e) {
      problems_.push_back(e.what());
    }
  }
  // A frame covers a panel at the ground resolution the recorded mission asked for.
  const inspection::CoverageConfig coverage{.required_gsd_m = reprocess::recorded_gsd_m(reader_)};
  // The one pass: which panels each frame covered, and when each vehicle's captures arrived.
  std::map<std::pair<std::string, double>, Nanoseconds> captured;
  auto frames = reader_.cursor({.topics = {topic_name<msg::CameraFrame>()}});
  while (auto s = frames.next()) {
    if (s->kind != recording::SampleKind::data) continue;
    try {
      const auto m = replay::decode_or_throw<msg::CameraFrame>(reader_, *s);
      ++frames_;
      captured.emplace(std::pair(m.vehicle_id().to_string(), m.stamp_s()), s->receive_ns);
      if (!field_) continue;
      const inspection::Frame f = inspection::from_msg(m);
      for (const report_store::PanelSighting& p :
           inspection::covered_panels(*field_, f.intrinsics, f.pose, f.stamp_s, coverage)) {
        covered_.push_back({.t = s->receive_ns, .sighting = p});
      }
    } catch (const std::exception& e) {
      if (problems_.size() < kMaxProblems) problems_.push_back(e.what());
    }
  }
  auto reports = reader_.cursor({.topics = {topic_name<msg::AnomalyReport>()}});
  while (auto s = reports.next()) {
    if (s->kind != recording::SampleKind::data || sighted_.contains(s->key)) continue;
    try {
      const auto m = replay::decode_or_throw<msg::AnomalyReport>(reader_, *s);
      const auto it = captured.find({m.vehicle_id(), m.stamp_s()});
      sighted_[m.report_id()] = it != captured.end() ? it->second : s->receive_ns;
    } catch (const std::exception& e) {
      if (problems_.size() < kMaxProblems) problems_.push_back(e.what());
    }
  }
}

report_store::Mission RecordingTimeline::mission() const {
  const recording::Metadata& meta = reader_.metadata();
  const auto wall = [](Nanoseconds ns) {
    return report_store::WallTime(std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::nanoseconds(ns)));
  };
  return {.id = meta.mission_id,
          .name = meta.mission_id,
          .field_name = field_ ? field_->name : meta.field_name,
          .started = wall(meta.start_ns),
          .ended = meta.end_ns ? std::optional(wall(*meta.end_ns)) : std::nullopt,
          .state = report_store::MissionState::running};
}

Moment RecordingTimeline::at(Nanoseconds t) const {
  t = std::clamp(t, begin_ns(), end_ns());
  Moment out{.t = t, .vehicles = {}, .samples = {}, .plans = {}, .reports = {}, .seen = {}};
  const auto note = [this](const std::exception& e) {
    if (problems_.size() < kMaxProblems) problems_.push_back(e.what());
  };

  for (const recording::Sample& s : reader_.latest(topic_name<msg::MissionPlan>(), t)) {
    if (s.kind != recording::SampleKind::data) continue;
    try {
      out.plans[s.key] = station::from_msg(replay::decode_or_throw<msg::MissionPlan>(reader_, s));
    } catch (const std::exception& e) {
      note(e);
    }
  }

  const auto now = station::Clock::now();
  const auto ago = [&](Nanoseconds when) {
    return now - std::chrono::duration_cast<station::Clock::duration>(std::chrono::nanoseconds(t - when));
  };
  const Nanoseconds history = seconds_ns(config_.history_s);
  const Nanoseconds period = seconds_ns(config_.sample_period_s);
  const std::string telemetry = topic_name<msg::Telemetry>();
  /// A vehicle's trail being gathered: its newest sample by t (no payload), the samples kept.
  struct Trail {
    recording::Sample last;
    std::vector<Sample>* samples = nullptr;
    std::optional<station::Telemetry> latest{};
    Nanoseconds latest_ns = 0;
    std::optional<recording::Sample> newest{};
    Nanoseconds kept_ns = 0;
  };
  std::map<std::string, Trail> trails;
  for (recording::Sample& last : reader_.latest(telemetry, t, false)) {
    const std::string key = last.key;
    trails[key] = Trail{.last = std::move(last), .samples = &out.samples[key]};
  }
  const auto keep = [&](Trail& trail, const recording::Sample& s) {
    try {
      station::Telemetry tm = station::from_msg(replay::decode_or_throw<msg::Telemetry>(reader_, s));
      std::vector<Sample>& samples = *trail.samples;
      if (!samples.empty() && tm.stamp_s < samples.back().stamp_s) samples.clear();  // a restarted vehicle
      samples.push_back(sample_of(tm));
      trail.latest = std::move(tm);
      trail.latest_ns = s.receive_ns;
    } catch (const std::exception& e) {
      note(e);
    }
  };
  // One pass over the fleet's history: per vehicle one sample per sample_period_s is decoded (the
  // live poll's rate, so trails are as long as live ones), and the newest one always: it is
  // where the vehicle is.
  for (auto cursor = reader_.cursor({.topics = {telemetry}, .from = t - history, .to = t, .payload = true});
       auto s = cursor.next();) {
    const auto it = trails.find(s->key);
    if (s->kind != recording::SampleKind::data || it == trails.end()) continue;
    Trail& trail = it->second;
    if (trail.latest && s->receive_ns < trail.kept_ns + period) {
      trail.newest = std::move(*s);
      continue;
    }
    trail.newest.reset();
    keep(trail, *s);
    trail.kept_ns = s->receive_ns;
  }
  for (auto& [key, trail] : trails) {
    if (trail.newest) keep(trail, *trail.newest);
    if (!trail.latest) {
      // Nothing within the history: the vehicle was last heard long before, and is shown there.
      for (const recording::Sample& s : reader_.latest(telemetry, trail.last.receive_ns)) {
        if (s.key != key || s.kind != recording::SampleKind::data) continue;
        try {
          trail.latest = station::from_msg(replay::decode_or_throw<msg::Telemetry>(reader_, s));
          trail.latest_ns = s.receive_ns;
        } catch (const std::exception& e) {
          note(e);
        }
      }
    }
    if (!trail.latest) {
      out.samples.erase(key);
      continue;
    }
    station::VehicleStatus v;
    v.telemetry = std::move(*trail.latest);
    v.last_seen = ago(trail.latest_ns);
    v.first_seen = v.last_seen;
    v.samples = trail.samples->size();
    const double silent_s = static_cast<double>(t - trail.latest_ns) * 1e-9;
    if (trail.last.kind != recording::SampleKind::data) {
      v.link = station::Link::lost;
      v.link_reason = trail.last.kind == recording::SampleKind::disposed ? "left: it disposed its telemetry"
                                                                          : "liveliness lost: no live telemetry writer";
    } else if (silent_s > config_.stale_s) {
      v.link = station::Link::lost;
      v.link_reason = "telemetry stale: none for " + std::to_string(static_cast<int>(silent_s)) + " s";
    }
    v.progress.plan_id = v.telemetry.plan_id;
    v.progress.waypoint_index = v.telemetry.waypoint_index;
    if (const auto p = out.plans.find(v.telemetry.vehicle_id);
        p != out.plans.end() && p->second.plan_id == v.telemetry.plan_id) {
      v.progress.total = p->second.waypoints.size();
      v.progress.complete = v.telemetry.waypoint_index >= 0 &&
                            static_cast<std::size_t>(v.telemetry.waypoint_index) >= v.progress.total;
    }
    out.vehicles.push_back(std::move(v));
  }
  std::sort(out.vehicles.begin(), out.vehicles.end(),
            [](const auto& a, const auto& b) { return a.telemetry.vehicle_id < b.telemetry.vehicle_id; });

  for (const recording::Sample& s : reader_.latest(topic_name<msg::AnomalyReport>(), t)) {
    if (s.kind != recording::SampleKind::data) continue;
    try {
      out.reports.push_back(inspection::from_msg(replay::decode_or_throw<msg::AnomalyReport>(reader_, s), mission_id()));
    } catch (const std::exception& e) {
      note(e);
    }
  }

  std::map<field::PanelId, report_store::PanelSeen> seen;
  const auto end = std::upper_bound(covered_.begin(), covered_.end(), t,
                                    [](Nanoseconds when, const Covered& c) { return when < c.t; });
  for (auto it = covered_.begin(); it != end; ++it) {
    const report_store::PanelSighting& p = it->sighting;
    auto [entry, fresh] = seen.try_emplace(p.panel, report_store::PanelSeen{.panel = p.panel,
                                                                            .first_seen_s = p.stamp_s,
                                                                            .best_gsd_m_per_px = p.gsd_m_per_px,
                                                                            .times_seen = 0});
    entry->second.best_gsd_m_per_px = std::min(entry->second.best_gsd_m_per_px, p.gsd_m_per_px);
    ++entry->second.times_seen;
  }
  for (auto& [panel, p] : seen) out.seen.push_back(p);
  return out;
}

std::optional<inspection::Frame> RecordingTimeline::frame(const std::string& vehicle_id, Nanoseconds t) const {
  for (const recording::Sample& s : reader_.latest(topic_name<msg::CameraFrame>(), t, false)) {
    if (s.key != vehicle_id || s.kind != recording::SampleKind::data) continue;
    // The payload of this one frame only: one more indexed look-up at its own time.
    auto cursor = reader_.cursor({.topics = {topic_name<msg::CameraFrame>()},
                                  .keys = {vehicle_id},
                                  .from = s.receive_ns,
                                  .to = s.receive_ns,
                                  .payload = true});
    while (auto full = cursor.next()) {
      if (full->id != s.id) continue;
      try {
        return inspection::from_msg(replay::decode_or_throw<msg::CameraFrame>(reader_, *full));
      } catch (const std::exception& e) {
        if (problems_.size() < kMaxProblems) problems_.push_back(e.what());
      }
    }
  }
  return std::nullopt;
}

std::optional<Nanoseconds> RecordingTimeline::first_sighting(const std::string& report_id) const {
  const auto it = sighted_.find(report_id);
  return it == sighted_.end() ? std::nullopt : std::optional(it->second);
}

std::vector<std::string> RecordingTimeline::problems() const {
  std::vector<std::string> out = reader_.problems();
  out.insert(out.end(), problems_.begin(), problems_.end());
  return out;
}

}  // namespace sunfleet::gui
