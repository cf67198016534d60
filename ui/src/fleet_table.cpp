#include "sunfleet/gui/fleet_table.hpp"

#include <array>

#include <QGridLayout>
#include <QHeaderView>
#include <QItemSelectionModel>
#include <QLabel>
#include <QPushButton>
#include <QTableView>
#include <QVBoxLayout>

#include "sunfleet/gui/style.hpp"

namespace sunfleet::gui {
namespace {

using station::CommandKind;

constexpr std::array kCommands{CommandKind::takeoff, CommandKind::pause,  CommandKind::resume,
                               CommandKind::return_home, CommandKind::land, CommandKind::abort};

QString label(CommandKind kind) {
  switch (kind) {
    case CommandKind::takeoff: return "Take off";
    case CommandKind::pause: return "Pause";
    case CommandKind::resume: return "Resume";
    case CommandKind::return_home: return "Return home";
    case CommandKind::land: return "Land";
    case CommandKind::abort: return "Abort";
  }
  return {};
}

QString age(station::TimePoint last_seen) {
  const double s = std::chrono::duration<double>(station::Clock::now() - last_seen).count();
  return s < 1.0 ? QString("%1 ms").arg(static_cast<int>(s * 1000.0)) : QString("%1 s").arg(s, 0, 'f', 1);
}

}  // namespace

FleetTableModel::FleetTableModel(const FleetPoller& poller, QObject* parent)
    : QAbstractTableModel(parent), poller_(poller) {
  connect(&poller, &FleetPoller::updated, this, &FleetTableModel::refresh);
}

void FleetTableModel::refresh() {
  std::vector<std::string> ids;
  for (const auto& v : poller_.history().vehicles()) ids.push_back(v.telemetry.vehicle_id);
  if (ids != ids_) {
    beginResetModel();
    ids_ = std::move(ids);
    endResetModel();
  } else if (!ids_.empty()) {
    emit dataChanged(index(0, 0), index(static_cast<int>(ids_.size()) - 1, columns - 1));
  }
}

int FleetTableModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(ids_.size());
}
int FleetTableModel::columnCount(const QModelIndex& parent) const { return parent.isValid() ? 0 : columns; }

std::string FleetTableModel::vehicle_at(int row) const {
  return row >= 0 && row < static_cast<int>(ids_.size()) ? ids_[static_cast<std::size_t>(row)] : std::string();
}

int FleetTableModel::row_of(const std::string& vehicle_id) const {
  for (std::size_t i = 0; i < ids_.size(); ++i) {
    if (ids_[i] == vehicle_id) return static_cast<int>(i);
  }
  return -1;
}

QVariant FleetTableModel::data(const QModelIndex& index, int role) const {
  const station::VehicleStatus* v = poller_.history().find(vehicle_at(index.row()));
  if (v == nullptr) return {};
  const station::Telemetry& t = v->telemetry;
  const bool lost = v->link == station::Link::lost;
  if (role == Qt::DisplayRole) {
    switch (index.column()) {
      case id: return QString::fromStdString(t.vehicle_id);
      case state: return QString::fromStdString(fleet::words(t.state));
      case battery: return QString("%1 %").arg(t.battery_percent, 0, 'f', 1);
      case position:
        return QString("%1, %2, %3")
            .arg(t.position_m.x(), 0, 'f', 1)
            .arg(t.position_m.y(), 0, 'f', 1)
            .arg(t.position_m.z(), 0, 'f', 1);
      case tracking_error: return QString("%1 cm").arg(t.tracking_error_m * 100.0, 0, 'f', 1);
      case progress:
        if (v->progress.plan_id.empty()) return QString("—");
        return QString::fromStdString(v->progress.plan_id) + " " +
               (v->progress.complete ? QString("done")
                                     : QString("%1/%2").arg(std::max(0, v->progress.waypoint_index))
                                           .arg(v->progress.total > 0 ? QString::number(v->progress.total) : "?"));
      case link:
        if (v->duplicate) return "duplicate id: two vehicles publish as " + QString::fromStdString(t.vehicle_id);
        if (v->link == station::Link::online) return "online, " + age(v->last_seen);
        return QString::fromUtf8(station::to_string(v->link)) + ": " + QString::fromStdString(v->link_reason);
      default: return {};
    }
  }
  if (role == Qt::ForegroundRole) {
    if (index.column() == state) return lost ? style::lost() : style::state(t.state);
    if (index.column() == link && (lost || v->duplicate)) return style::lost();
    if (index.column() == link && v->link == station::Link::degraded) return QColor(255, 140, 60);
    if (index.column() == battery && t.battery_percent < 30.0) return QColor(255, 140, 60);
    if (index.column() == id) return style::vehicle(static_cast<std::size_t>(index.row()));
  }
  if (role == Qt::TextAlignmentRole && index.column() != id && index.column() != link && index.column() != progress) {
    return int(Qt::AlignRight | Qt::AlignVCenter);
  }
  return {};
}

QVariant FleetTableModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation != Qt::Horizontal || role != Qt::DisplayRole) return {};
  static const std::array<const char*, columns> names{"Vehicle", "State", "Battery", "Position (m)",
                                                      "Tracking error", "Plan", "Link / last seen"};
  return names[static_cast<std::size_t>(section)];
}

FleetTable::FleetTable(const FleetPoller& poller, CommandSink commands, QWidget* parent)
    : QWidget(parent), model_(new FleetTableModel(poller, this)), view_(new QTableView(this)), commands_(std::move(commands)) {
  view_->setModel(model_);
  view_->setSelectionBehavior(QAbstractItemView::SelectRows);
  view_->setSelectionMode(QAbstractItemView::SingleSelection);
  view_->verticalHeader()->hide();
  view_->horizontalHeader()->setStretchLastSection(true);
  view_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  view_->setAlternatingRowColors(true);

  auto* grid = new QGridLayout;
  grid->addWidget(new QLabel("Selected"), 0, 0);
  grid->addWidget(new QLabel("All"), 1, 0);
  int column = 1;
  for (const CommandKind kind : kCommands) {
    auto* one = new QPushButton(label(kind), this);
    auto* all = new QPushButton(label(kind), this);
    if (kind == CommandKind::abort) {
      one->setStyleSheet("color: #ff6060");
      all->setStyleSheet("color: #ff6060");
    }
    one->setEnabled(false);
    connect(one, &QPushButton::clicked, this, [this, kind] {
      if (!selected_.empty()) commands_(selected_, kind);
    });
    connect(all, &QPushButton::clicked, this, [this, kind] { commands_({}, kind); });
    grid->addWidget(one, 0, column);
    grid->addWidget(all, 1, column);
    buttons_.emplace_back(one, all);
    ++column;
  }
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addWidget(view_);
  layout->addLayout(grid);

  connect(model_, &QAbstractItemModel::modelReset, this, [this] {
    if (!selected_.empty()) select(selected_);
  });
  connect(view_->selectionModel(), &QItemSelectionModel::currentRowChanged, this,
          [this](const QModelIndex& current) {
            const std::string id = model_->vehicle_at(current.row());
            if (id.empty() || id == selected_) return;
            selected_ = id;
            for (auto& [one, all] : buttons_) one->setEnabled(true);
            emit selectionChanged(QString::fromStdString(id));
          });
}

std::string FleetTable::selected() const { return selected_; }

void FleetTable::select(const std::string& vehicle_id) {
  const int row = model_->row_of(vehicle_id);
  if (row < 0) {
    selected_ = vehicle_id;
    return;
  }
  view_->selectionModel()->setCurrentIndex(model_->index(row, 0),
                                           QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
}

QPushButton* FleetTable::button(station::CommandKind kind, bool all) const {
  for (std::size_t i = 0; i < kCommands.size(); ++i) {
    if (kCommands[i] == kind) return all ? buttons_[i].second : buttons_[i].first;
  }
  return nullptr;
}

}  // namespace sunfleet::gui
