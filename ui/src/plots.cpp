#include "sunfleet/gui/plots.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <QCategoryAxis>
#include <QChart>
#include <QChartView>
#include <QGridLayout>
#include <QLabel>
#include <QLegendMarker>
#include <QLineSeries>
#include <QVBoxLayout>

#include "sunfleet/plot/plot.hpp"

namespace sunfleet::gui {
namespace {

/// Sets an axis to span [lo, hi] with ticks and labels from sunfleet::plot, as the PNG
/// plots have them: round steps, and no float noise such as "-0" or 5.55e-17 at zero,
/// which QValueAxis's printf formats show. A vertical axis keeps every other tick beyond
/// four: the dock's plots are about 80 px high, and QCategoryAxis elides a label ("…")
/// that is taller than its distance to the next.
void set_axis(QCategoryAxis* axis, double lo, double hi) {
  for (const QString& label : axis->categoriesLabels()) axis->remove(label);
  std::vector<double> ticks = plot::ticks(lo, hi);
  double step = ticks.size() > 1 ? ticks[1] - ticks[0] : hi - lo;
  if (axis->orientation() == Qt::Vertical && ticks.size() > 4) {
    std::erase_if(ticks, [&](double v) { return std::llround(v / step) % 2 != 0; });
    step *= 2.0;
  }
  for (const double v : ticks) axis->append(QString::fromStdString(plot::tick_label(v, step)), v);
  axis->setRange(lo, hi);
}

/// Sets an axis to span [lo, hi] with a little room, and at least `min_span`.
void fit_axis(QCategoryAxis* axis, double lo, double hi, double min_span) {
  if (!(hi >= lo)) {
    lo = 0.0;
    hi = min_span;
  }
  if (hi - lo < min_span) {
    const double mid = (lo + hi) / 2.0;
    lo = mid - min_span / 2.0;
    hi = mid + min_span / 2.0;
  }
  const double pad = 0.05 * (hi - lo);
  set_axis(axis, lo - pad, hi + pad);
}

QCategoryAxis* value_axis(const QString& title) {
  auto* axis = new QCategoryAxis;
  axis->setLabelsPosition(QCategoryAxis::AxisLabelsPositionOnValue);
  axis->setTitleText(title);
  return axis;
}

QLineSeries* series(QChart* chart, const QString& name, const QColor& colour, double width, Qt::PenStyle style = Qt::SolidLine) {
  auto* s = new QLineSeries(chart);
  s->setName(name);
  QPen pen(colour, width, style);
  s->setPen(pen);
  s->setUseOpenGL(false);
  chart->addSeries(s);
  for (auto* axis : chart->axes()) s->attachAxis(axis);
  return s;
}

}  // namespace

PlotsWidget::Plot PlotsWidget::make_plot(const QString& title, const QString& x_title, const QString& y_title) {
  Plot p;
  p.chart = new QChart;
  p.chart->setTheme(QChart::ChartThemeDark);
  p.chart->setTitle(title);
  p.chart->setMargins(QMargins(2, 2, 2, 2));
  p.chart->setBackgroundRoundness(0);
  p.chart->legend()->setAlignment(Qt::AlignBottom);
  p.chart->setAnimationOptions(QChart::NoAnimation);
  p.x = value_axis(x_title);
  p.y = value_axis(y_title);
  p.chart->addAxis(p.x, Qt::AlignBottom);
  p.chart->addAxis(p.y, Qt::AlignLeft);
  sunfleet::plot::keep_titles_whole(*p.chart);
  return p;
}

PlotsWidget::PlotsWidget(QWidget* parent) : QWidget(parent), title_(new QLabel(this)) {
  track_ = make_plot("Ground track", "x (m)", "y (m)");
  position_ = make_plot("Position (dashed: ref)", "sim time (s)", "position (m)");
  error_ = make_plot("Tracking error", "sim time (s)", "error (cm)");
  battery_ = make_plot("Battery charge", "sim time (s)", "charge (%)");
  thrust_ = make_plot("Thrust u1", "sim time (s)", "thrust (N)");
  torques_ = make_plot("Torques u2..u4", "sim time (s)", "torque (N m)");
  track_planned_ = series(track_.chart, "planned path", QColor(255, 255, 255, 160), 1.5, Qt::DashLine);
  track_flown_ = series(track_.chart, "flown", QColor(0, 200, 255), 2.0);
  const std::array<QColor, 3> axes{QColor(255, 110, 110), QColor(120, 230, 120), QColor(90, 170, 255)};
  const std::array<QString, 3> names{"x", "y", "z"};
  for (std::size_t i = 0; i < 3; ++i) {
    position_reference_[i] = series(position_.chart, names[i] + " ref", axes[i].lighter(150), 1.5, Qt::DashLine);
    position_flown_[i] = series(position_.chart, names[i], axes[i], 1.5);
    // Six legend entries do not fit the plot's width; the title says what dashed means.
    for (auto* marker : position_.chart->legend()->markers(position_reference_[i])) marker->setVisible(false);
  }
  error_series_ = series(error_.chart, "tracking error", QColor(255, 140, 80), 1.5);
  battery_series_ = series(battery_.chart, "state of charge", QColor(120, 230, 120), 2.0);
  thrust_series_ = series(thrust_.chart, "u1", QColor(255, 200, 80), 1.5);
  const std::array<QString, 3> torques{"u2 roll", "u3 pitch", "u4 yaw"};
  for (std::size_t i = 0; i < 3; ++i) torque_series_[i] = series(torques_.chart, torques[i], axes[i], 1.5);
  error_.chart->legend()->hide();
  battery_.chart->legend()->hide();
  thrust_.chart->legend()->hide();
  set_axis(battery_.y, 0, 100);

  auto* grid = new QGridLayout;
  int k = 0;
  for (Plot* p : {&track_, &position_, &error_, &thrust_, &torques_, &battery_}) {
    auto* view = new QChartView(p->chart, this);
    view->setRenderHint(QPainter::Antialiasing);
    view->setMinimumSize(200, 110);
    grid->addWidget(view, k / 2, k % 2);
    ++k;
  }
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  title_->setText("<i>Select a drone in the fleet table or on the map.</i>");
  // Wrapped: the selected drone's state must not widen the dock.
  title_->setWordWrap(true);
  layout->addWidget(title_);
  layout->addLayout(grid, 1);
}

void PlotsWidget::set_vehicle(const std::string& vehicle_id) {
  vehicle_ = vehicle_id;
  title_->setText("<b>" + QString::fromStdString(vehicle_id) + "</b>");
  for (auto* s : {track_flown_, track_planned_, error_series_, battery_series_, thrust_series_}) s->clear();
  for (std::size_t i = 0; i < 3; ++i) {
    position_flown_[i]->clear();
    position_reference_[i]->clear();
    torque_series_[i]->clear();
  }
}

void PlotsWidget::set_plans(const std::map<std::string, station::Plan>& plans) { plans_ = plans; }

void PlotsWidget::refresh(const FleetHistory& history) {
  if (vehicle_.empty() || !isVisible()) return;
  const auto& samples = history.samples(vehicle_);
  const station::VehicleStatus* status = history.find(vehicle_);
  const station::Plan* plan = nullptr;
  if (const auto it = plans_.find(vehicle_); it != plans_.end()) plan = &it->second;

  QList<QPointF> track, planned, error, battery, thrust;
  std::array<QList<QPointF>, 3> position, reference, torque;
  track.reserve(static_cast<qsizetype>(samples.size()));
  double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300, e_hi = 0.0;
  double p_lo = 1e300, p_hi = -1e300, u1_lo = 1e300, u1_hi = -1e300, tq_lo = 1e300, tq_hi = -1e300;
  const auto extend = [&](double x, double y) {
    x_lo = std::min(x_lo, x);
    x_hi = std::max(x_hi, x);
    y_lo = std::min(y_lo, y);
    y_hi = std::max(y_hi, y);
  };
  for (const Sample& s : samples) {
    track << QPointF(s.position_m.x(), s.position_m.y());
    extend(s.position_m.x(), s.position_m.y());
    for (int i = 0; i < 3; ++i) {
      position[static_cast<std::size_t>(i)] << QPointF(s.stamp_s, s.position_m[i]);
      reference[static_cast<std::size_t>(i)] << QPointF(s.stamp_s, s.reference_m[i]);
      p_lo = std::min({p_lo, s.position_m[i], s.reference_m[i]});
      p_hi = std::max({p_hi, s.position_m[i], s.reference_m[i]});
      torque[static_cast<std::size_t>(i)] << QPointF(s.stamp_s, s.inputs[i + 1]);
      tq_lo = std::min(tq_lo, s.inputs[i + 1]);
      tq_hi = std::max(tq_hi, s.inputs[i + 1]);
    }
    thrust << QPointF(s.stamp_s, s.inputs[0]);
    u1_lo = std::min(u1_lo, s.inputs[0]);
    u1_hi = std::max(u1_hi, s.inputs[0]);
    error << QPointF(s.stamp_s, s.tracking_error_m * 100.0);
    e_hi = std::max(e_hi, s.tracking_error_m * 100.0);
    battery << QPointF(s.stamp_s, s.battery_percent);
  }
  if (plan != nullptr) {
    for (const auto& w : plan->waypoints) {
      planned << QPointF(w.position_m.x(), w.position_m.y());
      extend(w.position_m.x(), w.position_m.y());
    }
  }
  track_flown_->replace(track);
  track_planned_->replace(planned);
  for (std::size_t i = 0; i < 3; ++i) {
    position_flown_[i]->replace(position[i]);
    position_reference_[i]->replace(reference[i]);
    torque_series_[i]->replace(torque[i]);
  }
  thrust_series_->replace(thrust);
  error_series_->replace(error);
  battery_series_->replace(battery);

  fit_axis(track_.x, x_lo, x_hi, 10.0);
  fit_axis(track_.y, y_lo, y_hi, 10.0);
  const double t_lo = samples.empty() ? 0.0 : samples.front().stamp_s;
  const double t_hi = samples.empty() ? 1.0 : samples.back().stamp_s;
  for (Plot* p : {&position_, &error_, &battery_, &thrust_, &torques_}) fit_axis(p->x, t_lo, t_hi, 5.0);
  fit_axis(position_.y, p_lo, p_hi, 1.0);
  fit_axis(thrust_.y, u1_lo, u1_hi, 1.0);
  fit_axis(torques_.y, tq_lo, tq_hi, 0.01);
  set_axis(error_.y, 0.0, std::max(1.0, e_hi * 1.15));
  if (status != nullptr) {
    title_->setText(QString("<b>%1</b> — %2, battery %3 %, tracking error %4 cm")
                        .arg(QString::fromStdString(vehicle_), QString::fromStdString(fleet::words(status->telemetry.state)))
                        .arg(status->telemetry.battery_percent, 0, 'f', 1)
                        .arg(status->telemetry.tracking_error_m * 100.0, 0, 'f', 1));
  }
}

int PlotsWidget::track_points() const { return static_cast<int>(track_flown_->count()); }
int PlotsWidget::error_points() const { return static_cast<int>(error_series_->count()); }
int PlotsWidget::reference_points() const { return static_cast<int>(position_reference_[0]->count()); }
int PlotsWidget::control_points() const { return static_cast<int>(thrust_series_->count()); }

}  // namespace sunfleet::gui
