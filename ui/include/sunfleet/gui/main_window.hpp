#pragma once
// sunfleet-gui's window: the map in the middle, docks around it (fleet, mission, anomalies,
// plots, simulated drones and their logs, events), the station core underneath. Every view reads
// one fleet state: the FleetPoller (fleet), the ReportSource (findings), the plans and the
// CameraFeed. Live, the station drives them (every DDS input through the poller's timer on the
// GUI thread); replaying, a recording read straight from its file drives them through the
// ReplayBar's timeline, and the same views show it.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>

#include <QMainWindow>
#include <QStringList>

#include <sunfleet/field/field.hpp>
#include <sunfleet/station/station_node.hpp>

class QApplication;
class QLabel;
class QMenu;
class QPlainTextEdit;
class QSettings;
class QSpinBox;
class QToolBar;

namespace sunfleet::gui {

class AnomalyPanel;
class CameraFeed;
class CameraView;
class FleetPoller;
class FleetTable;
class MapWidget;
class MissionPanel;
class PlotsWidget;
class ReplayBar;
class ReportSource;
class VehiclesPanel;

struct MainWindowOptions {
  std::optional<int> domain;                ///< none: the last one (settings), else 0
  std::filesystem::path field;              ///< none: the shipped default
  /// The station database missions are inspected into; none: station.db in the GUI's data folder.
  std::filesystem::path store;
  int spawn = 0;                            ///< simulated drones to start at once
  double spawn_speed = 1.0;                 ///< their sim time per wall time
  /// What the spawned drones' cameras render; none: the shipped truth with the shipped field.
  std::filesystem::path truth;
  /// Preview and dispatch the mission for `spawn` drones (or the panel's count) once they are
  /// online.
  bool start = false;
  std::filesystem::path log_dir;            ///< vehicle logs; none: a folder under /tmp
  QString settings_file;                    ///< none: the user's settings
  std::filesystem::path replay;             ///< a recording to open at once (--replay)
  int poll_ms = 50;                         ///< fleet registry poll period
  /// DDS-Security: the fleet PKI (scripts/fleet-pki) and the station identity in it; the
  /// spawned drones use it too. Empty: none.
  std::filesystem::path secure;
  std::string identity = "station";
};

/// Fusion with a dark palette: what an operator reads in a tent in the sun.
void apply_theme(QApplication& app);

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(MainWindowOptions options = {}, QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Loads a field file as the user's choice (File > Open recent lists it); returns what the
  /// status bar says: its panels, or why it could not be opened.
  QString open_field(const std::filesystem::path& file);
  /// Shows the findings of a station database as the user's choice (File > Open recent lists it).
  void open_store(const std::filesystem::path& file);
  /// The fields and station databases opened last, newest first (File > Open recent).
  QStringList recent(const QString& key) const;
  static inline const QString kRecentFields = "recent/fields";
  static inline const QString kRecentStores = "recent/stores";
  /// Moves the station to another DDS domain; returns why it could not, empty on success.
  QString set_domain(int domain);
  /// Saves the settings now (also done on close).
  void save_settings();
  /// Shows the recording `file` instead of the live station, paused at its start; returns why it
  /// could not, empty on success.
  QString open_recording(const std::filesystem::path& file);
  /// Back to the live station.
  void close_recording();
  bool replaying() const;
  /// Moves the replay to the first sighting of a report; false when it has none.
  bool jump_to_report(const std::string& report_id);

  station::StationNode* node() const { return node_.get(); }
  FleetPoller& poller() const { return *poller_; }
  MapWidget& map() const { return *map_; }
  FleetTable& fleet_table() const { return *fleet_table_; }
  MissionPanel& mission() const { return *mission_; }
  AnomalyPanel& anomalies() const { return *anomalies_; }
  PlotsWidget& plots() const { return *plots_; }
  VehiclesPanel& vehicles() const { return *vehicles_; }
  CameraView& camera() const { return *camera_; }
  ReplayBar& replay() const { return *replay_; }
  /// The station database missions write: --store, the one opened, or the data folder's.
  std::filesystem::path store_file() const;
  ReportSource& reports() const { return *reports_; }
  const std::optional<field::Field>& field() const { return field_; }
  /// Shows the dock whose title is `title` in front of its tab group.
  void raise_dock(const QString& title);

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  void command(const std::string& vehicle_id, station::CommandKind kind);
  void status(const QString& text);
  void on_poll();
  /// The --start mission: dispatched once the drones are online.
  void start_when_online();
  std::filesystem::path truth_for(const std::filesystem::path& field_file) const;
  /// open_field(), listed in File > Open recent only when `remember`: not the defaults the
  /// window starts with, which the user never chose.
  QString load_field(const std::filesystem::path& file, bool remember);
  void show_field(const field::Field& field, const std::filesystem::path& file);
  /// The replay's moment `t` in every view.
  void show_moment(qint64 t_ns);
  /// The replay's frame of the selected vehicle at the moment shown, with the detector's boxes.
  void show_replay_frame();
  QDockWidget* dock(const QString& title, QWidget* content, Qt::DockWidgetArea area);
  void remember_recent(const QString& key, const std::filesystem::path& file);
  void fill_recent(QMenu* menu);
  static constexpr int kRecentKept = 8;

  MainWindowOptions options_;
  std::unique_ptr<QSettings> settings_;
  std::unique_ptr<station::StationNode> node_;
  std::unique_ptr<CameraFeed> feed_;
  std::optional<field::Field> field_;
  std::filesystem::path field_file_;
  FleetPoller* poller_;
  ReportSource* reports_;
  MapWidget* map_;
  FleetTable* fleet_table_;
  MissionPanel* mission_;
  AnomalyPanel* anomalies_;
  PlotsWidget* plots_;
  VehiclesPanel* vehicles_;
  CameraView* camera_;
  QPlainTextEdit* events_;
  QSpinBox* domain_box_;
  QLabel* fleet_status_;
  QLabel* store_status_;
  QLabel* cursor_status_;
  ReplayBar* replay_;
  QToolBar* replay_bar_;
  std::uint64_t replay_frame_ = 0;  ///< frame_seq + 1 of the replayed frame shown, 0 none
  long polls_ = 0;
  bool start_pending_ = false;
};

}  // namespace sunfleet::gui
