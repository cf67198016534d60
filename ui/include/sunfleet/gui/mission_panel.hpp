#pragma once
// The mission panel: the operator's settings (ground resolution or altitude, overlaps, speed,
// drones), a preview of the plans on the map with what they cost, dispatch to the drones online,
// and the mission's progress (panels covered, flight time left).

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <QWidget>

#include <sunfleet/field/field.hpp>
#include <sunfleet/gui/fleet_history.hpp>
#include <sunfleet/gui/report_source.hpp>
#include <sunfleet/gui/sweep.hpp>
#include <sunfleet/station/station_node.hpp>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;

namespace sunfleet::gui {

class MissionPanel : public QWidget {
  Q_OBJECT

 public:
  /// `node` gives the station to dispatch through (nullptr while there is none); `fleet` is
  /// what the GUI knows of the vehicles.
  MissionPanel(std::function<station::StationNode*()> node, const FleetHistory& fleet, QWidget* parent = nullptr);
  /// Joins the dispatches still waiting for answers.
  ~MissionPanel() override;

  void set_field(const field::Field& field, const QString& file);
  /// The settings as the widgets hold them.
  MissionSettings settings() const;
  void set_settings(const MissionSettings& settings);

  /// Plans the mission for the settings (the seam to the planner); shows it and its cost.
  /// Returns false, with the reason shown, when it cannot.
  bool preview();
  /// Sends the previewed plans to the online vehicles (by id), taking off those on the ground
  /// once they accept. Returns false, with the reason shown, when it cannot start.
  bool dispatch();
  /// Whether a dispatch is waiting for answers.
  bool busy() const;
  /// Updates the progress bar and the time left.
  void update_progress(const ReportSource& reports);

  const std::vector<station::Plan>& previewed() const { return preview_; }
  /// The plans accepted, by vehicle id.
  const std::map<std::string, station::Plan>& accepted() const { return accepted_; }
  /// Every dispatch result so far, in order.
  const std::vector<station::DispatchResult>& results() const { return results_; }
  QPushButton* preview_button() const { return preview_button_; }
  QPushButton* dispatch_button() const { return dispatch_button_; }
  QSpinBox* drones_box() const { return drones_; }
  int progress_percent() const;

 signals:
  void openFieldRequested();
  void previewChanged(const std::vector<station::Plan>& plans);
  /// A vehicle accepted its plan: the plans in force, by vehicle.
  void plansChanged(const std::map<std::string, station::Plan>& plans);
  void message(const QString& text);

 private:
  void log(const QString& line);
  void finished(const station::DispatchResult& result, bool took_off);

  std::function<station::StationNode*()> node_;
  const FleetHistory& fleet_;
  std::optional<field::Field> field_;
  std::vector<station::Plan> preview_;
  std::map<std::string, station::Plan> assigned_;  ///< dispatched, by vehicle
  std::map<std::string, station::Plan> accepted_;
  std::vector<station::DispatchResult> results_;
  std::vector<std::jthread> workers_;
  int pending_ = 0;

  QLabel* field_label_;
  QComboBox* height_mode_;
  QDoubleSpinBox* gsd_;
  QDoubleSpinBox* altitude_;
  QSpinBox* forward_;
  QSpinBox* side_;
  QDoubleSpinBox* speed_;
  QSpinBox* drones_;
  QLabel* cost_;
  QPushButton* preview_button_;
  QPushButton* dispatch_button_;
  QProgressBar* progress_;
  QLabel* eta_;
  QPlainTextEdit* log_;
};

}  // namespace sunfleet::gui
