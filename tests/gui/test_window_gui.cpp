// The window itself: settings that outlive it (layout and preferences, not the last run's data), and a real X11 window under Xvfb (the xcb
// platform, not only offscreen), grabbed from the X server.
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include <QDockWidget>
#include <QGuiApplication>
#include <QScreen>
#include <QTest>
#include <QWindow>

#include <sunfleet/gui/map_widget.hpp>
#include <sunfleet/gui/mission_panel.hpp>
#include <sunfleet/process/child.hpp>

#include "gui_fixture.hpp"

namespace sunfleet::gui::test {
namespace {

using namespace std::chrono_literals;

class GuiWindow : public GuiTest {};

/// Settings keep the layout and the preferences (the domain); the field and the station database
/// of the last run come back only as File > Open recent, not by themselves.
TEST_F(GuiWindow, LayoutAndDomainPersistTheLastFieldAndDatabaseOnlyAsRecentFiles) {
  const auto field_file = small_field(dir(), 2, 5);
  const auto db = dir() / "station.db";
  {
    MainWindowOptions o = options();
    o.field = field_file;
    o.store = db;
    MainWindow window(o);
    window.show();
    ASSERT_TRUE(window.field());
    EXPECT_EQ(window.node()->domain(), domain_);
    window.findChild<QDockWidget*>("Events")->hide();
    window.resize(1234, 777);
    window.close();
  }
  MainWindowOptions o = options();
  o.domain.reset();
  MainWindow again(o);
  again.show();
  ASSERT_TRUE(again.field());
  EXPECT_NE(field::panel_count(*again.field()), 10u) << "the last run's field was reopened by itself";
  EXPECT_NE(again.store_file(), db) << "the last run's station database was reopened by itself";
  EXPECT_TRUE(again.recent(MainWindow::kRecentFields).contains(QString::fromStdString(std::filesystem::absolute(field_file).string())))
      << again.recent(MainWindow::kRecentFields).join(", ").toStdString();
  EXPECT_TRUE(again.recent(MainWindow::kRecentStores).contains(QString::fromStdString(std::filesystem::absolute(db).string())))
      << again.recent(MainWindow::kRecentStores).join(", ").toStdString();
  ASSERT_NE(again.node(), nullptr);
  EXPECT_EQ(again.node()->domain(), domain_);
  EXPECT_TRUE(again.findChild<QDockWidget*>("Events")->isHidden());
  // The frame the platform adds may differ by a few pixels between a save and a restore.
  EXPECT_NEAR(again.width(), 1234, 40);
  EXPECT_NEAR(again.height(), 777, 40);
}

TEST_F(GuiWindow, BadFieldFileIsNamedAndTheWindowKeepsItsField) {
  MainWindowOptions o = options();
  o.field = small_field(dir(), 2, 5);
  MainWindow window(o);
  std::ofstream(dir() / "broken.json") << R"({"name": "x", "home": [0, 0], "geofence": [[0, 0], [1, 0]], "rows": [)";
  const QString problem = window.open_field(dir() / "broken.json");
  EXPECT_TRUE(problem.contains("broken.json")) << problem.toStdString();
  EXPECT_EQ(field::panel_count(*window.field()), 10u);
}

std::string read(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Run by RealWindowUnderXvfb in a child process whose QApplication is on xcb.
TEST_F(GuiWindow, XcbChild) {
  const char* out = std::getenv("SUNFLEET_GUI_XCB_SHOT");
  if (out == nullptr) GTEST_SKIP() << "run by RealWindowUnderXvfb only";
  ASSERT_EQ(QGuiApplication::platformName(), "xcb");
  MainWindowOptions o = options();
  o.field = small_field(dir(), 6, 12);
  MainWindow window(o);
  window.resize(1280, 800);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window, 5000));
  window.mission().preview();
  QTest::qWait(300);
  // From the X server's framebuffer: what a person would see.
  const QImage shot = window.screen()->grabWindow(window.winId()).toImage();
  ASSERT_FALSE(shot.isNull());
  ASSERT_TRUE(shot.save(out));
}

TEST_F(GuiWindow, RealWindowUnderXvfb) {
  // Xvfb picks a free display itself and writes its number to stdout (our log file).
  const auto xvfb_log = dir() / "xvfb.log";
  process::Child xvfb("/usr/bin/Xvfb", {.args = {"-displayfd", "1", "-screen", "0", "1600x1000x24", "-nolisten", "tcp"},
                                        .env = {},
                                        .log_file = xvfb_log});
  std::string display;
  ASSERT_TRUE(wait_for(
      [&] {
        std::smatch m;
        const std::string text = read(xvfb_log);
        const std::regex number("^(\\d+)\\n");
        if (std::regex_search(text, m, number)) display = std::string(":").append(m[1].str());
        return !display.empty();
      },
      10s))
      << "Xvfb gave no display: " << read(xvfb_log);

  const auto shot = std::filesystem::path(SUNFLEET_ARTIFACT_DIR) / "gui" / "xvfb_window.png";
  std::filesystem::remove(shot);
  process::Child child("/proc/self/exe",
                       {.args = {"--gtest_filter=GuiWindow.XcbChild"},
                        .env = {{"DISPLAY", display}, {"QT_QPA_PLATFORM", "xcb"}, {"SUNFLEET_GUI_XCB_SHOT", shot.string()}},
                        .log_file = dir() / "xcb_child.log"});
  const auto status = child.wait_for(60s);
  ASSERT_TRUE(status) << "the xcb run did not finish: " << read(dir() / "xcb_child.log");
  ASSERT_TRUE(status->success()) << status->describe() << "\n" << read(dir() / "xcb_child.log");
  EXPECT_NE(read(dir() / "xcb_child.log").find("[  PASSED  ] 1 test"), std::string::npos) << read(dir() / "xcb_child.log");

  QImage image(QString::fromStdString(shot.string()));
  ASSERT_FALSE(image.isNull()) << shot;
  EXPECT_GE(image.width(), 1280);
  EXPECT_GE(image.height(), 800);
  // A real window: many colours (map, panels, docks), not one flat fill.
  std::set<QRgb> colours;
  for (int y = 0; y < image.height(); y += 7) {
    for (int x = 0; x < image.width(); x += 7) colours.insert(image.pixel(x, y));
  }
  EXPECT_GT(colours.size(), 50u);
}

}  // namespace
}  // namespace sunfleet::gui::test
