#include "sunfleet/mission/mission.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include <sunfleet/flight/trajectory.hpp>

namespace sunfleet::mission {

namespace {

/// A takeoff or resume the drone has not acted on after this long is sent again: the first may
/// have been refused while the drone was still settling, or lost with a link that came back.
constexpr auto kCommandRetry = std::chrono::seconds(3);
/// Dispatch rounds (each the station's attempts × ack timeout) a vehicle that is heard may leave
/// unanswered before it leaves the mission.
constexpr int kUnansweredRounds = 3;

using station::FlightState;
using station::VehicleStatus;

bool on_ground(FlightState s) { return s == FlightState::idle || s == FlightState::landed; }
/// Stages in which the mission watches the drone's telemetry for its next step.
bool followed(DroneStage s) {
  return s != DroneStage::unassigned && s != DroneStage::done && s != DroneStage::lost && s != DroneStage::left;
}
bool in_air_with_plan(FlightState s) { return s == FlightState::flying_plan || s == FlightState::holding; }
/// In the air and able to take a plan (a drone back from a lost link may be on its failsafe).
bool in_air_for_work(FlightState s) {
  return in_air_with_plan(s) || s == FlightState::failsafe || s == FlightState::returning_home;
}

std::string join_lines(const std::vector<std::size_t>& lines) {
  std::string out;
  for (const std::size_t l : lines) out += (out.empty() ? "" : ", ") + std::to_string(l);
  return out;
}

/// "R05-P01..R06-P12": the first and last panel of the lines.
std::string panel_range(const planner::Sweep& sweep, const std::vector<std::size_t>& lines) {
  std::optional<field::PanelId> lo, hi;
  for (const std::size_t l : lines) {
    for (const planner::RowSpan& r : sweep.lines.at(l).rows) {
      const field::PanelId a{static_cast<int>(r.row) + 1, r.first}, b{static_cast<int>(r.row) + 1, r.last};
      if (!lo || a < *lo) lo = a;
      if (!hi || b > *hi) hi = b;
    }
  }
  if (!lo) return "no panel";
  return field::to_string(*lo) + ".." + field::to_string(*hi);
}

const VehicleStatus* find(std::span<const VehicleStatus> fleet, const std::string& id) {
  for (const VehicleStatus& v : fleet) {
    if (v.telemetry.vehicle_id == id) return &v;
  }
  return nullptr;
}

std::vector<std::size_t> all_lines(const Assignment& a) {
  std::vector<std::size_t> out;
  for (const planner::Sortie& s : a.sorties) out.insert(out.end(), s.lines.begin(), s.lines.end());
  return out;
}

}  // namespace

std::string plan_id(std::string_view mission_id, std::string_view vehicle_id, int version) {
  std::string id(mission_id);
  id += '/';
  id += vehicle_id;
  id += "/v";
  id += std::to_string(version);
  return id;
}

station::Plan to_plan(const Assignment& a) {
  station::Plan p{.plan_id = a.plan_id, .waypoints = {}, .capture_spacing_m = 0.0};
  if (a.sorties.empty()) return p;
  const planner::Sortie& s = a.sorties.front();
  p.capture_spacing_m = s.capture_spacing_m;
  for (const planner::Waypoint& w : s.waypoints) {
    p.waypoints.push_back(
        {.position_m = w.position, .yaw_rad = w.yaw, .speed_mps = w.speed_mps, .capture = w.capture, .hold_s = 0.0});
  }
  return p;
}

std::string_view to_string(DroneStage stage) {
  switch (stage) {
    case DroneStage::unassigned: return "unassigned";
    case DroneStage::dispatching: return "dispatching";
    case DroneStage::restored: return "restored";
    case DroneStage::loaded: return "loaded";
    case DroneStage::flying: return "flying";
    case DroneStage::landing: return "landing";
    case DroneStage::done: return "done";
    case DroneStage::lost: return "lost";
    case DroneStage::left: return "left";
  }
  return "unknown";
}

std::string_view to_string(MissionPhase phase) {
  switch (phase) {
    case MissionPhase::running: return "running";
    case MissionPhase::paused: return "paused";
    case MissionPhase::finished: return "finished";
    case MissionPhase::aborted: return "aborted";
  }
  return "unknown";
}

std::string Reassignment::describe(const planner::Sweep& sweep) const {
  // Lines grouped by who gave and who took them, in line order of each group's first.
  std::vector<std::pair<std::pair<std::string, std::string>, std::vector<std::size_t>>> groups;
  for (const Move& m : moves) {
    const auto key = std::pair(m.from, m.to);
    const auto it = std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return g.first == key; });
    (it == groups.end() ? groups.emplace_back(key, std::vector<std::size_t>{}).second : it->second).push_back(m.line);
  }
  std::string out;
  for (const auto& [who, lines] : groups) {
    out += out.empty() ? "" : "; ";
    out += (lines.size() == 1 ? "line " : "lines ") + join_lines(lines) + " (" + panel_range(sweep, lines) + ") from " +
           (who.first.empty() ? std::string("nobody") : who.first) + " to " + who.second;
  }
  if (!given_up.empty()) {
    out += (out.empty() ? "" : "; ") + std::string("given up: lines ") + join_lines(given_up) + " (" +
           panel_range(sweep, given_up) + ")";
  }
  return out.empty() ? "nothing moved" : out;
}

Mission::Mission(const field::Field& field, planner::Sweep sweep, std::span<const planner::DroneSpec> drones,
                 MissionConfig config)
    : field_(field), sweep_(std::move(sweep)), router_(field_), config_(std::move(config)) {
  if (config_.mission_id.empty()) throw std::invalid_argument("mission: the mission id is empty");
  if (drones.empty()) throw std::invalid_argument("mission " + config_.mission_id + ": no drone");
  for (const planner::DroneSpec& d : drones) {
    Drone drone;
    drone.spec = d;
    if (!drones_.emplace(d.id, std::move(drone)).second) {
      throw std::invalid_argument("mission " + config_.mission_id + ": drone " + d.id + " given twice");
    }
  }
  for (const planner::SweepLine& l : sweep_.lines) {
    Line line;
    for (const planner::RowSpan& r : l.rows) {
      for (int i = r.first; i <= r.last; ++i) line.panels.push_back({static_cast<int>(r.row) + 1, i});
    }
    lines_.push_back(std::move(line));
  }
}

void Mission::assign(Drone& d, Assignment a) {
  for (const std::size_t l : all_lines(a)) {
    Line& line = lines_.at(l);
    line.owner = line.last_owner = d.spec.id;
    line.flown_at.reset();
  }
  d.assignment = std::move(a);
  d.saved = false;
  d.commanded_home = false;
  d.waiting_charge = false;
  d.rejoined = false;
  d.takeoff_sent.reset();
  d.resume_sent.reset();
  d.stage = DroneStage::dispatching;
}

Actions Mission::start(std::span<const planner::DronePlan> plans) {
  Actions out;
  for (const planner::DronePlan& p : plans) {
    const auto it = drones_.find(p.drone.id);
    if (it == drones_.end()) {
      throw std::invalid_argument("mission " + config_.mission_id + ": plan for " + p.drone.id +
                                  ", which is not in the mission");
    }
    Drone& d = it->second;
    if (p.sorties.empty()) {
      d.stage = DroneStage::done;
      out.notes.push_back(d.spec.id + " stays on its pad" + (p.idle_reason.empty() ? "" : ": " + p.idle_reason));
      continue;
    }
    assign(d, {.vehicle_id = d.spec.id,
               .version = 1,
               .issue = 0,
               .plan_id = plan_id(config_.mission_id, d.spec.id, 1),
               .home = d.spec.home,
               .sorties = p.sorties});
    out.dispatches.push_back({.assignment = *d.assignment, .saved = false});
  }
  issues_ = 1;
  return out;
}

void Mission::restore(std::span<const report_store::VehiclePlan> plans) {
  std::vector<Assignment> restored;
  for (const report_store::VehiclePlan& record : plans) {
    if (!drones_.contains(record.vehicle_id)) {
      throw std::invalid_argument("mission " + config_.mission_id + ": stored plan of " + record.vehicle_id +
                                  ", which is not in the mission");
    }
    restored.push_back(read_assignment(record, sweep_));
  }
  std::stable_sort(restored.begin(), restored.end(),
                   [](const Assignment& a, const Assignment& b) { return a.issue < b.issue; });
  for (Assignment& a : restored) {
    Drone& d = drones_.at(a.vehicle_id);
    issues_ = std::max(issues_, a.issue + 1);
    assign(d, std::move(a));
    d.saved = true;
    d.stage = DroneStage::restored;
  }
}

void Mission::panels_seen(std::span<const report_store::PanelSeen> seen,
                          std::span<const report_store::PendingSighting> pending) {
  std::set<field::PanelId> doubtful;
  for (const report_store::PendingSighting& s : pending) doubtful.insert(s.panel);
  unconfirmed_.clear();
  for (const report_store::PanelSeen& p : seen) {
    if (seen_.contains(p.panel)) continue;
    if (doubtful.contains(p.panel) && p.times_seen < config_.min_observations) {
      unconfirmed_.insert(p.panel);
      continue;
    }
    seen_.insert(p.panel);
  }
}

std::vector<field::PanelId> Mission::unconfirmed() const { return {unconfirmed_.begin(), unconfirmed_.end()}; }

bool Mission::covered(std::size_t line) const {
  return std::all_of(lines_[line].panels.begin(), lines_[line].panels.end(),
                     [&](const field::PanelId& p) { return seen_.contains(p); });
}

bool Mission::complete() const {
  for (std::size_t l = 0; l < lines_.size(); ++l) {
    if (!covered(l)) return false;
  }
  return true;
}

std::vector<field::PanelId> Mission::missing(std::size_t line) const {
  std::vector<field::PanelId> out;
  for (const field::PanelId& p : lines_.at(line).panels) {
    if (!seen_.contains(p)) out.push_back(p);
  }
  return out;
}

std::size_t Mission::end_waypoint(const Assignment& a, std::size_t line) {
  if (a.sorties.empty()) return std::string::npos;
  const auto& wps = a.sorties.front().waypoints;
  for (std::size_t k = wps.size(); k-- > 0;) {
    if (wps[k].line == static_cast<long>(line)) return k;
  }
  return std::string::npos;
}

void Mission::dispatched(const station::DispatchResult& result, TimePoint now) {
  const auto it = drones_.find(result.vehicle_id);
  if (it == drones_.end()) return;
  Drone& d = it->second;
  if (d.stage != DroneStage::dispatching || !d.assignment || d.assignment->plan_id != result.plan_id) return;
  d.saved = true;
  if (result.outcome == station::DispatchOutcome::accepted) {
    d.stage = DroneStage::loaded;
    d.unanswered = 0;
    return;
  }
  Actions ignored;  // the reason goes out with the next update's re-plan trigger
  if (result.outcome == station::DispatchOutcome::rejected) {
    release(d, DroneStage::left, "rejected plan " + result.plan_id + ": " + result.reason, now, ignored);
  } else if (++d.unanswered < kUnansweredRounds) {
    // A vehicle starved of CPU answers late, not never: counted as lost, it takes work again as
    // soon as its telemetry is heard, instead of leaving the mission for one slow moment.
    release(d, DroneStage::lost,
            fmt::format("did not answer plan {}, round {} of {}", result.plan_id, d.unanswered, kUnansweredRounds), now,
            ignored);
  } else {
    release(d, DroneStage::left,
            fmt::format("did not answer plan {} in {} rounds", result.plan_id, kUnansweredRounds), now, ignored);
  }
  for (std::string& note : ignored.notes) pending_notes_.push_back(std::move(note));
}

void Mission::release(Drone& d, DroneStage stage, const std::string& why, TimePoint now, Actions& out) {
  std::vector<std::size_t> given;
  for (std::size_t l = 0; l < lines_.size(); ++l) {
    if (lines_[l].owner == d.spec.id) {
      lines_[l].owner.clear();
      if (!covered(l)) given.push_back(l);
    }
  }
  d.stage = stage;
  const std::string reason = d.spec.id + " " + (stage == DroneStage::lost ? "lost" : "left") + " (" + why + ")";
  out.notes.push_back(reason + (given.empty() ? std::string(", nothing left to it to fly")
                                              : ", leaving lines " + join_lines(given) + " (" +
                                                    panel_range(sweep_, given) + ") uncovered"));
  if (!given.empty()) {
    pending_triggers_.push_back(reason);
    if (!pending_since_) pending_since_ = now;
  }
}

void Mission::rejoin(Drone& d, const VehicleStatus& v, Actions& out) {
  const FlightState s = v.telemetry.state;
  std::string what;
  if (!on_ground(s) && s != FlightState::landing && s != FlightState::taking_off) {
    // Whatever it flies was planned before its lines went to others: stop it until it is told.
    out.commands.push_back({.vehicle_id = d.spec.id, .kind = station::CommandKind::pause, .why = "back after it was lost"});
    what = ", paused until it is re-planned";
  }
  out.notes.push_back(d.spec.id + " is back (" + std::string(station::to_string(s)) +
                      (v.telemetry.plan_id.empty() ? std::string() : ", plan " + v.telemetry.plan_id) + ")" + what);
  d.stage = DroneStage::unassigned;
  d.rejoined = true;
  d.commanded_home = false;
}

Mission::Standing Mission::standing(const Assignment& a, const station::Telemetry& t) {
  const bool ours = t.plan_id == a.plan_id;
  const std::size_t size = a.sorties.empty() ? 0 : a.sorties.front().waypoints.size();
  return {.ours = ours, .flown = ours && t.waypoint_index >= 0 && static_cast<std::size_t>(t.waypoint_index) >= size};
}

bool Mission::released_on_link(Drone& d, const VehicleStatus* v, TimePoint now, Actions& out) {
  if (!v || v->link == station::Link::lost) {
    release(d, DroneStage::lost, v ? v->link_reason : "not seen", now, out);
    return true;
  }
  if (v->duplicate) {
    release(d, DroneStage::lost, "two live vehicles publish as " + d.spec.id, now, out);
    return true;
  }
  return false;
}

bool Mission::resend_restored(Drone& d, const station::Telemetry& t, Standing s, Actions& out) {
  const Assignment& a = *d.assignment;
  if (!s.ours) {
    out.notes.push_back(d.spec.id + " flies " + (t.plan_id.empty() ? std::string("no plan") : "plan " + t.plan_id) +
                        ", not its stored plan " + a.plan_id + ": sending it again");
    d.stage = DroneStage::dispatching;
    out.dispatches.push_back({.assignment = a, .saved = true});
    return true;
  }
  d.stage = on_ground(t.state) ? (s.flown ? DroneStage::landing : DroneStage::loaded) : DroneStage::flying;
  d.commanded_home = s.flown;
  return false;
}

bool Mission::take_off_loaded(Drone& d, const station::Telemetry& t, Standing s, TimePoint now, Actions& out) {
  const Assignment& a = *d.assignment;
  if (s.ours && !on_ground(t.state)) {
    d.stage = DroneStage::flying;
  } else if (on_ground(t.state) && !charged_for(a, t.battery_percent)) {
    // A later sortie is sent on landing; the vehicle swaps its pack on the home pad.
    if (!d.waiting_charge) {
      out.notes.push_back(fmt::format("{} waits on its pad for a fresh pack: {:.0f} % charge, the sortie needs {:.0f} %",
                                      d.spec.id, t.battery_percent, needed_percent(a)));
    }
    d.waiting_charge = true;
  } else if (on_ground(t.state) && (!d.takeoff_sent || now - *d.takeoff_sent > kCommandRetry)) {
    d.waiting_charge = false;
    d.takeoff_sent = now;
    out.commands.push_back({.vehicle_id = d.spec.id, .kind = station::CommandKind::takeoff, .why = "plan " + a.plan_id + " loaded"});
    return true;
  }
  return false;
}

bool Mission::back_on_the_ground(Drone& d, const station::Telemetry& t, Standing s, Actions& out) {
  if (!s.ours || !on_ground(t.state) || s.flown) return false;
  // On the ground with its plan unfinished: the vehicle restarted and took the plan up again
  // from the plan topic, or landed on a failsafe and heard the station again. It waits to be
  // told to take off.
  out.notes.push_back(d.spec.id + " holds " + d.assignment->plan_id + " on the ground, not started: it is told to take off again");
  d.stage = DroneStage::loaded;
  d.takeoff_sent.reset();
  return true;
}

void Mission::hand_back_passed_lines(const Drone& d, int waypoint_index, TimePoint now) {
  const Assignment& a = *d.assignment;
  const std::size_t reached = static_cast<std::size_t>(std::max(0, waypoint_index));
  for (const std::size_t l : a.sorties.front().lines) {
    Line& line = lines_[l];
    if (line.owner == d.spec.id && end_waypoint(a, l) < reached) {
      line.owner.clear();
      line.flown_at = now;
      ++line.attempts;
    }
  }
}

bool Mission::leaves_its_plan(Drone& d, const VehicleStatus& v, Standing s, TimePoint now, Actions& out) {
  const station::Telemetry& t = v.telemetry;
  if (t.battery_percent < config_.low_battery_percent) {
    std::ostringstream why;
    why << "battery low, " << t.battery_percent << " %";
    release(d, DroneStage::left, why.str(), now, out);
    return true;
  }
  if ((t.state == FlightState::returning_home || t.state == FlightState::landing) && !d.commanded_home) {
    // With a good battery that is its failsafe: it heard no station for its link timeout (the
    // link went, or this station restarted). It is not leaving: it is re-planned like a drone
    // back from a lost link.
    release(d, DroneStage::lost, std::string(station::to_string(t.state)) + " on its failsafe", now, out);
    rejoin(d, v, out);
    return true;
  }
  if (!s.ours && !on_ground(t.state) && t.state != FlightState::taking_off) {
    release(d, DroneStage::left, "flies " + (t.plan_id.empty() ? std::string("no plan") : "plan " + t.plan_id) +
                                     " instead of " + d.assignment->plan_id, now, out);
    return true;
  }
  return false;
}

void Mission::fly(Drone& d, const VehicleStatus& v, Standing s, TimePoint now, Actions& out) {
  const station::Telemetry& t = v.telemetry;
  if (s.ours) hand_back_passed_lines(d, t.waypoint_index, now);
  if (s.flown) {
    d.stage = DroneStage::landing;
    d.commanded_home = true;
    out.commands.push_back(
        {.vehicle_id = d.spec.id, .kind = station::CommandKind::land, .why = "sortie " + d.assignment->plan_id + " flown"});
    return;
  }
  if (leaves_its_plan(d, v, s, now, out)) return;
  // A vehicle that did not hear the station for a while holds mid-plan (failsafe, or this
  // station restarted); heard again it waits for a resume.
  if (s.ours && t.state == FlightState::holding && phase_ == MissionPhase::running &&
      (!d.resume_sent || now - *d.resume_sent > kCommandRetry)) {
    d.resume_sent = now;
    out.commands.push_back(
        {.vehicle_id = d.spec.id, .kind = station::CommandKind::resume, .why = "holding mid-plan " + d.assignment->plan_id});
  }
}

void Mission::next_sortie(Drone& d, Actions& out) {
  const Assignment& a = *d.assignment;
  if (a.sorties.size() <= 1) {
    d.stage = DroneStage::done;
    return;
  }
  Assignment next = a;
  next.sorties.erase(next.sorties.begin());
  next.version = a.version + 1;
  next.plan_id = plan_id(config_.mission_id, d.spec.id, next.version);
  assign(d, std::move(next));
  out.dispatches.push_back({.assignment = *d.assignment, .saved = false});
}

void Mission::follow(Drone& d, const VehicleStatus* v, TimePoint now, Actions& out) {
  const bool heard = v && v->link == station::Link::online && !v->duplicate;
  if (d.stage == DroneStage::lost && heard) {
    rejoin(d, *v, out);
    return;
  }
  if (!followed(d.stage) || released_on_link(d, v, now, out)) return;
  // Late is not lost: its lines stay its own, and nothing is decided on stale telemetry.
  if (v->link == station::Link::degraded || d.stage == DroneStage::dispatching) return;
  // Each step may move the drone on to the next stage, which is then looked at at once.
  const station::Telemetry& t = v->telemetry;
  const Standing s = standing(*d.assignment, t);
  if (d.stage == DroneStage::restored && resend_restored(d, t, s, out)) return;
  if (d.stage == DroneStage::loaded && take_off_loaded(d, t, s, now, out)) return;
  if (d.stage == DroneStage::flying) {
    if (!back_on_the_ground(d, t, s, out)) fly(d, *v, s, now, out);
    return;
  }
  // Idle is a vehicle restarted on its pad while it landed: down all the same.
  if (d.stage == DroneStage::landing && on_ground(t.state)) next_sortie(d, out);
}

double Mission::needed_percent(const Assignment& a) const {
  if (a.sorties.empty()) return 0.0;
  return 100.0 * a.sorties.front().energy_wh / config_.model.capacity_wh + config_.model.reserve_percent;
}

bool Mission::charged_for(const Assignment& a, double charge_percent) const {
  return charge_percent >= std::min(needed_percent(a), 100.0);
}

bool Mission::available(const Drone& d, const VehicleStatus* v) const {
  if (!v || v->link != station::Link::online || v->duplicate) return false;
  if (v->telemetry.battery_percent < config_.low_battery_percent) return false;
  const FlightState s = v->telemetry.state;
  switch (d.stage) {
    case DroneStage::unassigned:
    case DroneStage::done:
    case DroneStage::lost: return on_ground(s) || s == FlightState::holding || (d.rejoined && in_air_for_work(s));
    case DroneStage::loaded: return on_ground(s) || s == FlightState::taking_off;
    case DroneStage::flying: return in_air_with_plan(s) || s == FlightState::taking_off;
    default: return false;
  }
}

Mission::Unowned Mission::unowned_lines(TimePoint now, Actions& out) {
  Unowned u;
  std::vector<std::size_t>& orphans = u.orphans;
  std::vector<std::size_t>& given_up = u.given_up;
  for (std::size_t l = 0; l < lines_.size(); ++l) {
    Line& line = lines_[l];
    if (line.given_up || !line.owner.empty() || covered(l)) continue;
    if (line.flown_at && now - *line.flown_at < config_.settle) continue;
    if (line.attempts >= config_.max_attempts) {
      line.given_up = true;
      given_up.push_back(l);
      continue;
    }
    orphans.push_back(l);
  }
  if (!given_up.empty()) {
    out.notes.push_back("lines " + join_lines(given_up) + " (" + panel_range(sweep_, given_up) + ") flown " +
                        std::to_string(config_.max_attempts) + " times and still not covered: given up");
  }
  return u;
}

void Mission::settle_rejoined(std::span<const VehicleStatus> fleet, Actions& out) {
  pending_triggers_.clear();
  pending_since_.reset();
  if (phase_ != MissionPhase::running) return;
  // A drone back from a lost link with nothing left to fly is sent home, not left hovering.
  for (auto& [id, d] : drones_) {
    const VehicleStatus* v = find(fleet, id);
    if (!d.rejoined || !available(d, v)) continue;
    if (on_ground(v->telemetry.state)) {
      d.rejoined = false;
      d.stage = DroneStage::done;
    } else {
      send_home(d, v->telemetry.position_m, issues_++, out);
    }
  }
}

bool Mission::dispatch_pending(std::span<const VehicleStatus> fleet) const {
  return std::any_of(drones_.begin(), drones_.end(), [&](const auto& entry) {
    const VehicleStatus* v = find(fleet, entry.first);
    return entry.second.stage == DroneStage::dispatching && v && v->link == station::Link::online;
  });
}

std::vector<planner::DroneSpec> Mission::available_drones(std::span<const VehicleStatus> fleet) const {
  std::vector<planner::DroneSpec> specs;
  for (const auto& [id, d] : drones_) {
    const VehicleStatus* v = find(fleet, id);
    if (!available(d, v)) continue;
    planner::DroneSpec spec = d.spec;
    spec.charge_percent = std::clamp(v->telemetry.battery_percent, 0.0, 100.0);
    if (in_air_for_work(v->telemetry.state)) spec.airborne_at = v->telemetry.position_m;
    specs.push_back(std::move(spec));
  }
  return specs;
}

std::vector<std::size_t> Mission::lines_to_plan(const std::vector<std::size_t>& orphans,
                                                std::span<const planner::DroneSpec> specs) const {
  std::vector<std::size_t> lines = orphans;
  for (std::size_t l = 0; l < lines_.size(); ++l) {
    const std::string& owner = lines_[l].owner;
    if (!owner.empty() && std::any_of(specs.begin(), specs.end(), [&](const auto& s) { return s.id == owner; }))
      lines.push_back(l);
  }
  std::sort(lines.begin(), lines.end());
  return lines;
}

void Mission::hand_out(planner::DronePlan& p, int issue, Actions& out) {
  Drone& d = drones_.at(p.drone.id);
  if (p.sorties.empty()) {
    // Its lines went to others: a drone in the air flies home around the zones, one on the
    // ground stays there (its loaded plan is never started).
    for (Line& line : lines_) {
      if (line.owner == d.spec.id) line.owner.clear();
    }
    if (p.drone.airborne_at) {
      send_home(d, *p.drone.airborne_at, issue, out);
    } else {
      d.rejoined = false;
      d.stage = DroneStage::done;
    }
    return;
  }
  dispatch_next(d, std::move(p.sorties), issue, out);
}

void Mission::replan(std::span<const VehicleStatus> fleet, TimePoint now, Actions& out) {
  const Unowned unowned = unowned_lines(now, out);
  const std::vector<std::size_t>& orphans = unowned.orphans;
  if (orphans.empty()) {
    settle_rejoined(fleet, out);
    return;
  }
  if (phase_ != MissionPhase::running || dispatch_pending(fleet)) return;
  const std::vector<planner::DroneSpec> specs = available_drones(fleet);
  if (specs.empty()) return;  // a drone landing or reappearing may take them later
  const std::vector<std::size_t> lines = lines_to_plan(orphans, specs);
  std::vector<planner::DronePlan> plans;
  try {
    plans = planner::allocate(sweep_, lines, specs, config_.model, router_);
  } catch (const std::exception& e) {
    for (const std::size_t l : orphans) lines_[l].given_up = true;
    out.notes.push_back("re-plan of lines " + join_lines(orphans) + " failed, given up: " + e.what());
    return;
  }

  Reassignment r;
  r.trigger = pending_triggers_.empty() ? std::string("lines flown with panels still missing") : "";
  for (const std::string& t : pending_triggers_) r.trigger += (r.trigger.empty() ? "" : "; ") + t;
  r.noticed = pending_since_.value_or(now);
  r.given_up = unowned.given_up;
  std::map<std::size_t, std::string> before;
  for (const std::size_t l : lines) before[l] = lines_[l].owner.empty() ? lines_[l].last_owner : lines_[l].owner;
  const int issue = issues_++;
  for (planner::DronePlan& p : plans) hand_out(p, issue, out);
  const std::set<std::size_t> orphan_set(orphans.begin(), orphans.end());
  for (const std::size_t l : lines) {
    const std::string& to = lines_[l].owner;
    if (to != before[l] || orphan_set.contains(l)) r.moves.push_back({.line = l, .from = before[l], .to = to});
  }
  pending_triggers_.clear();
  pending_since_.reset();
  out.reassignments.push_back(std::move(r));
}

void Mission::send_home(Drone& d, const Eigen::Vector3d& at, int issue, Actions& out) {
  planner::Sortie home;
  const double z = std::max(at.z(), config_.model.cruise_altitude_m);
  for (const Eigen::Vector2d& q : router_.route(at.head<2>(), d.spec.home)) {
    home.waypoints.push_back(
        {.position = {q.x(), q.y(), z}, .yaw = 0.0, .speed_mps = config_.model.transit_speed_mps, .capture = false, .line = -1});
  }
  dispatch_next(d, {std::move(home)}, issue, out);
}

void Mission::dispatch_next(Drone& d, std::vector<planner::Sortie> sorties, int issue, Actions& out) {
  const int version = d.assignment ? d.assignment->version + 1 : 1;
  assign(d, {.vehicle_id = d.spec.id,
             .version = version,
             .issue = issue,
             .plan_id = plan_id(config_.mission_id, d.spec.id, version),
             .home = d.spec.home,
             .sorties = std::move(sorties)});
  out.dispatches.push_back({.assignment = *d.assignment, .saved = false});
}

Actions Mission::update(std::span<const VehicleStatus> fleet, TimePoint now) {
  Actions out;
  for (std::string& note : pending_notes_) out.notes.push_back(std::move(note));
  pending_notes_.clear();
  if (finished()) return out;
  for (auto& [id, d] : drones_) follow(d, find(fleet, id), now, out);
  replan(fleet, now, out);

  bool active = false, can_take_work = false;
  for (const auto& [id, d] : drones_) {
    switch (d.stage) {
      case DroneStage::dispatching:
      case DroneStage::restored:
      case DroneStage::loaded:
      case DroneStage::flying:
      case DroneStage::landing: active = true; break;
      default: break;
    }
    can_take_work = can_take_work || available(d, find(fleet, id));
  }
  bool open = false;
  for (std::size_t l = 0; l < lines_.size(); ++l) open = open || (!lines_[l].given_up && !covered(l));
  if (!active && (!open || !can_take_work)) {
    phase_ = MissionPhase::finished;
    if (open) out.notes.push_back("no drone left to fly the lines still uncovered");
  }
  return out;
}

double Mission::time_left_s(const Drone& d, const VehicleStatus* v) const {
  if (!d.assignment || d.assignment->sorties.empty()) return 0.0;
  const planner::VehicleModel& m = config_.model;
  const double descent = flight::vertical_time(m.cruise_altitude_m, m.descent_speed_mps);
  const Assignment& a = *d.assignment;
  const planner::Sortie& first = a.sorties.front();
  double t = 0.0;
  switch (d.stage) {
    case DroneStage::dispatching:
    case DroneStage::restored:
    case DroneStage::loaded: t = first.duration_s; break;
    case DroneStage::flying: {
      if (!v || v->telemetry.plan_id != a.plan_id) {
        t = first.duration_s;
        break;
      }
      Eigen::Vector3d at = v->telemetry.position_m;
      for (std::size_t k = static_cast<std::size_t>(std::max(0, v->telemetry.waypoint_index));
           k < first.waypoints.size(); ++k) {
        t += planner::leg_time_s(at, first.waypoints[k].position, first.waypoints[k].speed_mps, m.limits);
        at = first.waypoints[k].position;
      }
      t += descent;
      break;
    }
    case DroneStage::landing:
      t = v ? flight::vertical_time(std::max(0.0, v->telemetry.position_m.z()), m.descent_speed_mps) : descent;
      break;
    default: return 0.0;
  }
  for (std::size_t s = 1; s < a.sorties.size(); ++s) t += m.turnaround_s + a.sorties[s].duration_s;
  return t;
}

Progress Mission::progress(std::span<const VehicleStatus> fleet) const {
  Progress p;
  std::set<field::PanelId> panels;
  for (std::size_t l = 0; l < lines_.size(); ++l) {
    panels.insert(lines_[l].panels.begin(), lines_[l].panels.end());
    p.lines_done += covered(l);
  }
  p.panels = panels.size();
  p.panels_seen = static_cast<std::size_t>(
      std::count_if(panels.begin(), panels.end(), [&](const field::PanelId& id) { return seen_.contains(id); }));
  p.lines = lines_.size();
  for (const auto& [id, d] : drones_) {
    DroneProgress dp{.vehicle_id = id, .stage = d.stage, .plan_id = d.assignment ? d.assignment->plan_id : ""};
    for (const Line& l : lines_) dp.lines_left += l.owner == id;
    dp.time_left_s = time_left_s(d, find(fleet, id));
    p.time_left_s = std::max(p.time_left_s, dp.time_left_s);
    p.drones.push_back(std::move(dp));
  }
  return p;
}

std::vector<Assignment> Mission::assignments() const {
  std::vector<Assignment> out;
  for (const auto& [id, d] : drones_) {
    if (d.assignment) out.push_back(*d.assignment);
  }
  return out;
}

std::vector<std::string> Mission::owners() const {
  std::vector<std::string> out;
  for (const Line& l : lines_) out.push_back(l.owner);
  return out;
}

}  // namespace sunfleet::mission
