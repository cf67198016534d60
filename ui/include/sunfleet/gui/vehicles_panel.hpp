#pragma once
// Simulated drones from the GUI: how many, where, which controller gains, at what sim speed;
// the processes it started, and the log of the one selected, followed as it grows.

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <QWidget>

#include <sunfleet/field/field.hpp>
#include <sunfleet/gui/launcher.hpp>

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
  /// `domain` gives the DDS domain the station is on now; logs go to `log_dir`.
  VehiclesPanel(std::function<int()> domain, const std::filesystem::path& log_dir, QWidget* parent = nullptr);

  void set_field(const field::Field& field, const std::filesystem::path& file);
  /// Starts `count` drones at the homes the panel's settings give; returns the reason when it
  /// cannot, empty on success.
  QString spawn(int count);
  void stop_all();
  VehicleLauncher& launcher() { return *launcher_; }
  QSpinBox* count_box() const { return count_; }
  QDoubleSpinBox* speed_box() const { return speed_; }
  /// Shows the log of `vehicle_id` in the log view.
  void show_log(const std::string& vehicle_id);
  /// The text of the log view.
  QString log_text() const;

 signals:
  void message(const QString& text);

 private:
  void refresh();
  void follow_log();

  std::function<int()> domain_;
  std::unique_ptr<VehicleLauncher> launcher_;
  std::optional<field::Field> field_;
  std::filesystem::path field_file_;
  QSpinBox* count_;
  QDoubleSpinBox* home_x_;
  QDoubleSpinBox* home_y_;
  QDoubleSpinBox* spacing_;
  QDoubleSpinBox* speed_;
  QLineEdit* gains_;
  QListWidget* list_;
  QPlainTextEdit* log_;
  QTimer* timer_;
  std::string logged_;
  std::filesystem::path log_file_;
  std::uintmax_t log_offset_ = 0;
};

}  // namespace sunfleet::gui
