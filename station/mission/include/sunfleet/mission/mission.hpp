#pragma once
// The state of a fleet mission, pure: which sweep lines each drone's plan flies, which panels the
// camera frames covered, what is left and how long it will take, and what to do when a drone
// drops out. The shell (runner.hpp) feeds it the fleet's telemetry and the store's coverage and
// carries out what it asks for: plans to dispatch, commands to send.
//
// Lines are the unit of work: a line is assigned to one drone at a time; it is done when the
// frames covered every panel on it. Late is not lost: a drone whose link is degraded (its
// telemetry late) keeps its lines and gets no new ones. A drone that is lost (not heard for the
// registry's link-loss time, or two live vehicles under its id), that leaves
// on its own (returning home or landing uncommanded, its battery low) or that refuses or does not
// answer its plan gives its lines up; so does a line flown whose panels the frames still miss
// once the frames in transit had time to arrive. Lines given up are re-planned with
// planner::allocate over the drones still available, together with the lines those drones have
// not flown yet (a drone in the air from where it is), so that the fleet ends as early as it can.
// A lost drone heard again rejoins: it is paused at once, since the plan it holds may fly lines
// given away, and then re-planned with the others, or sent home when there is nothing left.
//
// Time: TimePoint is the station clock (settling, noticing); durations in the estimates are sim
// time, s.

#include <Eigen/Core>
#include <chrono>
#include <cstddef>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "sunfleet/field/field.hpp"
#include "sunfleet/planner/fleet.hpp"
#include "sunfleet/route/route.hpp"
#include "sunfleet/planner/sweep.hpp"
#include "sunfleet/report_store/report_store.hpp"
#include "sunfleet/station/clock.hpp"
#include "sunfleet/station/commands.hpp"
#include "sunfleet/station/dispatcher.hpp"
#include "sunfleet/station/fleet.hpp"

namespace sunfleet::mission {

using station::TimePoint;

struct MissionConfig {
  std::string mission_id;
  planner::VehicleModel model{};
  /// The vehicle returns home by itself below this charge and takes no plan, %.
  double low_battery_percent = 25.0;
  /// How long after a drone flew a line its frames may still be on their way to the store.
  std::chrono::milliseconds settle{2000};
  /// Times a line is handed out before its missing panels are given up.
  int max_attempts = 3;
  /// Frames that must see an anomaly before it is reported (inspection::MergeConfig).
  int min_observations = 3;
};

/// One drone's share: the sortie it flies now under `plan_id`, and those after it.
struct Assignment {
  std::string vehicle_id;
  int version = 1;  ///< of the vehicle's plan in the store
  /// The mission's plan that issued it: 0 the first, n the n-th re-plan. A restarted station
  /// takes stored assignments in this order, so a line moved away from a lost drone stays moved.
  int issue = 0;
  std::string plan_id;
  Eigen::Vector2d home = Eigen::Vector2d::Zero();  ///< m
  /// sorties[0] is the plan sent; the others follow, each after a landing. A sortie without
  /// lines is a flight home (a drone in the air left without work).
  std::vector<planner::Sortie> sorties;
};

/// "<mission>/<vehicle>/v<version>".
std::string plan_id(std::string_view mission_id, std::string_view vehicle_id, int version);

/// The first sortie of an assignment as the vehicle gets it.
station::Plan to_plan(const Assignment& assignment);

/// A plan to save in the store (version) and then send.
struct DispatchOrder {
  Assignment assignment;
  /// Already in the store (sent again to a vehicle that does not fly it): do not save it again.
  bool saved = false;
};

struct CommandOrder {
  std::string vehicle_id;
  station::CommandKind kind = station::CommandKind::land;
  std::string why;
};

/// One line changing hands in a re-plan.
struct Move {
  std::size_t line = 0;
  std::string from;  ///< empty: nobody held it (flown with panels still missing)
  std::string to;
};

/// What a re-plan did, for the log.
struct Reassignment {
  std::string trigger;  ///< why: "uav2 lost (telemetry stale)", ...
  TimePoint noticed{};  ///< when the first reason of this re-plan was noticed
  std::vector<Move> moves;
  std::vector<std::size_t> given_up;  ///< lines flown max_attempts times and still not covered
  /// "lines 3, 4 (R05-P01..R06-P12) from uav2 to uav1; line 5 (...) from uav2 to uav3".
  std::string describe(const planner::Sweep& sweep) const;
};

/// What the shell is to do now.
struct Actions {
  std::vector<DispatchOrder> dispatches;
  std::vector<CommandOrder> commands;
  std::vector<Reassignment> reassignments;
  /// Things worth a log line: drones lost or leaving, plans refused, lines given up.
  std::vector<std::string> notes;
  bool empty() const { return dispatches.empty() && commands.empty() && reassignments.empty() && notes.empty(); }
};

/// Where a drone stands in the mission.
enum class DroneStage {
  unassigned,  ///< no work handed to it (yet)
  dispatching,  ///< its plan is being sent
  restored,     ///< a restarted station's plan: the vehicle's telemetry will say whether it flies it
  loaded,       ///< plan accepted on the ground: takeoff commanded once its pack holds the sortie
  flying,
  landing,  ///< its sortie is flown, land commanded
  done,     ///< landed with nothing left to fly
  lost,     ///< not heard for the link-loss time, or its id is shared
  left,     ///< left the mission: battery low, went home uncommanded, plan refused or unanswered
};

std::string_view to_string(DroneStage stage);

struct DroneProgress {
  std::string vehicle_id;
  DroneStage stage = DroneStage::unassigned;
  std::string plan_id;
  std::size_t lines_left = 0;  ///< lines it holds and has not flown
  double time_left_s = 0.0;    ///< sim time until it lands after its last sortie
};

struct Progress {
  std::size_t panels = 0;
  std::size_t panels_seen = 0;
  std::size_t lines = 0;
  std::size_t lines_done = 0;  ///< every panel seen
  /// Sim time until the last drone holding work lands, s (the lines nobody holds not counted).
  double time_left_s = 0.0;
  std::vector<DroneProgress> drones;  ///< by id
  double fraction() const { return panels == 0 ? 1.0 : static_cast<double>(panels_seen) / panels; }
};

enum class MissionPhase { running, paused, finished, aborted };
/// "running", "paused", "finished", "aborted".
std::string_view to_string(MissionPhase phase);

class Mission {
 public:
  /// A mission over `sweep` (planned for `field`) with the drones of `drones` (their ids and
  /// homes; only these take part). Throws std::invalid_argument for no drone, a repeated id or
  /// an empty mission id.
  Mission(const field::Field& field, planner::Sweep sweep, std::span<const planner::DroneSpec> drones,
          MissionConfig config);

  /// Hands out the plan of the whole fleet (planner::plan_fleet over the same sweep and drones):
  /// version 1 of every drone's plan.
  Actions start(std::span<const planner::DronePlan> plans);
  /// Takes up the plans a station stored before it stopped (ReportStore::latest_plans): each is
  /// checked against the vehicle's telemetry on the next update() and sent again only when the
  /// vehicle does not fly it. Throws std::invalid_argument naming the vehicle for a record
  /// read_assignment() refuses or a vehicle not in the mission.
  void restore(std::span<const report_store::VehiclePlan> plans);

  /// The coverage as the store has it (every panel seen so far), and the sightings of anomalies
  /// not yet seen often enough to be reported (ReportStore::pending_sightings). A panel holding
  /// such a sighting counts as seen only once min_observations frames covered it: with fewer,
  /// frames were lost on the way (a station restarted) and the panel is flown again to decide
  /// the anomaly. A panel once counted stays counted.
  void panels_seen(std::span<const report_store::PanelSeen> seen,
                   std::span<const report_store::PendingSighting> pending = {});
  /// The answer to a dispatch the shell made.
  void dispatched(const station::DispatchResult& result, TimePoint now);
  /// The fleet now: follows each drone through its sortie, notices drones lost or leaving and
  /// lines flown without coverage, and re-plans what they leave.
  Actions update(std::span<const station::VehicleStatus> fleet, TimePoint now);

  /// Holds every drone (the shell sends pause to all); no re-plan is sent while paused, since a
  /// plan accepted in the air is flown at once.
  void pause() { if (phase_ == MissionPhase::running) phase_ = MissionPhase::paused; }
  void resume() { if (phase_ == MissionPhase::paused) phase_ = MissionPhase::running; }
  /// Ends the mission with the drones sent home (the shell sends abort or return_home to all).
  void abort() { phase_ = MissionPhase::aborted; }

  MissionPhase phase() const { return phase_; }
  /// Every panel seen (a panel holding an unconfirmed sighting does not count, see panels_seen).
  bool complete() const;
  /// Panels the frames covered that hold a sighting seen too few times to be reported or
  /// dismissed: evidence was lost on the way, and the panel does not count as seen. By id.
  std::vector<field::PanelId> unconfirmed() const;
  /// Nothing left that any drone can fly: complete, or the rest given up, or no drone left.
  bool finished() const { return phase_ == MissionPhase::finished || phase_ == MissionPhase::aborted; }

  Progress progress(std::span<const station::VehicleStatus> fleet) const;
  const planner::Sweep& sweep() const { return sweep_; }
  const MissionConfig& config() const { return config_; }
  /// The current assignment of each drone that has one, by id.
  std::vector<Assignment> assignments() const;
  /// Who holds each line, by line: empty for nobody.
  std::vector<std::string> owners() const;
  /// The panels of each line that no frame has covered yet.
  std::vector<field::PanelId> missing(std::size_t line) const;

 private:
  struct Drone {
    planner::DroneSpec spec;
    DroneStage stage = DroneStage::unassigned;
    std::optional<Assignment> assignment;
    bool saved = false;             ///< its assignment's version is in the store
    bool commanded_home = false;    ///< land / return home was ours
    bool waiting_charge = false;    ///< loaded, on the pad until its pack holds the sortie
    bool rejoined = false;          ///< heard again after it was lost; paused, waiting for work
    int unanswered = 0;             ///< dispatch rounds in a row it did not answer
    std::optional<TimePoint> resume_sent{};
    std::optional<TimePoint> takeoff_sent{};
  };
  struct Line {
    std::vector<field::PanelId> panels;
    std::string owner;            ///< empty: nobody
    std::string last_owner;       ///< who held it last
    std::optional<TimePoint> flown_at{};  ///< its owner passed its end
    int attempts = 0;
    bool given_up = false;
  };

  /// What a drone's telemetry says of its current assignment.
  struct Standing {
    bool ours = false;   ///< it flies the assignment's plan
    bool flown = false;  ///< and has passed its last waypoint
  };
  static Standing standing(const Assignment& a, const station::Telemetry& t);

  /// One drone's next step by its telemetry (`v` null: not seen). The steps of follow(), each
  /// returning whether it acted so that nothing more is decided this update:
  void follow(Drone& d, const station::VehicleStatus* v, TimePoint now, Actions& out);
  /// Released: not seen, its link lost or its id published twice.
  bool released_on_link(Drone& d, const station::VehicleStatus* v, TimePoint now, Actions& out);
  /// A plan restored from the store sent again, as the vehicle does not fly it; else the stage
  /// it is in by its telemetry.
  bool resend_restored(Drone& d, const station::Telemetry& t, Standing s, Actions& out);
  /// Told to take off (again after kCommandRetry) once its pack holds the sortie; flying once
  /// it is up.
  bool take_off_loaded(Drone& d, const station::Telemetry& t, Standing s, TimePoint now, Actions& out);
  /// Back to loaded: it was flying its plan and is on the ground with the plan unfinished.
  bool back_on_the_ground(Drone& d, const station::Telemetry& t, Standing s, Actions& out);
  /// Lines it has flown past, its own no more, told to land once the sortie is flown, released
  /// when it leaves its plan, resumed when it holds mid-plan.
  void fly(Drone& d, const station::VehicleStatus& v, Standing s, TimePoint now, Actions& out);
  /// The lines of its sortie whose end waypoint lies before `waypoint_index`: flown, no one's.
  void hand_back_passed_lines(const Drone& d, int waypoint_index, TimePoint now);
  /// Released for a low battery, a failsafe flight home or another plan than ours.
  bool leaves_its_plan(Drone& d, const station::VehicleStatus& v, Standing s, TimePoint now, Actions& out);
  /// Landed: the next sortie of its assignment dispatched, or done.
  void next_sortie(Drone& d, Actions& out);
  void release(Drone& d, DroneStage stage, const std::string& why, TimePoint now, Actions& out);
  void rejoin(Drone& d, const station::VehicleStatus& v, Actions& out);
  /// A flight home around the zones from `at` (m), as d's next assignment.
  void send_home(Drone& d, const Eigen::Vector3d& at, int issue, Actions& out);
  /// `sorties` as d's next assignment (the next version of its plan), dispatched.
  void dispatch_next(Drone& d, std::vector<planner::Sortie> sorties, int issue, Actions& out);
  /// Lines nobody holds, not covered, past their settle time after being flown: those to
  /// re-plan (orphans) and those flown max_attempts times, given up now (noted in `out`).
  struct Unowned {
    std::vector<std::size_t> orphans;
    std::vector<std::size_t> given_up;
  };
  /// The orphan lines, and the lines of available drones, planned again over the available
  /// drones. The steps of replan():
  void replan(std::span<const station::VehicleStatus> fleet, TimePoint now, Actions& out);
  Unowned unowned_lines(TimePoint now, Actions& out);
  /// Nothing to re-plan: drones back from a lost link are done, or sent home from the air.
  void settle_rejoined(std::span<const station::VehicleStatus> fleet, Actions& out);
  /// Whether a dispatch to a drone that is heard is still out: its answer comes first.
  bool dispatch_pending(std::span<const station::VehicleStatus> fleet) const;
  /// The drones that can take work now, with their charge and, in the air, their position.
  std::vector<planner::DroneSpec> available_drones(std::span<const station::VehicleStatus> fleet) const;
  /// The orphans and every line an available drone holds, in line order.
  std::vector<std::size_t> lines_to_plan(const std::vector<std::size_t>& orphans,
                                         std::span<const planner::DroneSpec> specs) const;
  /// A drone's new plan as its next assignment; with no sortie, home from the air or done.
  void hand_out(planner::DronePlan& p, int issue, Actions& out);
  void assign(Drone& d, Assignment a);
  bool covered(std::size_t line) const;
  /// Whether the drone can take work now: online, charged, on the ground or flying its plan.
  bool available(const Drone& d, const station::VehicleStatus* v) const;
  /// The charge the first sortie of `a` needs at takeoff, %: its energy and the model's reserve.
  double needed_percent(const Assignment& a) const;
  bool charged_for(const Assignment& a, double charge_percent) const;
  double time_left_s(const Drone& d, const station::VehicleStatus* v) const;
  /// Index of the waypoint ending `line` in sorties[0] of `a`; npos when not there.
  static std::size_t end_waypoint(const Assignment& a, std::size_t line);

  field::Field field_;
  planner::Sweep sweep_;
  route::Router router_;
  MissionConfig config_;
  std::map<std::string, Drone> drones_;
  std::vector<Line> lines_;
  std::set<field::PanelId> seen_;
  std::set<field::PanelId> unconfirmed_;  ///< covered, with a sighting still undecided
  MissionPhase phase_ = MissionPhase::running;
  /// Reasons noticed and not yet re-planned (no drone available), with the first's time.
  std::vector<std::string> pending_triggers_;
  std::optional<TimePoint> pending_since_{};
  std::vector<std::string> pending_notes_;  ///< from dispatched(), out with the next update()
  int issues_ = 0;  ///< plans issued: the first one and every re-plan
};

/// The store record of an assignment (VehiclePlan::plan): plan id, home, and each sortie's
/// lines and waypoints with the line each waypoint flies.
nlohmann::json write_assignment(const Assignment& a);
/// The assignment of a stored record. Throws std::invalid_argument naming the mission, the
/// vehicle and the version for a record that is not one, or a line not in `sweep`.
Assignment read_assignment(const report_store::VehiclePlan& record, const planner::Sweep& sweep);

}  // namespace sunfleet::mission
