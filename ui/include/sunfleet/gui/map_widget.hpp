#pragma once
// The map of the field, top view: panels coloured by coverage and findings, geofence, no-fly
// zones, home, each drone's planned path with its progress, the drones with heading and trail,
// and the anomaly markers. Drag pans, the wheel zooms about the cursor. Only these, fit() and a new
// field move the view: a resize (a dock, the window) keeps the zoom and the centre, and nothing
// that arrives (telemetry, plans, findings) refits it.
//
// Fast for large fields: the static layer (ground, geofence, zones, panels) is painted into a
// cached pixmap a quarter of the view larger on every side, with rows outside it skipped and far
// panels merged into runs; each frame only blits it (shifted while panning) and draws what moves.

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <QPixmap>
#include <QPolygonF>
#include <QStaticText>
#include <QWidget>

#include <Eigen/Core>

#include <sunfleet/field/field.hpp>
#include <sunfleet/gui/fleet_history.hpp>
#include <sunfleet/report_store/report_store.hpp>
#include <sunfleet/station/plan.hpp>

namespace sunfleet::gui {

class MapWidget : public QWidget {
  Q_OBJECT

 public:
  explicit MapWidget(QWidget* parent = nullptr);

  /// The field to draw; fits the view to its geofence (again when first shown, at its real size).
  void set_field(const field::Field& field);
  /// Panels seen in the mission (shaded as covered).
  void set_coverage(const std::vector<report_store::PanelSeen>& seen);
  /// The panels the plan cannot inspect (under or beside a no-fly zone): drawn apart from the
  /// panels merely not seen yet.
  void set_unreachable(const std::vector<field::PanelId>& panels);
  /// The panels drawn unreachable.
  const std::set<field::PanelId>& unreachable() const { return unreachable_; }
  /// The findings: one marker each, and their panels tinted by class.
  void set_reports(const std::vector<report_store::Report>& reports);
  /// The plans the vehicles fly, by vehicle id.
  void set_plans(const std::map<std::string, station::Plan>& plans);
  /// A plan not dispatched yet, drawn dashed; empty clears it.
  void set_preview(const std::vector<station::Plan>& plans);
  /// Where the drones come from; the map repaints when it updates.
  void set_fleet(const FleetHistory* history);
  void set_selected_vehicle(const std::string& vehicle_id);
  void set_selected_report(const std::string& report_id);

  /// Centres the field's geofence (or its rows) in the view.
  void fit();
  /// Pans by `delta` pixels and zooms by `factor` about the widget point `anchor`.
  void pan(const QPointF& delta);
  void zoom(double factor, const QPointF& anchor);
  /// Screen point of a field point, px.
  QPointF to_screen(const Eigen::Vector2d& world) const;
  Eigen::Vector2d to_world(const QPointF& screen) const;
  double pixels_per_metre() const { return scale_; }

  /// Drops the cached static layer, so the next paint draws everything (for the benchmark's
  /// worst case: every frame a new view).
  void invalidate_static_layer() { static_valid_ = false; }
  /// Frames painted so far.
  long frames() const { return frames_; }
  /// The report whose marker is within a few pixels of `screen`, if any.
  std::optional<std::string> report_at(const QPointF& screen) const;
  std::optional<std::string> vehicle_at(const QPointF& screen) const;

 signals:
  void reportClicked(const QString& report_id);
  void vehicleClicked(const QString& vehicle_id);
  void cursorMoved(double x_m, double y_m);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void showEvent(QShowEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;

 private:
  struct RowShape {
    QRectF bounds;                  ///< world, m
    std::vector<QPolygonF> panels;  ///< ground footprints, world m
  };
  /// Ground, geofence, zones, panels and home over `area` (widget px, beyond the widget).
  void paint_static(QPainter& p, const QRect& area);
  void paint_plans(QPainter& p);
  void paint_markers(QPainter& p);
  void paint_drones(QPainter& p);
  void paint_overlay(QPainter& p);
  QTransform world_to_screen() const;

  std::optional<field::Field> field_;
  std::vector<RowShape> rows_;
  std::map<field::PanelId, QColor> panel_colour_;  ///< panels not in it: unseen
  std::set<field::PanelId> seen_;
  std::set<field::PanelId> unreachable_;
  std::vector<report_store::Report> reports_;
  std::map<std::string, station::Plan> plans_;
  std::vector<station::Plan> preview_;
  const FleetHistory* fleet_ = nullptr;
  std::string selected_vehicle_;
  std::string selected_report_;

  Eigen::Vector2d centre_ = Eigen::Vector2d::Zero();  ///< world point at the widget centre, m
  double scale_ = 10.0;                               ///< px per m
  std::map<field::AnomalyClass, QPixmap> marker_sprites_;
  std::map<std::string, QStaticText> labels_;
  QPixmap static_layer_;
  bool static_valid_ = false;
  Eigen::Vector2d static_centre_ = Eigen::Vector2d::Zero();  ///< centre_ the layer was drawn at
  double static_scale_ = 0.0;                                ///< scale_ it was drawn at
  bool fit_on_show_ = false;  ///< the field came before the widget was on screen
  std::optional<QPointF> drag_from_;
  QPointF press_at_;
  QPointF cursor_;
  long frames_ = 0;
};

}  // namespace sunfleet::gui
