#include "sunfleet/gui/mission_panel.hpp"

#include <algorithm>
#include <chrono>

#include <QComboBox>
#include <QDateTime>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

namespace sunfleet::gui {
namespace {

QString duration(double s) {
  const int total = static_cast<int>(std::lround(s));
  return total >= 60 ? QString("%1 min %2 s").arg(total / 60).arg(total % 60, 2, 10, QChar('0')) : QString("%1 s").arg(total);
}

bool on_ground(station::FlightState s) {
  return s == station::FlightState::idle || s == station::FlightState::landed;
}

}  // namespace

MissionPanel::MissionPanel(std::function<station::StationNode*()> node, const FleetHistory& fleet, QWidget* parent)
    : QWidget(parent),
      node_(std::move(node)),
      fleet_(fleet),
      field_label_(new QLabel("<i>no field</i>", this)),
      height_mode_(new QComboBox(this)),
      gsd_(new QDoubleSpinBox(this)),
      altitude_(new QDoubleSpinBox(this)),
      forward_(new QSpinBox(this)),
      side_(new QSpinBox(this)),
      speed_(new QDoubleSpinBox(this)),
      drones_(new QSpinBox(this)),
      cost_(new QLabel(this)),
      preview_button_(new QPushButton("Preview", this)),
      dispatch_button_(new QPushButton("Dispatch", this)),
      progress_(new QProgressBar(this)),
      eta_(new QLabel(this)),
      log_(new QPlainTextEdit(this)) {
  height_mode_->addItems({"Ground resolution", "Altitude above panels"});
  gsd_->setRange(0.1, 50.0);
  gsd_->setDecimals(1);
  gsd_->setSuffix(" cm/px");
  altitude_->setRange(0.5, 200.0);
  altitude_->setDecimals(1);
  altitude_->setSuffix(" m");
  forward_->setRange(0, 95);
  forward_->setSuffix(" %");
  side_->setRange(0, 95);
  side_->setSuffix(" %");
  speed_->setRange(0.1, 20.0);
  speed_->setDecimals(1);
  speed_->setSuffix(" m/s");
  drones_->setRange(1, 100);
  set_settings({});
  connect(height_mode_, &QComboBox::currentIndexChanged, this, [this](int i) {
    gsd_->setEnabled(i == 0);
    altitude_->setEnabled(i == 1);
  });
  altitude_->setEnabled(false);

  auto* open = new QPushButton("Open field…", this);
  connect(open, &QPushButton::clicked, this, &MissionPanel::openFieldRequested);
  auto* field_row = new QHBoxLayout;
  field_row->addWidget(field_label_, 1);
  field_row->addWidget(open);

  auto* form = new QFormLayout;
  form->addRow("Field", field_row);
  form->addRow("Height by", height_mode_);
  form->addRow("Resolution", gsd_);
  form->addRow("Altitude", altitude_);
  form->addRow("Forward overlap", forward_);
  form->addRow("Side overlap", side_);
  form->addRow("Speed", speed_);
  form->addRow("Drones", drones_);

  dispatch_button_->setEnabled(false);
  dispatch_button_->setStyleSheet("font-weight: bold");
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(preview_button_);
  buttons->addWidget(dispatch_button_);
  connect(preview_button_, &QPushButton::clicked, this, [this] { preview(); });
  connect(dispatch_button_, &QPushButton::clicked, this, [this] { dispatch(); });

  cost_->setWordWrap(true);
  cost_->setTextFormat(Qt::RichText);
  progress_->setRange(0, 1000);
  progress_->setValue(0);
  progress_->setFormat("panels covered: %p%");
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(500);
  log_->setMinimumHeight(60);

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addLayout(form);
  layout->addLayout(buttons);
  layout->addWidget(cost_);
  layout->addWidget(progress_);
  layout->addWidget(eta_);
  layout->addWidget(log_, 1);
}

MissionPanel::~MissionPanel() { workers_.clear(); }

void MissionPanel::set_field(const field::Field& field, const QString& file) {
  field_ = field;
  field_label_->setText(QString("<b>%1</b> — %2 panels in %3 rows")
                            .arg(QString::fromStdString(field.name.empty() ? file.toStdString() : field.name))
                            .arg(field::panel_count(field))
                            .arg(field.rows.size()));
  field_label_->setToolTip(file);
  preview_.clear();
  dispatch_button_->setEnabled(false);
  emit previewChanged(preview_);
}

MissionSettings MissionPanel::settings() const {
  MissionSettings s;
  s.by_altitude = height_mode_->currentIndex() == 1;
  s.gsd_m_per_px = gsd_->value() / 100.0;
  s.altitude_m = altitude_->value();
  s.forward_overlap = forward_->value() / 100.0;
  s.side_overlap = side_->value() / 100.0;
  s.speed_mps = speed_->value();
  s.drones = drones_->value();
  return s;
}

void MissionPanel::set_settings(const MissionSettings& s) {
  height_mode_->setCurrentIndex(s.by_altitude ? 1 : 0);
  gsd_->setValue(s.gsd_m_per_px * 100.0);
  altitude_->setValue(s.altitude_m);
  forward_->setValue(static_cast<int>(std::lround(s.forward_overlap * 100.0)));
  side_->setValue(static_cast<int>(std::lround(s.side_overlap * 100.0)));
  speed_->setValue(s.speed_mps);
  drones_->setValue(s.drones);
}

void MissionPanel::log(const QString& line) {
  log_->appendPlainText(QDateTime::currentDateTime().toString("HH:mm:ss ") + line);
}

bool MissionPanel::preview() {
  if (!field_) {
    cost_->setText("<span style='color:#ff8080'>Open a field first.</span>");
    return false;
  }
  MissionSettings s = settings();
  s.plan_prefix = "gui-" + QDateTime::currentDateTime().toString("HHmmss").toStdString();
  try {
    preview_ = plan_mission(*field_, s);
  } catch (const std::invalid_argument& e) {
    preview_.clear();
    cost_->setText("<span style='color:#ff8080'>" + QString::fromUtf8(e.what()).toHtmlEscaped() + "</span>");
    dispatch_button_->setEnabled(false);
    emit previewChanged(preview_);
    return false;
  }
  QString text = "<table cellspacing=4><tr><th align=left>plan</th><th>waypoints</th><th>length</th><th>flight time</th><th>captures</th></tr>";
  double longest = 0.0, height = 0.0;
  int captures = 0;
  for (const auto& p : preview_) {
    const PlanCost c = cost(p, field_->home);
    longest = std::max(longest, c.flight_time_s);
    height = std::max(height, c.flight_height_m);
    captures += c.captures;
    text += QString("<tr><td>%1</td><td align=right>%2</td><td align=right>%3 m</td><td align=right>%4</td><td align=right>%5</td></tr>")
                .arg(QString::fromStdString(p.plan_id))
                .arg(p.waypoints.size())
                .arg(c.length_m, 0, 'f', 0)
                .arg(duration(c.flight_time_s))
                .arg(c.captures);
  }
  text += QString("</table>Mission ≈ %1 (sim time), %2 captures, flight height up to %3 m, one capture every %4 m")
              .arg(duration(longest))
              .arg(captures)
              .arg(height, 0, 'f', 1)
              .arg(preview_.front().capture_spacing_m, 0, 'f', 2);
  cost_->setText(text);
  dispatch_button_->setEnabled(true);
  emit previewChanged(preview_);
  return true;
}

bool MissionPanel::dispatch() {
  station::StationNode* node = node_();
  const auto refuse = [this](const QString& why) {
    log("cannot dispatch: " + why);
    emit message("cannot dispatch: " + why);
    return false;
  };
  if (node == nullptr) return refuse("no station (DDS) is running");
  if (preview_.empty()) return refuse("preview a plan first");
  if (busy()) return refuse("the previous dispatch is still waiting for answers");
  std::vector<const station::VehicleStatus*> online;
  for (const auto& v : fleet_.vehicles()) {
    if (v.link == station::Link::online) online.push_back(&v);
  }
  if (online.size() < preview_.size()) {
    return refuse(QString("%1 plan(s) but %2 drone(s) online").arg(preview_.size()).arg(online.size()));
  }
  assigned_.clear();
  for (std::size_t i = 0; i < preview_.size(); ++i) {
    const std::string id = online[i]->telemetry.vehicle_id;
    const bool takeoff = on_ground(online[i]->telemetry.state);
    const station::Plan plan = preview_[i];
    assigned_[id] = plan;
    ++pending_;
    log(QString("sending %1 (%2 waypoints) to %3").arg(QString::fromStdString(plan.plan_id)).arg(plan.waypoints.size()).arg(QString::fromStdString(id)));
    // StationNode::dispatch blocks until the vehicle answers: off the GUI thread, the result
    // comes back as a queued call.
    workers_.emplace_back([this, node, id, plan, takeoff] {
      station::DispatchResult result;
      bool took_off = false;
      try {
        result = node->dispatch(id, plan);
        if (result.outcome == station::DispatchOutcome::accepted && takeoff) {
          node->command(id, station::CommandKind::takeoff);
          took_off = true;
        }
      } catch (const std::exception& e) {
        result = {.vehicle_id = id, .plan_id = plan.plan_id, .outcome = station::DispatchOutcome::timed_out, .reason = e.what()};
      }
      QMetaObject::invokeMethod(this, [this, result, took_off] { finished(result, took_off); }, Qt::QueuedConnection);
    });
  }
  dispatch_button_->setEnabled(false);
  return true;
}

void MissionPanel::finished(const station::DispatchResult& result, bool took_off) {
  --pending_;
  results_.push_back(result);
  const QString id = QString::fromStdString(result.vehicle_id);
  log(QString("%1: plan %2 %3%4%5")
          .arg(id, QString::fromStdString(result.plan_id), QString::fromUtf8(station::to_string(result.outcome)),
               result.reason.empty() ? QString() : ": " + QString::fromStdString(result.reason),
               took_off ? ", taking off" : ""));
  if (result.outcome == station::DispatchOutcome::accepted) {
    accepted_[result.vehicle_id] = assigned_.at(result.vehicle_id);
    emit plansChanged(accepted_);
  }
  if (pending_ == 0) {
    std::erase_if(workers_, [](std::jthread& t) {
      t.join();
      return true;
    });
    dispatch_button_->setEnabled(!preview_.empty());
  }
}

bool MissionPanel::busy() const { return pending_ > 0; }

int MissionPanel::progress_percent() const { return progress_->value() / 10; }

void MissionPanel::update_progress(const ReportSource& reports) {
  if (!field_ || accepted_.empty()) {
    eta_->setText(accepted_.empty() ? "No mission dispatched." : "");
    return;
  }
  const double panels = static_cast<double>(field::panel_count(*field_));
  double left_s = 0.0;
  double flown_wp = 0.0, total_wp = 0.0;
  for (const auto& [id, plan] : accepted_) {
    total_wp += static_cast<double>(plan.waypoints.size());
    const station::VehicleStatus* v = fleet_.find(id);
    if (v == nullptr || v->telemetry.plan_id != plan.plan_id) continue;
    const int index = v->progress.complete ? static_cast<int>(plan.waypoints.size()) : std::max(0, v->telemetry.waypoint_index);
    flown_wp += index;
    double t = 0.0;
    Eigen::Vector3d at = v->telemetry.position_m;
    for (std::size_t i = static_cast<std::size_t>(index); i < plan.waypoints.size(); ++i) {
      t += (plan.waypoints[i].position_m - at).norm() / plan.waypoints[i].speed_mps + plan.waypoints[i].hold_s;
      at = plan.waypoints[i].position_m;
    }
    left_s = std::max(left_s, t);
  }
  if (!reports.panels_seen().empty()) {
    progress_->setFormat("panels covered: %p%");
    progress_->setValue(static_cast<int>(1000.0 * static_cast<double>(reports.panels_seen().size()) / panels));
  } else {
    // No camera coverage in the station database (yet): the share of the plans flown.
    progress_->setFormat("plans flown: %p% (no coverage recorded yet)");
    progress_->setValue(total_wp > 0.0 ? static_cast<int>(1000.0 * flown_wp / total_wp) : 0);
  }
  eta_->setText(left_s > 0.0 ? "Estimated flight time left: " + duration(left_s) + " (sim time)" : "Every plan flown.");
}

}  // namespace sunfleet::gui
