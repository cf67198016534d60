// `sunfleet-station score` and `inspect`, run as an operator runs them: real files, a real store,
// camera frames over real DDS on a random domain.

#include <sunfleet/test_files.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <sunfleet/camera/camera.hpp>
#include <sunfleet/dds/participant.hpp>
#include <sunfleet/field/generate.hpp>
#include <sunfleet/field/io.hpp>
#include <sunfleet/process/child.hpp>
#include <sunfleet/report_store/export.hpp>
#include <sunfleet/report_store/report_store.hpp>
#include <sunfleet/session/session.hpp>
#include <sunfleet/session/setup.hpp>
#include <sqlite3.h>
#include <sunfleet/test_support.hpp>

namespace {

namespace fs = std::filesystem;
namespace sf = sunfleet::field;
namespace rs = sunfleet::report_store;
using sunfleet::process::Child;
using namespace std::chrono_literals;

using sunfleet::test::read_all;

struct CliRun {
  int code = -1;
  std::string output;
};

CliRun station(const std::vector<std::string>& args, const fs::path& log) {
  Child c(sunfleet::process::sibling_program("sunfleet-station"), {.args = args, .env = {}, .log_file = log});
  const auto status = c.wait_for(30s);
  return {status ? status->value : -1, read_all(log)};
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(SUNFLEET_ARTIFACT_DIR) / "inspect_cli" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

nlohmann::json json_line(const std::string& output) {
  const auto start = output.find("{\"");
  if (start == std::string::npos) return nullptr;
  return nlohmann::json::parse(output.substr(start, output.find('\n', start) - start));
}

/// Reports of every anomaly but the last, 1 cm off, and a crack on a panel without anomalies.
std::vector<rs::Report> reports_of(const sf::GeneratedField& g) {
  std::vector<rs::Report> out;
  for (std::size_t i = 0; i + 1 < g.truth.anomalies.size(); ++i) {
    const sf::Anomaly& a = g.truth.anomalies[i];
    rs::Report r;
    r.id = "m1/" + std::to_string(i);
    r.mission_id = "m1";
    r.anomaly_class = a.anomaly_class;
    r.panel = a.panel;
    r.panel_uv = a.position + Eigen::Vector2d(0.01, 0.0);
    r.position = sf::panel(g.field, a.panel).point(r.panel_uv);
    r.confidence = 0.9;
    r.first_vehicle = "uav1";
    out.push_back(r);
  }
  rs::Report stray = out.front();
  stray.id = "m1/stray";
  stray.anomaly_class = sf::AnomalyClass::crack;
  for (int i = 1; i <= g.field.rows[0].panels; ++i) {
    const sf::PanelId id{.row = 1, .index = i};
    if (std::none_of(g.truth.anomalies.begin(), g.truth.anomalies.end(), [&](const sf::Anomaly& a) { return a.panel == id; })) {
      stray.panel = id;
    }
  }
  stray.panel_uv = {0.5, 1.0};
  stray.position = sf::panel(g.field, stray.panel).point(stray.panel_uv);
  out.push_back(stray);
  return out;
}

TEST(ScoreCli, PrintsPrecisionRecallAndTheLocalisationErrorOfAStoreOrItsCsvExport) {
  const fs::path dir = fresh_dir("score");
  const sf::GeneratedField g = sf::generate(3, 6, 8, 12);
  sf::write_generated(dir / "field", g);
  const auto reports = reports_of(g);
  {
    rs::ReportStore store(dir / "station.db");
    store.record_mission({.id = "m1", .name = "m1", .field_name = g.field.name});
    store.record_mission({.id = "m2", .name = "m2", .field_name = g.field.name});
    for (const auto& r : reports) store.upsert_report(r);
    std::ofstream(dir / "reports.csv", std::ios::binary) << rs::to_csv(reports, g.field.wgs84_origin);
  }
  const std::string truth = (dir / "field/truth.json").string();

  const CliRun table = station({"score", "--truth", truth, "--reports", (dir / "station.db").string(), "--mission", "m1"},
                               dir / "table.log");
  ASSERT_EQ(table.code, 0) << table.output;
  EXPECT_NE(table.output.find("overall"), std::string::npos) << table.output;
  EXPECT_NE(table.output.find("localisation error: median 0.010 m, p95 0.010 m over 7 matches"), std::string::npos)
      << table.output;
  const sf::Anomaly& last = g.truth.anomalies.back();
  const rs::Report& stray = reports.back();
  const std::string missed = fmt::format("missed {} {} on {} at ({:.2f}, {:.2f}) m", last.id,
                                         sf::to_string(last.anomaly_class), sf::to_string(last.panel),
                                         last.position.x(), last.position.y());
  const std::string wrong = fmt::format(
      "false m1/stray CRACK on {} at (0.50, 1.00) m, confidence 0.90, 1 observation; no anomaly on its panel",
      sf::to_string(stray.panel));
  EXPECT_NE(table.output.find(missed), std::string::npos) << table.output;
  EXPECT_NE(table.output.find(wrong), std::string::npos) << table.output;

  for (const fs::path& reports_file : {dir / "station.db", dir / "reports.csv"}) {
    const CliRun run = station({"score", "--truth", truth, "--reports", reports_file.string(), "--mission", "m1", "--json"},
                               dir / (reports_file.filename().string() + ".log"));
    ASSERT_EQ(run.code, 0) << run.output;
    const auto s = json_line(run.output);
    ASSERT_TRUE(s.is_object()) << run.output;
    const auto& overall = s.at("overall");
    EXPECT_EQ(overall.at("true_positives"), 7) << reports_file;
    EXPECT_EQ(overall.at("false_negatives"), 1) << reports_file;
    EXPECT_EQ(overall.at("false_positives"), 1) << reports_file << ": the stray crack";
    EXPECT_NEAR(overall.at("precision").get<double>(), 7.0 / 8.0, 1e-9);
    EXPECT_NEAR(overall.at("recall").get<double>(), 7.0 / 8.0, 1e-9);
    EXPECT_NEAR(s.at("median_error_m").get<double>(), 0.01, 1e-9);
    ASSERT_EQ(s.at("missed").size(), 1u) << run.output;
    EXPECT_EQ(s.at("missed")[0].at("id"), last.id);
    ASSERT_EQ(s.at("false_reports").size(), 1u) << run.output;
    EXPECT_EQ(s.at("false_reports")[0].at("report_id"), "m1/stray");
    EXPECT_TRUE(s.at("false_reports")[0].at("nearest").is_null());
  }
}

TEST(ScoreCli, FindsTheShippedFieldForTheShippedTruthWithoutField) {
  const fs::path dir = fresh_dir("score_shipped");
  const fs::path share(SUNFLEET_SHARE_DIR);
  sf::GeneratedField shipped;
  shipped.field = sf::load_field(share / "default_field.json");
  shipped.truth = sf::load_truth(share / "default_truth.json", shipped.field);
  ASSERT_GE(shipped.truth.anomalies.size(), 2u);
  std::ofstream(dir / "reports.csv", std::ios::binary) << rs::to_csv(reports_of(shipped), shipped.field.wgs84_origin);
  const CliRun run = station({"score", "--truth", (share / "default_truth.json").string(), "--reports",
                              (dir / "reports.csv").string(), "--json"},
                             dir / "score.log");
  ASSERT_EQ(run.code, 0) << run.output;
  const auto s = json_line(run.output);
  ASSERT_TRUE(s.is_object()) << run.output;
  EXPECT_EQ(s.at("overall").at("true_positives"), shipped.truth.anomalies.size() - 1);
  EXPECT_EQ(s.at("overall").at("false_negatives"), 1) << "the last anomaly has no report";
}

TEST(ScoreCli, BadInputExitsTwoWithAMessageNamingIt) {
  const fs::path dir = fresh_dir("score_bad");
  const sf::GeneratedField g = sf::generate(2, 4, 4, 3);
  sf::write_generated(dir / "field", g);
  {
    rs::ReportStore store(dir / "station.db");
    store.record_mission({.id = "m1", .name = "m1", .field_name = g.field.name});
    store.record_mission({.id = "m2", .name = "m2", .field_name = g.field.name});
  }
  const std::string truth = (dir / "field/truth.json").string();
  const auto expect_bad = [&](const std::vector<std::string>& args, const std::string& message) {
    const CliRun run = station(args, dir / "bad.log");
    EXPECT_EQ(run.code, 2) << run.output;
    EXPECT_NE(run.output.find(message), std::string::npos) << run.output;
  };
  expect_bad({"score", "--truth", truth, "--reports", (dir / "station.db").string()},
             "holds missions m1, m2: choose one with --mission");
  expect_bad({"score", "--truth", truth, "--reports", (dir / "station.db").string(), "--mission", "m9"},
             "has no mission 'm9' (it has m1, m2)");
  expect_bad({"score", "--truth", truth, "--reports", (dir / "field/field.json").string()},
             "is neither a station database nor a CSV export");
  std::ofstream(dir / "broken.csv") << "report_id,mission_id,class\r\nr1,m1,CRACK\r\n";
  expect_bad({"score", "--truth", truth, "--reports", (dir / "broken.csv").string()}, "no column 'panel_id'");
  std::ofstream(dir / "truth_only.json") << read_all(dir / "field/truth.json");
  expect_bad({"score", "--truth", (dir / "truth_only.json").string(), "--reports", (dir / "station.db").string(),
              "--mission", "m1"},
             "no --field given and no");
  expect_bad({"score", "--truth", (dir / "missing.json").string(), "--reports", (dir / "station.db").string()},
             "missing.json");
}

TEST(CheckStore, PassesAStoreForOneMissionNewOrResumedAndRefusesTheWrongOne) {
  namespace se = sunfleet::session;
  const fs::path db = fresh_dir("check_store") / "station.db";
  const se::CheckedStore fresh = se::check_store(db, "m1", false);
  // What MissionSession is handed instead of reading the store again covers that mission only.
  EXPECT_TRUE(fresh.covers(db, "m1", false));
  EXPECT_FALSE(fresh.covers(db, "m1", true));
  EXPECT_FALSE(fresh.covers(db, "m2", false));
  EXPECT_FALSE(fresh.covers(db.parent_path() / "other.db", "m1", false));
  rs::ReportStore(db).record_mission({.id = "m1", .name = "m1", .field_name = "f"});
  EXPECT_TRUE(se::check_store(db, "m1", true).covers(db, "m1", true));
  const auto refusal = [&](const std::string& mission, bool resume) {
    try {
      (void)se::check_store(db, mission, resume);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("<passed>");
  };
  EXPECT_EQ(refusal("m1", false),
            db.string() + " already holds mission 'm1': --resume to carry it on, or another --mission-id or --out");
  EXPECT_EQ(refusal("m2", true), "--resume: " + db.string() + " has no mission 'm2'");
}

TEST(MissionCli, AResumeOfAStoreHoldingAValueNoStationWritesExitsTwoNamingTheFileAndTheReport) {
  const fs::path dir = fresh_dir("resume_damaged");
  const sf::GeneratedField g = sf::generate(2, 4, 4, 3);
  sf::write_generated(dir / "field", g);
  const sunfleet::session::Setup setup{.field = dir / "field/field.json",
                                       .camera = fs::path(SUNFLEET_SHARE_DIR) / "default_camera.json",
                                       .drones = {{.id = "uav1", .home = {0.0, -5.0}}}};
  std::ofstream(dir / "mission.json") << setup.to_json().dump(2);
  {
    rs::ReportStore store(dir / "station.db");
    store.record_mission({.id = "mission", .name = "mission", .field_name = g.field.name,
                          .state = rs::MissionState::running});
    store.upsert_report({.id = "mission-r1", .mission_id = "mission", .anomaly_class = rs::AnomalyClass::crack,
                         .panel = {.row = 1, .index = 2}, .position = {3.0, 0.5, 0.6}, .panel_uv = {0.4, 0.5},
                         .confidence = 0.9, .first_seen_s = 4.0, .last_seen_s = 4.0, .first_vehicle = "uav1"});
  }
  {
    // What a damaged page or another program leaves: a value the store's writes refuse.
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((dir / "station.db").c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "UPDATE reports SET y_m = 9e999", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  }
  const CliRun run = station({"mission", "--out", dir.string(), "--resume", "--drones", "1", "--domain",
                              std::to_string(sunfleet::test::random_domain())},
                             dir / "resume.log");
  EXPECT_EQ(run.code, 2) << run.output;
  EXPECT_NE(run.output.find((dir / "station.db").string()), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("report 'mission-r1'"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("not finite"), std::string::npos) << run.output;
}

/// A frame of a plain grey-green image from `pose` over the field, as a vehicle sends it.
sunfleet::msg::CameraFrame frame(std::uint64_t seq, const sunfleet::camera::Pose& pose, bool truncated) {
  const auto in = sunfleet::camera::from_fov(640, 480, 1.0471975511965976);
  sunfleet::msg::CameraFrame f;
  f.vehicle_id("uav9");
  f.frame_seq(seq);
  f.stamp_s(static_cast<double>(seq));
  f.position_m({pose.position.x(), pose.position.y(), pose.position.z()});
  f.attitude_rad({pose.attitude.x(), pose.attitude.y(), pose.attitude.z()});
  f.intrinsics().fx_px(in.fx);
  f.intrinsics().fy_px(in.fy);
  f.intrinsics().cx_px(in.cx);
  f.intrinsics().cy_px(in.cy);
  f.intrinsics().width_px(640);
  f.intrinsics().height_px(480);
  f.encoding("jpeg");
  std::vector<std::uint8_t> bytes;
  cv::imencode(".jpg", cv::Mat(480, 640, CV_8UC3, cv::Scalar(70, 110, 90)), bytes);
  if (truncated) bytes.resize(bytes.size() / 2);
  f.data(bytes);
  return f;
}

TEST(InspectCli, ListensForFramesCountsCoverageSkipsABrokenFrameAndStopsOnSigterm) {
  const fs::path dir = fresh_dir("inspect");
  const sf::GeneratedField g = sf::generate(2, 6, 0, 1);
  sf::write_generated(dir / "field", g);
  const int domain = sunfleet::test::random_domain();
  Child inspect(sunfleet::process::sibling_program("sunfleet-station"),
                {.args = {"inspect", "--field", (dir / "field/field.json").string(), "--store",
                          (dir / "station.db").string(), "--mission", "m1", "--domain", std::to_string(domain),
                          "--duration", "60"},
                 .env = {},
                 .log_file = dir / "inspect.log"});
  sunfleet::dds_io::Participant participant({.domain = domain});
  auto writer = participant.writer<sunfleet::msg::CameraFrame>();
  ASSERT_TRUE(writer.wait_for_readers(1, 20s)) << read_all(dir / "inspect.log");
  // Over the middle of row 1, 8 m above its panels: every one of its panels whole at ~1.6 cm/px.
  const sunfleet::camera::Pose pose{.position = {3.06, 0.9, 9.0}, .attitude = {0.0, 0.0, M_PI / 2}};
  const auto logged = [&](const std::string& text) {
    return sunfleet::test::eventually([&] { return read_all(dir / "inspect.log").find(text) != std::string::npos; },
                                      300ms);
  };
  // Best effort: send each frame again until the station has dealt with it.
  bool skipped = false;
  for (int attempt = 0; attempt < 30 && !skipped; ++attempt) {
    writer.write(frame(1, pose, true));
    skipped = logged("skipped frame 1 of uav9: visible image is not a complete JPEG");
  }
  EXPECT_TRUE(skipped) << read_all(dir / "inspect.log");
  bool covered = false;
  for (int attempt = 0; attempt < 30 && !covered; ++attempt) {
    writer.write(frame(2, pose, false));
    std::this_thread::sleep_for(300ms);
    const rs::ReportStore store(dir / "station.db", rs::OpenMode::read_only);
    covered = !store.panels_seen("m1").empty();
  }
  ASSERT_TRUE(covered) << read_all(dir / "inspect.log");

  const auto status = inspect.terminate(10s);
  EXPECT_EQ(status.kind, sunfleet::process::ExitStatus::Kind::exited);
  EXPECT_EQ(status.value, 0);
  const std::string out = read_all(dir / "inspect.log");
  EXPECT_NE(out.find("interrupted: mission m1"), std::string::npos) << out;
  EXPECT_NE(out.find("6 of 12 panels seen"), std::string::npos) << out;
  const rs::ReportStore store(dir / "station.db", rs::OpenMode::read_only);
  EXPECT_EQ(store.panels_seen("m1").size(), 6u);
  EXPECT_TRUE(store.reports("m1").empty()) << "a plain image has no anomaly";
  ASSERT_EQ(store.vehicles().size(), 1u);
  EXPECT_EQ(store.vehicles()[0].id, "uav9");
}

TEST(InspectCli, BadArgumentsExitTwo) {
  const fs::path dir = fresh_dir("inspect_bad");
  const CliRun no_field = station({"inspect", "--field", (dir / "none.json").string(), "--store",
                                   (dir / "s.db").string(), "--mission", "m1"},
                                  dir / "no_field.log");
  EXPECT_EQ(no_field.code, 2) << no_field.output;
  const sf::GeneratedField g = sf::generate(1, 2, 0, 1);
  sf::write_generated(dir / "field", g);
  std::ofstream(dir / "not_a_db") << "hello";
  const CliRun bad_store = station({"inspect", "--field", (dir / "field/field.json").string(), "--store",
                                    (dir / "not_a_db").string(), "--mission", "m1", "--duration", "1"},
                                   dir / "bad_store.log");
  EXPECT_EQ(bad_store.code, 2) << bad_store.output;
  EXPECT_NE(bad_store.output.find("not_a_db"), std::string::npos) << bad_store.output;
}

}  // namespace
