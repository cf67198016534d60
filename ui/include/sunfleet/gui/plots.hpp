#pragma once
// Live plots of the selected drone (Qt Charts), the paper's figures live: its ground track
// against the planned path, position against the reference the controller tracks (x, y, z), the
// tracking error, the controls (thrust u1; torques u2..u4) and the battery, over the bounded
// history FleetHistory keeps.

#include <array>
#include <map>
#include <string>

#include <QWidget>

#include <sunfleet/gui/fleet_history.hpp>
#include <sunfleet/station/plan.hpp>

class QChart;
class QLineSeries;
class QScatterSeries;
class QCategoryAxis;
class QLabel;

namespace sunfleet::gui {

class PlotsWidget : public QWidget {
  Q_OBJECT

 public:
  explicit PlotsWidget(QWidget* parent = nullptr);

  void set_vehicle(const std::string& vehicle_id);
  void set_plans(const std::map<std::string, station::Plan>& plans);
  /// Redraws from `history` (the caller throttles: a few times a second is plenty).
  void refresh(const FleetHistory& history);

  /// Points in the series of the track, error, reference and controls plots (for tests).
  int track_points() const;
  int error_points() const;
  int reference_points() const;
  int control_points() const;

 private:
  struct Plot {
    QChart* chart = nullptr;
    QCategoryAxis* x = nullptr;  ///< ticks placed and labelled by sunfleet::plot
    QCategoryAxis* y = nullptr;
  };
  Plot make_plot(const QString& title, const QString& x_title, const QString& y_title);

  std::string vehicle_;
  std::map<std::string, station::Plan> plans_;
  QLabel* title_;
  Plot track_, position_, error_, battery_, thrust_, torques_;
  QLineSeries* track_flown_;
  QLineSeries* track_planned_;
  std::array<QLineSeries*, 3> position_flown_;     ///< x, y, z
  std::array<QLineSeries*, 3> position_reference_;
  QLineSeries* error_series_;
  QLineSeries* battery_series_;
  QLineSeries* thrust_series_;
  std::array<QLineSeries*, 3> torque_series_;  ///< u2, u3, u4
};

}  // namespace sunfleet::gui
