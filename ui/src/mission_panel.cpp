#include "sunfleet/gui/mission_panel.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <QCheckBox>
#include <QComboBox>
#include <QDateTime>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QVBoxLayout>

#include <nlohmann/json.hpp>

#include <sunfleet/install/paths.hpp>
#include <sunfleet/planner/estimate.hpp>
#include <sunfleet/planner/sweep.hpp>

namespace sunfleet::gui {
namespace {

QString duration(double s) {
  const int total = static_cast<int>(std::lround(s));
  if (total >= 3600) return QString("%1 h %2 min").arg(total / 3600).arg(total % 3600 / 60, 2, 10, QChar('0'));
  return total >= 60 ? QString("%1 min %2 s").arg(total / 60).arg(total % 60, 2, 10, QChar('0')) : QString("%1 s").arg(total);
}

QString error_html(const QString& text) {
  return "<span style='color:#ff8080'>" + text.toHtmlEscaped() + "</span>";
}

/// The camera of the drones the GUI spawns, which every plan is made for.
std::filesystem::path drones_camera() { return sunfleet::install::share_file("default_camera.json"); }

}  // namespace

session::Setup session_setup(const MissionSettings& s, const std::filesystem::path& field_file,
                             const std::filesystem::path& camera_file) {
  return {.field = field_file,
          .camera = camera_file,
          .gsd_m = s.gsd_m_per_px,
          .height_m = s.by_altitude ? std::optional(s.altitude_m) : std::nullopt,
          .forward_overlap = s.forward_overlap,
          .side_overlap = s.side_overlap,
          .line_speed_mps = s.speed_mps,
          .battery_capacity_wh = s.battery_capacity_wh,
          .turnaround_s = s.turnaround_s,
          .drones = {}};
}

planner::SweepRequest sweep_request(const MissionSettings& s, const std::filesystem::path& camera_file) {
  return session::sweep_request(session_setup(s, {}, camera_file));
}

std::vector<station::Plan> sortie_plans(const planner::FleetPlan& plan) {
  std::vector<station::Plan> out;
  for (const planner::DronePlan& d : plan.drones) {
    for (std::size_t k = 0; k < d.sorties.size(); ++k) {
      const mission::Assignment a{.vehicle_id = d.drone.id,
                                  .version = 1,
                                  .issue = 0,
                                  .plan_id = d.drone.id + " sortie " + std::to_string(k + 1),
                                  .home = d.drone.home,
                                  .sorties = {d.sorties[k]}};
      out.push_back(mission::to_plan(a));
    }
  }
  return out;
}

MissionPanel::MissionPanel(std::function<station::StationNode*()> node, const FleetHistory& fleet,
                           std::function<std::filesystem::path()> store,
                           std::function<void(const inspection::InspectedFrame&)> on_frame, QWidget* parent)
    : QWidget(parent),
      node_(std::move(node)),
      fleet_(fleet),
      store_(std::move(store)),
      on_frame_(std::move(on_frame)),
      field_label_(new QLabel("<i>no field</i>", this)),
      height_mode_(new QComboBox(this)),
      gsd_(new QDoubleSpinBox(this)),
      altitude_(new QDoubleSpinBox(this)),
      forward_(new QSpinBox(this)),
      side_(new QSpinBox(this)),
      speed_(new QDoubleSpinBox(this)),
      drones_(new QSpinBox(this)),
      capacity_(new QDoubleSpinBox(this)),
      turnaround_(new QDoubleSpinBox(this)),
      record_(new QCheckBox("Record the mission beside the station database", this)),
      cost_(new QLabel(this)),
      preview_button_(new QPushButton("Preview", this)),
      dispatch_button_(new QPushButton("Dispatch", this)),
      pause_button_(new QPushButton("Pause", this)),
      resume_button_(new QPushButton("Resume", this)),
      home_button_(new QPushButton("Return home", this)),
      abort_button_(new QPushButton("Abort", this)),
      progress_(new QProgressBar(this)),
      eta_(new QLabel(this)),
      log_(new QPlainTextEdit(this)) {
  height_mode_->addItems({"Ground resolution", "Altitude above panels"});
  gsd_->setRange(0.1, 50.0);
  gsd_->setDecimals(1);
  gsd_->setSuffix(" cm/px");
  // To the centimetre, as the estimate gives the plan's height. Its minimum reads "—": by
  // resolution, no altitude the planner can fly.
  altitude_->setRange(0.0, 200.0);
  altitude_->setDecimals(2);
  altitude_->setSuffix(" m");
  altitude_->setSpecialValueText("—");
  forward_->setRange(0, 95);
  forward_->setSuffix(" %");
  side_->setRange(0, 90);
  side_->setSuffix(" %");
  speed_->setRange(0.1, 20.0);
  speed_->setDecimals(1);
  speed_->setSuffix(" m/s");
  drones_->setRange(1, 100);
  capacity_->setRange(0.5, 1000.0);
  capacity_->setDecimals(1);
  capacity_->setSuffix(" Wh");
  turnaround_->setRange(0.0, 3600.0);
  turnaround_->setDecimals(0);
  turnaround_->setSuffix(" s");
  set_settings({});
  connect(height_mode_, &QComboBox::currentIndexChanged, this, [this] { show_planned_altitude(); });
  for (QDoubleSpinBox* box : {gsd_, speed_}) connect(box, &QDoubleSpinBox::valueChanged, this, [this] { show_planned_altitude(); });
  for (QSpinBox* box : {forward_, side_}) connect(box, &QSpinBox::valueChanged, this, [this] { show_planned_altitude(); });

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
  form->addRow("Side margin", side_);
  form->addRow("Line speed", speed_);
  form->addRow("Drones", drones_);
  form->addRow("Battery pack", capacity_);
  form->addRow("Turnaround", turnaround_);
  form->addRow(record_);

  dispatch_button_->setStyleSheet("font-weight: bold");
  abort_button_->setStyleSheet("QPushButton:enabled { color: #ff8080; } QPushButton { font-weight: bold; }");
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(preview_button_);
  buttons->addWidget(dispatch_button_);
  auto* controls = new QHBoxLayout;
  for (QPushButton* b : {pause_button_, resume_button_, home_button_, abort_button_}) controls->addWidget(b);
  connect(preview_button_, &QPushButton::clicked, this, [this] { preview(); });
  connect(dispatch_button_, &QPushButton::clicked, this, [this] { dispatch(); });
  connect(pause_button_, &QPushButton::clicked, this, [this] { control(MissionRun::Control::pause); });
  connect(resume_button_, &QPushButton::clicked, this, [this] { control(MissionRun::Control::resume); });
  connect(home_button_, &QPushButton::clicked, this, [this] { control(MissionRun::Control::return_home); });
  connect(abort_button_, &QPushButton::clicked, this, [this] { control(MissionRun::Control::abort); });

  cost_->setWordWrap(true);
  cost_->setTextFormat(Qt::RichText);
  progress_->setRange(0, 1000);
  progress_->setValue(0);
  progress_->setFormat("panels seen: %p%");
  eta_->setTextFormat(Qt::RichText);
  // Wrapped, like every text of the docks that grows with the mission: it must not widen the dock.
  eta_->setWordWrap(true);
  field_label_->setWordWrap(true);
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(1000);
  log_->setMinimumHeight(60);

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addLayout(form);
  layout->addLayout(buttons);
  layout->addWidget(cost_);
  layout->addWidget(progress_);
  layout->addWidget(eta_);
  layout->addLayout(controls);
  layout->addWidget(log_, 1);
  enable_controls();
}

MissionPanel::~MissionPanel() { run_.reset(); }

void MissionPanel::set_field(const field::Field& field, const QString& file) {
  field_ = field;
  field_file_ = file.toStdString();
  field_label_->setText(QString("<b>%1</b> — %2 panels in %3 rows")
                            .arg(QString::fromStdString(field.name.empty() ? file.toStdString() : field.name))
                            .arg(field::panel_count(field))
                            .arg(field.rows.size()));
  field_label_->setToolTip(file);
  preview_.reset();
  show_planned_altitude();
  enable_controls();
  emit previewChanged({});
}

MissionSettings MissionPanel::settings() const {
  return {.by_altitude = height_mode_->currentIndex() == 1,
          .gsd_m_per_px = gsd_->value() / 100.0,
          .altitude_m = altitude_->value(),
          .forward_overlap = forward_->value() / 100.0,
          .side_overlap = side_->value() / 100.0,
          .speed_mps = speed_->value(),
          .drones = drones_->value(),
          .battery_capacity_wh = capacity_->value(),
          .turnaround_s = turnaround_->value(),
          .record = record_->isChecked()};
}

void MissionPanel::set_settings(const MissionSettings& s) {
  // One plan for the shown altitude once every box is set, not one per box.
  const QSignalBlocker mode(height_mode_), gsd(gsd_), forward(forward_), side(side_), speed(speed_);
  altitude_->setValue(s.altitude_m);
  height_mode_->setCurrentIndex(s.by_altitude ? 1 : 0);
  gsd_->setValue(s.gsd_m_per_px * 100.0);
  forward_->setValue(static_cast<int>(std::lround(s.forward_overlap * 100.0)));
  side_->setValue(static_cast<int>(std::lround(s.side_overlap * 100.0)));
  speed_->setValue(s.speed_mps);
  drones_->setValue(s.drones);
  capacity_->setValue(s.battery_capacity_wh);
  turnaround_->setValue(s.turnaround_s);
  record_->setChecked(s.record);
  show_planned_altitude();
}

void MissionPanel::show_planned_altitude() {
  const bool by_altitude = height_mode_->currentIndex() == 1;
  altitude_->setEnabled(by_altitude);
  // Typed by the operator, the altitude is what the planner flies; set by the resolution, it is
  // the planner's choice, shown so that the panel never reads another altitude than the plan's.
  if (by_altitude || !field_) {
    altitude_->setToolTip(by_altitude ? "The camera flies this high above the panels' centres."
                                      : "Set by the ground resolution once a field is open.");
    return;
  }
  try {
    altitude_->setValue(planner::plan_sweep(*field_, sweep_request(settings(), drones_camera())).height_m);
    altitude_->setToolTip("The altitude the plan flies for this ground resolution; height by altitude to choose another.");
  } catch (const std::exception& e) {
    altitude_->setValue(altitude_->minimum());
    altitude_->setToolTip("No plan for these settings: " + QString::fromUtf8(e.what()));
  }
}

void MissionPanel::log(const QString& line) {
  log_->appendPlainText(QDateTime::currentDateTime().toString("HH:mm:ss ") + line);
}

std::vector<planner::DroneSpec> MissionPanel::drones(bool& online) const {
  const auto wanted = static_cast<std::size_t>(drones_->value());
  std::vector<planner::DroneSpec> out;
  for (const station::VehicleStatus& v : fleet_.vehicles()) {
    if (v.link != station::Link::online || out.size() == wanted) continue;
    out.push_back({.id = v.telemetry.vehicle_id,
                   .home = v.telemetry.position_m.head<2>(),
                   .charge_percent = std::clamp(v.telemetry.battery_percent, 0.0, 100.0)});
  }
  online = out.size() == wanted;
  if (online) return out;
  // Not enough drones yet: the plan as it would be for the fleet at the field's homes.
  out.clear();
  const auto homes = planner::spread_homes(*field_, wanted);
  for (std::size_t i = 0; i < wanted; ++i) out.push_back({.id = "drone" + std::to_string(i + 1), .home = homes[i]});
  return out;
}

std::optional<planner::FleetPlan> MissionPanel::plan(const std::vector<planner::DroneSpec>& drones,
                                                      QString& problem) const {
  try {
    return session::plan(*field_, session_setup(settings(), field_file_, drones_camera()), drones);
  } catch (const std::exception& e) {
    problem = QString::fromUtf8(e.what());
    return std::nullopt;
  }
}

bool MissionPanel::preview() {
  if (!field_) {
    cost_->setText(error_html("Open a field first."));
    return false;
  }
  QString problem;
  bool online = false;
  std::optional<planner::FleetPlan> p;
  try {
    p = plan(drones(online), problem);
  } catch (const std::exception& e) {
    problem = QString::fromUtf8(e.what());
  }
  preview_ = std::move(p);
  if (!preview_) {
    cost_->setText(error_html(problem));
    emit previewChanged({});
    enable_controls();
    return false;
  }
  show_estimate(*preview_, online);
  emit previewChanged(sortie_plans(*preview_));
  enable_controls();
  return true;
}

void MissionPanel::show_estimate(const planner::FleetPlan& plan, bool online) {
  const nlohmann::json e = planner::estimate_json(plan);
  QString text = QString("%1 panels in %2 lines at %3 m above the panels, a frame every %4 m at %5 m/s; "
                         "%6 cm/px at the image centre, %7 cm/px at worst.<br>"
                         "<b>%8 captures, %9 of flight, %10 Wh; the mission ends after %11</b> (lower bound %12, sim time).")
                     .arg(plan.panels)
                     .arg(plan.sweep.lines.size())
                     .arg(plan.sweep.height_m, 0, 'f', 2)
                     .arg(plan.sweep.capture_spacing_m, 0, 'f', 2)
                     .arg(plan.sweep.speed_mps, 0, 'f', 1)
                     .arg(100.0 * plan.sweep.gsd_centre_m_per_px, 0, 'f', 2)
                     .arg(100.0 * plan.sweep.gsd_worst_m_per_px, 0, 'f', 2)
                     .arg(e.at("captures").get<std::size_t>())
                     .arg(duration(e.at("flight_time_s").get<double>()))
                     .arg(e.at("energy_wh").get<double>(), 0, 'f', 1)
                     .arg(duration(plan.end_s))
                     .arg(duration(plan.lower_bound_s));
  std::vector<field::PanelId> unreachable;
  if (!plan.sweep.unreachable.empty()) {
    QString panels;
    for (const planner::Unreachable& u : plan.sweep.unreachable) {
      unreachable.push_back(u.panel);
      panels += QString("%1%2 (%3)")
                    .arg(panels.isEmpty() ? "" : ", ")
                    .arg(QString::fromStdString(field::to_string(u.panel)))
                    .arg(QString::fromStdString(planner::reason(u)));
    }
    text += QString("<br><b style=\"color:#e06060\">%1</b>: no view from outside the zone shows them at the "
                    "resolution; marked on the map: %2")
                .arg(QString::fromStdString(planner::unreachable_summary(plan.sweep.unreachable)).toHtmlEscaped())
                .arg(panels.toHtmlEscaped());
  }
  emit unreachableChanged(unreachable);
  text += "<table cellspacing=3><tr><th align=left>drone</th><th>sortie</th><th>start</th><th>duration</th>"
          "<th>energy</th><th>panels</th><th>captures</th></tr>";
  for (const planner::DronePlan& d : plan.drones) {
    for (std::size_t k = 0; k < d.sorties.size(); ++k) {
      const planner::Sortie& s = d.sorties[k];
      text += QString("<tr><td>%1</td><td align=right>%2</td><td align=right>%3</td><td align=right>%4</td>"
                      "<td align=right>%5 Wh</td><td align=right>%6</td><td align=right>%7</td></tr>")
                  .arg(QString::fromStdString(d.drone.id))
                  .arg(k + 1)
                  .arg(duration(s.start_s))
                  .arg(duration(s.duration_s))
                  .arg(s.energy_wh, 0, 'f', 1)
                  .arg(s.panels)
                  .arg(s.captures);
    }
  }
  text += "</table>";
  if (!online) text += "<i>Planned at the field's spread homes: dispatch plans again over the drones online.</i>";
  cost_->setText(text);
}

bool MissionPanel::dispatch() {
  const auto refuse = [this](const QString& why) {
    log("cannot dispatch: " + why);
    emit message("cannot dispatch: " + why);
    return false;
  };
  station::StationNode* node = node_();
  if (node == nullptr) return refuse("no station (DDS) is running");
  if (!field_) return refuse("open a field first");
  if (run_ && !run_->finished()) return refuse("a mission is flying: abort it or let it end first");
  bool online = false;
  const std::vector<planner::DroneSpec> specs = drones(online);
  if (!live_) return refuse("a recording is shown: close it to fly");
  if (!online) return refuse(QString("%1 drone(s) asked for, fewer online").arg(drones_->value()));
  const std::string id = "gui-" + QDateTime::currentDateTime().toString("yyyyMMdd-HHmmss").toStdString();
  const MissionSettings s = settings();
  session::Setup setup = session_setup(s, field_file_, drones_camera());
  for (const planner::DroneSpec& d : specs) setup.drones.push_back({.id = d.id, .home = d.home});
  const std::filesystem::path store = store_();
  run_.reset();
  try {
    run_ = std::make_unique<MissionRun>(*node, MissionRunSetup{.mission_id = id,
                                                               .field = *field_,
                                                               .setup = std::move(setup),
                                                               .drones = specs,
                                                               .store = store,
                                                               .out = store.parent_path() / id,
                                                               .record = s.record,
                                                               .on_frame = on_frame_});
  } catch (const std::exception& e) {
    return refuse(QString::fromUtf8(e.what()));
  }
  preview_ = run_->plan();
  show_estimate(*preview_, true);
  snapshot_ = {};
  shown_plans_.clear();
  log(QString("mission %1 dispatched to %2 drone(s), inspected into %3%4")
          .arg(QString::fromStdString(id))
          .arg(specs.size())
          .arg(QString::fromStdString(store.string()))
          .arg(run_->recording().empty() ? QString()
                                         : ", recorded into " + QString::fromStdString(run_->recording().string())));
  emit previewChanged({});
  emit missionStarted(QString::fromStdString(id));
  enable_controls();
  return true;
}

void MissionPanel::control(MissionRun::Control c) {
  if (!run_) return;
  log(QString("%1 requested").arg(QString::fromStdString(words(c))));
  run_->request(c);
}

void MissionPanel::set_live(bool live) {
  live_ = live;
  enable_controls();
}

void MissionPanel::enable_controls() {
  const bool flying = run_ && !run_->finished();
  preview_button_->setEnabled(field_.has_value() && live_);
  dispatch_button_->setEnabled(field_.has_value() && !flying && live_);
  for (QPushButton* b : {pause_button_, resume_button_, home_button_, abort_button_}) b->setEnabled(flying);
}

void MissionPanel::update_progress() {
  if (!run_) {
    eta_->setText("No mission dispatched.");
    return;
  }
  snapshot_ = run_->take();
  for (const std::string& e : snapshot_.events) log(QString::fromStdString(e));
  const mission::Progress& p = snapshot_.progress;
  progress_->setValue(p.panels == 0 ? 0 : static_cast<int>(1000.0 * static_cast<double>(p.panels_seen) / p.panels));
  progress_->setFormat(QString("panels seen: %1 of %2 (%p%)").arg(p.panels_seen).arg(p.panels));
  QString drones;
  for (const mission::DroneProgress& d : p.drones) {
    drones += QString("<br>%1: %2, %3 line(s) left, %4 left")
                  .arg(QString::fromStdString(d.vehicle_id),
                       QString::fromUtf8(mission::to_string(d.stage).data(), static_cast<qsizetype>(mission::to_string(d.stage).size())))
                  .arg(d.lines_left)
                  .arg(duration(d.time_left_s));
  }
  eta_->setText(QString("Mission %1: %2 of %3 lines done, ~%4 left (sim time); %5 frames inspected, %6 findings%7")
                    .arg(QString::fromUtf8(mission::to_string(snapshot_.phase).data(), static_cast<qsizetype>(mission::to_string(snapshot_.phase).size())))
                    .arg(p.lines_done)
                    .arg(p.lines)
                    .arg(duration(p.time_left_s))
                    .arg(snapshot_.inspection.used)
                    .arg(snapshot_.inspection.reports)
                    .arg(drones));
  std::map<std::string, std::string> ids;
  for (const auto& [vehicle, plan] : snapshot_.plans) ids[vehicle] = plan.plan_id;
  if (ids != shown_plans_) {
    shown_plans_ = ids;
    emit plansChanged(snapshot_.plans);
  }
  enable_controls();
}

QString MissionPanel::estimate_text() const { return cost_->text(); }
QString MissionPanel::log_text() const { return log_->toPlainText(); }
int MissionPanel::progress_permille() const { return progress_->value(); }

}  // namespace sunfleet::gui
