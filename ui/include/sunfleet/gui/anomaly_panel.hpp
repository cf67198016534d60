#pragma once
// The anomaly list: sortable, filtered by class and row, with the selected report's details
// (thumbnail, class, panel, confidence) and the exports of report_store (CSV, GeoJSON, the
// summary page).

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <QWidget>

#include <sunfleet/field/field.hpp>
#include <sunfleet/gui/report_source.hpp>
#include <sunfleet/report_store/export.hpp>

class QComboBox;
class QLabel;
class QSpinBox;
class QTableView;

namespace sunfleet::gui {

enum class ExportKind { csv, geojson, summary };

class AnomalyPanel : public QWidget {
  Q_OBJECT

 public:
  AnomalyPanel(ReportSource& source, QWidget* parent = nullptr);

  void set_field(const field::Field& field);
  /// The panels the plan of mission `mission_id` could not reach, with why: its summary page
  /// marks them (the store does not keep them; the plan flown or the recording does).
  void set_unreachable(const std::string& mission_id, std::vector<report_store::UnreachablePanel> panels);
  /// Why the summary page of the mission shown marks no panel unreachable although the field has
  /// no-fly zones: its plan is not known here (a mission of an earlier run, read from the
  /// database). Empty when its unreachable panels are known or the field has no zone.
  QString unreachable_unknown() const;
  /// Shows a report's details and selects its row; unknown ids clear the details.
  void show_report(const std::string& report_id);
  /// Writes the filtered reports (CSV, GeoJSON) or the mission's summary page to `file`;
  /// returns why it could not, empty on success.
  QString export_to(ExportKind kind, const std::filesystem::path& file) const;

  ReportFilter* filter() const { return filter_; }
  QTableView* view() const { return view_; }
  QComboBox* class_box() const { return class_box_; }
  QSpinBox* row_box() const { return row_box_; }
  /// The details shown: class, panel and confidence in words, and whether a thumbnail is shown.
  QString details_text() const;
  bool thumbnail_shown() const;
  /// Whether the thermal crop is shown beside it, in false colour.
  bool thermal_shown() const;
  const std::string& shown_report() const { return shown_; }

 signals:
  void reportSelected(const QString& report_id);
  void message(const QString& text);

 private:
  void choose_export(ExportKind kind);

  ReportSource& source_;
  std::optional<field::Field> field_;
  std::map<std::string, std::vector<report_store::UnreachablePanel>> unreachable_;  ///< by mission id
  ReportTableModel* model_;
  ReportFilter* filter_;
  QTableView* view_;
  QComboBox* class_box_;
  QSpinBox* row_box_;
  QComboBox* mission_box_;
  QLabel* thumbnail_;
  QLabel* thermal_;  ///< the same crop of the thermal channel, in false colour
  QLabel* details_;
  QLabel* counts_;
  std::string shown_;
};

}  // namespace sunfleet::gui
