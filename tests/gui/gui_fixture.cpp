#include "gui_fixture.hpp"

#include <QApplication>
#include <QDockWidget>
#include <QScrollArea>
#include <QTest>

#include <sunfleet/field/generate.hpp>
#include <sunfleet/gui/map_widget.hpp>
#include <sunfleet/test_support.hpp>

namespace sunfleet::gui::test {
namespace {

/// The one QApplication of the test program, made before the first test and kept to the end.
class QtEnvironment : public ::testing::Environment {
 public:
  void SetUp() override {
    // The xcb test re-runs this program with QT_QPA_PLATFORM=xcb; everything else is offscreen.
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
    qputenv("SUNFLEET_SHARE_DIR", SUNFLEET_SHARE_DIR);
    app_ = new QApplication(argc_, argv_);
    apply_theme(*app_);
  }
  void TearDown() override {
    delete app_;
    app_ = nullptr;
  }

 private:
  int argc_ = 1;
  char name_[16] = "test_gui";
  char* argv_[2] = {name_, nullptr};
  QApplication* app_ = nullptr;
};

[[maybe_unused]] const auto* const kEnvironment = ::testing::AddGlobalTestEnvironment(new QtEnvironment);

}  // namespace

void GuiTest::SetUp() {
  domain_ = sunfleet::test::random_domain();
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  dir_ = std::filesystem::path(SUNFLEET_ARTIFACT_DIR) / "gui" / (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir_);
  std::filesystem::create_directories(dir_);
}

MainWindowOptions GuiTest::options() const {
  MainWindowOptions o;
  o.domain = domain_;
  o.log_dir = dir_ / "vehicles";
  o.settings_file = QString::fromStdString((dir_ / "settings.ini").string());
  return o;
}

QImage GuiTest::screenshot(QWidget& widget, const std::string& name) const {
  const QImage image = widget.grab().toImage();
  const auto file = std::filesystem::path(SUNFLEET_ARTIFACT_DIR) / "gui" / (name + ".png");
  EXPECT_TRUE(image.save(QString::fromStdString(file.string()))) << "cannot write " << file;
  return image;
}

bool GuiTest::wait_for(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  return QTest::qWaitFor(done, static_cast<int>(timeout.count()));
}

ViewLayout::ViewLayout(MainWindow& window)
    : pixels_per_metre(window.map().pixels_per_metre()),
      centre(window.map().to_world(QRectF(window.map().rect()).center())),
      mission_dock_width(window.findChild<QDockWidget*>("Mission")->width()) {}

void expect_right_docks_whole(MainWindow& window, const std::string& moment) {
  const auto* mission = window.findChild<QDockWidget*>("Mission");
  ASSERT_NE(mission, nullptr);
  EXPECT_LE(mission->geometry().right(), window.rect().right()) << "the Mission dock leaves the window " << moment;
  const auto* scroll = qobject_cast<const QScrollArea*>(mission->widget());
  ASSERT_NE(scroll, nullptr);
  EXPECT_LE(scroll->widget()->minimumSizeHint().width(), scroll->viewport()->width())
      << "the mission panel is cut off " << moment;
  // Tabbed with it, they get its width when shown.
  for (const char* title : {"Anomalies", "Plots", "Events", "Camera"}) {
    const auto* dock = window.findChild<QDockWidget*>(title);
    ASSERT_NE(dock, nullptr) << title;
    EXPECT_LE(dock->widget()->minimumSizeHint().width(), mission->widget()->width()) << title << " is cut off " << moment;
  }
}

std::filesystem::path small_field(const std::filesystem::path& dir, int rows, int panels) {
  field::write_generated(dir / "field", field::generate(rows, panels, 0, 1));
  return dir / "field" / "field.json";
}

field::GeneratedField zoned_field() {
  field::GeneratedField g = field::generate(3, 20, 0, 1);
  Eigen::AlignedBox2d box;
  for (int i = 9; i <= 12; ++i) {
    for (const Eigen::Vector2d& p : field::make_panel(g.field.rows[1], 2, i).footprint()) box.extend(p);
  }
  const Eigen::Vector2d lo = box.min() - Eigen::Vector2d(6.0, 6.0), hi = box.max() + Eigen::Vector2d(6.0, 6.0);
  g.field.no_fly_zones.push_back({lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}});
  return g;
}

}  // namespace sunfleet::gui::test
