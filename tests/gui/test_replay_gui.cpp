// The GUI's replay of a real recording: two sunfleet-vehicle processes fly a mission dispatched
// from the mission panel, which records it by default beside the station database; the window
// then opens that recording (read from the file, not through DDS), seeks to its middle, to its
// end and back to its start, and at every moment the map shows each drone where the recording
// says it was (read here straight from the file with recording::Reader), the coverage grows, the
// findings appear, and a finding clicked moves the timeline to its first sighting with that
// frame and its boxes in the camera dock.
#include <fstream>

#include <QCheckBox>
#include <QPushButton>
#include <QSlider>
#include <QSpinBox>
#include <QTest>

#include <sunfleet/dds/topics.hpp>
#include <sunfleet/field/generate.hpp>
#include <sunfleet/gui/camera_view.hpp>
#include <sunfleet/gui/fleet_poller.hpp>
#include <sunfleet/gui/fleet_table.hpp>
#include <sunfleet/gui/map_widget.hpp>
#include <sunfleet/gui/mission_panel.hpp>
#include <sunfleet/gui/recording_timeline.hpp>
#include <sunfleet/gui/replay_bar.hpp>
#include <sunfleet/gui/report_source.hpp>
#include <sunfleet/gui/vehicles_panel.hpp>
#include <sunfleet/recording/reader.hpp>
#include <sunfleet/dds/cdr.hpp>

#include "gui_fixture.hpp"

namespace sunfleet::gui::test {
namespace {

using namespace std::chrono_literals;

class GuiReplay : public GuiTest {};

/// Where the recording says each vehicle was at `t`: its last telemetry received by then.
std::map<std::string, Eigen::Vector3d> recorded_positions(const recording::Reader& file, Nanoseconds t) {
  std::map<std::string, Eigen::Vector3d> out;
  const std::string topic(dds_io::topic_of(std::type_identity<msg::Telemetry>{}).name);
  for (const recording::Sample& s : file.latest(topic, t)) {
    if (s.kind != recording::SampleKind::data) continue;
    const auto m = dds_io::from_cdr<msg::Telemetry>(s.payload);
    out[s.key] = {m.position_m()[0], m.position_m()[1], m.position_m()[2]};
  }
  return out;
}

/// Every recorded vehicle is drawn at its recorded place: the map's hit test there finds it.
void expect_drones_where_recorded(MainWindow& window, const recording::Reader& file, Nanoseconds t,
                                  const char* moment) {
  const auto positions = recorded_positions(file, t);
  ASSERT_EQ(positions.size(), 2u) << moment;
  for (const auto& [id, p] : positions) {
    const station::VehicleStatus* shown = window.poller().history().find(id);
    ASSERT_NE(shown, nullptr) << id << " is not in the fleet at the " << moment;
    EXPECT_LT((shown->telemetry.position_m - p).norm(), 1e-9) << id << " at the " << moment;
    const QPointF at = window.map().to_screen(p.head<2>());
    EXPECT_TRUE(window.map().rect().contains(at.toPoint())) << id << " off the map at the " << moment;
    EXPECT_EQ(window.map().vehicle_at(at).value_or("none"), id) << "the map at the " << moment;
  }
}

TEST_F(GuiReplay, ARecordedMissionReplaysFromItsFileWithEveryDroneWhereTheRecordingSaysAtEveryMoment) {
  field::write_generated(dir() / "field", field::generate(2, 6, 3, 11));
  MainWindowOptions o = options();
  o.field = dir() / "field" / "field.json";
  o.truth = dir() / "field" / "truth.json";
  o.store = dir() / "station.db";
  MainWindow window(o);
  window.show();
  window.vehicles().speed_box()->setValue(8.0);
  ASSERT_EQ(window.vehicles().spawn(2), QString());
  ASSERT_TRUE(wait_for([&] { return window.fleet_table().model()->rowCount() == 2; }, 20s));

  // A mission from the panel, recorded by default.
  MissionPanel& mission = window.mission();
  EXPECT_TRUE(mission.record_box()->isChecked());
  mission.drones_box()->setValue(2);
  ASSERT_TRUE(mission.preview()) << mission.estimate_text().toStdString();
  ASSERT_TRUE(mission.dispatch()) << mission.log_text().toStdString();
  const std::filesystem::path file = mission.run()->recording();
  ASSERT_FALSE(file.empty());
  EXPECT_EQ(file.parent_path().parent_path(), o.store.parent_path()) << "beside the station database";
  ASSERT_TRUE(wait_for([&] { return !mission.busy(); }, 75s)) << mission.log_text().toStdString();
  mission.update_progress();
  EXPECT_TRUE(mission.log_text().contains(QString::fromStdString(file.string()))) << mission.log_text().toStdString();
  window.vehicles().stop_all();
  ASSERT_TRUE(std::filesystem::exists(file));

  // The replay, from the file.
  ASSERT_TRUE(window.open_recording(file).startsWith("replaying")) << file;
  ASSERT_TRUE(window.replaying());
  EXPECT_FALSE(mission.dispatch_button()->isEnabled()) << "no mission flies from a replay";
  const recording::Reader reader(file);
  const RecordingTimeline& timeline = *window.replay().timeline();
  EXPECT_TRUE(timeline.problems().empty()) << timeline.problems().front();
  ASSERT_GT(timeline.end_ns(), timeline.begin_ns());
  window.fleet_table().select("uav1");

  const Nanoseconds middle = timeline.begin_ns() + (timeline.end_ns() - timeline.begin_ns()) / 2;
  window.replay().seek(middle);
  QTest::qWait(100);
  expect_drones_where_recorded(window, reader, middle, "middle");
  const std::size_t seen_middle = window.reports().panels_seen().size();
  const std::size_t findings_middle = window.reports().reports().size();
  screenshot(window, "replay_middle");

  // The coverage grows: nothing before the first camera frame, some panels at it, all at the end.
  // (This short sweep has seen every panel by the middle of the recording.)
  const std::string camera(dds_io::topic_of(std::type_identity<msg::CameraFrame>{}).name);
  auto frames = reader.cursor({.topics = {camera}, .payload = false});
  const std::optional<recording::Sample> first_frame = frames.next();
  ASSERT_TRUE(first_frame);
  window.replay().seek(first_frame->receive_ns - 1);
  QTest::qWait(50);
  EXPECT_TRUE(window.reports().panels_seen().empty());
  window.replay().seek(first_frame->receive_ns);
  QTest::qWait(50);
  const std::size_t seen_first_frame = window.reports().panels_seen().size();
  EXPECT_GT(seen_first_frame, 0u);
  EXPECT_LT(seen_first_frame, 12u);

  window.replay().seek(timeline.end_ns());
  QTest::qWait(100);
  expect_drones_where_recorded(window, reader, timeline.end_ns(), "end");
  EXPECT_EQ(window.reports().panels_seen().size(), 12u) << "the mission covered every panel";
  EXPECT_GE(window.reports().panels_seen().size(), seen_middle);
  EXPECT_GE(window.reports().reports().size(), findings_middle);
  EXPECT_FALSE(window.reports().reports().empty());
  screenshot(window, "replay_end");

  // Backwards: the start shows the fleet on the ground, nothing covered yet.
  window.replay().seek(timeline.begin_ns());
  QTest::qWait(50);
  EXPECT_TRUE(window.reports().reports().empty());
  EXPECT_TRUE(window.reports().panels_seen().empty());

  // A finding clicked: the timeline goes to its first sighting, the camera dock shows that frame.
  window.replay().seek(timeline.end_ns());
  const report_store::Report first = window.reports().reports().front();
  // The other drone selected first, so that the jump has to select the one that saw it.
  window.fleet_table().select(first.first_vehicle == "uav1" ? "uav2" : "uav1");
  ASSERT_TRUE(window.jump_to_report(first.id));
  const std::optional<Nanoseconds> sighted = timeline.first_sighting(first.id);
  ASSERT_TRUE(sighted);
  EXPECT_EQ(window.replay().time(), *sighted);
  EXPECT_LT(window.replay().time(), timeline.end_ns());
  ASSERT_TRUE(timeline.frame(first.first_vehicle, *sighted)) << "the recording has no frame of " << first.first_vehicle;
  EXPECT_EQ(window.fleet_table().selected(), first.first_vehicle) << "the drone that saw it first is selected";
  window.raise_dock("Camera");
  ASSERT_TRUE(wait_for([&] { return !window.camera().image().isNull(); }, 2s)) << "no recorded frame shown";
  EXPECT_GT(window.camera().boxes(), 0u) << "the frame of a first sighting shows the anomaly";
  screenshot(window, "replay_first_sighting");

  // Playing moves the clock on at the speed chosen, and stops at the end.
  window.replay().set_speed(100.0);
  window.replay().seek(middle);
  window.replay().play();
  ASSERT_TRUE(wait_for([&] { return !window.replay().playing(); }, 20s));
  EXPECT_EQ(window.replay().time(), timeline.end_ns());

  window.close_recording();
  EXPECT_FALSE(window.replaying());
  EXPECT_TRUE(mission.dispatch_button()->isEnabled());
}

TEST_F(GuiReplay, AFileThatIsNotARecordingIsNamedAndTheWindowStaysLive) {
  const std::filesystem::path bogus = dir() / "not-a-recording.sfrec";
  {
    std::ofstream out(bogus);
    out << "this is not SQLite\n";
  }
  MainWindow window(options());
  const QString problem = window.open_recording(bogus);
  EXPECT_TRUE(problem.contains(QString::fromStdString(bogus.string()))) << problem.toStdString();
  EXPECT_FALSE(window.replaying());
}

}  // namespace
}  // namespace sunfleet::gui::test
