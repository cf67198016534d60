#pragma once
// One mission as the station flies it, wired once for every front end: the plan
// (setup.hpp), the mission's record in the station database, the inspection of the camera
// frames in-process (inspection::InspectionNode), the mission's state (mission::Mission) carried
// out by mission::MissionRunner, the recording of every sunfleet topic of the domain beside the
// database, and at the end the exports (reports.csv, reports.geojson, coverage.csv,
// summary.html). `sunfleet-station mission` drives it from its loop, the GUI from a thread of its
// own; neither wires any of it itself.
//
// Not thread-safe: one thread constructs, steps and finishes it (the callbacks of SessionConfig
// come from the inspection's worker thread and from the stepping thread).

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <sunfleet/field/field.hpp>
#include <sunfleet/inspection/coverage.hpp>
#include <sunfleet/inspection/inspection_node.hpp>
#include <sunfleet/mission/mission.hpp>
#include <sunfleet/mission/runner.hpp>
#include <sunfleet/planner/fleet.hpp>
#include <sunfleet/report_store/export.hpp>
#include <sunfleet/report_store/report_store.hpp>
#include <sunfleet/session/setup.hpp>
#include <sunfleet/station/station_node.hpp>

namespace sunfleet::replay {
class Recorder;
}  // namespace sunfleet::replay

namespace sunfleet::session {

struct SessionConfig {
  std::string mission_id = "mission";
  /// The mission's folder: mission.json, the exports and the recording.
  std::filesystem::path out;
  /// The station database; empty: out/station.db.
  std::filesystem::path store{};
  /// Carry on the mission the store holds (a restarted station): its stored plans are taken up,
  /// not sent again.
  bool resume = false;
  /// Record every sunfleet topic of the domain into recording() while the mission runs.
  bool record = true;
  /// Reports the inspection changed, on its worker thread.
  std::function<void(const std::vector<report_store::Report>&)> on_reports{};
  /// Each inspected frame, on the inspection's worker thread (InspectionNodeConfig::on_frame).
  std::function<void(const inspection::InspectedFrame&)> on_frame{};
  /// What the runner did (dispatches, re-plans, commands), on the stepping thread.
  std::function<void(const mission::RunnerEvent&)> on_event{};
};

/// The store file of `config`: config.store, else out/station.db.
std::filesystem::path store_file(const SessionConfig& config);
/// The recording file of the mission: out/mission.sfrec, or mission-N.sfrec with the first N
/// not taken (a resumed mission).
std::filesystem::path recording_file(const SessionConfig& config);

class CheckedStore;

/// The plan's unreachable panels with their reasons, as the summary marks them.
std::vector<report_store::UnreachablePanel> unreachable_panels(const planner::FleetPlan& plan);

/// Throws std::invalid_argument when `store` already holds `mission_id` (a new mission) or does
/// not (a resumed one), or cannot be opened, or (resumed) holds a damaged row in what the mission
/// reads back; the message names the file and what to do. Makes the store's folder. Returns what
/// it passed, which a MissionSession takes instead of reading the whole store again.
CheckedStore check_store(const std::filesystem::path& store, const std::string& mission_id, bool resume);

/// A store check_store() passed for one mission, new or resumed; made by check_store() only.
class CheckedStore {
 public:
  /// Whether it was made for `store` and that mission, new or resumed.
  bool covers(const std::filesystem::path& store, const std::string& mission_id, bool resume) const;

 private:
  friend CheckedStore check_store(const std::filesystem::path&, const std::string&, bool);
  CheckedStore(std::filesystem::path store, std::string mission_id, bool resume);

  std::filesystem::path store_;
  std::string mission_id_;
  bool resume_;
};

/// What a finished session wrote.
struct SessionResult {
  inspection::Coverage coverage;
  std::size_t reports = 0;
  /// The recording; empty when the session did not record.
  std::filesystem::path recording;
  /// How the recording went, in one line (samples per topic, samples lost); empty without one.
  std::string recording_stats;
};

class MissionSession {
 public:
  /// Plans `field` for `setup` over `drones` (ids, homes, charge now), keeps the setup as
  /// out/mission.json (a new mission), marks the mission running in the store, and starts the
  /// recording and the inspection. Nothing is sent to a drone before start(). Throws
  /// std::invalid_argument for a store check_store() refuses, a bad setup or camera file, what
  /// ReportStore, InspectionNode and Mission throw otherwise.
  /// `checked`: what check_store() said of store_file(config) for config's mission, which the
  /// front end asks before it starts any drone; std::logic_error when it was for another store or
  /// mission.
  MissionSession(station::StationNode& node, field::Field field, Setup setup,
                 std::span<const planner::DroneSpec> drones, SessionConfig config, const CheckedStore& checked);
  /// finish() when it was not called (errors logged).
  ~MissionSession();
  MissionSession(const MissionSession&) = delete;
  MissionSession& operator=(const MissionSession&) = delete;

  const planner::FleetPlan& plan() const { return plan_; }
  /// Dispatches the plan (version 1 of every drone's), or for a resumed mission takes up the
  /// stored plans.
  void start();
  /// One round of the runner; every 100 ms or so.
  void step();
  void pause();
  void resume();
  /// Every drone home and landed, the mission aborted.
  void abort();
  void return_home();

  bool finished() const { return mission_->finished(); }
  mission::MissionPhase phase() const { return mission_->phase(); }
  /// Every panel of the plan's lines seen, none holding a sighting left unconfirmed
  /// (mission::Mission::complete); the plan's unreachable panels are not on its lines.
  bool complete() const { return mission_->complete(); }
  /// Panels holding a sighting too few frames confirmed: frames were lost (Mission::unconfirmed).
  std::vector<field::PanelId> unconfirmed() const { return mission_->unconfirmed(); }
  mission::Progress progress() const;
  std::vector<mission::Assignment> assignments() const { return mission_->assignments(); }
  inspection::InspectionStats inspection() const { return inspection_->stats(); }
  const std::vector<double>& replan_latencies_s() const;

  const field::Field& field() const { return field_; }
  const Setup& setup() const { return setup_; }
  const SessionConfig& config() const { return config_; }
  /// Where the mission is recorded; empty when it is not.
  std::filesystem::path recording() const;

  /// Stops the inspection (its last batch stored) and the recording, and writes the exports into
  /// out from what the store holds. Once; later calls return the first result.
  const SessionResult& finish();

 private:
  field::Field field_;
  Setup setup_;
  SessionConfig config_;
  planner::FleetPlan plan_;
  station::StationNode& node_;
  std::unique_ptr<replay::Recorder> recorder_;
  std::unique_ptr<inspection::InspectionNode> inspection_;
  std::unique_ptr<mission::Mission> mission_;
  std::unique_ptr<mission::MissionRunner> runner_;
  std::optional<SessionResult> result_;
};

}  // namespace sunfleet::session
