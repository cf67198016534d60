#include "sunfleet/station/fleet.hpp"

#include <stdexcept>
#include <utility>

namespace sunfleet::station {

std::string_view to_string(Link link) {
  switch (link) {
    case Link::online: return "online";
    case Link::degraded: return "degraded";
    case Link::lost: return "lost";
  }
  return "unknown";
}

std::string_view to_string(FleetEventKind kind) {
  switch (kind) {
    case FleetEventKind::discovered: return "discovered";
    case FleetEventKind::state_changed: return "state_changed";
    case FleetEventKind::progress: return "progress";
    case FleetEventKind::degraded: return "degraded";
    case FleetEventKind::lost: return "lost";
    case FleetEventKind::reappeared: return "reappeared";
    case FleetEventKind::duplicate_id: return "duplicate_id";
    case FleetEventKind::duplicate_resolved: return "duplicate_resolved";
  }
  return "unknown";
}

namespace {

std::string milliseconds(std::chrono::steady_clock::duration d) {
  return std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(d).count()) + " ms";
}

}  // namespace

FleetRegistry::FleetRegistry(RegistryConfig config) : config_(config) {
  if (config_.degraded_after.count() <= 0) {
    throw std::invalid_argument("fleet registry: degraded_after must be positive, got " +
                                milliseconds(config_.degraded_after));
  }
  if (config_.lost_after < config_.degraded_after) {
    throw std::invalid_argument("fleet registry: lost_after (" + milliseconds(config_.lost_after) +
                                ") must not be shorter than degraded_after (" +
                                milliseconds(config_.degraded_after) + ")");
  }
}

void FleetRegistry::ingest(const Telemetry& sample, TimePoint now, std::optional<StreamKey> stream,
                           std::optional<WriterKey> writer) {
  if (sample.vehicle_id.empty()) {
    throw std::invalid_argument("fleet registry: telemetry sample without a vehicle id");
  }
  bool changed = false;
  {
    const std::lock_guard lock(mutex_);
    if (stream) streams_[*stream] = sample.vehicle_id;
    // A record may exist without samples, made by set_plan() for a vehicle not heard yet.
    Record& record = vehicles_[sample.vehicle_id];
    VehicleStatus& status = record.status;
    const bool is_new = status.samples == 0;
    const bool was_away = status.link != Link::online;
    const FlightState state_before = status.telemetry.state;
    const bool progressed = status.telemetry.plan_id != sample.plan_id ||
                            status.telemetry.waypoint_index != sample.waypoint_index;
    const std::size_t queued = events_.size();

    status.telemetry = sample;
    status.last_seen = now;
    ++status.samples;
    if (is_new) status.first_seen = now;
    status.link = Link::online;
    status.link_reason.clear();
    update_progress(record);

    if (is_new) {
      push(FleetEventKind::discovered, record, now);
    } else if (was_away) {
      push(FleetEventKind::reappeared, record, now);
    }
    if (writer) track_writer(record, *writer, now);
    if (!is_new && state_before != sample.state) {
      push(FleetEventKind::state_changed, record, now, state_before);
    }
    if (!is_new && progressed) push(FleetEventKind::progress, record, now);
    changed = events_.size() > queued;
  }
  if (changed) queued_.notify_all();
}

void FleetRegistry::stream_ended(const StreamKey& stream, std::string_view reason, bool left,
                                 TimePoint now) {
  {
    const std::lock_guard lock(mutex_);
    const auto key = streams_.find(stream);
    if (key == streams_.end()) return;
    const auto it = vehicles_.find(key->second);
    if (it == vehicles_.end()) return;
    const Link link = it->second.status.link;
    if (left && link != Link::lost) {
      lose(it->second, std::string(reason), now);
    } else if (!left && link == Link::online) {
      degrade(it->second, std::string(reason), now);
    } else {
      return;
    }
  }
  queued_.notify_all();
}

void FleetRegistry::expire(TimePoint now) {
  bool any = false;
  {
    const std::lock_guard lock(mutex_);
    for (auto& [id, record] : vehicles_) {
      VehicleStatus& status = record.status;
      if (status.samples == 0) continue;
      const auto age = now - status.last_seen;
      if (status.link != Link::lost && age > config_.lost_after) {
        lose(record, "not heard for " + milliseconds(age) + " (link-loss time " +
                         milliseconds(config_.lost_after) + ")",
             now);
        any = true;
      } else if (status.link == Link::online && age > config_.degraded_after) {
        degrade(record, "telemetry late: none for " + milliseconds(age), now);
        any = true;
      }
      if (status.duplicate) {
        forget_old_changes(record, now);
        if (record.writer_changes.size() < 2) {
          status.duplicate = false;
          push(FleetEventKind::duplicate_resolved, record, now);
          any = true;
        }
      }
    }
  }
  if (any) queued_.notify_all();
}

void FleetRegistry::set_plan(const std::string& vehicle_id, const std::string& plan_id,
                             std::size_t waypoints) {
  const std::lock_guard lock(mutex_);
  Record& record = vehicles_[vehicle_id];
  record.plan_lengths[plan_id] = waypoints;
  record.plan_started = false;
  // A plan for a vehicle not heard yet leaves a record without samples; snapshot() skips it.
  if (record.status.samples > 0) update_progress(record);
}

std::vector<VehicleStatus> FleetRegistry::snapshot() const {
  const std::lock_guard lock(mutex_);
  std::vector<VehicleStatus> all;
  all.reserve(vehicles_.size());
  for (const auto& [id, record] : vehicles_) {
    if (record.status.samples > 0) all.push_back(record.status);
  }
  return all;
}

std::optional<VehicleStatus> FleetRegistry::find(const std::string& vehicle_id) const {
  const std::lock_guard lock(mutex_);
  const auto it = vehicles_.find(vehicle_id);
  if (it == vehicles_.end() || it->second.status.samples == 0) return std::nullopt;
  return it->second.status;
}

std::vector<FleetEvent> FleetRegistry::drain_events() {
  const std::lock_guard lock(mutex_);
  return std::exchange(events_, {});
}

std::vector<FleetEvent> FleetRegistry::wait_events(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  queued_.wait_for(lock, timeout, [&] { return !events_.empty(); });
  return std::exchange(events_, {});
}

void FleetRegistry::degrade(Record& record, std::string reason, TimePoint now) {
  record.status.link = Link::degraded;
  record.status.link_reason = reason;
  push(FleetEventKind::degraded, record, now, {}, std::move(reason));
}

void FleetRegistry::lose(Record& record, std::string reason, TimePoint now) {
  record.status.link = Link::lost;
  record.status.link_reason = reason;
  push(FleetEventKind::lost, record, now, {}, std::move(reason));
}

void FleetRegistry::forget_old_changes(Record& record, TimePoint now) {
  std::erase_if(record.writer_changes,
                [&](TimePoint t) { return now - t > config_.degraded_after; });
}

void FleetRegistry::track_writer(Record& record, const WriterKey& writer, TimePoint now) {
  const bool changed = record.last_writer && *record.last_writer != writer;
  record.last_writer = writer;
  if (changed) record.writer_changes.push_back(now);
  forget_old_changes(record, now);
  if (!record.status.duplicate && record.writer_changes.size() >= 2) {
    record.status.duplicate = true;
    push(FleetEventKind::duplicate_id, record, now, {},
         "two live vehicles publish telemetry as " + record.status.telemetry.vehicle_id +
             ": it is not commanded until one of them stops");
  }
}

void FleetRegistry::push(FleetEventKind kind, const Record& record, TimePoint now,
                         std::optional<FlightState> previous, std::string reason) {
  const VehicleStatus& status = record.status;
  events_.push_back({.kind = kind,
                     .vehicle_id = status.telemetry.vehicle_id,
                     .at = now,
                     .stamp_s = status.telemetry.stamp_s,
                     .state = status.telemetry.state,
                     .previous = previous,
                     .progress = status.progress,
                     .reason = std::move(reason)});
}

void FleetRegistry::update_progress(Record& record) {
  const Telemetry& t = record.status.telemetry;
  PlanProgress& p = record.status.progress;
  p.plan_id = t.plan_id;
  p.waypoint_index = t.waypoint_index;
  const auto length = record.plan_lengths.find(t.plan_id);
  p.total = length == record.plan_lengths.end() ? 0 : length->second;
  const auto total = static_cast<int>(p.total);
  if (t.waypoint_index >= 0 && t.waypoint_index < total) record.plan_started = true;
  p.complete = record.plan_started && total > 0 && t.waypoint_index >= total;
}

}  // namespace sunfleet::station
