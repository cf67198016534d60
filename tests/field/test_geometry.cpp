// Panel geometry, ids and polygons, against positions worked out by hand.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "sunfleet/field/field.hpp"
#include "sunfleet/field/index.hpp"
#include "sunfleet/field/polygon.hpp"

namespace sunfleet::field {
namespace {

constexpr double kPi = std::numbers::pi;

void expect_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected,
                 double tol = 1e-12) {
  EXPECT_LT((actual - expected).norm(), tol)
      << "got " << actual.transpose() << ", expected " << expected.transpose();
}

Row flat_row() {
  return {.origin = {10.0, 20.0},
          .direction = 0.0,
          .panels = 3,
          .panel_width = 1.0,
          .panel_length = 2.0,
          .tilt = 0.0,
          .gap = 0.1,
          .height = 0.5};
}

TEST(PanelGeometry, FlatRowRunningEastHasItsCornersWhereTheyAreMeasured) {
  const Panel p = make_panel(flat_row(), 1, 2);
  // Panel 2 starts one panel width and one gap along the row.
  const auto c = p.corners();
  expect_near(c[0], {11.1, 20.0, 0.5});
  expect_near(c[1], {12.1, 20.0, 0.5});
  expect_near(c[2], {12.1, 22.0, 0.5});
  expect_near(c[3], {11.1, 22.0, 0.5});
  expect_near(p.plane().normal, Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(row_length(flat_row()), 3 * 1.0 + 2 * 0.1, 1e-12);
  EXPECT_NEAR(signed_area(p.footprint()), 2.0, 1e-12);
}

TEST(PanelGeometry, TiltRaisesTheUpperEdgeAndShortensTheFootprint) {
  Row row = flat_row();
  row.tilt = 30.0 * kPi / 180.0;
  const Panel p = make_panel(row, 1, 1);
  const auto c = p.corners();
  // Upper edge higher by length·sin(tilt) = 1 m; ground depth 2·cos 30° = √3 m, that is
  // shorter by length·(1 − cos tilt).
  EXPECT_NEAR(c[3].z() - c[0].z(), 2.0 * 0.5, 1e-12);
  EXPECT_NEAR(c[2].z() - c[1].z(), 1.0, 1e-12);
  EXPECT_NEAR(2.0 - (c[3].y() - c[0].y()), 2.0 * (1.0 - std::sqrt(3.0) / 2.0), 1e-12);
  expect_near(c[0], {10.0, 20.0, 0.5});
  expect_near(c[2], {11.0, 20.0 + std::sqrt(3.0), 1.5});
  // A row running east faces south and up.
  expect_near(p.plane().normal, {0.0, -0.5, std::sqrt(3.0) / 2.0});
  EXPECT_NEAR(signed_area(p.footprint()), std::sqrt(3.0), 1e-12);
  const Eigen::AlignedBox3d box = row_bounds(row);
  EXPECT_NEAR(box.max().z(), 1.5, 1e-12);
  EXPECT_NEAR(box.sizes().y(), std::sqrt(3.0), 1e-12);
}

TEST(PanelGeometry, RowRunningNorthRisesToTheWestAndFacesEast) {
  Row row = flat_row();
  row.direction = kPi / 2.0;
  row.tilt = 0.4;
  const Panel p = make_panel(row, 1, 3);
  // Panel 3 starts 2.2 m north of the origin; its upper edge lies west of its lower one.
  expect_near(p.origin, {10.0, 22.2, 0.5});
  expect_near(p.corners()[3], {10.0 - 2.0 * std::cos(0.4), 22.2, 0.5 + 2.0 * std::sin(0.4)});
  expect_near(p.plane().normal, {std::sin(0.4), 0.0, std::cos(0.4)});
}

TEST(PanelGeometry, PointToPanelToPointRoundTripsOnARotatedTiltedRow) {
  Field field;
  field.rows = {{.origin = {-3.0, 7.0},
                 .direction = 0.7,
                 .panels = 8,
                 .panel_width = 1.1,
                 .panel_length = 1.7,
                 .tilt = 0.45,
                 .gap = 0.03,
                 .height = 0.8}};
  const FieldIndex index(field);
  for (int k = 1; k <= 8; ++k) {
    const Panel p = panel(field, {1, k});
    for (const Eigen::Vector2d& uv : {Eigen::Vector2d(0.01, 0.01), Eigen::Vector2d(0.55, 0.85),
                                      Eigen::Vector2d(1.09, 1.69), Eigen::Vector2d(0.3, 1.2)}) {
      const Eigen::Vector3d point = p.point(uv);
      EXPECT_LT((p.uv(point) - uv).norm(), 1e-9);
      const auto hit = index.locate(point);
      ASSERT_TRUE(hit) << "panel " << k << " uv " << uv.transpose();
      EXPECT_EQ(hit->id, (PanelId{1, k}));
      EXPECT_LT((hit->uv - uv).norm(), 1e-9);
      EXPECT_LT((hit->point - point).norm(), 1e-9);
      const auto below = index.at(point.head<2>());
      ASSERT_TRUE(below);
      EXPECT_EQ(below->id, (PanelId{1, k}));
      EXPECT_LT((below->point - point).norm(), 1e-9);
    }
  }
  // 5 cm above the surface is found only with a tolerance that covers it.
  const Panel p = panel(field, {1, 4});
  const Eigen::Vector3d above = p.point({0.5, 0.5}) + 0.05 * p.plane().normal;
  EXPECT_FALSE(index.locate(above));
  const auto hit = index.locate(above, 0.06);
  ASSERT_TRUE(hit);
  EXPECT_LT((hit->uv - Eigen::Vector2d(0.5, 0.5)).norm(), 1e-9);
}

TEST(PanelIds, AreZeroPaddedAndRoundTrip) {
  EXPECT_EQ(to_string(PanelId{3, 17}), "R03-P17");
  EXPECT_EQ(to_string(PanelId{1, 1}), "R01-P01");
  EXPECT_EQ(to_string(PanelId{104, 7}), "R104-P07");
  EXPECT_EQ(row_name(9), "R09");
  for (const PanelId id : {PanelId{1, 1}, PanelId{3, 17}, PanelId{99, 100}, PanelId{4999, 50}}) {
    EXPECT_EQ(parse_panel_id(to_string(id)), id);
  }
  for (const char* bad : {"", "R3-P17", "R03P17", "R00-P01", "R03-P17x", "r03-p17", "R03-P",
                          "R-03-P17", "R03-P0017", "R99999999999-P01"}) {
    EXPECT_FALSE(parse_panel_id(bad)) << bad;
  }
}

TEST(PanelIds, AMissingPanelIsNamedWithTheFieldsExtent) {
  Field field;
  field.rows = {flat_row(), flat_row()};
  EXPECT_TRUE(has_panel(field, {2, 3}));
  EXPECT_FALSE(has_panel(field, {2, 4}));
  EXPECT_FALSE(has_panel(field, {0, 1}));
  EXPECT_EQ(panel_count(field), 6u);
  try {
    panel(field, {9, 2});
    FAIL() << "nothing thrown";
  } catch (const std::out_of_range& e) {
    EXPECT_STREQ(e.what(), "panel R09-P02 does not exist (the field has 2 rows)");
  }
  try {
    panel(field, {2, 4});
    FAIL() << "nothing thrown";
  } catch (const std::out_of_range& e) {
    EXPECT_STREQ(e.what(), "panel R02-P04 does not exist (row R02 has 3 panels)");
  }
}

TEST(Polygons, ConcaveContainmentSeesANotchThatNoCornerShows) {
  // A square with a notch from the top edge down to (5, 5).
  const Polygon fence{{0, 0}, {10, 0}, {10, 10}, {5.5, 10}, {5, 5}, {4.5, 10}, {0, 10}};
  EXPECT_TRUE(shape_problems(fence, "fence").empty());
  const Polygon across_the_notch{{1, 4}, {9, 4}, {9, 6}, {1, 6}};
  for (const auto& corner : across_the_notch) EXPECT_TRUE(contains(fence, corner));
  EXPECT_FALSE(lies_within(across_the_notch, fence));
  const Polygon below_the_notch{{1, 1}, {9, 1}, {9, 4}, {1, 4}};
  EXPECT_TRUE(lies_within(below_the_notch, fence));
  EXPECT_TRUE(contains(fence, {0.0, 3.0}));  // on the boundary
  EXPECT_FALSE(contains_strictly(fence, {0.0, 3.0}));
  EXPECT_FALSE(contains(fence, {5.0, 8.0}));  // in the notch
  EXPECT_NEAR(signed_area(fence), 100.0 - 0.5 * 1.0 * 5.0, 1e-12);
}

TEST(Polygons, ConvexIntersectionAndMeetingInteriors) {
  const Polygon a{{0, 0}, {4, 0}, {4, 2}, {0, 2}};
  const Polygon b{{3, 1}, {7, 1}, {7, 5}, {3, 5}};
  const Polygon common = intersect_convex(a, b);
  EXPECT_NEAR(signed_area(common), 1.0, 1e-12);
  EXPECT_LT((centroid(common) - Eigen::Vector2d(3.5, 1.5)).norm(), 1e-12);
  EXPECT_TRUE(interiors_meet(a, b));
  const Polygon touching{{4, 0}, {6, 0}, {6, 2}, {4, 2}};
  EXPECT_FALSE(interiors_meet(a, touching));
  EXPECT_NEAR(std::abs(signed_area(intersect_convex(a, touching))), 0.0, 1e-12);
  EXPECT_TRUE(interiors_meet(a, a));
}

TEST(Polygons, ShapeProblemsNameWhatIsWrong) {
  EXPECT_EQ(shape_problems({{0, 0}, {1, 1}}, "geofence"),
            std::vector<std::string>{"geofence has 2 vertices, needs at least 3"});
  EXPECT_EQ(shape_problems({{0, 0}, {1, 1}, {2, 2}}, "geofence"),
            std::vector<std::string>{"geofence encloses no area"});
  const auto bowtie = shape_problems({{0, 0}, {2, 2}, {2, 0}, {0, 2}}, "no_fly_zones[0]");
  ASSERT_EQ(bowtie.size(), 1u);
  EXPECT_EQ(bowtie[0],
            "no_fly_zones[0] is not simple: its edges from vertex 0 and from vertex 2 meet");
  const auto nan = shape_problems({{0, 0}, {std::nan(""), 1}, {2, 0}}, "geofence");
  ASSERT_EQ(nan.size(), 1u);
  EXPECT_EQ(nan[0], "geofence[1] is not finite: [nan, 1]");
}

}  // namespace
}  // namespace sunfleet::field
