#include "sunfleet/planner/estimate.hpp"

#include <fmt/format.h>

namespace sunfleet::planner {

namespace {

struct Totals {
  std::size_t captures = 0, panels = 0;
  double flight_s = 0.0, energy_wh = 0.0;
};

Totals totals(const DronePlan& d) {
  Totals t;
  for (const Sortie& s : d.sorties) {
    t.captures += s.captures;
    t.panels += s.panels;
    t.flight_s += s.duration_s;
    t.energy_wh += s.energy_wh;
  }
  return t;
}

std::string clock(double s) {
  const long whole = std::lround(s);
  return fmt::format("{}:{:02}:{:02}", whole / 3600, whole / 60 % 60, whole % 60);
}

}  // namespace

nlohmann::json estimate_json(const FleetPlan& plan) {
  nlohmann::json drones = nlohmann::json::array();
  Totals all;
  for (const DronePlan& d : plan.drones) {
    const Totals t = totals(d);
    all.captures += t.captures;
    all.flight_s += t.flight_s;
    all.energy_wh += t.energy_wh;
    nlohmann::json sorties = nlohmann::json::array();
    for (const Sortie& s : d.sorties) {
      sorties.push_back({{"start_s", s.start_s},
                         {"duration_s", s.duration_s},
                         {"energy_wh", s.energy_wh},
                         {"captures", s.captures},
                         {"distance_m", s.distance_m},
                         {"lines", s.lines.size()},
                         {"panels", s.panels},
                         {"waypoints", s.waypoints.size()}});
    }
    nlohmann::json drone = {{"id", d.drone.id},
                            {"home", {d.drone.home.x(), d.drone.home.y()}},
                            {"end_s", d.end_s},
                            {"captures", t.captures},
                            {"flight_time_s", t.flight_s},
                            {"energy_wh", t.energy_wh},
                            {"panels", t.panels},
                            {"sorties", std::move(sorties)}};
    if (!d.idle_reason.empty()) drone["idle_reason"] = d.idle_reason;
    drones.push_back(std::move(drone));
  }
  const Sweep& s = plan.sweep;
  nlohmann::json unreachable = nlohmann::json::array();
  for (const Unreachable& u : s.unreachable) {
    unreachable.push_back({{"panel_id", field::to_string(u.panel)}, {"zone", u.zone}, {"reason", reason(u)}});
  }
  return {{"panels", plan.panels},
          {"unreachable", std::move(unreachable)},
          {"lines", s.lines.size()},
          {"blocks", s.blocks},
          {"height_m", s.height_m},
          {"capture_spacing_m", s.capture_spacing_m},
          {"speed_mps", s.speed_mps},
          {"gsd_centre_m_per_px", s.gsd_centre_m_per_px},
          {"gsd_worst_m_per_px", s.gsd_worst_m_per_px},
          {"hover_power_w", plan.hover_power_w},
          {"captures", all.captures},
          {"flight_time_s", all.flight_s},
          {"energy_wh", all.energy_wh},
          {"end_s", plan.end_s},
          {"lower_bound_s", plan.lower_bound_s},
          {"drones", std::move(drones)}};
}

std::string estimate_table(const FleetPlan& plan) {
  const Sweep& s = plan.sweep;
  std::string out = fmt::format(
      "{} panels in {} lines ({} blocks); camera {:.2f} m above the panels, a frame every {:.2f} m at {:.1f} "
      "m/s\n"
      "ground resolution {:.2f} cm/px at the image centre, {:.2f} cm/px at worst on a panel corner\n"
      "mission ends after {} (lower bound {}); hover power {:.0f} W\n\n",
      plan.panels, s.lines.size(), s.blocks, s.height_m, s.capture_spacing_m, s.speed_mps,
      100.0 * s.gsd_centre_m_per_px, 100.0 * s.gsd_worst_m_per_px, clock(plan.end_s),
      clock(plan.lower_bound_s), plan.hover_power_w);
  if (!s.unreachable.empty()) {
    // Right under the sweep's figures: the operator must know before dispatch what will not be seen.
    std::string panels;
    for (const Unreachable& u : s.unreachable) {
      panels += fmt::format("{}{} ({})", panels.empty() ? "" : ", ", field::to_string(u.panel), reason(u));
    }
    out.insert(out.size() - 1, fmt::format("{}, no view from outside the zone shows them at the resolution: {}\n",
                                           unreachable_summary(s.unreachable), panels));
  }
  out += fmt::format("{:<12} {:>6} {:>9} {:>9} {:>8} {:>7} {:>9} {:>9} {:>6}\n", "drone", "sortie", "start",
                     "duration", "energy", "panels", "captures", "distance", "wps");
  for (const DronePlan& d : plan.drones) {
    if (d.sorties.empty()) out += fmt::format("{:<12} {:>6}  idle: {}\n", d.drone.id, "-", d.idle_reason);
    for (std::size_t k = 0; k < d.sorties.size(); ++k) {
      const Sortie& so = d.sorties[k];
      out += fmt::format("{:<12} {:>6} {:>9} {:>9} {:>6.2f}Wh {:>7} {:>9} {:>8.0f}m {:>6}\n", d.drone.id,
                         k + 1, clock(so.start_s), clock(so.duration_s), so.energy_wh, so.panels, so.captures,
                         so.distance_m, so.waypoints.size());
    }
  }
  return out;
}

}  // namespace sunfleet::planner
