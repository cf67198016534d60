#include "sunfleet/gui/main_window.hpp"

#include <unistd.h>

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QCloseEvent>
#include <QDateTime>
#include <QDockWidget>
#include <QFileDialog>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QPalette>
#include <QPlainTextEdit>
#include <QScrollArea>
#include <QSettings>
#include <QSpinBox>
#include <QStandardPaths>
#include <QStatusBar>
#include <QStyleFactory>
#include <QToolBar>

#include <sunfleet/dds/participant.hpp>
#include <sunfleet/detector/detector.hpp>
#include <sunfleet/field/io.hpp>
#include <sunfleet/inspection/frame.hpp>
#include <sunfleet/gui/anomaly_panel.hpp>
#include <sunfleet/gui/camera_view.hpp>
#include <sunfleet/gui/fleet_poller.hpp>
#include <sunfleet/gui/fleet_table.hpp>
#include <sunfleet/gui/map_widget.hpp>
#include <sunfleet/gui/mission_panel.hpp>
#include <sunfleet/gui/plots.hpp>
#include <sunfleet/gui/recording_timeline.hpp>
#include <sunfleet/gui/replay_bar.hpp>
#include <sunfleet/gui/report_source.hpp>
#include <sunfleet/gui/vehicles_panel.hpp>
#include <sunfleet/install/paths.hpp>
#include <sunfleet/session/session.hpp>

namespace sunfleet::gui {
namespace {

constexpr int kReportRefreshMs = 1000;
/// Plots and progress redraw every this many fleet polls.
constexpr long kSlowEvery = 5;
constexpr int kCameraRefreshMs = 100;

std::filesystem::path default_log_dir() {
  return std::filesystem::temp_directory_path() / ("sunfleet-gui-" + std::to_string(::getpid()));
}

}  // namespace

void apply_theme(QApplication& app) {
  app.setStyle(QStyleFactory::create("Fusion"));
  QPalette p;
  const QColor window(37, 40, 46), base(26, 28, 33), text(220, 224, 230), accent(0, 150, 220);
  p.setColor(QPalette::Window, window);
  p.setColor(QPalette::WindowText, text);
  p.setColor(QPalette::Base, base);
  p.setColor(QPalette::AlternateBase, QColor(33, 36, 42));
  p.setColor(QPalette::ToolTipBase, base);
  p.setColor(QPalette::ToolTipText, text);
  p.setColor(QPalette::Text, text);
  p.setColor(QPalette::Button, QColor(50, 54, 62));
  p.setColor(QPalette::ButtonText, text);
  p.setColor(QPalette::BrightText, Qt::red);
  p.setColor(QPalette::Highlight, accent);
  p.setColor(QPalette::HighlightedText, Qt::white);
  p.setColor(QPalette::PlaceholderText, QColor(130, 135, 145));
  p.setColor(QPalette::Disabled, QPalette::Text, QColor(110, 115, 125));
  p.setColor(QPalette::Disabled, QPalette::ButtonText, QColor(110, 115, 125));
  p.setColor(QPalette::Disabled, QPalette::WindowText, QColor(110, 115, 125));
  app.setPalette(p);
}

MainWindow::MainWindow(MainWindowOptions options, QWidget* parent)
    : QMainWindow(parent),
      options_(std::move(options)),
      settings_(options_.settings_file.isEmpty() ? std::make_unique<QSettings>("sunfleet", "sunfleet-gui")
                                                 : std::make_unique<QSettings>(options_.settings_file, QSettings::IniFormat)),
      feed_(std::make_unique<CameraFeed>()),
      poller_(new FleetPoller(nullptr, options_.poll_ms, this)),
      reports_(new ReportSource(kReportRefreshMs, this)),
      map_(new MapWidget(this)),
      events_(new QPlainTextEdit(this)),
      domain_box_(new QSpinBox(this)),
      fleet_status_(new QLabel(this)),
      store_status_(new QLabel(this)),
      cursor_status_(new QLabel(this)),
      replay_(new ReplayBar(options_.poll_ms, this)),
      replay_bar_(new QToolBar("Replay", this)) {
  setWindowTitle("sunfleet ground station");
  resize(1600, 1000);
  setDockOptions(QMainWindow::AnimatedDocks | QMainWindow::AllowTabbedDocks);

  fleet_table_ = new FleetTable(*poller_, [this](const std::string& id, station::CommandKind kind) { command(id, kind); }, this);
  mission_ = new MissionPanel(
      [this] { return node_.get(); }, poller_->history(), [this] { return store_file(); },
      [feed = feed_.get()](const inspection::InspectedFrame& frame) { feed->put(frame); }, this);
  camera_ = new CameraView(*feed_, kCameraRefreshMs, this);
  anomalies_ = new AnomalyPanel(*reports_, this);
  plots_ = new PlotsWidget(this);
  vehicles_ = new VehiclesPanel([this] { return domain_box_->value(); },
                                options_.log_dir.empty() ? default_log_dir() : options_.log_dir, options_.secure,
                                this);
  events_->setReadOnly(true);
  events_->setMaximumBlockCount(2000);

  setCentralWidget(map_);
  map_->set_fleet(&poller_->history());
  auto* fleet_dock = dock("Fleet", fleet_table_, Qt::BottomDockWidgetArea);
  tabifyDockWidget(fleet_dock, dock("Simulated drones", vehicles_, Qt::BottomDockWidgetArea));
  raise_dock("Fleet");
  // Scrolled: its estimate and progress grow with the fleet, the window must not.
  auto* mission_scroll = new QScrollArea(this);
  mission_scroll->setWidget(mission_);
  mission_scroll->setWidgetResizable(true);
  mission_scroll->setFrameShape(QFrame::NoFrame);
  auto* mission_dock = dock("Mission", mission_scroll, Qt::RightDockWidgetArea);
  tabifyDockWidget(mission_dock, dock("Anomalies", anomalies_, Qt::RightDockWidgetArea));
  tabifyDockWidget(mission_dock, dock("Plots", plots_, Qt::RightDockWidgetArea));
  tabifyDockWidget(mission_dock, dock("Events", events_, Qt::RightDockWidgetArea));
  splitDockWidget(mission_dock, dock("Camera", camera_, Qt::RightDockWidgetArea), Qt::Vertical);
  raise_dock("Mission");
  resizeDocks({mission_dock}, {520}, Qt::Horizontal);
  resizeDocks({fleet_dock}, {250}, Qt::Vertical);

  // Menus and the tool bar.
  auto* file = menuBar()->addMenu("&File");
  file->addAction("Open &field…", this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, "Open field", QString::fromStdString(field_file_.parent_path().string()), "Field (*.json)");
    if (!f.isEmpty()) status(open_field(f.toStdString()));
  });
  file->addAction("Open station &database…", this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, "Open station database", {}, "Station database (*.db *.sqlite);;All files (*)");
    if (!f.isEmpty()) open_store(f.toStdString());
  });
  file->addAction("Open &recording…", this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, "Open recording", QString::fromStdString(store_file().parent_path().string()),
                                                   "Recording (*.sfrec);;All files (*)");
    if (!f.isEmpty()) status(open_recording(f.toStdString()));
  });
  file->addAction("&Close recording (back to live)", this, [this] { close_recording(); });
  auto* recent = file->addMenu("Open rece&nt");
  connect(recent, &QMenu::aboutToShow, this, [this, recent] { fill_recent(recent); });
  file->addSeparator();
  file->addAction("&Quit", QKeySequence::Quit, this, &QWidget::close);
  auto* view = menuBar()->addMenu("&View");
  view->addAction("&Fit map", this, [this] { map_->fit(); });
  view->addSeparator();
  for (auto* d : findChildren<QDockWidget*>()) view->addAction(d->toggleViewAction());

  auto* tools = addToolBar("Station");
  tools->setObjectName("toolbar");
  tools->addWidget(new QLabel(" DDS domain "));
  domain_box_->setRange(0, dds_io::max_domain);
  tools->addWidget(domain_box_);
  connect(domain_box_, &QSpinBox::editingFinished, this, [this] {
    if (!node_ || node_->domain() != domain_box_->value()) status(set_domain(domain_box_->value()));
  });
  tools->addSeparator();
  tools->addAction("Fit map", this, [this] { map_->fit(); });
  tools->addAction("Spawn drones", this, [this] { raise_dock("Simulated drones"); });
  tools->addSeparator();
  tools->addAction("Return all home", this, [this] { command({}, station::CommandKind::return_home); });
  auto* abort_all = tools->addAction("ABORT ALL", this, [this] { command({}, station::CommandKind::abort); });
  abort_all->setToolTip("Abort every vehicle's mission");

  replay_bar_->setObjectName("replay");
  replay_bar_->setMovable(false);
  replay_bar_->addWidget(replay_);
  addToolBar(Qt::BottomToolBarArea, replay_bar_);
  replay_bar_->hide();
  connect(replay_, &ReplayBar::momentChanged, this, &MainWindow::show_moment);

  statusBar()->addPermanentWidget(fleet_status_);
  statusBar()->addPermanentWidget(store_status_);
  statusBar()->addPermanentWidget(cursor_status_);

  // Wiring: the poller drives every live view.
  connect(poller_, &FleetPoller::updated, this, &MainWindow::on_poll);
  connect(poller_, &FleetPoller::event, this, [this](const QString& text) {
    events_->appendPlainText(QDateTime::currentDateTime().toString("HH:mm:ss.zzz ") + text);
  });
  connect(fleet_table_, &FleetTable::selectionChanged, this, [this](const QString& id) {
    map_->set_selected_vehicle(id.toStdString());
    plots_->set_vehicle(id.toStdString());
    camera_->set_vehicle(id.toStdString());
    vehicles_->show_log(id.toStdString());
    if (replaying()) {
      replay_frame_ = 0;
      show_replay_frame();
    }
  });
  connect(map_, &MapWidget::vehicleClicked, this, [this](const QString& id) { fleet_table_->select(id.toStdString()); });
  connect(map_, &MapWidget::reportClicked, this, [this](const QString& id) {
    anomalies_->show_report(id.toStdString());
    raise_dock("Anomalies");
    if (replaying()) jump_to_report(id.toStdString());
  });
  connect(anomalies_, &AnomalyPanel::reportSelected, this, [this](const QString& id) {
    map_->set_selected_report(id.toStdString());
    if (replaying()) jump_to_report(id.toStdString());
  });
  connect(map_, &MapWidget::cursorMoved, this,
          [this](double x, double y) { cursor_status_->setText(QString(" x %1 m, y %2 m ").arg(x, 0, 'f', 1).arg(y, 0, 'f', 1)); });
  connect(reports_, &ReportSource::changed, this, [this] {
    map_->set_reports(reports_->reports());
    map_->set_coverage(reports_->panels_seen());
    store_status_->setText(QString(" database: %1, %2 findings ").arg(QString::fromStdString(reports_->file().filename().string())).arg(reports_->reports().size()));
  });
  connect(reports_, &ReportSource::problemChanged, this, [this](const QString& problem) {
    if (!problem.isEmpty()) store_status_->setText(" database: " + problem + " ");
  });
  connect(mission_, &MissionPanel::previewChanged, this, [this](const std::vector<station::Plan>& plans) { map_->set_preview(plans); });
  connect(mission_, &MissionPanel::unreachableChanged, map_, &MapWidget::set_unreachable);
  connect(mission_, &MissionPanel::plansChanged, this, [this](const std::map<std::string, station::Plan>& plans) {
    map_->set_plans(plans);
    plots_->set_plans(plans);
  });
  connect(mission_, &MissionPanel::missionStarted, this, [this](const QString& id) {
    if (reports_->file() != store_file()) open_store(store_file());
    reports_->set_mission(id.toStdString());
    anomalies_->set_unreachable(id.toStdString(), session::unreachable_panels(mission_->run()->plan()));
    status("mission " + id + " flying; findings and coverage from " + QString::fromStdString(store_file().string()));
  });
  connect(mission_, &MissionPanel::openFieldRequested, this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, "Open field", {}, "Field (*.json)");
    if (!f.isEmpty()) status(open_field(f.toStdString()));
  });
  connect(mission_, &MissionPanel::message, this, &MainWindow::status);
  connect(vehicles_, &VehiclesPanel::message, this, &MainWindow::status);
  connect(anomalies_, &AnomalyPanel::message, this, &MainWindow::status);

  // Settings, then what the command line says over them.
  restoreGeometry(settings_->value("window/geometry").toByteArray());
  restoreState(settings_->value("window/state").toByteArray());
  const int domain = options_.domain.value_or(settings_->value("domain", 0).toInt());
  domain_box_->setValue(domain);
  status(set_domain(domain));

  // The last run's field and database are not reopened by themselves: another mission's
  // findings over this run's map would pass for this run's. File > Open recent has them. The
  // command line's are the user's choice and become recent files; the defaults are not.
  if (!options_.field.empty()) {
    status(open_field(options_.field));
  } else if (const auto shipped = install::share_dir() / "default_field.json"; std::filesystem::exists(shipped)) {
    status(load_field(shipped, false));
  }
  if (!options_.store.empty()) {
    open_store(options_.store);
  } else {
    reports_->open(store_file());
  }

  poller_->start();
  vehicles_->speed_box()->setValue(options_.spawn_speed);
  if (options_.spawn > 0) {
    mission_->drones_box()->setValue(options_.spawn);
    status(vehicles_->spawn(options_.spawn));
  }
  start_pending_ = options_.start;
  mission_->record_box()->setChecked(settings_->value("mission/record", true).toBool());
  if (!options_.replay.empty()) status(open_recording(options_.replay));
}

std::filesystem::path MainWindow::store_file() const {
  if (!options_.store.empty()) return options_.store;
  if (!reports_->file().empty()) return reports_->file();
  const std::filesystem::path data = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation).toStdString();
  std::error_code error;
  std::filesystem::create_directories(data, error);
  return data / "station.db";
}

std::filesystem::path MainWindow::truth_for(const std::filesystem::path& field_file) const {
  if (!options_.truth.empty()) return options_.truth;
  std::error_code error;
  const auto shipped = install::share_dir() / "default_field.json";
  if (std::filesystem::exists(shipped) && std::filesystem::equivalent(field_file, shipped, error)) {
    return install::share_dir() / "default_truth.json";
  }
  return {};
}

void MainWindow::start_when_online() {
  int online = 0;
  for (const auto& v : poller_->history().vehicles()) online += v.link == station::Link::online;
  if (online < mission_->drones_box()->value()) return;
  start_pending_ = false;
  if (mission_->preview() && mission_->dispatch()) {
    raise_dock("Mission");
    if (!poller_->history().vehicles().empty()) fleet_table_->select(poller_->history().vehicles().front().telemetry.vehicle_id);
  }
}

MainWindow::~MainWindow() {
  poller_->stop();
  poller_->set_registry(nullptr);
  // The mission panel's dispatches run on the station node: they end before it does.
  delete mission_;
  vehicles_->stop_all();
  node_.reset();
}

QDockWidget* MainWindow::dock(const QString& title, QWidget* content, Qt::DockWidgetArea area) {
  auto* d = new QDockWidget(title, this);
  d->setObjectName(title);
  d->setWidget(content);
  addDockWidget(area, d);
  return d;
}

void MainWindow::raise_dock(const QString& title) {
  if (auto* d = findChild<QDockWidget*>(title)) {
    d->show();
    d->raise();
  }
}

QString MainWindow::open_field(const std::filesystem::path& file) { return load_field(file, true); }

QString MainWindow::load_field(const std::filesystem::path& file, bool remember) {
  try {
    show_field(field::load_field(file), std::filesystem::absolute(file));
    if (remember) remember_recent(kRecentFields, field_file_);
    return QString("field %1: %2 panels").arg(QString::fromStdString(file.filename().string())).arg(field::panel_count(*field_));
  } catch (const std::exception& e) {
    return "cannot open the field: " + QString::fromUtf8(e.what());
  }
}

void MainWindow::show_field(const field::Field& f, const std::filesystem::path& file) {
  field_ = f;
  field_file_ = file;
  map_->set_field(f);
  reports_->set_field(f.name);
  mission_->set_field(f, QString::fromStdString(field_file_.string()));
  anomalies_->set_field(f);
  vehicles_->set_field(f, field_file_, truth_for(field_file_));
  // Reports and coverage belong to the field: shown again on the new map.
  map_->set_reports(reports_->reports());
  map_->set_coverage(reports_->panels_seen());
}

bool MainWindow::replaying() const { return replay_->timeline() != nullptr; }

QString MainWindow::open_recording(const std::filesystem::path& file) {
  std::unique_ptr<RecordingTimeline> timeline;
  try {
    timeline = std::make_unique<RecordingTimeline>(file);
  } catch (const std::exception& e) {
    return "cannot open the recording: " + QString::fromUtf8(e.what());
  }
  if (mission_->busy()) return "a mission is flying: replay once it has ended or been aborted";
  poller_->stop();
  mission_->set_live(false);
  // The recorded field on the map and in the findings; the mission and the simulated drones keep
  // the live one.
  if (timeline->field()) {
    field_ = *timeline->field();
    map_->set_field(*field_);
    anomalies_->set_field(*field_);
    std::vector<field::PanelId> unreachable;
    for (const report_store::UnreachablePanel& u : timeline->unreachable()) unreachable.push_back(u.panel);
    map_->set_unreachable(unreachable);
  }
  anomalies_->set_unreachable(timeline->mission_id(), timeline->unreachable());
  const QString warnings = timeline->warnings().empty()
                               ? QString()
                               : QString("; %1 warning(s), the first: %2")
                                     .arg(timeline->warnings().size())
                                     .arg(QString::fromStdString(timeline->warnings().front()));
  const QString problems = timeline->problems().empty()
                               ? QString()
                               : QString("; %1 problem(s), the first: %2")
                                     .arg(timeline->problems().size())
                                     .arg(QString::fromStdString(timeline->problems().front()));
  const QString text = QString("replaying %1: mission %2, %3 s, %4 camera frames%5%6")
                           .arg(QString::fromStdString(file.string()), QString::fromStdString(timeline->mission_id()))
                           .arg(static_cast<double>(timeline->end_ns() - timeline->begin_ns()) * 1e-9, 0, 'f', 1)
                           .arg(timeline->frames())
                           .arg(warnings, problems);
  replay_frame_ = 0;
  replay_bar_->show();
  replay_->open(std::move(timeline));
  setWindowTitle("sunfleet ground station — replay of " + QString::fromStdString(file.filename().string()));
  return text;
}

void MainWindow::close_recording() {
  if (!replaying()) return;
  replay_->close();
  replay_bar_->hide();
  setWindowTitle("sunfleet ground station");
  mission_->set_live(true);
  map_->set_plans(mission_->snapshot().plans);
  plots_->set_plans(mission_->snapshot().plans);
  // The live field and database again, which the user chose before or were the defaults.
  if (!field_file_.empty()) status(load_field(field_file_, false));
  reports_->open(store_file());
  poller_->start();
  status("back to the live station");
}

void MainWindow::show_moment(qint64 t_ns) {
  const RecordingTimeline* timeline = replay_->timeline();
  if (timeline == nullptr) return;
  Moment m = timeline->at(t_ns);
  map_->set_plans(m.plans);
  plots_->set_plans(m.plans);
  reports_->show(timeline->mission(), std::move(m.reports), std::move(m.seen));
  poller_->show(std::move(m.vehicles), m.samples);
  plots_->refresh(poller_->history());
  show_replay_frame();
}

void MainWindow::show_replay_frame() {
  const RecordingTimeline* timeline = replay_->timeline();
  const std::string vehicle = fleet_table_->selected();
  if (timeline == nullptr || vehicle.empty()) return;
  camera_->set_vehicle(vehicle);
  const std::optional<inspection::Frame> frame = timeline->frame(vehicle, replay_->time());
  if (!frame || frame->frame_seq + 1 == replay_frame_) return;
  try {
    static const detector::Detector finder;
    const detector::Image image = inspection::decode(*frame);
    const std::vector<detector::Detection> boxes = finder.detect(image);
    feed_->put({.vehicle_id = frame->vehicle_id, .frame_seq = frame->frame_seq, .visible = image.visible, .detections = boxes});
    replay_frame_ = frame->frame_seq + 1;
    camera_->refresh();
  } catch (const inspection::BadFrame& e) {
    status(QString("replay: %1").arg(QString::fromUtf8(e.what())));
  }
}

bool MainWindow::jump_to_report(const std::string& report_id) {
  const RecordingTimeline* timeline = replay_->timeline();
  if (timeline == nullptr) return false;
  const std::optional<Nanoseconds> t = timeline->first_sighting(report_id);
  if (!t) return false;
  // Looked up before the seek: at the moment of its first sighting (the capture of the frame)
  // the report is not published yet, so the findings of that moment do not hold it.
  const report_store::Report* report = reports_->find(report_id);
  const std::string first_vehicle = report != nullptr ? report->first_vehicle : std::string();
  replay_->pause();
  replay_->seek(*t);
  // The drone that saw it first, with that frame in the camera dock.
  if (!first_vehicle.empty()) {
    fleet_table_->select(first_vehicle);
    replay_frame_ = 0;
    show_replay_frame();
  }
  return true;
}

void MainWindow::remember_recent(const QString& key, const std::filesystem::path& file) {
  QStringList files = settings_->value(key).toStringList();
  const QString name = QString::fromStdString(file.string());
  files.removeAll(name);
  files.prepend(name);
  while (files.size() > kRecentKept) files.removeLast();
  settings_->setValue(key, files);
}

QStringList MainWindow::recent(const QString& key) const { return settings_->value(key).toStringList(); }

void MainWindow::fill_recent(QMenu* menu) {
  menu->clear();
  for (const QString& f : recent(kRecentFields)) {
    menu->addAction("Field " + f, this, [this, f] { status(open_field(f.toStdString())); });
  }
  menu->addSeparator();
  for (const QString& f : recent(kRecentStores)) {
    menu->addAction("Station database " + f, this, [this, f] { open_store(f.toStdString()); });
  }
  if (menu->actions().size() == 1) menu->addAction("(nothing opened yet)")->setEnabled(false);
}

void MainWindow::open_store(const std::filesystem::path& file) {
  reports_->open(file);
  remember_recent(kRecentStores, std::filesystem::absolute(file));
}

QString MainWindow::set_domain(int domain) {
  if (mission_->busy()) return "a mission is flying: change the domain once it has ended or been aborted";
  mission_->release();
  poller_->set_registry(nullptr);
  node_.reset();
  try {
    node_ = std::make_unique<station::StationNode>(station::StationConfig{
        .domain = domain, .security = dds_io::security_from(options_.secure, options_.identity)});
  } catch (const std::exception& e) {
    return "no station on domain " + QString::number(domain) + ": " + QString::fromUtf8(e.what());
  }
  poller_->set_registry(&node_->fleet());
  settings_->setValue("domain", domain);
  domain_box_->setValue(domain);
  return "station on DDS domain " + QString::number(domain);
}

void MainWindow::command(const std::string& vehicle_id, station::CommandKind kind) {
  if (!node_) return status("no station: cannot send " + QString::fromUtf8(station::to_string(kind)));
  try {
    if (vehicle_id.empty()) {
      const auto sent = node_->command_all(kind);
      status(QString("%1 sent to %2 vehicle(s)").arg(QString::fromUtf8(station::to_string(kind))).arg(sent.size()));
    } else {
      const auto c = node_->command(vehicle_id, kind);
      status(QString("%1 #%2 sent to %3").arg(QString::fromUtf8(station::to_string(kind))).arg(c.seq).arg(QString::fromStdString(vehicle_id)));
    }
  } catch (const std::exception& e) {
    status("command failed: " + QString::fromUtf8(e.what()));
  }
}

void MainWindow::status(const QString& text) {
  if (text.isEmpty()) return;
  statusBar()->showMessage(text, 8000);
  events_->appendPlainText(QDateTime::currentDateTime().toString("HH:mm:ss.zzz ") + text);
}

void MainWindow::on_poll() {
  map_->update();
  ++polls_;
  if (polls_ % kSlowEvery != 0 || replaying()) return;
  plots_->refresh(poller_->history());
  mission_->update_progress();
  if (start_pending_) start_when_online();
  int online = 0;
  for (const auto& v : poller_->history().vehicles()) online += v.link == station::Link::online;
  fleet_status_->setText(QString(" domain %1 · %2 of %3 vehicles online ")
                             .arg(node_ ? node_->domain() : -1)
                             .arg(online)
                             .arg(poller_->history().vehicles().size()));
}

void MainWindow::save_settings() {
  settings_->setValue("window/geometry", saveGeometry());
  settings_->setValue("window/state", saveState());
  settings_->setValue("domain", domain_box_->value());
  settings_->setValue("mission/record", mission_->record_box()->isChecked());
  settings_->sync();
}

void MainWindow::closeEvent(QCloseEvent* event) {
  save_settings();
  event->accept();
}

}  // namespace sunfleet::gui
