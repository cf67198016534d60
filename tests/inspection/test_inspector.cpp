// The ingest pipeline without DDS: frames rendered by the vehicle's camera over a generated field,
// JPEG-encoded as the vehicle sends them, through the real detector into a real store, scored
// against the truth.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <iostream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include "sunfleet/field/generate.hpp"
#include "sunfleet/inspection/exports.hpp"
#include "sunfleet/inspection/inspector.hpp"
#include "sunfleet/inspection/score.hpp"
#include "sunfleet/report_store/export.hpp"
#include "sunfleet/renderer/renderer.hpp"
#include "sunfleet/test_files.hpp"

namespace {

namespace sf = sunfleet::field;
namespace sc = sunfleet::camera;
namespace rs = sunfleet::report_store;
namespace si = sunfleet::inspection;

std::filesystem::path fresh_store(const std::string& name) {
  const auto dir = std::filesystem::path(SUNFLEET_ARTIFACT_DIR) / "inspection";
  std::filesystem::create_directories(dir);
  const auto file = dir / (name + ".db");
  sunfleet::test::remove_database(file);
  return file;
}

/// Frames of a sweep along every row at `gsd` (m/px), every `spacing` m, heading east, with a
/// little roll and pitch and a navigation error of a few millimetres and a twentieth of a degree
/// in the pose the frame announces.
std::vector<si::Frame> sweep(const sf::GeneratedField& g, double gsd, double spacing) {
  const sunfleet::renderer::Settings settings;
  const sunfleet::renderer::Renderer renderer(g.field, g.truth, settings);
  const sc::Intrinsics& in = settings.intrinsics;
  const sf::Row& first = g.field.rows.front();
  const double height = first.height + 0.5 * first.panel_length * std::sin(first.tilt) +
                        sc::range_for_gsd(in, gsd, sf::row_plane(first).normal);
  std::vector<si::Frame> frames;
  std::uint64_t seq = 0;
  for (const sf::Row& row : g.field.rows) {
    const double y = row.origin.y() + 0.5 * row.panel_length * std::cos(row.tilt);
    for (double x = row.origin.x() - 2.0; x <= row.origin.x() + sf::row_length(row) + 2.0; x += spacing, ++seq) {
      const double wobble = (seq % 3 == 0 ? 1.0 : seq % 3 == 1 ? -1.0 : 0.5);
      const sc::Pose truth{.position = {x, y, height}, .attitude = {0.03 * wobble, -0.025 * wobble, 0.01 * wobble}};
      const auto image = renderer.render(truth, {.velocity_mps = {3.0, 0.0, 0.0}}, seq);
      si::Frame f;
      f.vehicle_id = "uav1";
      f.frame_seq = seq;
      f.stamp_s = static_cast<double>(seq);
      f.pose = {.position = truth.position + Eigen::Vector3d(0.004, -0.003, 0.005) * wobble,
                .attitude = truth.attitude + Eigen::Vector3d(0.0008, -0.0008, 0.0008) * wobble};
      f.intrinsics = in;
      f.encoding = "jpeg";
      cv::imencode(".jpg", image.visible, f.data, {cv::IMWRITE_JPEG_QUALITY, 90});
      f.thermal_encoding = "jpeg";
      cv::imencode(".jpg", image.thermal, f.thermal_data, {cv::IMWRITE_JPEG_QUALITY, 95});
      f.thermal_min_c = image.thermal_min_c;
      f.thermal_max_c = image.thermal_max_c;
      frames.push_back(std::move(f));
    }
  }
  return frames;
}

TEST(Inspector, RenderedFramesOfASweepBecomeReportsThatFindTheTruth) {
  const sf::GeneratedField g = sf::generate(2, 6, 10, 21);
  const auto frames = sweep(g, 0.0175, 1.5);
  rs::ReportStore store(fresh_store("inspector_sweep"));
  si::Inspector inspector(g.field, "m1", store);
  std::size_t detections = 0;
  for (const si::Frame& f : frames) {
    const auto out = inspector.ingest(f);
    ASSERT_TRUE(out.used) << out.problem;
    detections += out.detections;
  }
  inspector.flush();
  const auto reports = store.reports("m1");
  const si::Score s = si::score(g.field, g.truth, reports);
  std::cout << frames.size() << " frames, " << detections << " detections, " << reports.size() << " reports; precision "
            << s.overall.precision() << ", recall " << s.overall.recall() << ", median error " << s.median_error_m()
            << " m, p95 " << s.p95_error_m() << " m\n";
  for (const auto& r : reports) {
    EXPECT_GE(r.observations, 2) << r.id;
    ASSERT_TRUE(r.thumbnail) << r.id;
    EXPECT_TRUE(si::complete_jpeg(r.thumbnail->jpeg));
  }
  EXPECT_GE(s.overall.recall(), 0.95);
  EXPECT_GE(s.overall.precision(), 0.95);
  EXPECT_LE(s.median_error_m(), 0.05);
  EXPECT_EQ(si::mission_coverage(store, "m1", g.field).missing.size(), 0u) << "every panel seen whole at 1.75 cm/px";
}

TEST(Inspector, AHotSpotsReportCarriesItsDeltaTAndBothCropsWithTheBoxIntoTheStoreAndTheExports) {
  sf::GeneratedField g = sf::generate(1, 6, 0, 4);
  // A hot cell 25 °C above its panel (IEC: major) and a crack elsewhere, which has no ΔT.
  g.truth.anomalies = {{.id = "h", .anomaly_class = sf::AnomalyClass::hot_spot, .panel = {1, 3},
                        .position = {0.5, 1.0}, .size = {0.155, 0.16}, .severity = 0.5, .shape = sf::Shape::cell,
                        .angle = 0.0, .rise_c = 25.0, .look = {}},
                       {.id = "c", .anomaly_class = sf::AnomalyClass::crack, .panel = {1, 5},
                        .position = {0.5, 1.0}, .size = {0.35, 0.25}, .severity = 0.5, .shape = sf::Shape::line,
                        .angle = 0.6, .rise_c = 0.0, .look = {}}};
  const auto frames = sweep(g, 0.02, 1.0);
  rs::ReportStore store(fresh_store("inspector_delta_t"));
  si::Inspector inspector(g.field, "m1", store);
  for (const si::Frame& f : frames) ASSERT_TRUE(inspector.ingest(f).used);
  inspector.flush();
  const auto reports = store.reports("m1");
  int hot_spots = 0;
  for (const rs::Report& r : reports) {
    ASSERT_TRUE(r.thumbnail) << r.id;
    const rs::Thumbnail& t = *r.thumbnail;
    ASSERT_TRUE(t.box) << r.id;
    EXPECT_GT(t.box->width, 0);
    EXPECT_LE(t.box->x + t.box->width, t.width_px);
    ASSERT_TRUE(t.thermal) << r.id << ": the frames have a thermal channel";
    const cv::Mat thermal = cv::imdecode(t.thermal->png, cv::IMREAD_UNCHANGED);
    EXPECT_EQ(thermal.type(), CV_8UC1);
    EXPECT_EQ(thermal.size(), cv::Size(t.width_px, t.height_px)) << "the same crop as the visible one";
    EXPECT_EQ(cv::imdecode(t.jpeg, cv::IMREAD_UNCHANGED).channels(), 3) << "the visible crop, for every class";
    if (r.anomaly_class == sf::AnomalyClass::hot_spot) {
      ++hot_spots;
      ASSERT_TRUE(r.delta_t_c) << r.id;
      EXPECT_NEAR(*r.delta_t_c, 25.0, 1.5) << r.id;
      EXPECT_EQ(rs::severity(r), rs::Severity::major);
      std::cout << r.id << ": ΔT " << *r.delta_t_c << " °C over " << r.observations << " sightings\n";
    } else {
      EXPECT_FALSE(r.delta_t_c) << r.id;
    }
  }
  EXPECT_EQ(hot_spots, 1);

  const auto dir = std::filesystem::path(SUNFLEET_ARTIFACT_DIR) / "inspection" / "delta_t";
  std::filesystem::create_directories(dir);
  si::write_exports(dir, store, "m1", g.field);
  std::ifstream csv(dir / "reports.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find(",severity,delta_t_c"), std::string::npos) << header;
  std::ifstream html_file(dir / "summary.html");
  const std::string html((std::istreambuf_iterator<char>(html_file)), std::istreambuf_iterator<char>());
  std::size_t thermal_images = 0;
  for (auto at = html.find("data:image/png;base64,"); at != std::string::npos; at = html.find("data:image/png", at + 1))
    ++thermal_images;
  EXPECT_EQ(thermal_images, reports.size()) << "a false-colour crop beside every visible one";
}

/// Debian's chromium on the PATH, looked up when the test runs so that installing it later needs
/// no new configure.
std::optional<std::filesystem::path> chromium() {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const auto candidate = std::filesystem::path(dir) / "chromium";
    if (!dir.empty() && std::filesystem::exists(candidate)) return candidate;
  }
  return std::nullopt;
}

TEST(Inspector, TheSummaryOfARealSweepRendersInHeadlessChromium) {
  const auto browser = chromium();
  if (!browser) GTEST_SKIP() << "chromium is not on the PATH (scripts/deps installs it): summary.html not rendered";
  const sf::GeneratedField g = sf::generate(2, 6, 10, 21);
  const auto frames = sweep(g, 0.0175, 1.5);
  const auto dir = std::filesystem::path(SUNFLEET_ARTIFACT_DIR) / "inspection" / "summary";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  rs::ReportStore store(fresh_store("inspector_summary"));
  si::Inspector inspector(g.field, "m1", store);
  for (const si::Frame& f : frames) ASSERT_TRUE(inspector.ingest(f).used);
  inspector.flush();
  const auto exports = si::write_exports(dir, store, "m1", g.field);
  ASSERT_FALSE(exports.summary.reports.empty());

  const auto png = dir / "summary.png";
  // No sandbox: the tests run as root in CI; the profile stays in the artifact folder.
  const std::string command = "timeout 120 '" + browser->string() +
                              "' --headless --no-sandbox --disable-gpu --hide-scrollbars --user-data-dir='" +
                              (dir / "profile").string() + "' --screenshot='" + png.string() +
                              "' --window-size=1400,3000 'file://" + (dir / "summary.html").string() + "' > '" +
                              (dir / "chromium.log").string() + "' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command << ": see " << (dir / "chromium.log");
  std::filesystem::remove_all(dir / "profile");
  const cv::Mat shot = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(shot.empty()) << png << " is not a PNG";
  EXPECT_EQ(shot.cols, 1400);
  EXPECT_EQ(shot.rows, 3000);

  // The map's seen panels (#5b8fc7) are drawn, and the thumbnails (JPEG crops of rendered
  // frames) are on the page: they bring tens of thousands of colours, where the page without
  // them (text, tables and flat fills, antialiased) has about 1,400.
  const auto pixels_of = [&](cv::Scalar bgr) {
    cv::Mat mask;
    cv::inRange(shot, bgr - cv::Scalar::all(3), bgr + cv::Scalar::all(3), mask);
    return cv::countNonZero(mask);
  };
  const int seen_panels = pixels_of({0xc7, 0x8f, 0x5b});
  EXPECT_GT(seen_panels, 5000) << "the map's seen panels";
  cv::Mat labels;
  shot.reshape(1, static_cast<int>(shot.total())).convertTo(labels, CV_32S);
  std::set<int> colours;
  for (int i = 0; i < labels.rows; ++i)
    colours.insert((labels.at<int>(i, 0) << 16) | (labels.at<int>(i, 1) << 8) | labels.at<int>(i, 2));
  EXPECT_GT(colours.size(), 10000u) << "a blank page, or one whose thumbnails are not shown";
  // The thermal crops and their scales are in false colour: the iron palette's magenta (red
  // above blue, hardly any green), which nothing else on the page has (the visible crops' glass is
  // blue, the ground brown, the bird swatch bluer and greener).
  int iron = 0;
  for (int y = 0; y < shot.rows; ++y) {
    for (int x = 0; x < shot.cols; ++x) {
      const cv::Vec3b p = shot.at<cv::Vec3b>(y, x);
      iron += p[2] > 120 && p[1] < 60 && p[0] > 80 && p[2] > p[0] ? 1 : 0;
    }
  }
  EXPECT_GT(iron, 10000) << "no false-colour thermal crops on the page";
  std::cout << exports.summary.reports.size() << " reports; screenshot " << png << ": " << seen_panels
            << " px of seen panels, " << colours.size() << " colours, " << iron << " px of false-colour magenta\n";
}

TEST(Inspector, AStationRestartedMidSweepTakesUpItsReportsAndDuplicatesNone) {
  const sf::GeneratedField g = sf::generate(2, 6, 10, 8);
  const auto frames = sweep(g, 0.0175, 1.5);
  const auto file = fresh_store("inspector_restart");
  const std::size_t cut = frames.size() / 2 + 1;  // in the middle of a row
  {
    rs::ReportStore store(file);
    si::Inspector first(g.field, "m1", store);
    for (std::size_t i = 0; i < cut; ++i) first.ingest(frames[i]);
    first.flush();
  }
  rs::ReportStore store(file);
  const std::size_t before = store.reports("m1").size();
  si::Inspector second(g.field, "m1", store);
  EXPECT_EQ(second.report_count(), before);
  for (std::size_t i = cut - 2; i < frames.size(); ++i) second.ingest(frames[i]);  // two frames again
  second.flush();

  rs::ReportStore once_file(fresh_store("inspector_restart_once"));
  si::Inspector once(g.field, "m1", once_file);
  for (const si::Frame& f : frames) once.ingest(f);
  once.flush();

  const auto restarted = store.reports("m1");
  const auto uninterrupted = once_file.reports("m1");
  ASSERT_EQ(restarted.size(), uninterrupted.size());
  for (std::size_t i = 0; i < restarted.size(); ++i) {
    EXPECT_EQ(restarted[i].id, uninterrupted[i].id);
    EXPECT_EQ(restarted[i].observations, uninterrupted[i].observations) << restarted[i].id;
    EXPECT_LT((restarted[i].position - uninterrupted[i].position).norm(), 1e-9) << restarted[i].id;
  }
}

TEST(Inspector, SightingsNotYetReportedSurviveARestartAndTheReportsAreThoseOfAnUninterruptedSweep) {
  const sf::GeneratedField g = sf::generate(2, 6, 10, 8);
  const auto frames = sweep(g, 0.0175, 1.5);
  rs::ReportStore once_file(fresh_store("inspector_pending_once"));
  si::Inspector once(g.field, "m1", once_file);
  // Flushed as often as the restarted one: confirmation is decided per flush.
  for (std::size_t i = 0; i < frames.size(); ++i) {
    once.ingest(frames[i]);
    if (i % 3 == 2) once.flush();
  }
  once.flush();
  const auto uninterrupted = once_file.reports("m1");

  // Stopped after every third frame, with no frame seen twice: the sightings of an anomaly seen
  // once or twice before a stop would be lost with the station, its panels counting as seen.
  const auto file = fresh_store("inspector_pending");
  std::size_t restarts_with_pending = 0;
  for (std::size_t start = 0; start < frames.size(); start += 3) {
    rs::ReportStore store(file);
    restarts_with_pending += store.pending_sightings("m1").empty() ? 0 : 1;
    si::Inspector inspector(g.field, "m1", store);
    for (std::size_t i = start; i < std::min(start + 3, frames.size()); ++i) inspector.ingest(frames[i]);
    inspector.flush();
  }
  EXPECT_GT(restarts_with_pending, 0u) << "no stop fell between the sightings of an anomaly";
  rs::ReportStore store(file);
  const auto restarted = store.reports("m1");
  ASSERT_EQ(restarted.size(), uninterrupted.size());
  for (std::size_t i = 0; i < restarted.size(); ++i) {
    EXPECT_EQ(restarted[i].id, uninterrupted[i].id);
    EXPECT_EQ(restarted[i].observations, uninterrupted[i].observations) << restarted[i].id;
    EXPECT_EQ(store.observations(restarted[i].id).size(), static_cast<std::size_t>(restarted[i].observations));
    EXPECT_LT((restarted[i].position - uninterrupted[i].position).norm(), 1e-9) << restarted[i].id;
  }
  for (const auto& p : store.pending_sightings("m1")) {
    EXPECT_FALSE(store.report(p.report_id)) << p.report_id << " is reported and still pending";
  }
  EXPECT_EQ(si::score(g.field, g.truth, restarted).overall.recall(),
            si::score(g.field, g.truth, uninterrupted).overall.recall());
}

TEST(Inspector, ACorruptOrTruncatedFrameIsSkippedAndTheStoreKeepsEverythingItHad) {
  const sf::GeneratedField g = sf::generate(1, 6, 5, 4);
  auto frames = sweep(g, 0.0175, 1.5);
  rs::ReportStore store(fresh_store("inspector_corrupt"));
  si::Inspector inspector(g.field, "m1", store);
  for (const si::Frame& f : frames) inspector.ingest(f);
  inspector.flush();
  const auto before = store.reports("m1");
  const auto seen_before = store.panels_seen("m1");
  ASSERT_FALSE(before.empty());

  si::Frame truncated = frames[frames.size() / 2];
  truncated.frame_seq = 1000;
  truncated.data.resize(truncated.data.size() / 2);
  si::Frame corrupt = frames[frames.size() / 2];
  corrupt.frame_seq = 1001;
  std::fill(corrupt.data.begin() + 2, corrupt.data.end() - 2, 0x5A);
  for (const si::Frame& bad : {truncated, corrupt}) {
    const auto out = inspector.ingest(bad);
    EXPECT_FALSE(out.used);
    EXPECT_NE(out.problem.find("frame " + std::to_string(bad.frame_seq) + " of uav1"), std::string::npos) << out.problem;
  }
  inspector.flush();
  const auto after = store.reports("m1");
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t i = 0; i < after.size(); ++i) {
    EXPECT_EQ(after[i].id, before[i].id);
    EXPECT_EQ(after[i].observations, before[i].observations);
  }
  EXPECT_EQ(store.panels_seen("m1").size(), seen_before.size());
}

}  // namespace
