// The GUI on real vehicle processes: sunfleet-vehicle ×2 spawned from the GUI's own launcher on a
// random domain; the fleet table, the map and the plots follow their telemetry, a plan previewed
// and dispatched from the mission panel reaches them, and the commands of the fleet table fly them.
#include <QDoubleSpinBox>
#include <QPushButton>
#include <QSpinBox>
#include <QTableView>
#include <QTest>

#include <sunfleet/gui/fleet_poller.hpp>
#include <sunfleet/gui/fleet_table.hpp>
#include <sunfleet/gui/map_widget.hpp>
#include <sunfleet/gui/mission_panel.hpp>
#include <sunfleet/gui/plots.hpp>
#include <sunfleet/gui/vehicles_panel.hpp>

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
  EXPECT_EQ(cell(model, 0, FleetTableModel::id), "sim1");
  EXPECT_EQ(cell(model, 1, FleetTableModel::id), "sim2");
  for (int row = 0; row < 2; ++row) {
    EXPECT_EQ(cell(model, row, FleetTableModel::state), "idle");
    EXPECT_TRUE(cell(model, row, FleetTableModel::link).startsWith("online")) << cell(model, row, FleetTableModel::link).toStdString();
    EXPECT_EQ(cell(model, row, FleetTableModel::battery), "100.0 %");
  }
  // The homes the launcher gave them: the field's home, then 3 m east.
  const Eigen::Vector3d home = window.field()->home;
  EXPECT_EQ(cell(model, 0, FleetTableModel::position), QString("%1, %2, 0.0").arg(home.x(), 0, 'f', 1).arg(home.y(), 0, 'f', 1));
  EXPECT_EQ(cell(model, 1, FleetTableModel::position), QString("%1, %2, 0.0").arg(home.x() + 3.0, 0, 'f', 1).arg(home.y(), 0, 'f', 1));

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

  // Take off from the table: select sim2, press its Take off.
  window.fleet_table().select("sim2");
  QTest::mouseClick(window.fleet_table().button(station::CommandKind::takeoff, false), Qt::LeftButton);
  ASSERT_TRUE(wait_for([&] { return cell(model, 1, FleetTableModel::state) == "holding"; }, 20s))
      << "sim2 is " << cell(model, 1, FleetTableModel::state).toStdString();
  EXPECT_EQ(cell(model, 0, FleetTableModel::state), "idle") << "the command went to sim1 too";
  const auto* sim2 = window.poller().history().find("sim2");
  ASSERT_NE(sim2, nullptr);
  EXPECT_GT(sim2->telemetry.position_m.z(), 1.0);
  EXPECT_LT(sim2->telemetry.battery_percent, 100.0);

  // The plots follow the selected drone; the log dock shows its process's log.
  window.raise_dock("Plots");
  ASSERT_TRUE(wait_for([&] { return window.plots().track_points() > 10; }, 5s)) << window.plots().track_points();
  EXPECT_GT(window.plots().error_points(), 10);
  ASSERT_TRUE(wait_for([&] { return window.vehicles().log_text().contains("idle -> taking off"); }, 5s))
      << window.vehicles().log_text().toStdString();
  screenshot(window, "fleet_sim2_holding_plots");

  // Land all from the "all" row.
  QTest::mouseClick(window.fleet_table().button(station::CommandKind::land, true), Qt::LeftButton);
  EXPECT_TRUE(wait_for([&] { return cell(model, 1, FleetTableModel::state) == "landed"; }, 20s))
      << "sim2 is " << cell(model, 1, FleetTableModel::state).toStdString();

  // Stopped processes leave the table as lost, on the map in the lost colour.
  window.vehicles().stop_all();
  EXPECT_TRUE(wait_for([&] { return cell(model, 0, FleetTableModel::link).startsWith("lost"); }, 5s))
      << cell(model, 0, FleetTableModel::link).toStdString();
  EXPECT_FALSE(idle.isNull());
}

TEST_F(GuiFleet, PlanPreviewedAndDispatchedFromTheMissionPanelReachesTheVehicles) {
  MainWindowOptions o = options();
  o.field = small_field(dir(), 4, 6);
  MainWindow window(o);
  window.show();
  window.vehicles().speed_box()->setValue(8.0);
  ASSERT_EQ(window.vehicles().spawn(2), QString());
  ASSERT_TRUE(wait_for([&] { return window.fleet_table().model()->rowCount() == 2; }, 20s));

  MissionPanel& mission = window.mission();
  mission.drones_box()->setValue(2);
  QTest::mouseClick(mission.preview_button(), Qt::LeftButton);
  ASSERT_EQ(mission.previewed().size(), 2u);
  ASSERT_TRUE(mission.dispatch_button()->isEnabled());
  QTest::qWait(100);
  screenshot(window, "mission_preview");

  QTest::mouseClick(mission.dispatch_button(), Qt::LeftButton);
  ASSERT_TRUE(wait_for([&] { return mission.results().size() == 2; }, 15s)) << mission.results().size();
  for (const auto& r : mission.results()) {
    EXPECT_EQ(r.outcome, station::DispatchOutcome::accepted) << r.vehicle_id << ": " << r.reason;
  }
  ASSERT_EQ(mission.accepted().size(), 2u);

  // Taken off by the panel, both fly their plan: the one the panel made for them.
  const auto flying = [&](const std::string& id) {
    const auto* v = window.poller().history().find(id);
    return v != nullptr && v->telemetry.state == station::FlightState::flying_plan &&
           v->telemetry.plan_id == mission.accepted().at(id).plan_id;
  };
  ASSERT_TRUE(wait_for([&] { return flying("sim1") && flying("sim2"); }, 20s));
  EXPECT_NE(mission.accepted().at("sim1").plan_id, mission.accepted().at("sim2").plan_id);
  ASSERT_TRUE(wait_for([&] { return mission.progress_percent() > 0; }, 20s));
  window.fleet_table().select("sim1");
  QTest::qWait(300);
  screenshot(window, "mission_flying");
}

}  // namespace
}  // namespace sunfleet::gui::test
