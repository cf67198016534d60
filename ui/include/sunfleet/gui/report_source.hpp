#pragma once
// The findings every view shows: live, the station database as the GUI reads it (a read-only
// ReportStore on the file the station writes, WAL: reading never blocks the writer), re-read at
// a fixed rate on the GUI thread; replaying, a recording's moment shown through it (show()).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <QAbstractTableModel>
#include <QObject>
#include <QSortFilterProxyModel>
#include <QTimer>

#include <sunfleet/report_store/export.hpp>
#include <sunfleet/report_store/report_store.hpp>

namespace sunfleet::gui {

class ReportSource : public QObject {
  Q_OBJECT

 public:
  explicit ReportSource(int period_ms, QObject* parent = nullptr);

  /// Reads `file` from now on (it may not exist yet: it is opened once it does).
  void open(const std::filesystem::path& file);
  const std::filesystem::path& file() const { return file_; }
  /// The mission shown; empty: the latest started one over the field set_field() names.
  void set_mission(const std::string& mission_id);
  /// The field on the map. Unless set_mission() chose one, only a mission flown over this field
  /// is shown: a store holding other fields' missions shows none of their findings by itself.
  void set_field(const std::string& field_name);
  /// Re-reads the store now (also what the timer does).
  void refresh();
  /// Shows findings that do not come from the store (a recording's moment) until open() is
  /// called again: the mission, its reports and the panels seen.
  void show(const report_store::Mission& mission, std::vector<report_store::Report> reports,
            std::vector<report_store::PanelSeen> seen);
  /// Whether the findings shown come from show() rather than the store.
  bool fed() const { return fed_; }

  const std::vector<report_store::Mission>& missions() const { return missions_; }
  /// The mission whose reports are shown; empty when the store has none.
  const std::string& mission_id() const { return mission_; }
  const std::vector<report_store::Report>& reports() const { return reports_; }
  const std::vector<report_store::PanelSeen>& panels_seen() const { return seen_; }
  const report_store::Report* find(const std::string& report_id) const;
  /// Why the store cannot be read now; empty when it can.
  const QString& problem() const { return problem_; }
  /// The open store; nullptr before the file could be opened.
  const report_store::ReportStore* store() const { return store_ ? &*store_ : nullptr; }
  /// The mission shown as its summary page has it: from the store, or what show() was given (a
  /// replayed mission as of the moment shown); no unreachable panels, which neither knows. Throws
  /// std::invalid_argument saying why when no mission is shown.
  report_store::MissionSummary summary() const;

 signals:
  /// The reports, the coverage or the missions changed.
  void changed();
  void problemChanged(const QString& problem);

 private:
  void set_problem(const QString& problem);

  std::filesystem::path file_;
  std::optional<report_store::ReportStore> store_;
  std::string wanted_mission_;
  std::string field_name_;
  std::string mission_;
  std::vector<report_store::Mission> missions_;
  std::vector<report_store::Report> reports_;
  std::vector<report_store::PanelSeen> seen_;
  QString problem_;
  QTimer timer_;
  bool fed_ = false;
};

/// The reports of the source's mission, one row each.
class ReportTableModel : public QAbstractTableModel {
  Q_OBJECT

 public:
  enum Column { anomaly_class, panel, row, confidence, observations, x, y, first_seen, vehicle, id, columns };
  /// The role holding each cell's value for sorting (numbers as numbers).
  static constexpr int kSortRole = Qt::UserRole;
  /// The role of column 0 holding the report id.
  static constexpr int kIdRole = Qt::UserRole + 1;

  explicit ReportTableModel(const ReportSource& source, QObject* parent = nullptr);

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role) const override;
  QVariant headerData(int section, Qt::Orientation orientation, int role) const override;
  const report_store::Report& report(int row) const;

 private:
  const ReportSource& source_;
};

/// Sorts the reports and keeps those of one class and one row.
class ReportFilter : public QSortFilterProxyModel {
  Q_OBJECT

 public:
  explicit ReportFilter(QObject* parent = nullptr);
  void set_class(std::optional<report_store::AnomalyClass> c);
  /// 1-based panel row; nullopt: every row.
  void set_row(std::optional<int> row);
  /// The reports that pass, in the view's order.
  std::vector<report_store::Report> visible() const;

 protected:
  bool filterAcceptsRow(int source_row, const QModelIndex& source_parent) const override;

 private:
  std::optional<report_store::AnomalyClass> class_;
  std::optional<int> row_;
};

}  // namespace sunfleet::gui
