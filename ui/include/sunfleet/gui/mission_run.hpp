#pragma once
// One mission flown from the GUI: the station core's mission::MissionRunner (the one
// `sunfleet-station mission` uses) on a thread of its own, with an inspection::InspectionNode
// writing the GUI's station database. The GUI thread only queues controls and takes snapshots:
// neither ever waits for DDS, the store or a vehicle.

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
#include <sunfleet/station/plan.hpp>
#include <sunfleet/station/station_node.hpp>

namespace sunfleet::mission {
// Only declared here: the GUI's headers need not see the runner's.
class MissionRunner;
}  // namespace sunfleet::mission

namespace sunfleet::gui {

struct MissionRunSetup {
  std::string mission_id;
  field::Field field;
  planner::FleetPlan plan;                 ///< planner::plan_fleet over `drones`
  std::vector<planner::DroneSpec> drones;  ///< those taking part (ids and homes)
  std::filesystem::path store;             ///< the station database, created when missing
  double required_gsd_m = 0.03;            ///< a panel counts as seen at this resolution or finer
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

  /// Records the mission in the store, starts the inspection and the runner's thread, which
  /// dispatches the plan at once. `node` must outlive the run. Throws what ReportStore,
  /// InspectionNode and Mission throw for a store, field or setup they refuse.
  MissionRun(station::StationNode& node, MissionRunSetup setup);
  /// Ends the runner's thread (waiting for dispatches on their way) and the inspection.
  ~MissionRun();
  MissionRun(const MissionRun&) = delete;
  MissionRun& operator=(const MissionRun&) = delete;

  /// Carried out by the runner on its next round (within ~100 ms).
  void request(Control control);
  /// The latest state; takes the events out.
  MissionSnapshot take();
  bool finished() const { return finished_; }
  const MissionRunSetup& setup() const { return setup_; }

 private:
  void run(const std::stop_token& stop);

  MissionRunSetup setup_;
  station::StationNode& node_;
  std::unique_ptr<inspection::InspectionNode> inspection_;
  std::unique_ptr<mission::Mission> mission_;
  std::unique_ptr<mission::MissionRunner> runner_;
  mutable std::mutex mutex_;
  std::vector<Control> controls_;
  MissionSnapshot snapshot_;
  std::atomic<bool> finished_{false};
  std::jthread thread_;
};

}  // namespace sunfleet::gui
