#pragma once
// One mission flown from the GUI: the station's session::MissionSession (the one
// `sunfleet-station mission` flies: plan, inspection into the GUI's station database, runner,
// recording, exports) stepped on a thread of its own. The GUI thread only queues controls and
// takes snapshots: neither ever waits for DDS, the store or a vehicle.

#include <atomic>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <sunfleet/field/field.hpp>
#include <sunfleet/inspection/inspection_node.hpp>
#include <sunfleet/mission/mission.hpp>
#include <sunfleet/planner/fleet.hpp>
#include <sunfleet/session/session.hpp>
#include <sunfleet/station/plan.hpp>
#include <sunfleet/station/station_node.hpp>

namespace sunfleet::gui {

struct MissionRunSetup {
  std::string mission_id;
  field::Field field;
  /// What the mission is planned from; its drones are those taking part (ids and homes).
  session::Setup setup;
  std::vector<planner::DroneSpec> drones;  ///< the same drones with their charge now
  std::filesystem::path store;             ///< the station database, created when missing
  /// The mission's folder (mission.json, exports, the recording).
  std::filesystem::path out;
  bool record = true;  ///< record the domain into out/mission.sfrec
  /// Each inspected frame, on the inspection's worker thread (see InspectionNodeConfig::on_frame).
  std::function<void(const inspection::InspectedFrame&)> on_frame{};
};

/// What the GUI shows of the mission, as of the runner's last round.
struct MissionSnapshot {
  mission::Progress progress;
  mission::MissionPhase phase = mission::MissionPhase::running;
  std::map<std::string, station::Plan> plans;  ///< the sortie each drone flies now, by vehicle
  inspection::InspectionStats inspection;
  /// The runner's events since the last snapshot taken, as log lines ("dispatch: uav1: ...").
  std::vector<std::string> events;
};

class MissionRun {
 public:
  enum class Control { pause, resume, abort, return_home };

  /// Plans the mission and starts its session (store, inspection, recording) and the thread
  /// that dispatches the plan at once. `node` must outlive the run. Throws what
  /// session::MissionSession throws for a store, field or setup it refuses.
  MissionRun(station::StationNode& node, MissionRunSetup setup);
  /// Ends the thread (waiting for dispatches on their way) and the session (exports written).
  ~MissionRun();
  MissionRun(const MissionRun&) = delete;
  MissionRun& operator=(const MissionRun&) = delete;

  /// Carried out by the runner on its next round (within ~100 ms).
  void request(Control control);
  /// The latest state; takes the events out.
  MissionSnapshot take();
  bool finished() const { return finished_; }
  const MissionRunSetup& setup() const { return setup_; }
  /// The plan dispatched.
  const planner::FleetPlan& plan() const { return session_->plan(); }
  /// Where the mission is recorded; empty when it is not.
  std::filesystem::path recording() const { return session_->recording(); }

 private:
  void run(const std::stop_token& stop);

  MissionRunSetup setup_;
  std::unique_ptr<session::MissionSession> session_;
  mutable std::mutex mutex_;
  std::vector<Control> controls_;
  MissionSnapshot snapshot_;
  std::atomic<bool> finished_{false};
  std::jthread thread_;
};

/// "pause", "resume", "abort", "return home": the fleet command each control sends, in words.
std::string words(MissionRun::Control control);

}  // namespace sunfleet::gui
