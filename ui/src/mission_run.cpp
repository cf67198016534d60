#include "sunfleet/gui/mission_run.hpp"

#include <chrono>

#include <sunfleet/fleet/contract.hpp>
#include <sunfleet/log/log.hpp>

namespace sunfleet::gui {
namespace {

using namespace std::chrono_literals;

/// The runner's round, as runner.hpp asks.
constexpr auto kStep = 100ms;

/// What the mission log puts before an event's text.
std::string prefix(mission::RunnerEvent::Kind kind) {
  switch (kind) {
    case mission::RunnerEvent::Kind::note: return "";
    case mission::RunnerEvent::Kind::reassignment: return "re-plan: ";
    case mission::RunnerEvent::Kind::dispatch:
    case mission::RunnerEvent::Kind::command: return std::string(mission::to_string(kind)) + ": ";
  }
  return "";
}

}  // namespace

MissionRun::MissionRun(station::StationNode& node, MissionRunSetup setup) : setup_(std::move(setup)) {
  session::SessionConfig config{.mission_id = setup_.mission_id,
                                .out = setup_.out,
                                .store = setup_.store,
                                .resume = false,
                                .record = setup_.record,
                                .on_reports = {},
                                .on_frame = setup_.on_frame,
                                .on_event = [this](const mission::RunnerEvent& e) {
                                  std::string line = prefix(e.kind);
                                  if (!e.vehicle_id.empty()) line.append(e.vehicle_id).append(": ");
                                  line.append(e.text);
                                  const std::lock_guard lock(mutex_);
                                  snapshot_.events.push_back(std::move(line));
                                }};
  const session::CheckedStore checked = session::check_store(session::store_file(config), config.mission_id, config.resume);
  session_ = std::make_unique<session::MissionSession>(node, setup_.field, setup_.setup, setup_.drones, std::move(config),
                                                       checked);
  thread_ = std::jthread([this](const std::stop_token& stop) { run(stop); });
}

MissionRun::~MissionRun() {
  thread_.request_stop();
  if (thread_.joinable()) thread_.join();
  session_.reset();
}

std::string words(MissionRun::Control control) {
  switch (control) {
    case MissionRun::Control::pause: return fleet::words(fleet::CommandKind::pause);
    case MissionRun::Control::resume: return fleet::words(fleet::CommandKind::resume);
    case MissionRun::Control::abort: return fleet::words(fleet::CommandKind::abort);
    case MissionRun::Control::return_home: return fleet::words(fleet::CommandKind::return_home);
  }
  return "unknown";
}

void MissionRun::request(Control control) {
  const std::lock_guard lock(mutex_);
  controls_.push_back(control);
}

MissionSnapshot MissionRun::take() {
  const std::lock_guard lock(mutex_);
  MissionSnapshot out = snapshot_;
  snapshot_.events.clear();
  return out;
}

void MissionRun::run(const std::stop_token& stop) {
  const auto log = sunfleet::log::get("gui");
  try {
    session_->start();
    bool ended = false;
    while (!stop.stop_requested()) {
      std::vector<Control> controls;
      {
        const std::lock_guard lock(mutex_);
        controls.swap(controls_);
      }
      for (const Control c : controls) {
        switch (c) {
          case Control::pause: session_->pause(); break;
          case Control::resume: session_->resume(); break;
          case Control::abort: session_->abort(); break;
          case Control::return_home: session_->return_home(); break;
        }
      }
      if (!session_->finished()) session_->step();
      MissionSnapshot now;
      now.progress = session_->progress();
      now.phase = session_->phase();
      for (const mission::Assignment& a : session_->assignments()) now.plans[a.vehicle_id] = mission::to_plan(a);
      now.inspection = session_->inspection();
      if (session_->finished() && !ended) {
        ended = true;
        const session::SessionResult& result = session_->finish();
        const std::string unreachable = planner::unreachable_summary(session_->plan().sweep.unreachable);
        now.events.push_back("mission ended: " + std::to_string(result.coverage.seen.size()) + " of " +
                             std::to_string(result.coverage.panels) + " panels seen, " +
                             (unreachable.empty() ? std::string() : unreachable + ", ") +
                             std::to_string(result.reports) + " reports; exports in " + setup_.out.string() +
                             (result.recording.empty() ? std::string()
                                                       : "; recording " + result.recording.string() + " (" +
                                                             result.recording_stats + ")"));
      }
      {
        const std::lock_guard lock(mutex_);
        for (std::string& e : now.events) snapshot_.events.push_back(std::move(e));
        now.events = std::move(snapshot_.events);
        snapshot_ = std::move(now);
      }
      finished_ = session_->finished();
      std::this_thread::sleep_for(kStep);
    }
  } catch (const std::exception& e) {
    // The mission cannot go on (the store or DDS refused); the drones keep their last orders.
    log->error("mission {} stopped: {}", setup_.mission_id, e.what());
    const std::lock_guard lock(mutex_);
    snapshot_.events.push_back(std::string("the mission stopped: ").append(e.what()));
    finished_ = true;
  }
}

}  // namespace sunfleet::gui
