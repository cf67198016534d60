#include "sunfleet/gui/vehicles_panel.hpp"

#include <fstream>

#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QListWidget>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QScrollBar>
#include <QSpinBox>
#include <QSplitter>
#include <QTimer>
#include <QVBoxLayout>

namespace sunfleet::gui {
namespace {

QDoubleSpinBox* metres(QWidget* parent, double lo, double hi, double value, const QString& suffix) {
  auto* box = new QDoubleSpinBox(parent);
  box->setRange(lo, hi);
  box->setDecimals(1);
  box->setValue(value);
  box->setSuffix(suffix);
  return box;
}

}  // namespace

VehiclesPanel::VehiclesPanel(std::function<int()> domain, const std::filesystem::path& log_dir, QWidget* parent)
    : QWidget(parent),
      domain_(std::move(domain)),
      launcher_(std::make_unique<VehicleLauncher>(log_dir)),
      count_(new QSpinBox(this)),
      home_x_(metres(this, -1e5, 1e5, 0.0, " m")),
      home_y_(metres(this, -1e5, 1e5, 0.0, " m")),
      spacing_(metres(this, 0.5, 100.0, 3.0, " m")),
      speed_(metres(this, 0.1, 50.0, 1.0, " ×")),
      gains_(new QLineEdit(this)),
      list_(new QListWidget(this)),
      log_(new QPlainTextEdit(this)),
      timer_(new QTimer(this)) {
  count_->setRange(1, 50);
  count_->setValue(3);
  gains_->setPlaceholderText("shipped NTSMC gains");
  auto* browse = new QPushButton("…", this);
  connect(browse, &QPushButton::clicked, this, [this] {
    const QString file = QFileDialog::getOpenFileName(this, "Controller gains", {}, "Gains (*.json)");
    if (!file.isEmpty()) gains_->setText(file);
  });
  auto* gains_row = new QHBoxLayout;
  gains_row->addWidget(gains_, 1);
  gains_row->addWidget(browse);
  auto* home_row = new QHBoxLayout;
  home_row->addWidget(home_x_);
  home_row->addWidget(home_y_);

  auto* form = new QFormLayout;
  form->addRow("Drones", count_);
  form->addRow("First home (x, y)", home_row);
  form->addRow("Spacing (east)", spacing_);
  form->addRow("Sim speed", speed_);
  form->addRow("Gains", gains_row);

  auto* spawn_button = new QPushButton("Spawn", this);
  auto* stop = new QPushButton("Stop selected", this);
  auto* stop_all_button = new QPushButton("Stop all", this);
  connect(spawn_button, &QPushButton::clicked, this, [this] {
    const QString problem = spawn(count_->value());
    if (!problem.isEmpty()) emit message("cannot spawn: " + problem);
  });
  connect(stop, &QPushButton::clicked, this, [this] {
    if (auto* item = list_->currentItem()) {
      launcher_->stop(item->data(Qt::UserRole).toString().toStdString());
      refresh();
    }
  });
  connect(stop_all_button, &QPushButton::clicked, this, &VehiclesPanel::stop_all);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(spawn_button);
  buttons->addWidget(stop);
  buttons->addWidget(stop_all_button);

  log_->setReadOnly(true);
  log_->setMaximumBlockCount(5000);
  log_->setLineWrapMode(QPlainTextEdit::NoWrap);
  QFont mono("DejaVu Sans Mono");
  mono.setStyleHint(QFont::Monospace);
  mono.setPointSize(8);
  log_->setFont(mono);
  connect(list_, &QListWidget::currentItemChanged, this, [this](QListWidgetItem* item) {
    if (item != nullptr) show_log(item->data(Qt::UserRole).toString().toStdString());
  });

  auto* top = new QWidget(this);
  auto* top_layout = new QVBoxLayout(top);
  top_layout->setContentsMargins(0, 0, 0, 0);
  top_layout->addLayout(form);
  top_layout->addLayout(buttons);
  top_layout->addWidget(list_, 1);
  auto* split = new QSplitter(Qt::Horizontal, this);
  split->addWidget(top);
  split->addWidget(log_);
  split->setStretchFactor(1, 2);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addWidget(split);

  timer_->setInterval(500);
  connect(timer_, &QTimer::timeout, this, [this] {
    refresh();
    follow_log();
  });
  timer_->start();
}

void VehiclesPanel::set_field(const field::Field& field, const std::filesystem::path& file) {
  field_ = field;
  field_file_ = file;
  home_x_->setValue(field.home.x());
  home_y_->setValue(field.home.y());
}

QString VehiclesPanel::spawn(int count) {
  if (!field_) return "open a field first: the drones check their plans against its geofence";
  try {
    const auto homes = fleet_homes(*field_, count, spacing_->value(), {home_x_->value(), home_y_->value()});
    for (const auto& home : homes) {
      const std::string id = launcher_->next_id();
      launcher_->start({.id = id,
                        .home = home,
                        .domain = domain_(),
                        .speed = speed_->value(),
                        .field = field_file_,
                        .gains = gains_->text().toStdString()});
      emit message(QString("started %1 at (%2, %3) on domain %4")
                       .arg(QString::fromStdString(id))
                       .arg(home.x())
                       .arg(home.y())
                       .arg(domain_()));
    }
  } catch (const std::exception& e) {
    refresh();
    return QString::fromUtf8(e.what());
  }
  refresh();
  return {};
}

void VehiclesPanel::stop_all() {
  launcher_->stop_all();
  refresh();
}

void VehiclesPanel::refresh() {
  const auto vehicles = launcher_->vehicles();
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    const auto& v = vehicles[i];
    const QString text = QString("%1  pid %2  %3")
                             .arg(QString::fromStdString(v.id))
                             .arg(v.pid)
                             .arg(v.running ? "running" : "ended: " + QString::fromStdString(v.ended));
    if (static_cast<int>(i) >= list_->count()) {
      auto* item = new QListWidgetItem(text, list_);
      item->setData(Qt::UserRole, QString::fromStdString(v.id));
    } else if (list_->item(static_cast<int>(i))->text() != text) {
      list_->item(static_cast<int>(i))->setText(text);
    }
    list_->item(static_cast<int>(i))->setForeground(v.running ? QColor(140, 230, 140) : QColor(230, 120, 120));
  }
  if (list_->currentItem() == nullptr && list_->count() > 0) list_->setCurrentRow(0);
}

void VehiclesPanel::show_log(const std::string& vehicle_id) {
  if (vehicle_id == logged_) return;
  logged_ = vehicle_id;
  log_file_ = launcher_->log_dir() / (vehicle_id + ".log");
  log_offset_ = 0;
  log_->clear();
  follow_log();
}

void VehiclesPanel::follow_log() {
  if (log_file_.empty()) return;
  std::error_code error;
  const auto size = std::filesystem::file_size(log_file_, error);
  if (error || size <= log_offset_) return;
  std::ifstream in(log_file_, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(log_offset_));
  std::string chunk(size - log_offset_, '\0');
  in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
  chunk.resize(static_cast<std::size_t>(in.gcount()));
  // Only whole lines: the rest is read once the vehicle finishes writing it.
  const auto last = chunk.rfind('\n');
  if (last == std::string::npos) return;
  chunk.resize(last);
  log_offset_ += last + 1;
  const bool at_end = log_->verticalScrollBar()->value() == log_->verticalScrollBar()->maximum();
  log_->appendPlainText(QString::fromStdString(chunk));
  if (at_end) log_->verticalScrollBar()->setValue(log_->verticalScrollBar()->maximum());
}

QString VehiclesPanel::log_text() const { return log_->toPlainText(); }

}  // namespace sunfleet::gui
