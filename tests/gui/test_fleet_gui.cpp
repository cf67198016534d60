// The GUI on real vehicle processes: sunfleet-vehicle ×2 spawned from the GUI through the station's
// launcher on a random domain; the fleet table, the map and the plots follow their telemetry, the
// commands of the fleet table fly them, and a mission dispatched from the mission panel (the
// station's mission runner and inspection) covers panels, finds anomalies and feeds the camera
// dock live.
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QTableView>
#include <QTest>

#include <sunfleet/field/generate.hpp>
#include <sunfleet/gui/camera_view.hpp>
#include <sunfleet/gui/fleet_poller.hpp>
#include <sunfleet/gui/fleet_table.hpp>
#include <sunfleet/gui/map_widget.hpp>
#include <sunfleet/gui/mission_panel.hpp>
#include <sunfleet/gui/plots.hpp>
#include <sunfleet/gui/report_source.hpp>
#include <sunfleet/gui/vehicles_panel.hpp>
#include <sunfleet/planner/fleet.hpp>

#include <sunfleet/gui/style.hpp>
#include "gui_fixture.hpp"

namespace sunfleet::gui::test {
namespace {

using namespace std::chrono_literals;

class GuiFleet : public GuiTest {};

QString cell(const FleetTableModel& model, int row, int column) {
  return model.data(model.index(row, column), Qt::DisplayRole).toString();
}

/// Whether two colours are within `tolerance` per channel.
bool near(const QColor& a, const QColor& b, int tolerance = 40) {
  return std::abs(a.red() - b.red()) <= tolerance && std::abs(a.green() - b.green()) <= tolerance &&
         std::abs(a.blue() - b.blue()) <= tolerance;
}

TEST_F(GuiFleet, TableAndMapFollowTwoVehicleProcesses) {
  MainWindowOptions o = options();
  o.field = small_field(dir(), 3, 8);
  MainWindow window(o);
  window.show();
  window.vehicles().speed_box()->setValue(4.0);
  ASSERT_EQ(window.vehicles().spawn(2), QString());

  const FleetTableModel& model = *window.fleet_table().model();
  ASSERT_TRUE(wait_for([&] { return model.rowCount() == 2; }, 20s))
      << "vehicles in the table: " << model.rowCount() << "; logs in " << (dir() / "vehicles").string();
  EXPECT_EQ(cell(model, 0, FleetTableModel::id), "uav1");
  EXPECT_EQ(cell(model, 1, FleetTableModel::id), "uav2");
  for (int row = 0; row < 2; ++row) {
    EXPECT_EQ(cell(model, row, FleetTableModel::state), "idle");
    EXPECT_TRUE(cell(model, row, FleetTableModel::link).startsWith("online")) << cell(model, row, FleetTableModel::link).toStdString();
    EXPECT_EQ(cell(model, row, FleetTableModel::battery), "100.0 %");
  }
  // The homes the station's launcher gave them: the planner's row of homes by the field's home.
  const auto homes = planner::spread_homes(*window.field(), 2);
  for (int row = 0; row < 2; ++row) {
    const Eigen::Vector2d& h = homes[static_cast<std::size_t>(row)];
    EXPECT_EQ(cell(model, row, FleetTableModel::position), QString("%1, %2, 0.0").arg(h.x(), 0, 'f', 1).arg(h.y(), 0, 'f', 1));
  }

  // The map draws each drone, in its colour, where its telemetry puts it.
  QTest::qWait(200);
  const QImage idle = screenshot(window, "fleet_two_vehicles_idle");
  const QImage map = window.map().grab().toImage();
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& v = window.poller().history().vehicles()[k];
    const QPoint at = window.map().to_screen(v.telemetry.position_m.head<2>()).toPoint() + QPoint(1, 0);
    EXPECT_TRUE(near(map.pixelColor(at), style::vehicle(k)))
        << v.telemetry.vehicle_id << " at " << at.x() << "," << at.y() << " is drawn " << map.pixelColor(at).name().toStdString();
  }
  EXPECT_GT(window.map().frames(), 5) << "the map does not repaint as telemetry comes";

  // Take off from the table: select uav2, press its Take off.
  window.fleet_table().select("uav2");
  QTest::mouseClick(window.fleet_table().button(station::CommandKind::takeoff, false), Qt::LeftButton);
  ASSERT_TRUE(wait_for([&] { return cell(model, 1, FleetTableModel::state) == "holding"; }, 20s))
      << "uav2 is " << cell(model, 1, FleetTableModel::state).toStdString();
  EXPECT_EQ(cell(model, 0, FleetTableModel::state), "idle") << "the command went to uav1 too";
  const auto* uav2 = window.poller().history().find("uav2");
  ASSERT_NE(uav2, nullptr);
  EXPECT_GT(uav2->telemetry.position_m.z(), 1.0);
  EXPECT_LT(uav2->telemetry.battery_percent, 100.0);

  // The plots follow the selected drone; the log dock shows its process's log.
  window.raise_dock("Plots");
  ASSERT_TRUE(wait_for([&] { return window.plots().track_points() > 10; }, 5s)) << window.plots().track_points();
  EXPECT_GT(window.plots().error_points(), 10);
  EXPECT_GT(window.plots().reference_points(), 10) << "position vs reference is not plotted";
  EXPECT_GT(window.plots().control_points(), 10) << "the controls are not plotted";
  ASSERT_TRUE(wait_for([&] { return window.vehicles().log_text().contains("idle -> taking off"); }, 5s))
      << window.vehicles().log_text().toStdString();
  screenshot(window, "fleet_uav2_holding_plots");

  // Land all from the "all" row.
  QTest::mouseClick(window.fleet_table().button(station::CommandKind::land, true), Qt::LeftButton);
  EXPECT_TRUE(wait_for([&] { return cell(model, 1, FleetTableModel::state) == "landed"; }, 20s))
      << "uav2 is " << cell(model, 1, FleetTableModel::state).toStdString();

  // Stopped processes leave the table as lost, on the map in the lost colour.
  window.vehicles().stop_all();
  EXPECT_TRUE(wait_for([&] { return cell(model, 0, FleetTableModel::link).startsWith("lost"); }, 5s))
      << cell(model, 0, FleetTableModel::link).toStdString();
  EXPECT_FALSE(idle.isNull());
}

TEST_F(GuiFleet, MissionFromThePanelIsInspectedLiveWithCoverageFindingsAndTheCameraFeed) {
  // 6 rows of 6 panels with 6 anomalies the cameras render.
  field::write_generated(dir() / "field", field::generate(6, 6, 6, 5));
  MainWindowOptions o = options();
  o.field = dir() / "field" / "field.json";
  o.truth = dir() / "field" / "truth.json";
  o.store = dir() / "station.db";
  MainWindow window(o);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window, 5000));
  QTest::qWait(200);
  // The view and the docks as the window opened: the mission must not change them.
  const ViewLayout opened(window);
  expect_right_docks_whole(window, "when the window opened");
  EXPECT_EQ(window.vehicles().truth_box()->text().toStdString(), o.truth.string());
  window.vehicles().speed_box()->setValue(8.0);
  ASSERT_EQ(window.vehicles().spawn(2), QString());
  ASSERT_TRUE(wait_for([&] { return window.fleet_table().model()->rowCount() == 2; }, 20s));

  MissionPanel& mission = window.mission();
  mission.drones_box()->setValue(2);
  QTest::mouseClick(mission.preview_button(), Qt::LeftButton);
  ASSERT_TRUE(mission.previewed()) << mission.estimate_text().toStdString();
  EXPECT_EQ(mission.previewed()->drones.size(), 2u);
  EXPECT_TRUE(mission.estimate_text().contains("captures")) << mission.estimate_text().toStdString();
  EXPECT_TRUE(mission.estimate_text().contains("uav2")) << "planned for the drones online";
  QTest::qWait(100);
  screenshot(window, "mission_preview");

  const auto wall = std::chrono::steady_clock::now();
  QTest::mouseClick(mission.dispatch_button(), Qt::LeftButton);
  ASSERT_NE(mission.run(), nullptr) << mission.log_text().toStdString();
  window.fleet_table().select("uav1");
  window.raise_dock("Camera");

  // Both fly the plans the runner gave them, and the map draws them.
  const auto flying = [&](const std::string& id) {
    const auto* v = window.poller().history().find(id);
    const auto& plans = mission.snapshot().plans;
    return v != nullptr && v->telemetry.state == station::FlightState::flying_plan && plans.contains(id) &&
           v->telemetry.plan_id == plans.at(id).plan_id;
  };
  ASSERT_TRUE(wait_for([&] { return flying("uav1") && flying("uav2"); }, 30s)) << mission.log_text().toStdString();

  // Coverage rises, findings come from the live inspection, the camera dock shows boxes.
  const ReportSource& reports = window.reports();
  ASSERT_TRUE(wait_for([&] { return mission.progress_permille() > 0 && !reports.panels_seen().empty(); }, 40s))
      << mission.log_text().toStdString();
  const int early = mission.progress_permille();
  // The dock shows the selected drone's newest frame; which drone's line holds the anomalies is
  // the planner's choice, so both drones are looked at in turn.
  int look = 0;
  ASSERT_TRUE(wait_for(
      [&] {
        window.camera().set_vehicle(++look % 2 == 1 ? "uav1" : "uav2");
        window.camera().refresh();
        return window.camera().boxes() > 0;
      },
      60s))
      << "no frame with detections shown";
  EXPECT_FALSE(window.camera().image().isNull());
  screenshot(window.camera(), "mission_camera_feed");
  ASSERT_TRUE(wait_for([&] { return !reports.reports().empty(); }, 60s)) << mission.log_text().toStdString();
  EXPECT_EQ(reports.mission_id(), mission.run()->setup().mission_id);
  ASSERT_TRUE(wait_for([&] { return mission.progress_permille() > early; }, 30s));
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count();
  RecordProperty("first_finding_wall_s", std::to_string(wall_s));
  std::cout << "coverage " << mission.progress_permille() / 10.0 << " %, " << reports.reports().size()
            << " findings, camera frame " << window.camera().frame_seq() << " with " << window.camera().boxes()
            << " boxes after " << wall_s << " s wall\n";
  // The marker of a finding is drawn where the report lies.
  const auto& first = reports.reports().front();
  QTest::qWait(200);
  const QPointF at = window.map().to_screen(first.position.head<2>());
  EXPECT_EQ(window.map().report_at(at), first.id);
  screenshot(window, "mission_inspected_live");
  // Telemetry, plans, progress and findings came: the map and the docks stayed as they were.
  window.raise_dock("Mission");
  QTest::qWait(200);
  const ViewLayout mid_mission(window);
  EXPECT_DOUBLE_EQ(mid_mission.pixels_per_metre, opened.pixels_per_metre) << "the map zoomed by itself";
  EXPECT_LT((mid_mission.centre - opened.centre).norm(), 1e-9) << "the map moved by itself";
  EXPECT_EQ(mid_mission.mission_dock_width, opened.mission_dock_width) << "the dock changed its width";
  expect_right_docks_whole(window, "mid-mission");

  // Abort through the runner: every drone is sent home.
  window.raise_dock("Mission");
  mission.control(MissionRun::Control::abort);
  ASSERT_TRUE(wait_for([&] { return mission.snapshot().phase == mission::MissionPhase::aborted; }, 5s));
  const auto going_home = [&](const std::string& id) {
    const auto* v = window.poller().history().find(id);
    return v != nullptr && v->telemetry.state != station::FlightState::flying_plan;
  };
  EXPECT_TRUE(wait_for([&] { return going_home("uav1") && going_home("uav2"); }, 10s));
  EXPECT_FALSE(mission.busy());
}

}  // namespace
}  // namespace sunfleet::gui::test
