#include "sunfleet/inspection/inspector.hpp"

#include <algorithm>

#include "sunfleet/inspection/geolocate.hpp"
#include "sunfleet/log/log.hpp"

namespace sunfleet::inspection {

namespace {

report_store::WallTime wall_now() {
  return std::chrono::time_point_cast<std::chrono::milliseconds>(std::chrono::system_clock::now());
}

bool near_border(const cv::Rect& box, const camera::Intrinsics& in, int border_px) {
  return box.x < border_px || box.y < border_px || box.x + box.width > in.width - border_px ||
         box.y + box.height > in.height - border_px;
}

/// The bounding box (m) of the box's outline on the panel's plane; empty when a corner's ray misses it.
Eigen::AlignedBox2d footprint_on_panel(const field::Panel& panel, const Frame& f, const cv::Rect& box) {
  Eigen::AlignedBox2d out;
  for (const auto& corner : {cv::Point2d(box.x, box.y), cv::Point2d(box.x + box.width, box.y),
                             cv::Point2d(box.x + box.width, box.y + box.height), cv::Point2d(box.x, box.y + box.height)}) {
    const auto uv = on_panel_plane(panel, f.intrinsics, f.pose, {corner.x, corner.y});
    if (!uv) return {};
    out.extend(*uv);
  }
  return out;
}

}  // namespace

std::vector<Located> locate(const field::Field& field, const field::FieldIndex& index, const Frame& frame,
                            std::span<const detector::Detection> detections, int border_px) {
  std::vector<Located> out;
  for (std::size_t i = 0; i < detections.size(); ++i) {
    const detector::Detection& d = detections[i];
    if (near_border(d.box, frame.intrinsics, border_px)) continue;
    const auto hit = geolocate(index, frame.intrinsics, frame.pose, d.centre_px);
    if (!hit) continue;
    const Eigen::AlignedBox2d footprint = footprint_on_panel(field::panel(field, hit->id), frame, d.box);
    out.push_back({.sighting = {.vehicle_id = frame.vehicle_id,
                                .frame_seq = frame.frame_seq,
                                .stamp_s = frame.stamp_s,
                                .anomaly_class = d.anomaly_class,
                                .panel = hit->id,
                                .uv = hit->uv,
                                .position = hit->point,
                                .extent_m = footprint.isEmpty() ? 0.0 : footprint.sizes().maxCoeff(),
                                .footprint = footprint,
                                .confidence = std::clamp(d.confidence, 0.0, 1.0),
                                .delta_t_c = d.anomaly_class == field::AnomalyClass::hot_spot
                                                 ? std::optional(d.delta_t_c)
                                                 : std::nullopt},
                   .detection = i});
  }
  return out;
}

Inspector::Inspector(const field::Field& field, std::string mission_id, report_store::ReportStore& store,
                     InspectorConfig config)
    : field_(field),
      index_(field_),
      store_(store),
      config_(config),
      detector_(config_.detector),
      merger_(std::move(mission_id), config_.merge) {
  if (config_.border_px < 0) throw std::invalid_argument("inspector: border_px must not be negative");
  if (!store_.mission(merger_.mission_id())) {
    store_.record_mission({.id = merger_.mission_id(),
                           .name = merger_.mission_id(),
                           .field_name = field_.name,
                           .started = wall_now(),
                           .ended = std::nullopt,
                           .state = report_store::MissionState::running});
  }
  const auto stored = store_.reports(merger_.mission_id());
  for (const report_store::Report& r : stored) merger_.restore(r, store_.observations(r.id));
  const auto pending = store_.pending_sightings(merger_.mission_id());
  merger_.restore_pending(pending);
  if (!stored.empty() || !pending.empty()) {
    log::get("inspection")
        ->info("mission {}: took up {} stored reports and {} sightings not yet reported from {}",
               merger_.mission_id(), stored.size(), pending.size(), store_.path().string());
  }
}

FrameOutcome Inspector::ingest(const Frame& frame, const FrameSeen& seen) {
  detector::Image image;
  try {
    image = decode(frame);
  } catch (const BadFrame& e) {
    log::get("inspection")->warn("skipped {}", e.what());
    return {.used = false, .problem = e.what()};
  }
  batch_.vehicles[frame.vehicle_id] = wall_now();
  merger_.saw_frame(frame.vehicle_id, frame.frame_seq);
  const std::vector<detector::Detection> detections = detector_.detect(image);
  const std::vector<Located> located = locate(field_, index_, frame, detections, config_.border_px);
  for (const Located& l : located) {
    const Merged m = merger_.add(l.sighting);
    if (!m.best) continue;
    const detector::Detection& d = detections[l.detection];
    merger_.set_thumbnail(m.report_id, thumbnail(image, d.box, d.confidence, config_.thumbnail_min_px));
  }
  auto covered = covered_panels(field_, frame.intrinsics, frame.pose, frame.stamp_s, config_.coverage);
  const std::size_t panels = covered.size();
  batch_.panels.insert(batch_.panels.end(), covered.begin(), covered.end());
  if (seen) seen(image, detections);
  return {.used = true,
          .problem = {},
          .detections = detections.size(),
          .sightings = located.size(),
          .panels_covered = panels};
}

std::vector<report_store::Report> Inspector::flush(Frames frames) {
  Changes changes = merger_.take_changes(frames);
  for (auto& s : changes.summaries) batch_.summaries.push_back(std::move(s));
  batch_.observations.insert(batch_.observations.end(), changes.observations.begin(), changes.observations.end());
  for (auto& r : changes.reports) batch_.changed.insert_or_assign(r.id, std::move(r));
  batch_.unconfirmed.insert(batch_.unconfirmed.end(), changes.unconfirmed.begin(), changes.unconfirmed.end());
  batch_.settled.insert(batch_.settled.end(), changes.settled.begin(), changes.settled.end());
  if (batch_.vehicles.empty() && batch_.summaries.empty() && batch_.panels.empty() && batch_.unconfirmed.empty() &&
      batch_.settled.empty()) {
    return {};
  }

  report_store::Transaction tx = store_.transaction();
  for (const auto& [id, seen] : batch_.vehicles) store_.record_vehicle(id, seen);
  for (const auto& s : batch_.summaries) store_.upsert_report(s);
  store_.add_observations(batch_.observations);
  // Kept first and settled after: a batch kept from a failed flush may hold both for one report.
  store_.add_pending_sightings(batch_.unconfirmed);
  store_.remove_pending_sightings(batch_.settled);
  store_.mark_panels_seen(merger_.mission_id(), batch_.panels);
  tx.commit();

  std::vector<report_store::Report> changed;
  changed.reserve(batch_.changed.size());
  for (auto& [id, r] : batch_.changed) changed.push_back(std::move(r));
  batch_ = Batch{};
  return changed;
}

}  // namespace sunfleet::inspection
