// End to end with processes: one sunfleet-vehicle with its camera over a generated field, a
// `sunfleet-station inspect` turning its frames into reports, `sunfleet-station score` judging
// them against the ground truth. And a broken frame sent into the running station is skipped with
// nothing stored lost.
#include <sunfleet/test_files.hpp>
#include <gtest/gtest.h>

#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include <sunfleet/dds/participant.hpp>
#include <sunfleet/field/generate.hpp>
#include <sunfleet/report_store/report_store.hpp>
#include <sunfleet/test_support.hpp>

#include "fleet_fixture.hpp"

namespace {

using namespace sunfleet::station;
using namespace std::chrono_literals;
namespace sf = sunfleet::field;
namespace rs = sunfleet::report_store;
namespace fs = std::filesystem;
using sunfleet::harness::FleetFixture;
using sunfleet::process::Child;

class Inspection : public FleetFixture {};

using sunfleet::test::read_all;

/// A boustrophedon over the rows of `field`: one line along each row at `height` (m), `margin`
/// (m) beyond its ends, the camera firing every `spacing` m on the lines and not in between.
Plan sweep(const sf::Field& field, double height, double margin, double spacing, double speed) {
  Plan p{.plan_id = "inspection-sweep", .waypoints = {}, .capture_spacing_m = spacing};
  std::vector<const sf::Row*> rows;
  for (const auto& r : field.rows) rows.push_back(&r);
  std::sort(rows.begin(), rows.end(), [](const sf::Row* a, const sf::Row* b) {
    return std::pair(a->origin.x(), a->origin.y()) < std::pair(b->origin.x(), b->origin.y());
  });
  bool eastwards = true;
  for (const sf::Row* r : rows) {
    const double y = r->origin.y() + 0.5 * r->panel_length * std::cos(r->tilt);
    double from = r->origin.x() - margin, to = r->origin.x() + sf::row_length(*r) + margin;
    if (!eastwards) std::swap(from, to);
    eastwards = !eastwards;
    p.waypoints.push_back({.position_m = {from, y, height}, .speed_mps = speed});
    p.waypoints.push_back({.position_m = {to, y, height}, .speed_mps = speed, .capture = true});
  }
  return p;
}

/// Runs sunfleet-station with `args` to its end (killed after `timeout`); its output.
std::pair<int, std::string> station_cli(const std::vector<std::string>& args, const fs::path& log,
                                        std::chrono::milliseconds timeout) {
  Child c(sunfleet::process::sibling_program("sunfleet-station"), {.args = args, .env = {}, .log_file = log});
  const auto status = c.wait_for(timeout);
  return {status ? status->value : -1, read_all(log)};
}

TEST_F(Inspection, ADroneSweepsAFieldAndTheStationFindsItsAnomalies) {
  const std::uint64_t seed = 31;
  const sf::GeneratedField g = sf::generate(3, 6, 10, seed);
  const fs::path field_dir = dir() / "field";
  sf::write_generated(field_dir, g);
  const fs::path store = dir() / "station.db";

  Child inspect(sunfleet::process::sibling_program("sunfleet-station"),
                {.args = {"inspect", "--field", (field_dir / "field.json").string(), "--store", store.string(),
                          "--mission", "e2e", "--domain", std::to_string(domain()), "--json"},
                 .env = {},
                 .log_file = dir() / "inspect.log"});
  start_vehicle({.id = "uav1",
                 .home = g.field.home.head<2>(),
                 .speed = 4.0,
                 .field = field_dir / "field.json",
                 .truth = field_dir / "truth.json"});
  ASSERT_TRUE(wait_online({"uav1"}, 30s));
  ASSERT_TRUE(sunfleet::test::eventually(
      [&] { return read_all(dir() / "inspect.log").find("inspecting camera frames") != std::string::npos; }, 10s))
      << read_all(dir() / "inspect.log");

  // 1.75 cm/px on the panels with the vehicle's 60° camera: about 8.8 m above their middle.
  const sf::Row& row = g.field.rows.front();
  const double height = row.height + 0.5 * row.panel_length * std::sin(row.tilt) + 8.8;
  const Plan plan = sweep(g.field, height, 2.0, 1.5, 3.0);
  const DispatchResult r = station().dispatch("uav1", plan);
  ASSERT_EQ(r.outcome, DispatchOutcome::accepted) << r.reason;
  station().command("uav1", CommandKind::takeoff);
  const auto start = Clock::now();
  bool flown = false;
  while (!flown && Clock::now() - start < 60s) {
    station().fleet().wait_events(50ms);
    const auto v = station().fleet().find("uav1");
    ASSERT_TRUE(v && v->link == Link::online) << (v ? v->link_reason : "uav1 vanished");
    flown = v->progress.plan_id == plan.plan_id && v->progress.complete;
  }
  ASSERT_TRUE(flown) << "the sweep was not flown within 60 s";
  std::cout << "sweep of " << plan.waypoints.size() << " waypoints flown in " << std::chrono::duration<double>(Clock::now() - start).count()
            << " s wall\n";
  station().command("uav1", CommandKind::land);
  std::this_thread::sleep_for(1s);  // the last frames reach the station and its last batch is written

  // A truncated and a corrupt JPEG from a vehicle the station has not met: logged and skipped.
  std::size_t reports_before = 0;
  {
    const rs::ReportStore read(store, rs::OpenMode::read_only);
    reports_before = read.reports("e2e").size();
  }
  {
    sunfleet::dds_io::Participant participant({.domain = domain()});
    auto writer = participant.writer<sunfleet::msg::CameraFrame>();
    ASSERT_TRUE(writer.wait_for_readers(1, 10s));
    for (const std::uint64_t seq : {7u, 8u}) {
      sunfleet::msg::CameraFrame f;
      f.vehicle_id("uav-broken");
      f.frame_seq(seq);
      f.position_m({2.0, 1.0, height});
      f.intrinsics().fx_px(554.0);
      f.intrinsics().fy_px(554.0);
      f.intrinsics().cx_px(320.0);
      f.intrinsics().cy_px(240.0);
      f.intrinsics().width_px(640);
      f.intrinsics().height_px(480);
      f.encoding("jpeg");
      std::vector<std::uint8_t> bytes(5000, 0x3C);
      bytes[0] = 0xFF;
      bytes[1] = 0xD8;
      if (seq == 8) {  // complete markers, nonsense inside
        bytes[bytes.size() - 2] = 0xFF;
        bytes.back() = 0xD9;
      }
      f.data(bytes);
      // A volatile writer the station may not have matched yet: send again until it has seen it.
      const std::string logged = "skipped frame " + std::to_string(seq) + " of uav-broken";
      EXPECT_TRUE(sunfleet::test::eventually(
          [&] {
            writer.write(f);
            std::this_thread::sleep_for(100ms);
            return read_all(dir() / "inspect.log").find(logged) != std::string::npos;
          },
          10s))
          << read_all(dir() / "inspect.log");
    }
  }

  const auto stopped = inspect.terminate(10s);
  EXPECT_EQ(stopped.kind, sunfleet::process::ExitStatus::Kind::exited);
  EXPECT_EQ(stopped.value, 0) << read_all(dir() / "inspect.log");
  const std::string inspect_log = read_all(dir() / "inspect.log");
  {
    const rs::ReportStore read(store, rs::OpenMode::read_only);
    EXPECT_EQ(read.reports("e2e").size(), reports_before) << "the broken frames changed the reports";
  }

  const auto [code, output] =
      station_cli({"score", "--truth", (field_dir / "truth.json").string(), "--reports", store.string(), "--mission",
                   "e2e", "--json"},
                  dir() / "score.log", 30s);
  ASSERT_EQ(code, 0) << output;
  const auto line = output.find("{\"");
  ASSERT_NE(line, std::string::npos) << output;
  const nlohmann::json s = nlohmann::json::parse(output.substr(line, output.find('\n', line) - line));
  const auto& overall = s.at("overall");
  const double precision = overall.at("precision"), recall = overall.at("recall");
  const double median = s.at("median_error_m").is_null() ? 1e9 : s.at("median_error_m").get<double>();
  const double p95 = s.at("p95_error_m").is_null() ? 1e9 : s.at("p95_error_m").get<double>();
  std::cout << "seed " << seed << ": " << s.at("anomalies") << " anomalies, " << s.at("report_count")
            << " reports; precision " << precision << ", recall " << recall << ", F1 " << overall.at("f1")
            << "; localisation error median " << median << " m, p95 " << p95 << " m\n"
            << "station: " << inspect_log.substr(inspect_log.rfind("{\"detections\"")) << "\n";
  for (const auto& [cls, c] : s.at("classes").items()) std::cout << "  " << cls << ": " << c.dump() << "\n";
  RecordProperty("precision", std::to_string(precision));
  RecordProperty("recall", std::to_string(recall));
  RecordProperty("median_error_m", std::to_string(median));
  EXPECT_GE(recall, 0.95);
  EXPECT_GE(precision, 0.95);
  EXPECT_LE(median, 0.10);
}

}  // namespace
