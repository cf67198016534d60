#pragma once
// The fleet table: one row per vehicle the station hears (state, battery, position, tracking
// error, plan progress, link), and the commands for the selected vehicle or for all.

#include <functional>
#include <string>

#include <QAbstractTableModel>
#include <QWidget>

#include <sunfleet/gui/fleet_poller.hpp>
#include <sunfleet/station/commands.hpp>

class QTableView;
class QPushButton;

namespace sunfleet::gui {

class FleetTableModel : public QAbstractTableModel {
  Q_OBJECT

 public:
  enum Column { id, state, battery, position, tracking_error, progress, link, columns };

  explicit FleetTableModel(const FleetPoller& poller, QObject* parent = nullptr);

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role) const override;
  QVariant headerData(int section, Qt::Orientation orientation, int role) const override;

  /// The vehicle id of a row; empty out of range.
  std::string vehicle_at(int row) const;
  int row_of(const std::string& vehicle_id) const;

 private:
  void refresh();

  const FleetPoller& poller_;
  std::vector<std::string> ids_;
};

/// Sends a command; an empty vehicle id means every vehicle online.
using CommandSink = std::function<void(const std::string& vehicle_id, station::CommandKind kind)>;

class FleetTable : public QWidget {
  Q_OBJECT

 public:
  FleetTable(const FleetPoller& poller, CommandSink commands, QWidget* parent = nullptr);

  FleetTableModel* model() const { return model_; }
  QTableView* view() const { return view_; }
  /// The selected vehicle; empty when none.
  std::string selected() const;
  void select(const std::string& vehicle_id);
  /// The button sending `kind` to the selected vehicle (all: to every vehicle).
  QPushButton* button(station::CommandKind kind, bool all) const;

 signals:
  void selectionChanged(const QString& vehicle_id);

 private:
  FleetTableModel* model_;
  QTableView* view_;
  CommandSink commands_;
  std::vector<std::pair<QPushButton*, QPushButton*>> buttons_;  ///< per CommandKind: one, all
  std::string selected_;
};

}  // namespace sunfleet::gui
