#pragma once
// Simulated drones from the GUI: how many, how far apart, which controller gains, which ground
// truth their cameras render, at what sim speed; started as launcher::Fleet batches (the launcher
// `sunfleet-station spawn` uses), each batch numbering on from the ones before; the processes it
// started, and the log of the one selected, followed as it grows.

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <QWidget>

#include <sunfleet/field/field.hpp>
#include <sunfleet/launcher/launcher.hpp>

class QDoubleSpinBox;
class QLineEdit;
class QListWidget;
class QPlainTextEdit;
class QSpinBox;
class QTimer;

namespace sunfleet::gui {

class VehiclesPanel : public QWidget {
  Q_OBJECT

 public:
  /// `domain` gives the DDS domain the station is on now; logs go to `log_dir`; the drones
  /// authenticate with the fleet PKI `secure` (empty: no DDS-Security).
  VehiclesPanel(std::function<int()> domain, const std::filesystem::path& log_dir,
                const std::filesystem::path& secure = {}, QWidget* parent = nullptr);

  /// The field the drones check their plans against; `truth` is what their cameras render
  /// (empty: clean panels).
  void set_field(const field::Field& field, const std::filesystem::path& file, const std::filesystem::path& truth);
  /// Starts `count` drones at the next homes of the field's row of homes; returns the reason
  /// when it cannot, empty on success.
  QString spawn(int count);
  void stop_all();

  /// A drone the panel started, as it stands.
  struct Spawned {
    std::string id;
    Eigen::Vector2d home = Eigen::Vector2d::Zero();  ///< m
    std::filesystem::path log_file;
    std::string ended;  ///< how it ended ("exit code 2"); empty while it runs
  };
  /// Every drone started, in order (reaping those that ended).
  const std::vector<Spawned>& spawned();
  const std::filesystem::path& log_dir() const { return log_dir_; }
  QSpinBox* count_box() const { return count_; }
  QDoubleSpinBox* speed_box() const { return speed_; }
  QLineEdit* gains_box() const { return gains_; }
  QLineEdit* truth_box() const { return truth_; }
  /// Shows the log of `vehicle_id` in the log view.
  void show_log(const std::string& vehicle_id);
  /// The text of the log view.
  QString log_text() const;

 signals:
  void message(const QString& text);

 private:
  void refresh();
  void follow_log();

  void stop(const std::string& vehicle_id);

  std::function<int()> domain_;
  std::filesystem::path log_dir_;
  std::filesystem::path secure_;
  std::vector<std::unique_ptr<launcher::Fleet>> fleets_;  ///< one per spawn, in order
  std::vector<Spawned> spawned_;
  std::optional<field::Field> field_;
  std::filesystem::path field_file_;
  QSpinBox* count_;
  QDoubleSpinBox* spacing_;
  QDoubleSpinBox* speed_;
  QLineEdit* gains_;
  QLineEdit* truth_;
  QListWidget* list_;
  QPlainTextEdit* log_;
  QTimer* timer_;
  std::string logged_;
  std::filesystem::path log_file_;
  std::uintmax_t log_offset_ = 0;
};

}  // namespace sunfleet::gui
