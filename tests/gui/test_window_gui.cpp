// The window itself: settings that outlive it (layout and preferences, not the last run's data), and a real X11 window under Xvfb (the xcb
// platform, not only offscreen), grabbed from the X server.
#include <cstdlib>
#include <fstream>
#include <regex>
#include <thread>

#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QGuiApplication>
#include <QScreen>
#include <QTest>
#include <QWindow>

#include <sunfleet/gui/anomaly_panel.hpp>
#include <sunfleet/gui/fleet_poller.hpp>
#include <sunfleet/gui/fleet_table.hpp>
#include <sunfleet/gui/map_widget.hpp>
#include <sunfleet/gui/mission_panel.hpp>
#include <sunfleet/gui/report_source.hpp>
#include <sunfleet/gui/style.hpp>
#include <sunfleet/field/generate.hpp>
#include <sunfleet/planner/sweep.hpp>
#include <sunfleet/process/child.hpp>
#include <sunfleet/test_files.hpp>

#include "gui_fixture.hpp"

namespace sunfleet::gui::test {

using sunfleet::test::read_all;
namespace {

using namespace std::chrono_literals;

class GuiWindow : public GuiTest {};

/// Settings keep the layout and the preferences (the domain); the field and the station database
/// of the last run come back only as File > Open recent, not by themselves. The defaults a window
/// starts with (the shipped field, the data folder's station.db) were never the user's choice and
/// are not recent files.
TEST_F(GuiWindow, LayoutAndDomainPersistTheLastFieldAndDatabaseOnlyAsRecentFiles) {
  const auto field_file = small_field(dir(), 2, 5);
  const auto db = dir() / "station.db";
  {
    MainWindow defaults(options());
    defaults.show();
    ASSERT_TRUE(defaults.field()) << "the shipped field";
    EXPECT_FALSE(defaults.reports().file().empty()) << "the data folder's station.db";
    defaults.close();
    EXPECT_TRUE(defaults.recent(MainWindow::kRecentFields).isEmpty())
        << defaults.recent(MainWindow::kRecentFields).join(", ").toStdString();
    EXPECT_TRUE(defaults.recent(MainWindow::kRecentStores).isEmpty())
        << defaults.recent(MainWindow::kRecentStores).join(", ").toStdString();
  }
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
  // The defaults this run started with did not join them.
  EXPECT_EQ(again.recent(MainWindow::kRecentFields).size(), 1) << again.recent(MainWindow::kRecentFields).join(", ").toStdString();
  EXPECT_EQ(again.recent(MainWindow::kRecentStores).size(), 1) << again.recent(MainWindow::kRecentStores).join(", ").toStdString();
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

/// The altitude box reads the altitude the plan flies: by ground resolution the planner's (shown
/// before any preview), by altitude the operator's, which the plan then flies.
TEST_F(GuiWindow, TheAltitudeShownIsTheOneThePlanFlies) {
  MainWindow window(options());
  window.show();
  ASSERT_TRUE(window.field()) << "the shipped field";
  MissionPanel& mission = window.mission();
  QDoubleSpinBox& altitude = *mission.altitude_box();
  const field::Row& row = window.field()->rows.front();
  const field::Panel panel = field::make_panel(row, 1, 1);
  const double panel_centre_z = panel.point({panel.width / 2.0, panel.length / 2.0}).z();
  // The plan's altitude above the panels: its first line's height over the panels' centres.
  const auto planned = [&] {
    EXPECT_TRUE(mission.preview()) << mission.estimate_text().toStdString();
    const planner::Sweep& sweep = mission.previewed()->sweep;
    EXPECT_NEAR(sweep.lines.front().start.z() - panel_centre_z, sweep.height_m, 1e-9);
    return sweep.height_m;
  };

  ASSERT_EQ(mission.height_mode_box()->currentIndex(), 0) << "by ground resolution";
  EXPECT_FALSE(altitude.isEnabled());
  const double shown = altitude.value();
  const double flown = planned();
  EXPECT_NEAR(shown, flown, 0.005);
  EXPECT_EQ(altitude.text(), QString("%1 m").arg(flown, 0, 'f', 2));
  EXPECT_TRUE(mission.estimate_text().contains(QString("at %1 m above the panels").arg(flown, 0, 'f', 2)))
      << mission.estimate_text().toStdString();

  // A finer resolution flies lower, and the box follows before any preview.
  mission.resolution_box()->setValue(2.0);
  EXPECT_LT(altitude.value(), shown - 1.0);
  EXPECT_NEAR(altitude.value(), planned(), 0.005);

  // A resolution the field's altitude limits cannot fly: no altitude, and the planner's reason,
  // the one the preview gives.
  mission.resolution_box()->setValue(mission.resolution_box()->maximum());
  EXPECT_EQ(altitude.text(), "—");
  EXPECT_FALSE(mission.preview());
  const QString prefix = "No plan for these settings: ";
  ASSERT_TRUE(altitude.toolTip().startsWith(prefix)) << altitude.toolTip().toStdString();
  EXPECT_TRUE(mission.estimate_text().contains(altitude.toolTip().mid(prefix.size()).toHtmlEscaped()))
      << altitude.toolTip().toStdString() << " | " << mission.estimate_text().toStdString();
  mission.resolution_box()->setValue(3.0);

  // By altitude: the box starts at the plan's and is the operator's; the plan flies it.
  mission.height_mode_box()->setCurrentIndex(1);
  EXPECT_TRUE(altitude.isEnabled());
  EXPECT_NEAR(altitude.value(), flown, 0.005) << "switching the mode changed the altitude";
  altitude.setValue(9.5);
  EXPECT_DOUBLE_EQ(planned(), 9.5);
  EXPECT_DOUBLE_EQ(mission.settings().altitude_m, 9.5);
  mission.resolution_box()->setValue(2.5);
  EXPECT_DOUBLE_EQ(altitude.value(), 9.5) << "the operator's altitude was replaced";
}

TEST_F(GuiWindow, PanelsUnderANoFlyZoneThePlanCannotReachAreMarkedOnTheMapAndNamedInTheMissionTab) {
  const field::GeneratedField g = zoned_field();
  field::write_generated(dir() / "zoned", g);
  MainWindowOptions o = options();
  o.field = dir() / "zoned" / "field.json";
  MainWindow window(o);
  window.resize(1400, 900);
  window.show();
  ASSERT_TRUE(window.field());
  MissionPanel& mission = window.mission();
  ASSERT_TRUE(mission.preview()) << mission.estimate_text().toStdString();
  const std::vector<planner::Unreachable>& unreachable = mission.previewed()->sweep.unreachable;
  ASSERT_FALSE(unreachable.empty());
  EXPECT_TRUE(mission.estimate_text().contains(
      QString::fromStdString(planner::unreachable_summary(unreachable)).toHtmlEscaped()))
      << mission.estimate_text().toStdString();
  EXPECT_TRUE(mission.estimate_text().contains(QString::fromStdString(field::to_string(unreachable.front().panel))));

  // Close enough that each panel is drawn on its own: an unreachable panel in the zone's colour,
  // a reachable one far from the zone in the colour of a panel not seen yet.
  MapWidget& map = window.map();
  const auto centre = [&](field::PanelId id) {
    const field::Panel p = field::make_panel(g.field.rows[static_cast<std::size_t>(id.row - 1)], id.row, id.index);
    return Eigen::Vector2d(p.point({p.width / 2.0, p.length / 2.0}).head<2>());
  };
  const Eigen::Vector2d at = centre(unreachable.front().panel);
  map.zoom(20.0 / map.pixels_per_metre(), map.to_screen(at));
  map.pan(QPointF(map.width() / 2.0, map.height() / 2.0) - map.to_screen(at));
  const QImage image = screenshot(map, "unreachable_panels");
  const auto pixels_of = [&](field::PanelId id, const QColor& colour) {
    const QPointF q = map.to_screen(centre(id)) * image.devicePixelRatio();
    int n = 0;
    for (int dx = -4; dx <= 4; ++dx) {
      for (int dy = -4; dy <= 4; ++dy) n += image.pixelColor(static_cast<int>(q.x()) + dx, static_cast<int>(q.y()) + dy) == colour;
    }
    return n;
  };
  EXPECT_GT(pixels_of(unreachable.front().panel, style::kPanelUnreachable), 0);
  EXPECT_EQ(pixels_of(unreachable.front().panel, style::kPanel), 0);
  // Row R01's first panel lies west of the zone, about 8 m from the first unreachable one.
  const field::PanelId far{1, 1};
  ASSERT_TRUE(std::none_of(unreachable.begin(), unreachable.end(), [&](const planner::Unreachable& u) { return u.panel == far; }));
  ASSERT_TRUE(map.rect().contains(map.to_screen(centre(far)).toPoint()));
  EXPECT_GT(pixels_of(far, style::kPanel), 0);
}

/// The map keeps its zoom and centre and the docks their width while plans, telemetry and
/// findings arrive, and the right panel is whole at the default window size; only the user's
/// fit changes the view.
TEST_F(GuiWindow, ZoomAndDockWidthStayAsPlansTelemetryAndFindingsArrive) {
  MainWindow window(options());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window, 5000));
  QTest::qWait(200);
  ASSERT_TRUE(window.field()) << "the shipped field";
  const field::Field f = *window.field();
  screenshot(window, "layout_start");
  const ViewLayout start(window);
  expect_right_docks_whole(window, "at the start");
  // Fitted at the size it is shown with, not before.
  window.map().fit();
  EXPECT_DOUBLE_EQ(window.map().pixels_per_metre(), start.pixels_per_metre);

  // A preview, the plans in force, three drones' telemetry, the selected drone, and findings of
  // every class in a mission with a long name.
  MissionPanel& mission = window.mission();
  mission.drones_box()->setValue(3);
  ASSERT_TRUE(mission.preview()) << mission.estimate_text().toStdString();
  std::map<std::string, station::Plan> plans;
  std::vector<station::VehicleStatus> fleet;
  const std::vector<station::Plan> sorties = sortie_plans(*mission.previewed());
  for (std::size_t k = 0; k < sorties.size(); ++k) {
    station::VehicleStatus v;
    v.telemetry.vehicle_id = "uav" + std::to_string(k + 1);
    v.telemetry.stamp_s = 1.0;
    v.telemetry.state = station::FlightState::flying_plan;
    v.telemetry.position_m = sorties[k].waypoints.front().position_m;
    v.telemetry.plan_id = sorties[k].plan_id;
    v.telemetry.battery_percent = 87.5;
    v.link = station::Link::online;
    plans[v.telemetry.vehicle_id] = sorties[k];
    fleet.push_back(v);
  }
  emit mission.plansChanged(plans);
  window.poller().stop();
  window.poller().show(fleet, {});
  window.fleet_table().select("uav1");
  std::vector<report_store::Report> reports;
  std::vector<report_store::PanelSeen> seen;
  for (const auto c : report_store::kAnomalyClasses) {
    const field::PanelId id{1, 1 + static_cast<int>(reports.size())};
    report_store::Report r;
    r.id = "finding-" + std::to_string(reports.size());
    r.mission_id = "gui-20261225-001931 over the shipped field, afternoon sortie";
    r.anomaly_class = c;
    r.panel = id;
    r.position = field::panel(f, id).point({0.5, 1.0});
    r.confidence = 0.9;
    reports.push_back(r);
    seen.push_back({.panel = id, .times_seen = 2});
  }
  const std::string& mission_id = reports.front().mission_id;
  window.reports().show({.id = mission_id, .name = mission_id, .field_name = {}}, reports, seen);
  window.anomalies().show_report(reports.front().id);
  for (int poll = 0; poll < 10; ++poll) window.poller().show(fleet, {});
  QTest::qWait(300);
  screenshot(window, "layout_after_arrivals");

  const ViewLayout after(window);
  EXPECT_DOUBLE_EQ(after.pixels_per_metre, start.pixels_per_metre) << "the map zoomed by itself";
  EXPECT_LT((after.centre - start.centre).norm(), 1e-9) << "the map moved by itself";
  EXPECT_EQ(after.mission_dock_width, start.mission_dock_width) << "the dock changed its width";
  expect_right_docks_whole(window, "after the arrivals");
  for (const char* title : {"Anomalies", "Plots", "Camera"}) {
    window.raise_dock(title);
    QTest::qWait(50);
    EXPECT_EQ(window.findChild<QDockWidget*>("Mission")->width(), start.mission_dock_width) << "showing " << title;
  }

  // A smaller window keeps the map's zoom; the user's fit changes it.
  window.resize(1300, 850);
  QTest::qWait(200);
  EXPECT_DOUBLE_EQ(window.map().pixels_per_metre(), start.pixels_per_metre) << "a resize zoomed the map";
  window.map().fit();
  EXPECT_NE(window.map().pixels_per_metre(), start.pixels_per_metre);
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
        const std::string text = read_all(xvfb_log);
        const std::regex number("^(\\d+)\\n");
        if (std::regex_search(text, m, number)) display = std::string(":").append(m[1].str());
        return !display.empty();
      },
      10s))
      << "Xvfb gave no display: " << read_all(xvfb_log);

  const auto shot = std::filesystem::path(SUNFLEET_ARTIFACT_DIR) / "gui" / "xvfb_window.png";
  std::filesystem::remove(shot);
  process::Child child("/proc/self/exe",
                       {.args = {"--gtest_filter=GuiWindow.XcbChild"},
                        .env = {{"DISPLAY", display}, {"QT_QPA_PLATFORM", "xcb"}, {"SUNFLEET_GUI_XCB_SHOT", shot.string()}},
                        .log_file = dir() / "xcb_child.log"});
  const auto status = child.wait_for(60s);
  const std::string log = read_all(dir() / "xcb_child.log");
  ASSERT_TRUE(status) << "the xcb run did not finish: " << log;
  ASSERT_TRUE(status->success()) << status->describe() << "\n" << log;
  EXPECT_NE(log.find("[  PASSED  ] 1 test"), std::string::npos) << log;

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
