#include "sunfleet/mission/runner.hpp"

#include <sunfleet/log/log.hpp>

namespace sunfleet::mission {

namespace {

using station::Clock;
namespace rs = report_store;

double seconds_between(station::TimePoint a, station::TimePoint b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

MissionRunner::MissionRunner(station::FleetLink& link, Mission& mission, const std::filesystem::path& store,
                             RunnerConfig config)
    : link_(link), mission_(mission), store_(store), config_(std::move(config)) {}

MissionRunner::~MissionRunner() {
  for (Pending& p : pending_) {
    if (p.answer.valid()) p.answer.wait();
  }
}

std::string_view to_string(RunnerEvent::Kind kind) {
  switch (kind) {
    case RunnerEvent::Kind::note: return "note";
    case RunnerEvent::Kind::reassignment: return "reassignment";
    case RunnerEvent::Kind::dispatch: return "dispatch";
    case RunnerEvent::Kind::command: return "command";
  }
  return "unknown";
}

void MissionRunner::report(RunnerEvent::Kind kind, const std::string& vehicle, const std::string& text) const {
  if (config_.on_event) config_.on_event({.kind = kind, .vehicle_id = vehicle, .text = text});
}

void MissionRunner::record_state(rs::MissionState state) {
  const std::string& id = mission_.config().mission_id;
  try {
    rs::Mission m = store_.mission(id).value_or(rs::Mission{.id = id, .name = id, .field_name = {}});
    m.state = state;
    if (!m.started) m.started = std::chrono::time_point_cast<std::chrono::milliseconds>(std::chrono::system_clock::now());
    if (state == rs::MissionState::completed || state == rs::MissionState::aborted) {
      m.ended = std::chrono::time_point_cast<std::chrono::milliseconds>(std::chrono::system_clock::now());
    }
    store_.record_mission(m);
  } catch (const std::exception& e) {
    log::get("mission")->error("mission {}: its state {} could not be stored: {}", id, rs::to_string(state), e.what());
  }
}

void MissionRunner::carry_out(Actions actions) {
  const auto log = log::get("mission");
  for (const std::string& note : actions.notes) {
    log->warn("{}", note);
    report(RunnerEvent::Kind::note, "", note);
  }
  std::optional<std::size_t> replan;
  for (const Reassignment& r : actions.reassignments) {
    station::TimePoint noticed = r.noticed;
    for (const Move& m : r.moves) {
      if (const auto it = lost_at_.find(m.from); it != lost_at_.end() && it->second < noticed) noticed = it->second;
    }
    const std::string text = "re-assignment after " + r.trigger + ": " + r.describe(mission_.sweep());
    log->info("{}", text);
    report(RunnerEvent::Kind::reassignment, "", text);
    replans_.push_back({.noticed = noticed, .waiting = 0});
    replan = replans_.size() - 1;
  }
  for (DispatchOrder& d : actions.dispatches) {
    const Assignment& a = d.assignment;
    if (!d.saved) {
      try {
        store_.save_plan({.mission_id = mission_.config().mission_id,
                          .vehicle_id = a.vehicle_id,
                          .version = a.version,
                          .plan = write_assignment(a)});
      } catch (const std::exception& e) {
        // Flown anyway: a restarted station then finds the vehicle on a plan it does not know
        // and hands its lines out again, which costs time and loses nothing.
        log->error("plan {} could not be stored: {}", a.plan_id, e.what());
      }
    }
    std::size_t lines = 0;
    for (const planner::Sortie& s : a.sorties) lines += s.lines.size();
    const std::string text = "sending " + a.plan_id + " to " + a.vehicle_id + ": " +
                             std::to_string(a.sorties.front().lines.size()) + " lines now, " +
                             std::to_string(lines) + " in " + std::to_string(a.sorties.size()) + " sortie(s)";
    log->info("{}", text);
    report(RunnerEvent::Kind::dispatch, a.vehicle_id, text);
    if (replan) ++replans_[*replan].waiting;
    pending_.push_back({.answer = std::async(std::launch::async,
                                             [this, vehicle = a.vehicle_id, plan = to_plan(a)] {
                                               return link_.dispatch(vehicle, plan);
                                             }),
                        .replan = replan});
  }
  for (const CommandOrder& c : actions.commands) {
    try {
      link_.command(c.vehicle_id, c.kind);
    } catch (const station::DuplicateVehicle& e) {
      log->error("{} not sent to {}: {}", station::to_string(c.kind), c.vehicle_id, e.what());
      continue;
    }
    const std::string text = std::string(station::to_string(c.kind)) + " to " + c.vehicle_id + " (" + c.why + ")";
    log->info("{}", text);
    report(RunnerEvent::Kind::command, c.vehicle_id, text);
  }
}

void MissionRunner::step() {
  const auto log = log::get("mission");
  for (const station::FleetEvent& e : link_.fleet().drain_events()) {
    if (e.kind == station::FleetEventKind::lost) lost_at_[e.vehicle_id] = e.at;
  }
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (it->answer.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
      ++it;
      continue;
    }
    station::DispatchResult r;
    try {
      r = it->answer.get();
    } catch (const std::exception& e) {
      log->error("a plan could not be sent: {}", e.what());
      it = pending_.erase(it);
      continue;
    }
    mission_.dispatched(r, Clock::now());
    if (it->replan) {
      Replan& p = replans_[*it->replan];
      if (--p.waiting == 0) {
        latencies_.push_back(seconds_between(p.noticed, r.finished));
        log->info("re-plan dispatched {:.0f} ms after its cause was noticed", 1000.0 * latencies_.back());
      }
    }
    it = pending_.erase(it);
  }
  const station::TimePoint now = Clock::now();
  if (now >= next_coverage_) {
    next_coverage_ = now + config_.coverage_period;
    try {
      const std::string& id = mission_.config().mission_id;
      mission_.panels_seen(store_.panels_seen(id), store_.pending_sightings(id));
    } catch (const std::exception& e) {
      log->warn("coverage could not be read: {}", e.what());
    }
  }
  carry_out(mission_.update(link_.fleet().snapshot(), now));
  if (mission_.finished() && !recorded_end_) {
    recorded_end_ = true;
    record_state(mission_.complete() ? rs::MissionState::completed : rs::MissionState::aborted);
  }
}

void MissionRunner::command_all(station::CommandKind kind) {
  const auto log = log::get("mission");
  for (const station::Command& c : link_.command_all(kind)) {
    log->info("{} to {}", station::to_string(kind), c.vehicle_id);
    report(RunnerEvent::Kind::command, c.vehicle_id, std::string(station::to_string(kind)) + " to " + c.vehicle_id);
  }
}

void MissionRunner::pause() {
  mission_.pause();
  command_all(station::CommandKind::pause);
  record_state(rs::MissionState::paused);
}

void MissionRunner::resume() {
  mission_.resume();
  command_all(station::CommandKind::resume);
  record_state(rs::MissionState::running);
}

void MissionRunner::abort() {
  mission_.abort();
  command_all(station::CommandKind::abort);
  recorded_end_ = true;
  record_state(rs::MissionState::aborted);
}

void MissionRunner::return_home() {
  mission_.abort();
  command_all(station::CommandKind::return_home);
  recorded_end_ = true;
  record_state(rs::MissionState::aborted);
}

}  // namespace sunfleet::mission
