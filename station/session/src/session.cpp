#include "sunfleet/session/session.hpp"

#include <chrono>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <sunfleet/inspection/exports.hpp>
#include <sunfleet/log/log.hpp>
#include <sunfleet/replay/recorder.hpp>

namespace sunfleet::session {
namespace fs = std::filesystem;
namespace rs = report_store;
using namespace std::chrono_literals;

fs::path store_file(const SessionConfig& config) {
  return config.store.empty() ? config.out / "station.db" : config.store;
}

fs::path recording_file(const SessionConfig& config) {
  // A resumed mission's station records afresh beside the first run's file.
  fs::path file = config.out / "mission.sfrec";
  for (int n = 2; fs::exists(file); ++n) file = config.out / ("mission-" + std::to_string(n) + ".sfrec");
  return file;
}

CheckedStore::CheckedStore(fs::path store, std::string mission_id, bool resume)
    : store_(std::move(store)), mission_id_(std::move(mission_id)), resume_(resume) {}

bool CheckedStore::covers(const fs::path& store, const std::string& mission_id, bool resume) const {
  return store == store_ && mission_id == mission_id_ && resume == resume_;
}

CheckedStore check_store(const fs::path& store, const std::string& mission_id, bool resume) {
  if (!store.parent_path().empty()) fs::create_directories(store.parent_path());
  std::optional<rs::Mission> stored;
  try {
    const rs::ReportStore s(store);
    stored = s.mission(mission_id);
    if (resume && stored) {
      // Everything a resumed mission reads back, read once here, where a damaged store is still
      // bad input refused before any drone flies, and not a failure halfway through the mission.
      (void)s.latest_plans(mission_id);
      for (const rs::Report& r : s.reports(mission_id)) (void)s.observations(r.id);
      (void)s.pending_sightings(mission_id);
      (void)s.panels_seen(mission_id);
    }
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(e.what());
  }
  if (resume && !stored) {
    throw std::invalid_argument("--resume: " + store.string() + " has no mission '" + mission_id + "'");
  }
  if (!resume && stored) {
    throw std::invalid_argument(store.string() + " already holds mission '" + mission_id +
                                "': --resume to carry it on, or another --mission-id or --out");
  }
  return {store, mission_id, resume};
}

std::vector<rs::UnreachablePanel> unreachable_panels(const planner::FleetPlan& plan) {
  std::vector<rs::UnreachablePanel> out;
  for (const planner::Unreachable& u : plan.sweep.unreachable) out.push_back({.panel = u.panel, .reason = planner::reason(u)});
  return out;
}

MissionSession::MissionSession(station::StationNode& node, field::Field field, Setup setup,
                               std::span<const planner::DroneSpec> drones, SessionConfig config,
                               const CheckedStore& checked)
    : field_(std::move(field)),
      setup_(std::move(setup)),
      config_(std::move(config)),
      plan_(session::plan(field_, setup_, drones)),
      node_(node) {
  const fs::path store = store_file(config_);
  fs::create_directories(config_.out);
  if (!checked.covers(store, config_.mission_id, config_.resume)) {
    throw std::logic_error("mission " + config_.mission_id + ": " + store.string() +
                           " was not the store checked for it, new or resumed");
  }
  if (!config_.resume) inspection::write_file(config_.out / "mission.json", setup_.to_json().dump(2) + "\n");
  {
    rs::ReportStore s(store);
    rs::Mission record =
        s.mission(config_.mission_id)
            .value_or(rs::Mission{.id = config_.mission_id, .name = config_.mission_id, .field_name = field_.name});
    record.state = rs::MissionState::running;
    if (!record.started) {
      record.started = std::chrono::time_point_cast<std::chrono::milliseconds>(std::chrono::system_clock::now());
    }
    record.ended.reset();
    s.record_mission(record);
  }
  // Recording first: it then hears the plans dispatched and every frame inspected. With
  // DDS-Security it records as the station, whose permissions read every vehicle topic.
  if (config_.record) {
    recording::Metadata meta;
    meta.mission_id = config_.mission_id;
    for (const planner::DroneSpec& d : setup_.drones) meta.fleet.push_back(d.id);
    // The plan's unreachable panels, which a reprocess of the recording marks as this mission did:
    // kept rather than planned again, since a later planner may plan differently and the camera
    // file need not be at hand.
    meta.extra = {{"required_gsd_m", fmt::format("{}", setup_.gsd_m)},
                  {"store", fs::absolute(store).string()},
                  {std::string(rs::kUnreachableKey), rs::unreachable_to_json(unreachable_panels(plan_)).dump()}};
    recorder_ = std::make_unique<replay::Recorder>(replay::RecorderConfig{.domain = node_.domain(),
                                                                          .profile = node_.profile(),
                                                                          .qos_file = {},
                                                                          .file = recording_file(config_),
                                                                          .topics = {},
                                                                          .metadata = std::move(meta),
                                                                          .field_file = setup_.field,
                                                                          .security = node_.security()});
  }
  inspection_ = std::make_unique<inspection::InspectionNode>(inspection::InspectionNodeConfig{
      .domain = node_.domain(),
      .profile = node_.profile(),
      .store = store,
      .mission_id = config_.mission_id,
      .field = field_,
      .inspector = {.detector = {}, .merge = {}, .coverage = {.required_gsd_m = setup_.gsd_m}},
      .on_reports = config_.on_reports,
      .on_frame = config_.on_frame,
      .security = node_.security()});
  mission::MissionConfig mission_config{.mission_id = config_.mission_id};
  mission_config.model = vehicle_model(setup_);
  mission_ = std::make_unique<mission::Mission>(field_, plan_.sweep, setup_.drones, mission_config);
  runner_ = std::make_unique<mission::MissionRunner>(
      node_, *mission_, store, mission::RunnerConfig{.coverage_period = 200ms, .on_event = config_.on_event});
}

MissionSession::~MissionSession() {
  try {
    finish();
  } catch (const std::exception& e) {
    log::get("mission")->error("mission {}: the end of the session failed: {}", config_.mission_id, e.what());
  }
}

void MissionSession::start() {
  if (config_.resume) {
    const rs::ReportStore store(store_file(config_), rs::OpenMode::read_only);
    mission_->restore(store.latest_plans(config_.mission_id));
    log::get("mission")->info("mission {} resumed: {} stored plans", config_.mission_id, mission_->assignments().size());
  } else {
    runner_->carry_out(mission_->start(plan_.drones));
  }
}

void MissionSession::step() { runner_->step(); }
void MissionSession::pause() { runner_->pause(); }
void MissionSession::resume() { runner_->resume(); }
void MissionSession::abort() { runner_->abort(); }
void MissionSession::return_home() { runner_->return_home(); }

mission::Progress MissionSession::progress() const { return runner_->progress(); }
const std::vector<double>& MissionSession::replan_latencies_s() const { return runner_->replan_latencies_s(); }

fs::path MissionSession::recording() const { return recorder_ ? recorder_->file() : fs::path(); }

const SessionResult& MissionSession::finish() {
  if (result_) return *result_;
  inspection_->stop();
  SessionResult result;
  if (recorder_) {
    const replay::RecorderStats stats = recorder_->stop();
    result.recording = stats.file;
    std::string topics;
    for (const replay::TopicStats& t : stats.topics) {
      if (t.samples > 0) topics += fmt::format("{}{} {}", topics.empty() ? "" : ", ", t.topic, t.samples);
    }
    result.recording_stats = fmt::format("{} samples ({}), {} lost, {} dropped, {:.1f} s", stats.samples, topics,
                                         stats.lost, stats.dropped, stats.seconds);
    log::get("mission")->info("mission {} recorded into {}: {}", config_.mission_id, result.recording.string(),
                              result.recording_stats);
  }
  const rs::ReportStore store(store_file(config_), rs::OpenMode::read_only);
  inspection::MissionExports exports =
      inspection::write_exports(config_.out, store, config_.mission_id, field_, unreachable_panels(plan_));
  result.reports = exports.summary.reports.size();
  result.coverage = std::move(exports.coverage);
  result_ = std::move(result);
  return *result_;
}

}  // namespace sunfleet::session
