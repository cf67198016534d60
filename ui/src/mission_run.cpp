#include "sunfleet/gui/mission_run.hpp"

#include <chrono>

#include <sunfleet/log/log.hpp>
#include <sunfleet/mission/runner.hpp>
#include <sunfleet/report_store/report_store.hpp>

namespace sunfleet::gui {
namespace {

using namespace std::chrono_literals;

/// The runner's round, as runner.hpp asks.
constexpr auto kStep = 100ms;

}  // namespace

MissionRun::MissionRun(station::StationNode& node, MissionRunSetup setup) : setup_(std::move(setup)), node_(node) {
  {
    namespace rs = report_store;
    rs::ReportStore store(setup_.store);
    rs::Mission record =
        store.mission(setup_.mission_id)
            .value_or(rs::Mission{.id = setup_.mission_id, .name = setup_.mission_id, .field_name = setup_.field.name});
    record.state = rs::MissionState::running;
    record.started = std::chrono::time_point_cast<std::chrono::milliseconds>(std::chrono::system_clock::now());
    record.ended.reset();
    store.record_mission(record);
  }
  inspection_ = std::make_unique<inspection::InspectionNode>(inspection::InspectionNodeConfig{
      .domain = node.domain(),
      .profile = {},
      .store = setup_.store,
      .mission_id = setup_.mission_id,
      .field = setup_.field,
      .inspector = {.detector = {}, .merge = {}, .coverage = {.required_gsd_m = setup_.required_gsd_m}},
      .on_reports = {},
      .on_frame = setup_.on_frame,
      .security = node.security()});
  mission_ = std::make_unique<mission::Mission>(setup_.field, setup_.plan.sweep, setup_.drones,
                                                mission::MissionConfig{.mission_id = setup_.mission_id});
  runner_ = std::make_unique<mission::MissionRunner>(
      node_, *mission_, setup_.store,
      mission::RunnerConfig{.coverage_period = 200ms, .on_event = [this](const mission::RunnerEvent& e) {
                              static constexpr const char* kinds[] = {"", "re-plan: ", "dispatch: ", "command: "};
                              std::string line = kinds[static_cast<int>(e.kind)];
                              if (!e.vehicle_id.empty()) line.append(e.vehicle_id).append(": ");
                              line.append(e.text);
                              const std::lock_guard lock(mutex_);
                              snapshot_.events.push_back(std::move(line));
                            }});
  thread_ = std::jthread([this](const std::stop_token& stop) { run(stop); });
}

MissionRun::~MissionRun() {
  thread_.request_stop();
  if (thread_.joinable()) thread_.join();
  runner_.reset();
  inspection_->stop();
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
    runner_->carry_out(mission_->start(setup_.plan.drones));
    while (!stop.stop_requested()) {
      std::vector<Control> controls;
      {
        const std::lock_guard lock(mutex_);
        controls.swap(controls_);
      }
      for (const Control c : controls) {
        switch (c) {
          case Control::pause: runner_->pause(); break;
          case Control::resume: runner_->resume(); break;
          case Control::abort: runner_->abort(); break;
          case Control::return_home: runner_->return_home(); break;
        }
      }
      if (!mission_->finished()) runner_->step();
      MissionSnapshot now;
      now.progress = runner_->progress();
      now.phase = mission_->phase();
      for (const mission::Assignment& a : mission_->assignments()) now.plans[a.vehicle_id] = mission::to_plan(a);
      now.inspection = inspection_->stats();
      {
        const std::lock_guard lock(mutex_);
        now.events = std::move(snapshot_.events);
        snapshot_ = std::move(now);
      }
      finished_ = mission_->finished();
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
