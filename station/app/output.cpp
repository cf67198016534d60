#include "output.hpp"

#include <chrono>
#include <iostream>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace sunfleet::station::app {
namespace {

using nlohmann::json;

json vector_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json progress_json(const PlanProgress& p) {
  return {{"plan_id", p.plan_id},
          {"waypoint_index", p.waypoint_index},
          {"total", p.total},
          {"complete", p.complete}};
}

std::string progress_text(const PlanProgress& p) {
  if (p.plan_id.empty()) return "no plan";
  const std::string total = p.total > 0 ? std::to_string(p.total) : "?";
  if (p.complete) return fmt::format("plan {} complete ({} waypoints)", p.plan_id, total);
  return fmt::format("plan {} to waypoint {}/{}", p.plan_id, p.waypoint_index + 1, total);
}

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

void line(const json& j) { std::cout << j.dump() << std::endl; }
void line(const std::string& text) { std::cout << text << std::endl; }

}  // namespace

void Output::vehicle(const VehicleStatus& v, TimePoint now) const {
  const Telemetry& t = v.telemetry;
  const double age_s = seconds(now - v.last_seen);
  if (json_) {
    line(json{{"type", "vehicle"},
              {"vehicle", t.vehicle_id},
              {"state", to_string(t.state)},
              {"link", to_string(v.link)},
              {"link_reason", v.link_reason},
              {"duplicate", v.duplicate},
              {"battery_percent", t.battery_percent},
              {"position_m", vector_json(t.position_m)},
              {"velocity_mps", vector_json(t.velocity_mps)},
              {"stamp_s", t.stamp_s},
              {"last_seen_age_s", age_s},
              {"samples", v.samples},
              {"progress", progress_json(v.progress)}});
    return;
  }
  line(fmt::format(
      "{:<12} {:<14} {:<8} battery {:5.1f} %  position ({:.2f}, {:.2f}, {:.2f}) m  "
      "last seen {:.2f} s ago (sim {:.2f} s)  {}{}{}",
      t.vehicle_id, to_string(t.state), to_string(v.link), t.battery_percent, t.position_m.x(),
      t.position_m.y(), t.position_m.z(), age_s, t.stamp_s, progress_text(v.progress),
      v.link_reason.empty() ? "" : "  (" + v.link_reason + ")",
      v.duplicate ? "  DUPLICATE ID: two vehicles publish as " + t.vehicle_id + ", not commanded" : ""));
}

void Output::event(const FleetEvent& e) const {
  if (json_) {
    json j{{"type", "event"},         {"event", to_string(e.kind)},
           {"vehicle", e.vehicle_id}, {"state", to_string(e.state)},
           {"stamp_s", e.stamp_s},    {"progress", progress_json(e.progress)}};
    if (e.previous) j["previous"] = to_string(*e.previous);
    if (!e.reason.empty()) j["reason"] = e.reason;
    line(j);
    return;
  }
  std::string what;
  switch (e.kind) {
    case FleetEventKind::discovered:
      what = fmt::format("discovered, {}", to_string(e.state));
      break;
    case FleetEventKind::state_changed:
      what = fmt::format("{} -> {}", e.previous ? to_string(*e.previous) : "?", to_string(e.state));
      break;
    case FleetEventKind::progress: what = progress_text(e.progress); break;
    case FleetEventKind::degraded: what = "degraded: " + e.reason; break;
    case FleetEventKind::lost: what = "LOST: " + e.reason; break;
    case FleetEventKind::reappeared: what = fmt::format("back, {}", to_string(e.state)); break;
    case FleetEventKind::duplicate_id: what = "DUPLICATE ID: " + e.reason; break;
    case FleetEventKind::duplicate_resolved: what = "one vehicle left under this id"; break;
  }
  line(fmt::format("[sim {:8.2f} s] {}: {}", e.stamp_s, e.vehicle_id, what));
}

void Output::dispatch(const DispatchResult& r) const {
  if (json_) {
    line(json{{"type", "dispatch"},
              {"vehicle", r.vehicle_id},
              {"plan_id", r.plan_id},
              {"outcome", to_string(r.outcome)},
              {"reason", r.reason},
              {"attempts", r.attempts},
              {"seconds", seconds(r.finished - r.started)}});
    return;
  }
  line(fmt::format("plan {} for {}: {}{}{} ({} attempt(s), {:.2f} s)", r.plan_id, r.vehicle_id,
                   to_string(r.outcome), r.reason.empty() ? "" : ": ", r.reason, r.attempts,
                   seconds(r.finished - r.started)));
}

void Output::command(const Command& c) const {
  if (json_) {
    line(json{{"type", "command"},
              {"vehicle", c.vehicle_id},
              {"command", to_string(c.kind)},
              {"seq", c.seq}});
    return;
  }
  line(fmt::format("command {} #{} sent to {}", to_string(c.kind), c.seq, c.vehicle_id));
}

void Output::result(std::string_view outcome, std::string_view detail, int exit_code) const {
  if (json_) {
    line(json{
        {"type", "result"}, {"outcome", outcome}, {"detail", detail}, {"exit_code", exit_code}});
    return;
  }
  line(fmt::format("{}{}{}", outcome, detail.empty() ? "" : ": ", detail));
}

}  // namespace sunfleet::station::app
