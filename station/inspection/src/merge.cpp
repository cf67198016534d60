#include "sunfleet/inspection/merge.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sunfleet::inspection {

namespace {

/// How many times the extent of one reading of a thing the other's may be: a dropping on a crack
/// twice its length or more is two findings.
constexpr double kSameSize = 2.0;

/// The other class the detector reads the same small white mark as: a crack for a dropping, a
/// dropping for a crack; none for the other classes.
std::optional<field::AnomalyClass> other_reading(field::AnomalyClass c) {
  if (c == field::AnomalyClass::crack) return field::AnomalyClass::bird;
  if (c == field::AnomalyClass::bird) return field::AnomalyClass::crack;
  return std::nullopt;
}

std::string describe(const Sighting& s) {
  return "sighting in frame " + std::to_string(s.frame_seq) + " of " + s.vehicle_id;
}

/// Classes the detector sees in pieces where something lies on them or the glass ends.
bool breaks_up(field::AnomalyClass c) { return c == field::AnomalyClass::soiling || c == field::AnomalyClass::crack; }

Sighting as_sighting(const report_store::PendingSighting& p) {
  return {.vehicle_id = p.vehicle_id,
          .frame_seq = p.frame_seq,
          .stamp_s = p.stamp_s,
          .anomaly_class = p.anomaly_class,
          .panel = p.panel,
          .uv = p.panel_uv,
          .position = p.position,
          .extent_m = p.extent_m,
          .footprint = p.footprint,
          .confidence = p.confidence,
          .delta_t_c = p.delta_t_c};
}

}  // namespace

ReportMerger::ReportMerger(std::string mission_id, MergeConfig config)
    : mission_id_(std::move(mission_id)), config_(config) {
  if (mission_id_.empty()) throw std::invalid_argument("report merger: empty mission id");
  if (!(config_.tolerance_m >= 0.0) || !(config_.extent_fraction >= 0.0)) {
    throw std::invalid_argument("report merger: tolerance_m and extent_fraction must not be negative");
  }
  if (!(config_.dominance >= 1.0)) {
    throw std::invalid_argument("report merger: dominance must be at least 1, got " + std::to_string(config_.dominance));
  }
  if (config_.min_observations < 1) {
    throw std::invalid_argument("report merger: min_observations must be at least 1, got " +
                                std::to_string(config_.min_observations));
  }
}

std::string ReportMerger::prefix(field::PanelId panel, field::AnomalyClass c) const {
  std::string p = mission_id_;
  p += '/';
  p += field::to_string(panel);
  p += '/';
  p += field::to_string(c);
  p += '/';
  return p;
}

std::string ReportMerger::next_id(field::PanelId panel, field::AnomalyClass c) {
  const std::string p = prefix(panel, c);
  return p + std::to_string(++last_number_[p]);
}

void ReportMerger::restore(const report_store::Report& report,
                           std::span<const report_store::Observation> observations) {
  if (report.mission_id != mission_id_) {
    throw std::invalid_argument("report merger of mission " + mission_id_ + ": report " + report.id +
                                " belongs to mission " + report.mission_id);
  }
  if (entries_.contains(report.id)) {
    throw std::invalid_argument("report merger: report " + report.id + " restored twice");
  }
  Entry e{.report = report,
          .position_sum = report.position * report.observations,
          .uv_sum = report.panel_uv * report.observations,
          .best_confidence = report.thumbnail ? report.thumbnail->confidence : 0.0,
          .extent_m = report.extent_m,
          .confirmed = true,
          .frames = {},
          .pending = {},
          .sightings = {},
          .handed_out = 0};
  for (const auto& o : observations) e.frames.emplace(o.vehicle_id, o.frame_seq);
  reserve(report.id, report.panel, report.anomaly_class);
  by_panel_[{report.panel, report.anomaly_class}].push_back(report.id);
  entries_.emplace(report.id, std::move(e));
}

void ReportMerger::reserve(const std::string& id, field::PanelId panel, field::AnomalyClass c) {
  // An id of this scheme reserves its number; any other id (another station's) reserves none.
  const std::string p = prefix(panel, c);
  if (id.starts_with(p)) {
    const std::string tail = id.substr(p.size());
    if (!tail.empty() && tail.find_first_not_of("0123456789") == std::string::npos && tail.size() < 9) {
      int& last = last_number_[p];
      last = std::max(last, std::stoi(tail));
    }
  }
}

void ReportMerger::restore_pending(std::span<const report_store::PendingSighting> sightings) {
  for (const report_store::PendingSighting& p : sightings) {
    if (p.mission_id != mission_id_) {
      throw std::invalid_argument("report merger of mission " + mission_id_ + ": pending sighting of report " +
                                  p.report_id + " belongs to mission " + p.mission_id);
    }
    const Sighting s = as_sighting(p);
    const auto it = entries_.find(p.report_id);
    Entry* e = it == entries_.end() ? nullptr : &it->second;
    if (!e) {
      reserve(p.report_id, p.panel, p.anomaly_class);
      e = &create(p.report_id, s);
    } else if (e->confirmed) {
      throw std::invalid_argument("report merger: pending sighting of report " + p.report_id +
                                  ", which is confirmed");
    } else if (e->report.panel != p.panel || e->report.anomaly_class != p.anomaly_class) {
      throw std::invalid_argument("report merger: pending sightings of report " + p.report_id +
                                  " on different panels or of different classes");
    }
    if (e->frames.contains({s.vehicle_id, s.frame_seq})) continue;
    accumulate(*e, s);
    e->handed_out = e->sightings.size();
  }
  // Their thumbnails were not kept: the next sighting of each cuts one.
  for (auto& [id, e] : entries_) {
    if (!e.confirmed) e.best_confidence = 0.0;
  }
}

double ReportMerger::gate(double extent_a, double extent_b, field::AnomalyClass c) const {
  // A hot region is seen whole (the detector joins no pieces of it), so a hot spot much smaller
  // than one beside it is another: a hot cell next to a hot substring.
  const double extent = c == field::AnomalyClass::hot_spot ? std::min(extent_a, extent_b) : std::max(extent_a, extent_b);
  return config_.tolerance_m + config_.extent_fraction * extent;
}

bool ReportMerger::piece_of(const Sighting& s, const Entry& e) const {
  const Eigen::AlignedBox2d& whole = e.report.footprint;
  if (s.footprint.isEmpty() || whole.isEmpty() || !breaks_up(s.anomaly_class)) return false;
  return s.extent_m <= e.extent_m ? whole.contains(s.uv) : s.footprint.contains(e.report.panel_uv);
}

ReportMerger::Entry* ReportMerger::nearest(const Sighting& s) {
  const auto candidates = by_panel_.find({s.panel, s.anomaly_class});
  if (candidates == by_panel_.end()) return nullptr;
  Entry* best = nullptr;
  double best_distance = std::numeric_limits<double>::infinity();
  for (const std::string& id : candidates->second) {
    Entry& e = entries_.at(id);
    const double d = (e.report.panel_uv - s.uv).norm();
    if ((d <= gate(s.extent_m, e.extent_m, s.anomaly_class) || piece_of(s, e)) && d < best_distance) {
      best = &e;
      best_distance = d;
    }
  }
  return best;
}

Merged ReportMerger::add(const Sighting& s) {
  if (!(s.confidence >= 0.0 && s.confidence <= 1.0)) {
    throw std::invalid_argument(describe(s) + ": confidence must be in [0, 1], got " + std::to_string(s.confidence));
  }
  if (!s.uv.allFinite() || !s.position.allFinite() || !std::isfinite(s.stamp_s) || !(s.extent_m >= 0.0)) {
    throw std::invalid_argument(describe(s) + ": position, stamp and extent must be finite numbers");
  }
  saw_frame(s.vehicle_id, s.frame_seq);
  Entry* e = nearest(s);
  if (e && e->frames.contains({s.vehicle_id, s.frame_seq})) return {.report_id = e->report.id, .repeated = true};
  if (!e) {
    const std::string id = next_id(s.panel, s.anomaly_class);
    e = &create(id, s);
  }
  const bool best = accumulate(*e, s);
  return {.report_id = e->report.id, .best = best, .repeated = false};
}

void ReportMerger::saw_frame(const std::string& vehicle_id, std::uint64_t frame_seq) {
  // The last one, not the highest: a restarted vehicle counts its frames from the start again.
  latest_frame_[vehicle_id] = frame_seq;
}

ReportMerger::Entry& ReportMerger::create(const std::string& id, const Sighting& s) {
  by_panel_[{s.panel, s.anomaly_class}].push_back(id);
  Entry& e = entries_[id];
  e.report = {.id = id,
              .mission_id = mission_id_,
              .anomaly_class = s.anomaly_class,
              .panel = s.panel,
              .position = s.position,
              .panel_uv = s.uv,
              .confidence = 0.0,
              .observations = 0,
              .first_seen_s = s.stamp_s,
              .last_seen_s = s.stamp_s,
              .first_vehicle = s.vehicle_id,
              .thumbnail = std::nullopt};
  return e;
}

bool ReportMerger::accumulate(Entry& e, const Sighting& s) {
  report_store::Report& r = e.report;
  e.frames.emplace(s.vehicle_id, s.frame_seq);
  e.position_sum += s.position;
  e.uv_sum += s.uv;
  ++r.observations;
  r.position = e.position_sum / r.observations;
  r.panel_uv = e.uv_sum / r.observations;
  // The mean of the sightings' calibrated confidences: frames of one anomaly are not independent
  // draws (the same shape seen from nearly the same place), so multiplying their doubts away
  // would say 1.00 of everything.
  r.confidence += (s.confidence - r.confidence) / r.observations;
  if (s.stamp_s < r.first_seen_s) {
    r.first_seen_s = s.stamp_s;
    r.first_vehicle = s.vehicle_id;
  }
  r.last_seen_s = std::max(r.last_seen_s, s.stamp_s);
  e.extent_m = std::max(e.extent_m, s.extent_m);
  r.footprint.extend(s.footprint);
  if (s.delta_t_c) r.delta_t_c = std::max(r.delta_t_c.value_or(*s.delta_t_c), *s.delta_t_c);

  Pending& p = e.pending;
  if (p.count == 0 || s.stamp_s < p.first_s) {
    p.first_s = s.stamp_s;
    p.first_vehicle = s.vehicle_id;
  }
  p.last_s = p.count == 0 ? s.stamp_s : std::max(p.last_s, s.stamp_s);
  ++p.count;
  p.position_sum += s.position;
  p.uv_sum += s.uv;
  p.observations.push_back({.report_id = r.id,
                            .vehicle_id = s.vehicle_id,
                            .frame_seq = s.frame_seq,
                            .stamp_s = s.stamp_s,
                            .position = s.position,
                            .confidence = s.confidence});
  if (!e.confirmed) {
    e.sightings.push_back({.report_id = r.id,
                         .mission_id = mission_id_,
                         .anomaly_class = s.anomaly_class,
                         .panel = s.panel,
                         .vehicle_id = s.vehicle_id,
                         .frame_seq = s.frame_seq,
                         .stamp_s = s.stamp_s,
                         .position = s.position,
                         .panel_uv = s.uv,
                         .extent_m = s.extent_m,
                         .footprint = s.footprint,
                         .confidence = s.confidence,
                         .delta_t_c = s.delta_t_c});
  }

  const bool best = s.confidence > e.best_confidence;
  if (best) e.best_confidence = s.confidence;
  return best;
}

void ReportMerger::set_thumbnail(std::string_view report_id, report_store::Thumbnail thumbnail) {
  const auto it = entries_.find(std::string(report_id));
  if (it == entries_.end()) throw std::invalid_argument("report merger: no report " + std::string(report_id));
  it->second.report.thumbnail = std::move(thumbnail);
  it->second.pending.new_thumbnail = true;
}

std::vector<std::string> ReportMerger::join_pieces() {
  const auto one_thing = [](const Entry& a, const Entry& b) {
    const Eigen::AlignedBox2d &fa = a.report.footprint, &fb = b.report.footprint;
    if ((a.confirmed && b.confirmed) || fa.isEmpty() || fb.isEmpty()) return false;
    const bool within = a.report.anomaly_class == field::AnomalyClass::crack && (fa.contains(fb) || fb.contains(fa));
    return within || (fa.contains(b.report.panel_uv) && fb.contains(a.report.panel_uv));
  };
  std::vector<std::string> handed_out;
  for (auto& [key, ids] : by_panel_) {
    if (!breaks_up(key.second)) continue;
    // Joining grows the keeper's footprint, so after each join the pairs are looked at afresh.
    const auto pair = [&]() -> std::optional<std::pair<Entry*, Entry*>> {
      for (std::size_t i = 0; i < ids.size(); ++i) {
        for (std::size_t j = i + 1; j < ids.size(); ++j) {
          Entry &a = entries_.at(ids[i]), &b = entries_.at(ids[j]);
          if (one_thing(a, b)) return std::pair{&a, &b};
        }
      }
      return std::nullopt;
    };
    while (auto found = pair()) {
      auto [whole, piece] = *found;
      if (piece->confirmed || (!whole->confirmed && evidence(*piece) > evidence(*whole))) std::swap(whole, piece);
      const std::string piece_id = piece->report.id;
      if (piece->handed_out > 0) handed_out.push_back(piece_id);
      take_in(*whole, piece_id);
      std::erase(ids, piece_id);
    }
  }
  return handed_out;
}

void ReportMerger::take_in(Entry& whole, const std::string& piece_id) {
  Entry& piece = entries_.at(piece_id);
  const bool better_thumbnail = piece.report.thumbnail && piece.best_confidence > whole.best_confidence;
  const double best_confidence = better_thumbnail ? piece.best_confidence : whole.best_confidence;
  for (const report_store::PendingSighting& p : piece.sightings) {
    const Sighting s = as_sighting(p);
    if (whole.frames.contains({s.vehicle_id, s.frame_seq})) {
      // The other piece of one frame: the frame is counted once, its outline whole.
      whole.report.footprint.extend(s.footprint);
      whole.extent_m = std::max(whole.extent_m, s.extent_m);
    } else {
      accumulate(whole, s);
    }
  }
  whole.best_confidence = best_confidence;
  if (better_thumbnail) {
    whole.report.thumbnail = std::move(piece.report.thumbnail);
    whole.pending.new_thumbnail = true;
  }
  entries_.erase(piece_id);
}

double ReportMerger::evidence(const Entry& e) { return e.report.confidence * e.report.observations; }

bool ReportMerger::open(const Entry& a, const Entry& b, bool ended) const {
  const auto in_view = [&](const Entry& e) {
    return std::ranges::any_of(latest_frame_, [&](const auto& latest) { return e.frames.contains(latest); });
  };
  return !ended && (in_view(a) || in_view(b));
}

bool ReportMerger::same_thing(const Entry& e, const Entry& other) const {
  if ((other.report.panel_uv - e.report.panel_uv).norm() > gate(e.extent_m, other.extent_m, e.report.anomaly_class)) return false;
  const auto [small, large] = std::minmax(e.extent_m, other.extent_m);
  return large <= kSameSize * small;
}

bool ReportMerger::confirmable(const Entry& e, bool ended) const {
  if (e.confirmed) return true;
  if (e.report.observations < config_.min_observations) return false;
  if (breaks_up(e.report.anomaly_class)) {
    for (const std::string& id : by_panel_.at({e.report.panel, e.report.anomaly_class})) {
      const Entry& other = entries_.at(id);
      if (&other != &e && other.report.footprint.intersects(e.report.footprint) && open(e, other, ended)) return false;
    }
  }
  const std::optional<field::AnomalyClass> rival_class = other_reading(e.report.anomaly_class);
  if (!rival_class) return true;
  const auto rivals = by_panel_.find({e.report.panel, *rival_class});
  if (rivals == by_panel_.end()) return true;
  for (const std::string& id : rivals->second) {
    const Entry& other = entries_.at(id);
    if (!same_thing(e, other)) continue;
    if (other.confirmed) {
      if (evidence(e) < config_.dominance * evidence(other)) return false;
      continue;
    }
    if (open(e, other, ended)) return false;
    // Of two readings equally sure, the class named first is taken, so that the outcome does
    // not depend on the order the reports are looked at in.
    if (evidence(other) > evidence(e) || (evidence(other) == evidence(e) && *rival_class < e.report.anomaly_class)) {
      return false;
    }
  }
  return true;
}

Changes ReportMerger::take_changes(Frames frames) {
  Changes changes;
  changes.settled = join_pieces();
  for (auto& [id, e] : entries_) e.confirmed = confirmable(e, frames == Frames::ended);
  for (auto& [id, e] : entries_) {
    Pending& p = e.pending;
    if (!e.confirmed) {
      const auto unsaved = e.sightings.begin() + static_cast<std::ptrdiff_t>(e.handed_out);
      changes.unconfirmed.insert(changes.unconfirmed.end(), unsaved, e.sightings.end());
      e.handed_out = e.sightings.size();
      continue;
    }
    if (e.handed_out > 0) changes.settled.push_back(id);
    e.sightings.clear();
    e.handed_out = 0;
    if (p.count == 0) continue;
    report_store::Report summary = e.report;
    summary.position = p.position_sum / p.count;
    summary.panel_uv = p.uv_sum / p.count;
    summary.observations = p.count;
    summary.first_seen_s = p.first_s;
    summary.last_seen_s = p.last_s;
    summary.first_vehicle = p.first_vehicle;
    summary.extent_m = e.extent_m;
    if (!p.new_thumbnail) summary.thumbnail.reset();
    changes.summaries.push_back(std::move(summary));
    changes.observations.insert(changes.observations.end(), p.observations.begin(), p.observations.end());
    changes.reports.push_back(e.report);
    p = Pending{};
  }
  return changes;
}

std::vector<report_store::Report> ReportMerger::reports() const {
  std::vector<report_store::Report> out;
  for (const auto& [id, e] : entries_) {
    if (confirmable(e)) out.push_back(e.report);
  }
  return out;
}

std::size_t ReportMerger::confirmed() const {
  std::size_t n = 0;
  for (const auto& [id, e] : entries_) n += confirmable(e) ? 1 : 0;
  return n;
}

}  // namespace sunfleet::inspection
