#include "sunfleet/gui/map_widget.hpp"

#include <algorithm>
#include <cmath>

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QStaticText>
#include <QWheelEvent>

#include "sunfleet/gui/style.hpp"

namespace sunfleet::gui {
namespace {

constexpr double kMinScale = 0.05;   // px per m: a 20 km field in view
constexpr double kMaxScale = 400.0;  // px per m: a crack fills the screen
constexpr double kMarkerRadius = 5.0;
constexpr double kDroneSize = 9.0;

QPointF qt(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }

QPolygonF polygon(const field::Polygon& poly) {
  QPolygonF out;
  for (const auto& v : poly) out << qt(v);
  return out;
}

/// The class a panel with several findings is shown in: the one that costs the most energy.
int severity(field::AnomalyClass c) {
  switch (c) {
    case field::AnomalyClass::hot_spot: return 4;
    case field::AnomalyClass::crack: return 3;
    case field::AnomalyClass::soiling: return 2;
    case field::AnomalyClass::bird: return 1;
    case field::AnomalyClass::other: return 0;
  }
  return 0;
}

/// A round step for a scale bar or grid near `metres`: 1, 2 or 5 times a power of ten.
double nice_step(double metres) {
  const double p = std::pow(10.0, std::floor(std::log10(metres)));
  for (const double m : {1.0, 2.0, 5.0}) {
    if (m * p >= metres) return m * p;
  }
  return 10.0 * p;
}

}  // namespace

MapWidget::MapWidget(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);
  setMinimumSize(320, 240);
  setAttribute(Qt::WA_OpaquePaintEvent);
  setFocusPolicy(Qt::StrongFocus);
}

void MapWidget::set_field(const field::Field& field) {
  field_ = field;
  unreachable_.clear();
  rows_.clear();
  for (std::size_t r = 0; r < field.rows.size(); ++r) {
    const field::Row& row = field.rows[r];
    RowShape shape;
    shape.panels.reserve(static_cast<std::size_t>(row.panels));
    for (int i = 1; i <= row.panels; ++i) {
      shape.panels.push_back(polygon(field::make_panel(row, static_cast<int>(r) + 1, i).footprint()));
    }
    shape.bounds = polygon(field::row_footprint(row)).boundingRect();
    rows_.push_back(std::move(shape));
  }
  plans_.clear();
  preview_.clear();
  reports_.clear();
  seen_.clear();
  panel_colour_.clear();
  // Before the widget is on screen its size is not yet the one it shows: fitted again then.
  fit_on_show_ = !isVisible();
  fit();
}

void MapWidget::set_coverage(const std::vector<report_store::PanelSeen>& seen) {
  std::set<field::PanelId> ids;
  for (const auto& s : seen) ids.insert(s.panel);
  if (ids == seen_) return;
  seen_ = std::move(ids);
  static_valid_ = false;
  update();
}

void MapWidget::set_unreachable(const std::vector<field::PanelId>& panels) {
  std::set<field::PanelId> ids(panels.begin(), panels.end());
  if (ids == unreachable_) return;
  unreachable_ = std::move(ids);
  static_valid_ = false;
  update();
}

void MapWidget::set_reports(const std::vector<report_store::Report>& reports) {
  reports_ = reports;
  std::map<field::PanelId, field::AnomalyClass> worst;
  for (const auto& r : reports_) {
    const auto it = worst.find(r.panel);
    if (it == worst.end() || severity(r.anomaly_class) > severity(it->second)) worst[r.panel] = r.anomaly_class;
  }
  panel_colour_.clear();
  for (const auto& [panel, c] : worst) panel_colour_[panel] = style::anomaly(c);
  static_valid_ = false;
  update();
}

void MapWidget::set_plans(const std::map<std::string, station::Plan>& plans) {
  plans_ = plans;
  update();
}

void MapWidget::set_preview(const std::vector<station::Plan>& plans) {
  preview_ = plans;
  update();
}

void MapWidget::set_fleet(const FleetHistory* history) {
  fleet_ = history;
  update();
}

void MapWidget::set_selected_vehicle(const std::string& vehicle_id) {
  selected_vehicle_ = vehicle_id;
  update();
}

void MapWidget::set_selected_report(const std::string& report_id) {
  selected_report_ = report_id;
  update();
}

void MapWidget::fit() {
  QRectF box;
  if (field_ && !field_->geofence.empty()) {
    box = polygon(field_->geofence).boundingRect();
  } else {
    for (const auto& r : rows_) box = box.united(r.bounds);
  }
  if (box.isEmpty()) box = QRectF(-50, -50, 100, 100);
  centre_ = {box.center().x(), box.center().y()};
  scale_ = std::clamp(0.92 * std::min(width() / box.width(), height() / box.height()), kMinScale, kMaxScale);
  static_valid_ = false;
  update();
}

void MapWidget::pan(const QPointF& delta) {
  // The static layer has a margin: a pan within it is a shifted blit, not a redraw.
  centre_ -= Eigen::Vector2d(delta.x(), -delta.y()) / scale_;
  update();
}

void MapWidget::zoom(double factor, const QPointF& anchor) {
  const Eigen::Vector2d before = to_world(anchor);
  scale_ = std::clamp(scale_ * factor, kMinScale, kMaxScale);
  centre_ += before - to_world(anchor);
  static_valid_ = false;
  update();
}

QTransform MapWidget::world_to_screen() const {
  QTransform t;
  t.translate(width() / 2.0, height() / 2.0);
  t.scale(scale_, -scale_);
  t.translate(-centre_.x(), -centre_.y());
  return t;
}

QPointF MapWidget::to_screen(const Eigen::Vector2d& world) const {
  return {width() / 2.0 + (world.x() - centre_.x()) * scale_, height() / 2.0 - (world.y() - centre_.y()) * scale_};
}

Eigen::Vector2d MapWidget::to_world(const QPointF& screen) const {
  return {centre_.x() + (screen.x() - width() / 2.0) / scale_, centre_.y() - (screen.y() - height() / 2.0) / scale_};
}

std::optional<std::string> MapWidget::report_at(const QPointF& screen) const {
  std::optional<std::string> best;
  double best_d = kMarkerRadius + 3.0;
  for (const auto& r : reports_) {
    const double d = QLineF(to_screen(r.position.head<2>()), screen).length();
    if (d <= best_d) {
      best_d = d;
      best = r.id;
    }
  }
  return best;
}

std::optional<std::string> MapWidget::vehicle_at(const QPointF& screen) const {
  if (fleet_ == nullptr) return std::nullopt;
  for (const auto& v : fleet_->vehicles()) {
    if (QLineF(to_screen(v.telemetry.position_m.head<2>()), screen).length() <= kDroneSize + 3.0) {
      return v.telemetry.vehicle_id;
    }
  }
  return std::nullopt;
}

void MapWidget::showEvent(QShowEvent*) {
  if (!fit_on_show_) return;
  fit_on_show_ = false;
  fit();
}

void MapWidget::resizeEvent(QResizeEvent*) { static_valid_ = false; }

void MapWidget::paintEvent(QPaintEvent*) {
  const qreal dpr = devicePixelRatioF();
  const QSize margin(width() / 4, height() / 4);
  const QSize layer_size = (size() + 2 * margin) * dpr;
  QPointF shift((static_centre_.x() - centre_.x()) * scale_, -(static_centre_.y() - centre_.y()) * scale_);
  if (!static_valid_ || static_layer_.size() != layer_size || static_scale_ != scale_ ||
      std::abs(shift.x()) > margin.width() || std::abs(shift.y()) > margin.height()) {
    static_layer_ = QPixmap(layer_size);
    static_layer_.setDevicePixelRatio(dpr);
    QPainter sp(&static_layer_);
    sp.translate(margin.width(), margin.height());
    paint_static(sp, rect().adjusted(-margin.width(), -margin.height(), margin.width(), margin.height()));
    static_valid_ = true;
    static_centre_ = centre_;
    static_scale_ = scale_;
    shift = {0.0, 0.0};
  }
  QPainter p(this);
  p.drawPixmap(QPointF(-margin.width(), -margin.height()) + shift, static_layer_);
  p.setRenderHint(QPainter::Antialiasing);
  paint_plans(p);
  paint_markers(p);
  paint_drones(p);
  paint_overlay(p);
  ++frames_;
}

void MapWidget::paint_static(QPainter& p, const QRect& area) {
  p.fillRect(area, style::kGround.darker(130));
  if (!field_) {
    p.setPen(QColor(180, 180, 180));
    p.drawText(rect(), Qt::AlignCenter, "No field loaded: File → Open field…");
    return;
  }
  const QTransform t = world_to_screen();
  const QRectF view = t.inverted().mapRect(QRectF(area));
  const QTransform base = p.transform();
  p.setTransform(t, true);

  const QPolygonF fence = polygon(field_->geofence);
  p.setPen(Qt::NoPen);
  p.setBrush(style::kGround);
  p.drawPolygon(fence);

  // A faint grid at a round spacing of about 60 px.
  const double step = nice_step(60.0 / scale_);
  QPen grid(QColor(255, 255, 255, 18));
  grid.setCosmetic(true);
  p.setPen(grid);
  for (double x = std::floor(view.left() / step) * step; x <= view.right(); x += step) {
    p.drawLine(QPointF(x, view.top()), QPointF(x, view.bottom()));
  }
  for (double y = std::floor(view.top() / step) * step; y <= view.bottom(); y += step) {
    p.drawLine(QPointF(view.left(), y), QPointF(view.right(), y));
  }

  // Panels. Seen from afar (a few pixels each) a run of neighbours of one colour is one quad,
  // so a 10 000-panel field costs a few hundred fills; close up, each panel with its outline.
  const auto colour = [this](const field::PanelId& id) {
    if (const auto it = panel_colour_.find(id); it != panel_colour_.end()) return it->second;
    if (unreachable_.contains(id)) return style::kPanelUnreachable;
    return seen_.contains(id) ? style::kPanelSeen : style::kPanel;
  };
  const bool close_up = scale_ >= 6.0;
  QPen edge(QColor(10, 14, 20));
  edge.setCosmetic(true);
  p.setPen(close_up ? edge : QPen(Qt::NoPen));
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    if (!rows_[r].bounds.intersects(view)) continue;
    const auto& panels = rows_[r].panels;
    const int row = static_cast<int>(r) + 1;
    if (close_up) {
      for (std::size_t i = 0; i < panels.size(); ++i) {
        if (!panels[i].boundingRect().intersects(view)) continue;
        p.setBrush(colour({row, static_cast<int>(i) + 1}));
        p.drawPolygon(panels[i]);
      }
      continue;
    }
    for (std::size_t first = 0; first < panels.size();) {
      const QColor c = colour({row, static_cast<int>(first) + 1});
      std::size_t last = first;
      while (last + 1 < panels.size() && colour({row, static_cast<int>(last) + 2}) == c) ++last;
      p.setBrush(c);
      p.drawPolygon(QPolygonF{panels[first][0], panels[last][1], panels[last][2], panels[first][3]});
      first = last + 1;
    }
  }

  QPen nfz(style::kNoFly, 2.0);
  nfz.setCosmetic(true);
  p.setPen(nfz);
  p.setBrush(QBrush(QColor(220, 60, 60, 90), Qt::BDiagPattern));
  for (const auto& zone : field_->no_fly_zones) p.drawPolygon(polygon(zone));

  QPen fence_pen(style::kGeofence, 2.0, Qt::DashLine);
  fence_pen.setCosmetic(true);
  p.setPen(fence_pen);
  p.setBrush(Qt::NoBrush);
  p.drawPolygon(fence);

  p.setTransform(base);
  p.setRenderHint(QPainter::Antialiasing);
  const QPointF home = to_screen(field_->home.head<2>());
  p.setPen(QPen(Qt::white, 2.0));
  p.setBrush(QColor(40, 120, 200));
  p.drawEllipse(home, 9.0, 9.0);
  QFont bold = p.font();
  bold.setBold(true);
  p.setFont(bold);
  p.drawText(QRectF(home - QPointF(9, 9), QSizeF(18, 18)), Qt::AlignCenter, "H");
}

void MapWidget::paint_plans(QPainter& p) {
  const auto colour_of = [this](const std::string& id) {
    if (fleet_ != nullptr) {
      const auto& vs = fleet_->vehicles();
      for (std::size_t i = 0; i < vs.size(); ++i) {
        if (vs[i].telemetry.vehicle_id == id) return style::vehicle(i);
      }
    }
    return QColor(200, 200, 200);
  };
  for (const auto& [id, plan] : plans_) {
    const QColor c = colour_of(id);
    int done = 0;
    if (fleet_ != nullptr) {
      if (const auto* v = fleet_->find(id); v != nullptr && v->telemetry.plan_id == plan.plan_id) {
        done = std::max(0, v->telemetry.waypoint_index);
      }
    }
    const bool selected = id == selected_vehicle_;
    for (std::size_t i = 1; i < plan.waypoints.size(); ++i) {
      const bool flown = static_cast<int>(i) < done;
      QColor lc = c;
      lc.setAlpha(flown ? 70 : (selected ? 255 : 190));
      // Lines of 1 px take the raster engine's fast antialiased path; only the selected plan is bold.
      QPen pen(lc, selected && plan.waypoints[i].capture ? 2.5 : 1.0);
      if (!plan.waypoints[i].capture) pen.setStyle(Qt::DotLine);
      p.setPen(pen);
      p.drawLine(to_screen(plan.waypoints[i - 1].position_m.head<2>()), to_screen(plan.waypoints[i].position_m.head<2>()));
    }
    if (done < static_cast<int>(plan.waypoints.size())) {
      const QPointF target = to_screen(plan.waypoints[static_cast<std::size_t>(done)].position_m.head<2>());
      p.setPen(QPen(c, 1.5));
      p.setBrush(Qt::NoBrush);
      p.drawEllipse(target, 4.0, 4.0);
    }
  }
  QPen dashed(QColor(255, 255, 255, 200), 1.5, Qt::DashLine);
  for (std::size_t k = 0; k < preview_.size(); ++k) {
    QColor c = style::vehicle(k);
    dashed.setColor(c);
    p.setPen(dashed);
    const auto& w = preview_[k].waypoints;
    QPolygonF line;
    for (const auto& wp : w) line << to_screen(wp.position_m.head<2>());
    p.drawPolyline(line);
    p.setBrush(c);
    p.setPen(Qt::NoPen);
    for (const QPointF& pt : line) p.drawEllipse(pt, 2.0, 2.0);
  }
}

void MapWidget::paint_markers(QPainter& p) {
  // One antialiased sprite per class, blitted: hundreds of markers cost hundreds of blits.
  const qreal dpr = devicePixelRatioF();
  const double half = kMarkerRadius + 1.5;
  for (const auto& r : reports_) {
    const QPointF at = to_screen(r.position.head<2>());
    if (!rect().adjusted(-10, -10, 10, 10).contains(at.toPoint())) continue;
    auto sprite = marker_sprites_.find(r.anomaly_class);
    if (sprite == marker_sprites_.end() || sprite->second.devicePixelRatio() != dpr) {
      QPixmap pix(QSize(static_cast<int>(2 * half + 1), static_cast<int>(2 * half + 1)) * dpr);
      pix.setDevicePixelRatio(dpr);
      pix.fill(Qt::transparent);
      QPainter sp(&pix);
      sp.setRenderHint(QPainter::Antialiasing);
      sp.setPen(QPen(QColor(0, 0, 0, 230), 2.0));
      sp.setBrush(style::anomaly(r.anomaly_class));
      sp.drawEllipse(QPointF(half + 0.5, half + 0.5), kMarkerRadius, kMarkerRadius);
      sprite = marker_sprites_.insert_or_assign(r.anomaly_class, pix).first;
    }
    p.drawPixmap(at - QPointF(half + 0.5, half + 0.5), sprite->second);
    if (r.id == selected_report_) {
      p.setBrush(Qt::NoBrush);
      p.setPen(QPen(Qt::white, 2.0));
      p.drawEllipse(at, kMarkerRadius + 4.0, kMarkerRadius + 4.0);
    }
  }
}

void MapWidget::paint_drones(QPainter& p) {
  if (fleet_ == nullptr) return;
  const auto& vs = fleet_->vehicles();
  for (std::size_t k = 0; k < vs.size(); ++k) {
    const station::VehicleStatus& v = vs[k];
    const std::string& id = v.telemetry.vehicle_id;
    const bool lost = v.link == station::Link::lost;
    const QColor c = lost ? style::lost() : style::vehicle(k);

    const auto& samples = fleet_->samples(id);
    const std::size_t start = fleet_->trail_start(id);
    const std::size_t n = samples.size() - start;
    if (n >= 2) {
      QPolygonF trail;
      trail.reserve(static_cast<qsizetype>(n));
      for (std::size_t i = start; i < samples.size(); ++i) trail << to_screen(samples[i].position_m.head<2>());
      QColor tc = c;
      tc.setAlpha(150);
      p.setPen(QPen(tc, 1.0));
      p.drawPolyline(trail);
    }

    const QPointF at = to_screen(v.telemetry.position_m.head<2>());
    p.save();
    p.translate(at);
    p.rotate(-v.telemetry.attitude_rad.z() * 180.0 / M_PI);
    const QPolygonF arrow{QPointF(kDroneSize, 0), QPointF(-kDroneSize * 0.7, kDroneSize * 0.65),
                          QPointF(-kDroneSize * 0.35, 0), QPointF(-kDroneSize * 0.7, -kDroneSize * 0.65)};
    p.setPen(QPen(Qt::black, 1.2));
    p.setBrush(c);
    p.drawPolygon(arrow);
    p.restore();
    if (id == selected_vehicle_) {
      p.setPen(QPen(Qt::white, 1.5, Qt::DashLine));
      p.setBrush(Qt::NoBrush);
      p.drawEllipse(at, kDroneSize + 5.0, kDroneSize + 5.0);
    }
    // Laid out once per vehicle: text shaping every frame would cost more than the map.
    auto label = labels_.find(id);
    if (label == labels_.end()) {
      label = labels_.emplace(id, QStaticText(QString::fromStdString(id))).first;
      label->second.setPerformanceHint(QStaticText::AggressiveCaching);
    }
    const QPointF corner = at + QPointF(kDroneSize + 3.0, -kDroneSize - p.fontMetrics().ascent());
    p.setPen(QColor(0, 0, 0, 180));
    p.drawStaticText(corner + QPointF(1.0, 1.0), label->second);
    p.setPen(c);
    p.drawStaticText(corner, label->second);
  }
}

void MapWidget::paint_overlay(QPainter& p) {
  // Scale bar, bottom left.
  const double metres = nice_step(120.0 / scale_);
  const double px = metres * scale_;
  const QPointF a(16, height() - 20);
  p.setPen(QPen(Qt::white, 2.0));
  p.drawLine(a, a + QPointF(px, 0));
  p.drawLine(a, a + QPointF(0, -6));
  p.drawLine(a + QPointF(px, 0), a + QPointF(px, -6));
  p.drawText(a + QPointF(0, -9), metres >= 1000 ? QString("%1 km").arg(metres / 1000) : QString("%1 m").arg(metres));

  // North arrow, top right.
  const QPointF n(width() - 24, 34);
  p.setBrush(Qt::white);
  p.setPen(Qt::NoPen);
  p.drawPolygon(QPolygonF{n + QPointF(0, -16), n + QPointF(6, 4), n + QPointF(0, 0), n + QPointF(-6, 4)});
  p.setPen(Qt::white);
  p.drawText(QRectF(n.x() - 10, n.y() + 4, 20, 16), Qt::AlignCenter, "N");

  // Legend, top left.
  struct Entry {
    QColor colour;
    QString text;
  };
  std::vector<Entry> legend{{style::kPanel, "panel, not seen"}, {style::kPanelSeen, "panel seen"}};
  if (!unreachable_.empty()) legend.push_back({style::kPanelUnreachable, "panel unreachable"});
  for (const auto c : report_store::kAnomalyClasses) {
    if (c != field::AnomalyClass::other) legend.push_back({style::anomaly(c), style::anomaly_name(c)});
  }
  const QFontMetrics fm(p.font());
  const double line = fm.height() + 2;
  QRectF box(10, 10, 150, line * static_cast<double>(legend.size()) + 10);
  p.setPen(Qt::NoPen);
  p.setBrush(QColor(0, 0, 0, 140));
  p.drawRoundedRect(box, 4, 4);
  for (std::size_t i = 0; i < legend.size(); ++i) {
    const double y = box.top() + 5 + line * static_cast<double>(i);
    p.setBrush(legend[i].colour);
    p.setPen(Qt::NoPen);
    p.drawRect(QRectF(box.left() + 8, y + 3, 14, line - 6));
    p.setPen(QColor(230, 230, 230));
    p.drawText(QPointF(box.left() + 30, y + fm.ascent()), legend[i].text);
  }

  // Cursor position, bottom right.
  const Eigen::Vector2d w = to_world(cursor_);
  const QString where = QString("x %1 m  y %2 m").arg(w.x(), 0, 'f', 1).arg(w.y(), 0, 'f', 1);
  const QRectF text_box(width() - fm.horizontalAdvance(where) - 22, height() - line - 12, fm.horizontalAdvance(where) + 12, line + 4);
  p.setPen(Qt::NoPen);
  p.setBrush(QColor(0, 0, 0, 140));
  p.drawRoundedRect(text_box, 4, 4);
  p.setPen(QColor(230, 230, 230));
  p.drawText(text_box, Qt::AlignCenter, where);
}

void MapWidget::wheelEvent(QWheelEvent* event) {
  zoom(std::pow(1.0015, event->angleDelta().y()), event->position());
  event->accept();
}

void MapWidget::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton) {
    drag_from_ = event->position();
    press_at_ = event->position();
  }
}

void MapWidget::mouseMoveEvent(QMouseEvent* event) {
  cursor_ = event->position();
  if (drag_from_ && (event->buttons() & Qt::LeftButton)) {
    pan(event->position() - *drag_from_);
    drag_from_ = event->position();
  } else {
    update();
  }
  const Eigen::Vector2d w = to_world(cursor_);
  emit cursorMoved(w.x(), w.y());
}

void MapWidget::mouseReleaseEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton) return;
  drag_from_.reset();
  if (QLineF(press_at_, event->position()).length() > 4.0) return;
  if (const auto report = report_at(event->position())) {
    selected_report_ = *report;
    update();
    emit reportClicked(QString::fromStdString(*report));
  } else if (const auto vehicle = vehicle_at(event->position())) {
    emit vehicleClicked(QString::fromStdString(*vehicle));
  }
}

}  // namespace sunfleet::gui
