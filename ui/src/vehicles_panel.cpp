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

VehiclesPanel::VehiclesPanel(std::function<int()> domain, const std::filesystem::path& log_dir,
                             const std::filesystem::path& secure, QWidget* parent)
    : QWidget(parent),
      domain_(std::move(domain)),
      log_dir_(log_dir),
      secure_(secure),
      count_(new QSpinBox(this)),
      spacing_(metres(this, 0.5, 100.0, 3.0, " m")),
      speed_(metres(this, 0.1, 50.0, 1.0, " ×")),
      gains_(new QLineEdit(this)),
      truth_(new QLineEdit(this)),
      list_(new QListWidget(this)),
      log_(new QPlainTextEdit(this)),
      timer_(new QTimer(this)) {
  count_->setRange(1, 50);
  count_->setValue(3);
  gains_->setPlaceholderText("shipped NTSMC gains");
  truth_->setPlaceholderText("none: clean panels");
  const auto file_row = [this](QLineEdit* edit, const QString& title) {
    auto* browse = new QPushButton("…", this);
    connect(browse, &QPushButton::clicked, this, [this, edit, title] {
      const QString file = QFileDialog::getOpenFileName(this, title, {}, "JSON (*.json)");
      if (!file.isEmpty()) edit->setText(file);
    });
    auto* row = new QHBoxLayout;
    row->addWidget(edit, 1);
    row->addWidget(browse);
    return row;
  };

  auto* form = new QFormLayout;
  form->addRow("Drones", count_);
  form->addRow("Home spacing", spacing_);
  form->addRow("Sim speed", speed_);
  form->addRow("Gains", file_row(gains_, "Controller gains"));
  form->addRow("Ground truth", file_row(truth_, "Ground truth the cameras render"));

  auto* spawn_button = new QPushButton("Spawn", this);
  auto* stop_button = new QPushButton("Stop selected", this);
  auto* stop_all_button = new QPushButton("Stop all", this);
  connect(spawn_button, &QPushButton::clicked, this, [this] {
    const QString problem = spawn(count_->value());
    if (!problem.isEmpty()) emit message("cannot spawn: " + problem);
  });
  connect(stop_button, &QPushButton::clicked, this, [this] {
    if (auto* item = list_->currentItem()) stop(item->data(Qt::UserRole).toString().toStdString());
  });
  connect(stop_all_button, &QPushButton::clicked, this, &VehiclesPanel::stop_all);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(spawn_button);
  buttons->addWidget(stop_button);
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

void VehiclesPanel::set_field(const field::Field& field, const std::filesystem::path& file,
                              const std::filesystem::path& truth) {
  field_ = field;
  field_file_ = file;
  truth_->setText(QString::fromStdString(truth.string()));
}

QString VehiclesPanel::spawn(int count) {
  if (!field_) return "open a field first: the drones check their plans against its geofence";
  launcher::FleetSpec spec;
  spec.drones = static_cast<std::size_t>(std::max(count, 0));
  spec.domain = domain_();
  spec.field_file = field_file_;
  spec.speed = speed_->value();
  spec.first_index = spawned_.size() + 1;
  spec.home_spacing_m = spacing_->value();
  spec.log_dir = log_dir_;
  spec.secure = secure_;
  if (!gains_->text().isEmpty()) spec.extra_args = {"--gains", gains_->text().toStdString()};
  if (!truth_->text().isEmpty()) spec.extra_args.insert(spec.extra_args.end(), {"--truth", truth_->text().toStdString()});
  try {
    fleets_.push_back(std::make_unique<launcher::Fleet>(spec, *field_));
  } catch (const std::exception& e) {
    refresh();
    return QString::fromUtf8(e.what());
  }
  for (const launcher::Vehicle& v : fleets_.back()->vehicles()) {
    spawned_.push_back({.id = v.id, .home = v.home, .log_file = v.log_file, .ended = {}});
    emit message(QString("started %1 at (%2, %3) on domain %4")
                     .arg(QString::fromStdString(v.id))
                     .arg(v.home.x())
                     .arg(v.home.y())
                     .arg(spec.domain));
  }
  refresh();
  return {};
}

void VehiclesPanel::stop(const std::string& vehicle_id) {
  for (const auto& fleet : fleets_) {
    for (const launcher::Vehicle& v : fleet->vehicles()) {
      if (v.id != vehicle_id) continue;
      try {
        fleet->request_stop(vehicle_id);
      } catch (const std::invalid_argument&) {
        // Ended already: the next refresh lists it so.
      }
    }
  }
  refresh();
}

void VehiclesPanel::stop_all() {
  for (const auto& fleet : fleets_) {
    for (const launcher::Exit& e : fleet->stop(std::chrono::seconds(2))) {
      for (Spawned& s : spawned_) {
        if (s.id == e.id) s.ended = e.status.describe();
      }
    }
  }
  refresh();
}

const std::vector<VehiclesPanel::Spawned>& VehiclesPanel::spawned() {
  for (const auto& fleet : fleets_) {
    for (const launcher::Exit& e : fleet->poll()) {
      for (Spawned& s : spawned_) {
        if (s.id == e.id) s.ended = e.status.describe();
      }
    }
  }
  return spawned_;
}

void VehiclesPanel::refresh() {
  const auto& vehicles = spawned();
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    const auto& v = vehicles[i];
    const bool running = v.ended.empty();
    const QString text = QString("%1  home (%2, %3)  %4")
                             .arg(QString::fromStdString(v.id))
                             .arg(v.home.x(), 0, 'f', 1)
                             .arg(v.home.y(), 0, 'f', 1)
                             .arg(running ? "running" : "ended: " + QString::fromStdString(v.ended));
    if (static_cast<int>(i) >= list_->count()) {
      auto* item = new QListWidgetItem(text, list_);
      item->setData(Qt::UserRole, QString::fromStdString(v.id));
    } else if (list_->item(static_cast<int>(i))->text() != text) {
      list_->item(static_cast<int>(i))->setText(text);
    }
    list_->item(static_cast<int>(i))->setForeground(running ? QColor(140, 230, 140) : QColor(230, 120, 120));
  }
  if (list_->currentItem() == nullptr && list_->count() > 0) list_->setCurrentRow(0);
}

void VehiclesPanel::show_log(const std::string& vehicle_id) {
  if (vehicle_id == logged_) return;
  logged_ = vehicle_id;
  log_file_ = log_dir_ / (vehicle_id + ".log");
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
