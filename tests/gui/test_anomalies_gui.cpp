// Findings from a real station database (SQLite, WAL) the test writes while the GUI reads it:
// markers on the map, the details of a clicked marker, the list's filters and sorting, the
// exports, and a report added while the GUI runs.

#include <QBuffer>
#include <QComboBox>
#include <QPainter>
#include <QSpinBox>
#include <QTableView>
#include <QTest>

#include <nlohmann/json.hpp>

#include <sunfleet/field/io.hpp>
#include <sunfleet/gui/anomaly_panel.hpp>
#include <sunfleet/gui/map_widget.hpp>
#include <sunfleet/gui/report_source.hpp>
#include <sunfleet/report_store/report_store.hpp>
#include <sunfleet/test_files.hpp>

#include "gui_fixture.hpp"

namespace sunfleet::gui::test {

using sunfleet::test::read_all;
namespace {

using namespace std::chrono_literals;
namespace rs = report_store;
using field::AnomalyClass;

class GuiAnomalies : public GuiTest {};

/// A real JPEG of a w × h thumbnail: a panel's blue with a coloured blob.
rs::Thumbnail thumbnail(const QColor& blob, double confidence) {
  QImage image(64, 48, QImage::Format_RGB32);
  image.fill(QColor(30, 50, 110));
  QPainter p(&image);
  p.setBrush(blob);
  p.setPen(Qt::NoPen);
  p.drawEllipse(QPointF(32, 24), 10, 8);
  p.end();
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  EXPECT_TRUE(image.save(&buffer, "JPEG", 90));
  return {.jpeg = std::vector<std::uint8_t>(bytes.begin(), bytes.end()), .width_px = 64, .height_px = 48, .confidence = confidence};
}

rs::Report report(const field::Field& f, const std::string& id, AnomalyClass c, field::PanelId panel, double confidence) {
  const Eigen::Vector2d uv(0.5, 1.0);
  return {.id = id,
          .mission_id = "m1",
          .anomaly_class = c,
          .panel = panel,
          .position = field::panel(f, panel).point(uv),
          .panel_uv = uv,
          .confidence = confidence,
          .observations = 3,
          .first_seen_s = 10.0,
          .last_seen_s = 12.0,
          .first_vehicle = "uav1",
          .thumbnail = thumbnail(QColor(255, 80, 40), confidence)};
}

TEST_F(GuiAnomalies, MarkersListDetailsAndExportsFollowTheStationDatabase) {
  const auto field_file = small_field(dir(), 3, 8);
  const field::Field f = field::load_field(field_file);
  const auto db = dir() / "station.db";
  rs::ReportStore store(db);
  store.record_mission({.id = "m1", .name = "morning", .field_name = f.name,
                        .started = std::chrono::time_point_cast<std::chrono::milliseconds>(std::chrono::system_clock::now()),
                        .ended = std::nullopt, .state = rs::MissionState::running});
  rs::Report hot = report(f, "r1", AnomalyClass::hot_spot, {1, 2}, 0.95);
  {
    // The thermal channel's crop: warm glass with a hotter cell, as the station keeps it.
    QImage grey(64, 48, QImage::Format_Grayscale8);
    grey.fill(90);
    QPainter p(&grey);
    p.fillRect(QRect(26, 18, 12, 12), QColor(220, 220, 220));
    p.end();
    QByteArray png;
    QBuffer buffer(&png);
    buffer.open(QIODevice::WriteOnly);
    ASSERT_TRUE(grey.save(&buffer, "PNG"));
    hot.delta_t_c = 24.5;
    hot.thumbnail->thermal = rs::ThermalCrop{.png = std::vector<std::uint8_t>(png.begin(), png.end()), .min_c = 0.0, .max_c = 100.0};
  }
  store.upsert_report(hot);
  store.upsert_report(report(f, "r2", AnomalyClass::crack, {2, 5}, 0.80));
  store.upsert_report(report(f, "r3", AnomalyClass::soiling, {2, 7}, 0.60));
  store.upsert_report(report(f, "r4", AnomalyClass::bird, {3, 1}, 0.90));
  const std::vector<rs::PanelSighting> seen{{.panel = {1, 1}, .stamp_s = 9.0, .gsd_m_per_px = 0.02},
                                            {.panel = {1, 2}, .stamp_s = 9.0, .gsd_m_per_px = 0.02}};
  store.mark_panels_seen("m1", seen);

  MainWindowOptions o = options();
  o.field = field_file;
  o.store = db;
  MainWindow window(o);
  window.show();
  ASSERT_TRUE(wait_for([&] { return window.reports().reports().size() == 4; }, 5s)) << window.reports().problem().toStdString();
  EXPECT_EQ(window.reports().mission_id(), "m1");
  EXPECT_EQ(window.reports().panels_seen().size(), 2u);

  // Each marker is on the map where its report is: clicking it shows the report.
  MapWidget& map = window.map();
  QTest::qWait(50);
  for (const auto& r : window.reports().reports()) {
    const QPoint at = map.to_screen(r.position.head<2>()).toPoint();
    ASSERT_EQ(map.report_at(at), r.id) << "no marker of " << r.id << " at " << at.x() << "," << at.y();
  }
  const auto& r2 = *window.reports().find("r2");
  QTest::mouseClick(&map, Qt::LeftButton, {}, map.to_screen(r2.position.head<2>()).toPoint());
  AnomalyPanel& panel = window.anomalies();
  EXPECT_EQ(panel.shown_report(), "r2");
  EXPECT_TRUE(panel.details_text().contains("crack")) << panel.details_text().toStdString();
  EXPECT_TRUE(panel.details_text().contains("R02-P05")) << panel.details_text().toStdString();
  EXPECT_TRUE(panel.details_text().contains("confidence 0.80")) << panel.details_text().toStdString();
  EXPECT_TRUE(panel.thumbnail_shown());
  EXPECT_FALSE(panel.thermal_shown()) << "r2 has no thermal crop";
  QTest::qWait(50);
  screenshot(window, "anomalies_marker_clicked");
  // A hot spot shows its thermal crop beside the visible one.
  panel.show_report("r1");
  EXPECT_TRUE(panel.thumbnail_shown());
  EXPECT_TRUE(panel.thermal_shown());
  EXPECT_TRUE(panel.details_text().contains("major, ΔT 24.5 °C")) << panel.details_text().toStdString();
  QTest::qWait(50);
  screenshot(window, "anomalies_hot_spot_thermal");

  // Sorted by confidence, highest first; filtered by class and by row.
  ReportFilter& filter = *panel.filter();
  ASSERT_EQ(filter.rowCount(), 4);
  panel.view()->sortByColumn(ReportTableModel::confidence, Qt::DescendingOrder);
  std::vector<std::string> order;
  for (const auto& r : filter.visible()) order.push_back(r.id);
  EXPECT_EQ(order, (std::vector<std::string>{"r1", "r4", "r2", "r3"}));
  panel.row_box()->setValue(2);
  EXPECT_EQ(filter.rowCount(), 2);
  panel.class_box()->setCurrentIndex(panel.class_box()->findData(static_cast<int>(AnomalyClass::soiling)));
  ASSERT_EQ(filter.rowCount(), 1);
  EXPECT_EQ(filter.visible().front().id, "r3");

  // Exports: what the list shows, and the mission's page.
  EXPECT_EQ(panel.export_to(ExportKind::csv, dir() / "findings.csv"), QString());
  const std::string csv = read_all(dir() / "findings.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2) << csv;
  EXPECT_NE(csv.find("r3"), std::string::npos);
  panel.class_box()->setCurrentIndex(0);
  panel.row_box()->setValue(0);
  EXPECT_EQ(panel.export_to(ExportKind::geojson, dir() / "findings.geojson"), QString());
  EXPECT_EQ(nlohmann::json::parse(read_all(dir() / "findings.geojson"))["features"].size(), 4u);
  EXPECT_EQ(panel.export_to(ExportKind::summary, dir() / "summary.html"), QString());
  EXPECT_NE(read_all(dir() / "summary.html").find("R02-P05"), std::string::npos);

  // A finding stored while the GUI runs appears within the refresh period.
  store.upsert_report(report(f, "r5", AnomalyClass::hot_spot, {3, 8}, 0.99));
  ASSERT_TRUE(wait_for([&] { return window.reports().reports().size() == 5; }, 5s));
  const QPoint r5 = map.to_screen(window.reports().find("r5")->position.head<2>()).toPoint();
  EXPECT_EQ(map.report_at(r5), "r5");
  EXPECT_EQ(filter.rowCount(), 5);
  screenshot(window, "anomalies_refreshed");
}

/// A station database that holds only another field's mission shows none of its findings over
/// the field on the map, until the operator chooses that mission.
TEST_F(GuiAnomalies, AnotherFieldsMissionIsShownOnlyWhenChosen) {
  const field::Field flown = field::load_field(small_field(dir() / "flown", 3, 8));
  const auto shown_file = small_field(dir() / "shown", 2, 5);
  ASSERT_NE(flown.name, field::load_field(shown_file).name);
  const auto db = dir() / "station.db";
  {
    rs::ReportStore store(db);
    store.record_mission({.id = "m1", .name = "morning", .field_name = flown.name,
                          .started = std::chrono::time_point_cast<std::chrono::milliseconds>(std::chrono::system_clock::now()),
                          .ended = std::nullopt, .state = rs::MissionState::completed});
    store.upsert_report(report(flown, "r1", AnomalyClass::hot_spot, {1, 2}, 0.95));
  }
  MainWindowOptions o = options();
  o.field = shown_file;
  o.store = db;
  MainWindow window(o);
  window.show();
  ASSERT_TRUE(wait_for([&] { return window.reports().missions().size() == 1; }, 5s)) << window.reports().problem().toStdString();
  EXPECT_EQ(window.reports().mission_id(), "");
  EXPECT_TRUE(window.reports().reports().empty()) << "another field's findings over this map";
  window.reports().set_mission("m1");
  EXPECT_EQ(window.reports().mission_id(), "m1");
  EXPECT_EQ(window.reports().reports().size(), 1u);
}

/// A mission read from the database alone (flown in an earlier run): its plan, and so its
/// unreachable panels, are not known here, and the export says so rather than pass for a mission
/// that reached every panel.
TEST_F(GuiAnomalies, TheSummaryOfAMissionWhosePlanIsNotKnownHereSaysItMarksNoPanelUnreachable) {
  field::write_generated(dir() / "zoned", zoned_field());
  MainWindowOptions o = options();
  o.field = dir() / "zoned" / "field.json";
  o.store = dir() / "station.db";
  const field::Field f = field::load_field(o.field);
  {
    rs::ReportStore store(o.store);
    store.record_mission({.id = "m1", .name = "earlier", .field_name = f.name,
                          .started = std::chrono::time_point_cast<std::chrono::milliseconds>(std::chrono::system_clock::now()),
                          .ended = std::nullopt, .state = rs::MissionState::completed});
  }
  MainWindow window(o);
  ASSERT_TRUE(wait_for([&] { return window.reports().mission_id() == "m1"; }, 5s)) << window.reports().problem().toStdString();
  AnomalyPanel& panel = window.anomalies();
  EXPECT_TRUE(panel.unreachable_unknown().contains("mission m1")) << panel.unreachable_unknown().toStdString();
  ASSERT_EQ(panel.export_to(ExportKind::summary, dir() / "unknown.html"), QString());
  EXPECT_EQ(read_all(dir() / "unknown.html").find(": unreachable, "), std::string::npos);

  panel.set_unreachable("m1", {{.panel = {2, 10}, .reason = "under no-fly zone 1"}});
  EXPECT_EQ(panel.unreachable_unknown(), QString());
  ASSERT_EQ(panel.export_to(ExportKind::summary, dir() / "known.html"), QString());
  EXPECT_NE(read_all(dir() / "known.html").find("R02-P10: unreachable, under no-fly zone 1</title>"), std::string::npos);
}

TEST_F(GuiAnomalies, AMissingDatabaseIsNamedAndOpenedOnceItExists) {
  MainWindowOptions o = options();
  o.field = small_field(dir(), 2, 4);
  o.store = dir() / "later.db";
  MainWindow window(o);
  EXPECT_TRUE(window.reports().problem().contains("later.db")) << window.reports().problem().toStdString();
  const field::Field f = field::load_field(o.field);
  {
    rs::ReportStore store(o.store);
    store.record_mission({.id = "m1", .name = "", .field_name = f.name, .started = std::nullopt, .ended = std::nullopt,
                          .state = rs::MissionState::planned});
    store.upsert_report(report(f, "r1", AnomalyClass::bird, {1, 1}, 0.7));
  }
  ASSERT_TRUE(wait_for([&] { return window.reports().reports().size() == 1; }, 5s)) << window.reports().problem().toStdString();
  EXPECT_EQ(window.reports().problem(), QString());
}

}  // namespace
}  // namespace sunfleet::gui::test
