#pragma once
// Live plots of the selected drone (Qt Charts): its ground track against the planned path,
// altitude against the target waypoint's, tracking error and battery, over the bounded history
// FleetHistory keeps.

#include <map>
#include <string>

#include <QWidget>

#include <sunfleet/gui/fleet_history.hpp>
#include <sunfleet/station/plan.hpp>

class QChart;
class QLineSeries;
class QScatterSeries;
class QValueAxis;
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

  /// Points in the series of the track, error and battery plots (for tests).
  int track_points() const;
  int error_points() const;

 private:
  struct Plot {
    QChart* chart = nullptr;
    QValueAxis* x = nullptr;
    QValueAxis* y = nullptr;
  };
  Plot make_plot(const QString& title, const QString& x_title, const QString& y_title);

  std::string vehicle_;
  std::map<std::string, station::Plan> plans_;
  QLabel* title_;
  Plot track_, altitude_, error_, battery_;
  QLineSeries* track_flown_;
  QLineSeries* track_planned_;
  QLineSeries* altitude_flown_;
  QLineSeries* altitude_target_;
  QLineSeries* error_series_;
  QLineSeries* battery_series_;
};

}  // namespace sunfleet::gui
