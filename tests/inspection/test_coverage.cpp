// Coverage per frame and per mission, through a real store.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "sunfleet/field/generate.hpp"
#include "sunfleet/inspection/coverage.hpp"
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

}  // namespace
