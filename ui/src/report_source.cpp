#include "sunfleet/gui/report_source.hpp"

#include <array>
#include <stdexcept>

#include "sunfleet/gui/style.hpp"

namespace sunfleet::gui {
namespace {

/// Whether two readings of the reports differ in what the GUI shows.
bool same(const std::vector<report_store::Report>& a, const std::vector<report_store::Report>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].id != b[i].id || a[i].observations != b[i].observations || a[i].confidence != b[i].confidence ||
        a[i].position != b[i].position) {
      return false;
    }
  }
  return true;
}

bool same(const std::vector<report_store::PanelSeen>& a, const std::vector<report_store::PanelSeen>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].panel != b[i].panel || a[i].times_seen != b[i].times_seen) return false;
  }
  return true;
}

}  // namespace

ReportSource::ReportSource(int period_ms, QObject* parent) : QObject(parent) {
  timer_.setInterval(period_ms);
  connect(&timer_, &QTimer::timeout, this, &ReportSource::refresh);
}

void ReportSource::open(const std::filesystem::path& file) {
  fed_ = false;
  file_ = file;
  store_.reset();
  mission_.clear();
  missions_.clear();
  reports_.clear();
  seen_.clear();
  refresh();
  emit changed();
  timer_.start();
}

void ReportSource::set_mission(const std::string& mission_id) {
  wanted_mission_ = mission_id;
  refresh();
}

void ReportSource::set_field(const std::string& field_name) {
  field_name_ = field_name;
  refresh();
}

void ReportSource::set_problem(const QString& problem) {
  if (problem == problem_) return;
  problem_ = problem;
  emit problemChanged(problem_);
}

void ReportSource::show(const report_store::Mission& mission, std::vector<report_store::Report> reports,
                        std::vector<report_store::PanelSeen> seen) {
  if (!fed_) {
    timer_.stop();
    store_.reset();
    fed_ = true;
    mission_.clear();
  }
  missions_ = {mission};
  if (mission.id == mission_ && same(reports, reports_) && same(seen, seen_)) return;
  mission_ = mission.id;
  reports_ = std::move(reports);
  seen_ = std::move(seen);
  set_problem({});
  emit changed();
}

void ReportSource::refresh() {
  if (file_.empty() || fed_) return;
  try {
    if (!store_) {
      if (!std::filesystem::exists(file_)) {
        set_problem("no station database at " + QString::fromStdString(file_.string()) + " yet");
        return;
      }
      store_.emplace(file_, report_store::OpenMode::read_only);
    }
    auto missions = store_->missions();
    std::string mission = wanted_mission_;
    if (mission.empty()) {
      // missions() lists started ones by start time, unstarted ones last: the latest started.
      for (const auto& m : missions) {
        if (m.field_name == field_name_ && (m.started || mission.empty())) mission = m.id;
      }
    }
    auto reports = mission.empty() ? std::vector<report_store::Report>{} : store_->reports(mission);
    auto seen = mission.empty() ? std::vector<report_store::PanelSeen>{} : store_->panels_seen(mission);
    set_problem({});
    bool missions_changed = missions.size() != missions_.size();
    for (std::size_t i = 0; !missions_changed && i < missions.size(); ++i) {
      missions_changed = missions[i].id != missions_[i].id || missions[i].state != missions_[i].state;
    }
    if (!missions_changed && mission == mission_ && same(reports, reports_) && same(seen, seen_)) return;
    missions_ = std::move(missions);
    mission_ = std::move(mission);
    reports_ = std::move(reports);
    seen_ = std::move(seen);
    emit changed();
  } catch (const std::exception& e) {
    store_.reset();
    set_problem(QString::fromUtf8(e.what()));
  }
}

report_store::MissionSummary ReportSource::summary() const {
  if (fed_) return {.mission = missions_.front(), .reports = reports_, .panels_seen = seen_};
  if (!store_) throw std::invalid_argument(problem_.isEmpty() ? "no station database open" : problem_.toStdString());
  if (mission_.empty()) throw std::invalid_argument("no mission in " + file_.string());
  return report_store::summarize(*store_, mission_);
}

const report_store::Report* ReportSource::find(const std::string& report_id) const {
  for (const auto& r : reports_) {
    if (r.id == report_id) return &r;
  }
  return nullptr;
}

ReportTableModel::ReportTableModel(const ReportSource& source, QObject* parent)
    : QAbstractTableModel(parent), source_(source) {
  connect(&source, &ReportSource::changed, this, [this] {
    beginResetModel();
    endResetModel();
  });
}

int ReportTableModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(source_.reports().size());
}
int ReportTableModel::columnCount(const QModelIndex& parent) const { return parent.isValid() ? 0 : columns; }

const report_store::Report& ReportTableModel::report(int row) const {
  return source_.reports().at(static_cast<std::size_t>(row));
}

QVariant ReportTableModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount()) return {};
  const report_store::Report& r = report(index.row());
  if (role == kIdRole) return QString::fromStdString(r.id);
  if (role == Qt::DisplayRole || role == kSortRole) {
    const bool sort = role == kSortRole;
    switch (index.column()) {
      case anomaly_class: return style::anomaly_name(r.anomaly_class);
      case panel:
        return sort ? QVariant(r.panel.row * 1000000 + r.panel.index) : QString::fromStdString(field::to_string(r.panel));
      case row: return r.panel.row;
      case confidence: return sort ? QVariant(r.confidence) : QString::number(r.confidence, 'f', 2);
      case observations: return r.observations;
      case x: return sort ? QVariant(r.position.x()) : QString::number(r.position.x(), 'f', 2);
      case y: return sort ? QVariant(r.position.y()) : QString::number(r.position.y(), 'f', 2);
      case first_seen: return sort ? QVariant(r.first_seen_s) : QString::number(r.first_seen_s, 'f', 1);
      case vehicle: return QString::fromStdString(r.first_vehicle);
      case id: return QString::fromStdString(r.id);
      default: return {};
    }
  }
  if (role == Qt::DecorationRole && index.column() == anomaly_class) return style::anomaly(r.anomaly_class);
  return {};
}

QVariant ReportTableModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation != Qt::Horizontal || role != Qt::DisplayRole) return {};
  static const std::array<const char*, columns> names{"Class", "Panel", "Row",     "Confidence", "Sightings",
                                                      "x (m)", "y (m)", "First seen (s)", "Vehicle", "Report"};
  return names[static_cast<std::size_t>(section)];
}

ReportFilter::ReportFilter(QObject* parent) : QSortFilterProxyModel(parent) {
  setSortRole(ReportTableModel::kSortRole);
}

void ReportFilter::set_class(std::optional<report_store::AnomalyClass> c) {
  class_ = c;
  invalidateFilter();
}

void ReportFilter::set_row(std::optional<int> row) {
  row_ = row;
  invalidateFilter();
}

bool ReportFilter::filterAcceptsRow(int source_row, const QModelIndex&) const {
  const auto* model = static_cast<const ReportTableModel*>(sourceModel());
  const report_store::Report& r = model->report(source_row);
  return (!class_ || r.anomaly_class == *class_) && (!row_ || r.panel.row == *row_);
}

std::vector<report_store::Report> ReportFilter::visible() const {
  const auto* model = static_cast<const ReportTableModel*>(sourceModel());
  std::vector<report_store::Report> out;
  for (int i = 0; i < rowCount(); ++i) out.push_back(model->report(mapToSource(index(i, 0)).row()));
  return out;
}

}  // namespace sunfleet::gui
