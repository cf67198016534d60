// Coverage per frame and per mission, through a real store.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "sunfleet/field/generate.hpp"
#include "sunfleet/inspection/coverage.hpp"
#include "sunfleet/inspection/exports.hpp"
#include "sunfleet/test_files.hpp"

namespace {

namespace sf = sunfleet::field;
namespace sc = sunfleet::camera;
namespace rs = sunfleet::report_store;
using sunfleet::inspection::covered_panels;
using sunfleet::inspection::mission_coverage;

const sc::Intrinsics kCamera = sc::from_fov(640, 480, 1.0);

TEST(Coverage, AFrameCoversThePanelsItShowsWholeAtTheRequiredResolution) {
  const sf::GeneratedField g = sf::generate(2, 10, 0, 1);
  // Over the middle of row 1 at ~6 m above its panels, heading north: 6 m / 586 px ≈ 1 cm/px,
  // stretched by the 25° tilt; the image reaches about 6 m along the row at the panels' top edge,
  // so four panels whole and parts of two more.
  const sc::Pose pose{.position = {5.1, 0.9, 7.0}, .attitude = {0, 0, M_PI / 2}};
  const auto covered = covered_panels(g.field, kCamera, pose, 12.5, {.required_gsd_m = 0.03, .margin_px = 2});
  ASSERT_EQ(covered.size(), 4u);
  for (const auto& s : covered) {
    EXPECT_EQ(s.panel.row, 1);
    EXPECT_DOUBLE_EQ(s.stamp_s, 12.5);
    EXPECT_GT(s.gsd_m_per_px, 0.008);
    EXPECT_LT(s.gsd_m_per_px, 0.014);
  }
  EXPECT_TRUE(covered_panels(g.field, kCamera, pose, 12.5, {.required_gsd_m = 0.008}).empty())
      << "too coarse for an 8 mm/px requirement";
}

TEST(Coverage, TheMissionCoverageIsWhatTheStoreHasAgainstEveryPanelOfTheField) {
  const sf::GeneratedField g = sf::generate(2, 10, 0, 1);
  const auto dir = std::filesystem::path(SUNFLEET_ARTIFACT_DIR) / "inspection";
  std::filesystem::create_directories(dir);
  const auto file = dir / "coverage.db";
  sunfleet::test::remove_database(file);
  rs::ReportStore store(file);
  store.record_mission({.id = "m1", .name = "m1", .field_name = g.field.name});
  const sc::Pose pose{.position = {5.1, 0.9, 5.0}, .attitude = {0, 0, M_PI / 2}};
  const auto covered = covered_panels(g.field, kCamera, pose, 1.0);
  store.mark_panels_seen("m1", covered);
  store.mark_panels_seen("m1", covered);
  const auto c = mission_coverage(store, "m1", g.field);
  EXPECT_EQ(c.panels, 20u);
  EXPECT_EQ(c.seen.size(), covered.size());
  EXPECT_EQ(c.missing.size(), 20u - covered.size());
  EXPECT_EQ(c.seen.front().times_seen, 2);
  EXPECT_NEAR(c.fraction(), static_cast<double>(covered.size()) / 20.0, 1e-12);
  EXPECT_FALSE(c.complete());
}

TEST(Coverage, TheCsvSinglesOutThePanelsNoLineCouldReachWithTheirReason) {
  const sf::GeneratedField g = sf::generate(1, 4, 0, 1);
  sunfleet::inspection::Coverage c;
  c.panels = 4;
  c.seen = {{.panel = {1, 1}, .first_seen_s = 3.5, .best_gsd_m_per_px = 0.02, .times_seen = 2}};
  const std::vector<rs::UnreachablePanel> unreachable{{.panel = {1, 3}, .reason = "under no-fly zone 1"},
                                                      {.panel = {1, 4}, .reason = "beside no-fly zone 0, \"a\""}};
  EXPECT_EQ(sunfleet::inspection::coverage_csv(g.field, c, unreachable),
            "panel_id,seen,first_seen_s,best_gsd_m_per_px,times_seen,unreachable\r\n"
            "R01-P01,1,3.5,0.02,2,\r\n"
            "R01-P02,0,,,0,\r\n"
            "R01-P03,0,,,0,under no-fly zone 1\r\n"
            "R01-P04,0,,,0,\"beside no-fly zone 0, \"\"a\"\"\"\r\n");
}

}  // namespace
