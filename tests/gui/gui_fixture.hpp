#pragma once
// What every GUI test needs: one QApplication (offscreen unless the test asks for another
// platform), a folder of its own under SUNFLEET_ARTIFACT_DIR/gui, screenshots as PNG there, and
// waits that keep the event loop turning.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>

#include <Eigen/Core>
#include <QImage>
#include <QString>
#include <QWidget>

#include <sunfleet/field/generate.hpp>
#include <sunfleet/gui/main_window.hpp>

namespace sunfleet::gui::test {

class GuiTest : public ::testing::Test {
 protected:
  void SetUp() override;

  /// The test's folder: logs, settings, screenshots.
  const std::filesystem::path& dir() const { return dir_; }
  /// Options for a window of this test: its own domain, settings file and log folder.
  MainWindowOptions options() const;
  /// Saves `widget` as SUNFLEET_ARTIFACT_DIR/gui/<name>.png and returns the image.
  QImage screenshot(QWidget& widget, const std::string& name) const;
  /// Runs the event loop until `done` holds or `timeout` passes; returns its last value.
  static bool wait_for(const std::function<bool()>& done, std::chrono::milliseconds timeout);

  int domain_ = 0;

 private:
  std::filesystem::path dir_;
};

/// The map's view and the right docks' width: what only the user changes.
struct ViewLayout {
  explicit ViewLayout(MainWindow& window);
  double pixels_per_metre = 0.0;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< world point at the map's centre, m
  int mission_dock_width = 0;                        ///< px
};

/// The right docks show their panels whole: the Mission dock lies within the window, the mission
/// panel needs no horizontal scroll bar, and no panel tabbed with it needs more width than it has.
void expect_right_docks_whole(MainWindow& window, const std::string& moment);

/// A generated field of rows × panels (no anomalies) written under `dir`; returns its file.
std::filesystem::path small_field(const std::filesystem::path& dir, int rows, int panels);

/// A generated 3 × 20 field (no anomalies) with a no-fly zone, a substation, reaching 6 m round
/// panels 9 to 12 of row R02: the planner can reach some of the panels under it from outside, not
/// all.
field::GeneratedField zoned_field();

}  // namespace sunfleet::gui::test
