#pragma once
// The mission panel: the operator's settings (ground resolution or altitude, overlaps, speed,
// drones), a preview of the station planner's fleet plan (planner::plan_fleet) on the map with
// its estimate, and dispatch as a MissionRun (the station's mission runner and inspection) whose
// progress, re-plans and controls (pause, resume, abort, return home) the panel follows.

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <QWidget>

#include <sunfleet/field/field.hpp>
#include <sunfleet/gui/fleet_history.hpp>
#include <sunfleet/gui/mission_run.hpp>
#include <sunfleet/planner/fleet.hpp>
#include <sunfleet/station/station_node.hpp>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;

namespace sunfleet::gui {

struct MissionSettings {
  /// true: fly at altitude_m above the panels; false: as high as gsd_m_per_px allows.
  bool by_altitude = false;
  double gsd_m_per_px = 0.03;     ///< coarsest ground resolution on the panels, m/px
  /// Camera above the panels' centres, m: the operator's with by_altitude, else the one the
  /// planner chose for gsd_m_per_px (what the panel shows).
  double altitude_m = 8.0;
  double forward_overlap = 0.5;   ///< of consecutive frames along a line, 0..0.95
  double side_overlap = 0.2;      ///< image width kept as side margin, 0..0.9
  double speed_mps = 3.0;         ///< along the sweep lines, m/s
  int drones = 1;
  /// The drones' full pack, Wh, and their time on the pad between sorties, s (the vehicles'
  /// --battery-capacity and --battery-swap): where the planner cuts sorties.
  double battery_capacity_wh = planner::VehicleModel{}.capacity_wh;
  double turnaround_s = planner::VehicleModel{}.turnaround_s;
  /// Record every mission beside the station database (session::SessionConfig::record).
  bool record = true;
};

/// The session's setup for `settings` over `field_file` with the drones' camera (the vehicles'
/// camera file); no drones yet.
session::Setup session_setup(const MissionSettings& settings, const std::filesystem::path& field_file,
                             const std::filesystem::path& camera_file);
/// The planner's request for `settings` with the drones' camera (the vehicles' camera file).
planner::SweepRequest sweep_request(const MissionSettings& settings, const std::filesystem::path& camera_file);

/// The plans of a fleet plan, one per sortie, as the map draws them.
std::vector<station::Plan> sortie_plans(const planner::FleetPlan& plan);

class MissionPanel : public QWidget {
  Q_OBJECT

 public:
  /// `node` gives the station to fly through (nullptr while there is none); `fleet` is what the
  /// GUI knows of the vehicles; `store` the station database the inspection writes; `on_frame`
  /// receives each inspected frame on the inspection's thread.
  MissionPanel(std::function<station::StationNode*()> node, const FleetHistory& fleet,
               std::function<std::filesystem::path()> store,
               std::function<void(const inspection::InspectedFrame&)> on_frame, QWidget* parent = nullptr);
  /// Ends the mission run (its thread and its inspection).
  ~MissionPanel() override;

  void set_field(const field::Field& field, const QString& file);
  /// Off while a recording is replayed: the fleet shown then is not one to fly.
  void set_live(bool live);
  MissionSettings settings() const;
  void set_settings(const MissionSettings& settings);

  /// Plans the fleet for the settings over the drones online (or, while fewer are, as many at the
  /// field's spread homes); draws it and shows its estimate. Returns false, with the reason shown,
  /// when it cannot.
  bool preview();
  /// Plans again over the drones online and starts the mission run. Returns false, with the
  /// reason shown, when it cannot start.
  bool dispatch();
  void control(MissionRun::Control c);
  /// Whether a mission flies: the station must stay on its domain.
  bool busy() const { return run_ != nullptr && !run_->finished(); }
  /// Ends the run of a finished mission (before the station it ran on goes).
  void release() { run_.reset(); }
  /// Takes the run's latest snapshot: progress, plans, events (the main window's slow poll).
  void update_progress();

  const std::optional<planner::FleetPlan>& previewed() const { return preview_; }
  const MissionRun* run() const { return run_.get(); }
  /// The run's latest snapshot.
  const MissionSnapshot& snapshot() const { return snapshot_; }
  QPushButton* preview_button() const { return preview_button_; }
  QPushButton* dispatch_button() const { return dispatch_button_; }
  QSpinBox* drones_box() const { return drones_; }
  QComboBox* height_mode_box() const { return height_mode_; }
  QDoubleSpinBox* resolution_box() const { return gsd_; }
  /// The altitude above the panels: typed with the height by altitude, else the plan's.
  QDoubleSpinBox* altitude_box() const { return altitude_; }
  QCheckBox* record_box() const { return record_; }
  QString estimate_text() const;
  QString log_text() const;
  int progress_permille() const;

 signals:
  void openFieldRequested();
  void previewChanged(const std::vector<station::Plan>& plans);
  /// The panels the plan shown cannot inspect (planner::Sweep::unreachable), for the map.
  void unreachableChanged(const std::vector<field::PanelId>& panels);
  /// The sorties in force changed: by vehicle.
  void plansChanged(const std::map<std::string, station::Plan>& plans);
  /// A mission run started: its id in the station database.
  void missionStarted(const QString& mission_id);
  void message(const QString& text);

 private:
  void log(const QString& line);
  /// The altitude box for the height mode: editable by altitude; by resolution, disabled and
  /// showing the height the planner flies for the settings over the field.
  void show_planned_altitude();
  /// The drones a plan is made for now; `online` tells whether they are real.
  std::vector<planner::DroneSpec> drones(bool& online) const;
  std::optional<planner::FleetPlan> plan(const std::vector<planner::DroneSpec>& drones, QString& problem) const;
  void show_estimate(const planner::FleetPlan& plan, bool online);
  void enable_controls();

  std::function<station::StationNode*()> node_;
  const FleetHistory& fleet_;
  std::function<std::filesystem::path()> store_;
  std::function<void(const inspection::InspectedFrame&)> on_frame_;
  std::optional<field::Field> field_;
  std::filesystem::path field_file_;
  bool live_ = true;
  std::optional<planner::FleetPlan> preview_;
  std::unique_ptr<MissionRun> run_;
  MissionSnapshot snapshot_;
  std::map<std::string, std::string> shown_plans_;  ///< plan id by vehicle, as last emitted

  QLabel* field_label_;
  QComboBox* height_mode_;
  QDoubleSpinBox* gsd_;
  QDoubleSpinBox* altitude_;
  QSpinBox* forward_;
  QSpinBox* side_;
  QDoubleSpinBox* speed_;
  QSpinBox* drones_;
  QDoubleSpinBox* capacity_;
  QDoubleSpinBox* turnaround_;
  QCheckBox* record_;
  QLabel* cost_;
  QPushButton* preview_button_;
  QPushButton* dispatch_button_;
  QPushButton* pause_button_;
  QPushButton* resume_button_;
  QPushButton* home_button_;
  QPushButton* abort_button_;
  QProgressBar* progress_;
  QLabel* eta_;
  QPlainTextEdit* log_;
};

}  // namespace sunfleet::gui
