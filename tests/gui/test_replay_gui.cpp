// The GUI's replay of a real recording: two sunfleet-vehicle processes fly a mission dispatched
// from the mission panel, which records it by default beside the station database; the window
// then opens that recording (read from the file, not through DDS), seeks to its middle, to its
// end and back to its start, and at every moment the map shows each drone where the recording
// says it was (read here straight from the file with recording::Reader), the coverage grows, the
// findings appear, and a finding clicked moves the timeline to its first sighting with that
// frame and its boxes in the camera dock. Then what a replay must say of its file (reports of
// before ΔT), and the unreachable panels a summary exported live or from a replay marks.
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include <QCheckBox>
#include <QLabel>
#include <QPushButton>
#include <QSlider>
#include <QSpinBox>
#include <QTest>

#include <sunfleet/dds/topics.hpp>
#include <sunfleet/field/generate.hpp>
#include <sunfleet/field/io.hpp>
#include <sunfleet/gui/anomaly_panel.hpp>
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
#include <sunfleet/report_store/export.hpp>
#include <sunfleet/dds/cdr.hpp>
#include <sunfleet/old_recording.hpp>
#include <sunfleet/planner/sweep.hpp>
#include <sunfleet/test_files.hpp>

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

/// The panels a summary page marks unreachable, with the reason it gives: panel id to reason.
std::map<std::string, std::string> marked_unreachable(const std::string& html) {
  static const std::regex title("<title>([^<:]+): unreachable, ([^<]*)</title>");
  std::map<std::string, std::string> out;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), title); it != std::sregex_iterator(); ++it) {
    out[(*it)[1].str()] = (*it)[2].str();
  }
  return out;
}

/// A recording made before reports carried a hot spot's ΔT: the replay bar says so for as long as
/// it is open, its hot spot's ΔT shows as not measured (not 0 °C), and a recording of today's
/// layout of the same reports shows neither.
TEST_F(GuiReplay, ARecordingFromBeforeDeltaTSaysSoAndShowsItsHotSpotsDeltaTNotMeasured) {
  const field::Field f = field::generate(1, 6, 0, 1).field;
  const auto report = [](const std::string& id, msg::AnomalyClass c, const std::string& panel, double delta_t_c) {
    msg::AnomalyReport r;
    r.report_id(id);
    r.anomaly_class(c);
    r.panel_id(panel);
    r.position_m({1.0, 2.0, 0.5});
    r.confidence(0.9);
    r.observations(3);
    r.vehicle_id("uav1");
    r.stamp_s(10.0);
    r.delta_t_c(delta_t_c);
    return r;
  };
  const std::filesystem::path today = dir() / "today.sfrec", old = dir() / "old.sfrec";
  ASSERT_NO_FATAL_FAILURE(sunfleet::test::record_reports(
      today, {report("hot", msg::ANOMALY_CLASS_HOT_SPOT, "R01-P02", 14.5), report("crack", msg::ANOMALY_CLASS_CRACK, "R01-P04", 0.0)},
      {.mission_id = "m-old",
       .field_json = field::to_json(f).dump(),
       // A mission's recording keeps its unreachable panels: none here, so that the one warning
       // is the old reports' (the generated field has a no-fly zone).
       .extra = {{std::string(report_store::kUnreachableKey), "[]"}}}));
  sunfleet::test::rewrite_as_old(today, old, sunfleet::test::idl_before_delta_t());

  MainWindow window(options());
  window.show();
  const QString opened = window.open_recording(old);
  ASSERT_TRUE(opened.startsWith("replaying")) << opened.toStdString();
  EXPECT_TRUE(opened.contains("1 warning(s)")) << opened.toStdString();
  const QLabel& warning = *window.replay().warning_label();
  EXPECT_TRUE(warning.isVisible());
  const std::string text = warning.text().toStdString();
  EXPECT_NE(text.find(old.string()), std::string::npos) << text;
  EXPECT_NE(text.find("sunfleet/anomaly"), std::string::npos) << text;
  EXPECT_NE(text.find("ΔT not measured"), std::string::npos) << text;

  window.replay().seek(window.replay().timeline()->end_ns());
  ASSERT_EQ(window.reports().reports().size(), 2U);
  const report_store::Report* hot = window.reports().find("hot");
  ASSERT_NE(hot, nullptr);
  EXPECT_FALSE(hot->delta_t_c) << "a ΔT the old layout never carried";
  window.raise_dock("Anomalies");
  window.anomalies().show_report("hot");
  EXPECT_TRUE(window.anomalies().details_text().contains("ΔT not measured"))
      << window.anomalies().details_text().toStdString();
  QTest::qWait(100);
  screenshot(window, "replay_old_recording");
  // The summary exported from the replay says so too.
  ASSERT_EQ(window.anomalies().export_to(ExportKind::summary, dir() / "old_summary.html"), QString());
  EXPECT_NE(sunfleet::test::read_all(dir() / "old_summary.html").find("not measured"), std::string::npos);

  window.close_recording();
  EXPECT_FALSE(warning.isVisible());
  ASSERT_TRUE(window.open_recording(today).startsWith("replaying"));
  EXPECT_FALSE(warning.isVisible()) << warning.text().toStdString();
  window.replay().seek(window.replay().timeline()->end_ns());
  window.anomalies().show_report("hot");
  EXPECT_TRUE(window.anomalies().details_text().contains("ΔT 14.5 °C"))
      << window.anomalies().details_text().toStdString();
}

/// The summary exported from the GUI marks the panels the plan flown cannot reach, with their
/// reasons, as the mission's own summary.html (the CLI's) does: live, while the mission flies, and
/// replayed, from its recording.
TEST_F(GuiReplay, TheExportedSummaryMarksThePanelsThePlanFlownCannotReachLiveAndReplayed) {
  field::write_generated(dir() / "zoned", zoned_field());
  MainWindowOptions o = options();
  o.field = dir() / "zoned" / "field.json";
  o.store = dir() / "station.db";
  MainWindow window(o);
  window.show();
  ASSERT_EQ(window.vehicles().spawn(1), QString());
  ASSERT_TRUE(wait_for([&] { return window.fleet_table().model()->rowCount() == 1; }, 20s));
  MissionPanel& mission = window.mission();
  mission.drones_box()->setValue(1);
  ASSERT_TRUE(mission.dispatch()) << mission.log_text().toStdString();
  const std::string id = mission.run()->setup().mission_id;
  const std::filesystem::path recording = mission.run()->recording();
  std::map<std::string, std::string> planned;
  for (const planner::Unreachable& u : mission.run()->plan().sweep.unreachable) {
    planned[field::to_string(u.panel)] = planner::reason(u);
  }
  ASSERT_FALSE(planned.empty()) << "the zone keeps no panel from view";

  // Live: once the mission is in the station database.
  const std::filesystem::path live = dir() / "live_summary.html";
  ASSERT_TRUE(wait_for([&] { return window.anomalies().export_to(ExportKind::summary, live).isEmpty(); }, 10s))
      << window.anomalies().export_to(ExportKind::summary, live).toStdString();
  EXPECT_EQ(marked_unreachable(sunfleet::test::read_all(live)), planned);
  EXPECT_EQ(window.anomalies().unreachable_unknown(), QString());

  mission.control(MissionRun::Control::abort);
  ASSERT_TRUE(wait_for([&] { return !mission.busy(); }, 20s)) << mission.log_text().toStdString();
  window.vehicles().stop_all();
  const std::filesystem::path cli = o.store.parent_path() / id / "summary.html";
  ASSERT_TRUE(std::filesystem::exists(cli)) << cli;
  EXPECT_EQ(marked_unreachable(sunfleet::test::read_all(cli)), planned) << "the mission's own summary";

  // Replayed: from the recording's metadata.
  ASSERT_TRUE(window.open_recording(recording).startsWith("replaying")) << recording;
  EXPECT_FALSE(window.replay().warning_label()->isVisible()) << window.replay().warning_label()->text().toStdString();
  std::set<std::string> on_map, planned_panels;
  for (const field::PanelId& p : window.map().unreachable()) on_map.insert(field::to_string(p));
  for (const auto& [panel, reason] : planned) planned_panels.insert(panel);
  EXPECT_EQ(on_map, planned_panels) << "the map of the replay marks other panels";
  window.replay().seek(window.replay().timeline()->end_ns());
  QTest::qWait(100);
  screenshot(window, "replay_unreachable_panels");
  const std::filesystem::path replayed = dir() / "replayed_summary.html";
  ASSERT_EQ(window.anomalies().export_to(ExportKind::summary, replayed), QString());
  EXPECT_EQ(marked_unreachable(sunfleet::test::read_all(replayed)), planned);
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
