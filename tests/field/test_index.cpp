// Point and ray lookups, against hand-worked cases and a brute-force scan of every row.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>

#include "sunfleet/field/generate.hpp"
#include "sunfleet/field/grid.hpp"
#include "sunfleet/field/index.hpp"
#include "sunfleet/test_support.hpp"

namespace sunfleet::field {
namespace {

constexpr double kPi = std::numbers::pi;

/// Two rows of 4 panels 1 m × 2 m, 25° tilt, 0.1 m gaps, low edge 0.6 m up, 5 m pitch.
Field two_rows() {
  Field f;
  const Row row{.origin = {0.0, 0.0},
                .direction = 0.0,
                .panels = 4,
                .panel_width = 1.0,
                .panel_length = 2.0,
                .tilt = 25.0 * kPi / 180.0,
                .gap = 0.1,
                .height = 0.6};
  f.rows = {row, row};
  f.rows[1].origin = {0.0, 5.0};
  return f;
}

/// The panel under xy by testing every panel's footprint polygon.
std::optional<PanelId> brute_force_at(const Field& f, const Eigen::Vector2d& xy) {
  for (std::size_t r = 0; r < f.rows.size(); ++r) {
    if (!contains(row_footprint(f.rows[r]), xy)) continue;
    for (int k = 1; k <= f.rows[r].panels; ++k) {
      const PanelId id{static_cast<int>(r) + 1, k};
      if (contains(panel(f, id).footprint(), xy)) return id;
    }
  }
  return std::nullopt;
}

TEST(FieldIndex, PointLookupFindsThePanelAndNothingInGapsAndAisles) {
  const Field f = two_rows();
  const FieldIndex index(f);
  const double c = std::cos(25.0 * kPi / 180.0);
  // Middle of panel 3 of row 2: u = 0.5, v = 1 (its ground point is v·cos tilt north of the edge).
  const auto hit = index.at({2.2 + 0.5, 5.0 + 1.0 * c});
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->id, (PanelId{2, 3}));
  EXPECT_NEAR(hit->uv.x(), 0.5, 1e-12);
  EXPECT_NEAR(hit->uv.y(), 1.0, 1e-12);
  EXPECT_NEAR(hit->point.z(), 0.6 + std::sin(25.0 * kPi / 180.0), 1e-12);
  EXPECT_FALSE(index.at({1.05, 1.0}));   // the gap between P01 and P02
  EXPECT_FALSE(index.at({2.0, 3.5}));    // the aisle between the rows
  EXPECT_FALSE(index.at({4.35, 1.0}));   // past the row's end (4 × 1 + 3 × 0.1 = 4.3 m)
  EXPECT_FALSE(index.at({-0.01, 1.0}));  // before its start
  EXPECT_FALSE(index.at({100.0, 100.0}));
  // Edges belong to the panel.
  const auto end = index.at({4.3, 2.0 * c});
  ASSERT_TRUE(end);
  EXPECT_EQ(end->id, (PanelId{1, 4}));
}

TEST(FieldIndex, RayLookupHitsTheNearestPanelAtTheDistanceOfTheGeometry) {
  const Field f = two_rows();
  const FieldIndex index(f);
  const double t = 25.0 * kPi / 180.0;
  // Straight down over row 1, panel 2, at v = 1.5: the surface is at 0.6 + 1.5 sin t.
  const Eigen::Vector2d ground(1.1 + 0.3, 1.5 * std::cos(t));
  const auto down = index.cast({ground.x(), ground.y(), 20.0}, {0.0, 0.0, -3.0});
  ASSERT_TRUE(down);
  EXPECT_EQ(down->panel.id, (PanelId{1, 2}));
  EXPECT_NEAR(down->distance, 20.0 - (0.6 + 1.5 * std::sin(t)), 1e-12);
  EXPECT_NEAR(down->panel.uv.x(), 0.3, 1e-12);
  EXPECT_NEAR(down->panel.uv.y(), 1.5, 1e-12);

  // A camera 15 m from a chosen panel point, looking at it obliquely, sees exactly that point.
  const Panel target = panel(f, {2, 4});
  const Eigen::Vector3d aim = target.point({0.7, 0.4});
  const Eigen::Vector3d camera = aim + 15.0 * Eigen::Vector3d(0.3, -0.2, 0.9).normalized();
  const auto oblique = index.cast(camera, aim - camera);
  ASSERT_TRUE(oblique);
  EXPECT_EQ(oblique->panel.id, (PanelId{2, 4}));
  EXPECT_NEAR(oblique->distance, 15.0, 1e-9);
  EXPECT_LT((oblique->panel.uv - Eigen::Vector2d(0.7, 0.4)).norm(), 1e-9);

  // Level with the middle of the panels (v = 1), a ray from the north meets row 2 first,
  // at the ground distance from y = 20 to the line v = 1 of row 2.
  const double z = 0.6 + std::sin(t);
  const auto level = index.cast({2.0, 20.0, z}, {0.0, -1.0, 0.0});
  ASSERT_TRUE(level);
  EXPECT_EQ(level->panel.id, (PanelId{2, 2}));
  EXPECT_NEAR(level->distance, 20.0 - (5.0 + std::cos(t)), 1e-9);
  // From the aisle, southwards, row 1.
  const auto from_aisle = index.cast({2.0, 3.0, z}, {0.0, -1.0, 0.0});
  ASSERT_TRUE(from_aisle);
  EXPECT_EQ(from_aisle->panel.id, (PanelId{1, 2}));
  EXPECT_NEAR(from_aisle->distance, 3.0 - std::cos(t), 1e-9);

  EXPECT_FALSE(index.cast({1.05, 1.0, 20.0}, {0.0, 0.0, -1.0}));  // through a gap
  EXPECT_FALSE(index.cast({2.0, 1.0, 20.0}, {0.0, 0.0, 1.0}));    // looking up
  EXPECT_FALSE(index.cast({2.0, 3.5, 20.0}, {0.0, 0.0, -1.0}));   // into the aisle
  EXPECT_THROW(index.cast({0.0, 0.0, 1.0}, Eigen::Vector3d::Zero()), std::invalid_argument);
}

TEST(FieldIndex, RefusesRowsWithBadNumbers) {
  Field f = two_rows();
  f.rows[1].panel_width = -1.0;
  try {
    FieldIndex index(f);
    FAIL() << "nothing thrown";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "field index: key \"rows[1].panel_width\" (row R02) must be in (0, 10] m, got -1");
  }
}

TEST(BoxGrid, AgreesWithAScanOfEveryBox) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> where(0.0, 100.0), size(0.1, 8.0);
  std::vector<Eigen::AlignedBox2d> boxes;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector2d lo(where(rng), where(rng));
    boxes.emplace_back(lo, lo + Eigen::Vector2d(size(rng), size(rng)));
  }
  const BoxGrid grid(boxes);
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    for (std::size_t j = i + 1; j < boxes.size(); ++j) pairs += boxes[i].intersects(boxes[j]);
  }
  const auto found = grid.overlapping_pairs();
  EXPECT_EQ(found.size(), pairs);
  for (const auto& [i, j] : found) EXPECT_TRUE(boxes[i].intersects(boxes[j]));

  for (int q = 0; q < 300; ++q) {
    const Eigen::Vector2d a(where(rng), where(rng));
    const Eigen::Vector2d b = q % 3 == 0 ? a : Eigen::Vector2d(where(rng), where(rng));
    const auto along = grid.along(a, b);
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      // Sample the segment densely: any sample inside a box must have that box reported.
      for (int s = 0; s <= 200; ++s) {
        if (boxes[i].contains(a + (b - a) * (s / 200.0))) {
          EXPECT_TRUE(std::binary_search(along.begin(), along.end(), i)) << "segment " << q;
          break;
        }
      }
    }
    const auto near = grid.near(a);
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      if (boxes[i].contains(a)) {
        EXPECT_NE(std::find(near.begin(), near.end(), i), near.end());
      }
    }
  }
}

TEST(FieldIndex, AnswersOneHundredThousandQueriesOnAQuarterMillionPanelsQuickly) {
  const Field f = generate(5000, 50, 0, 1).field;
  ASSERT_EQ(panel_count(f), 250000u);
  const auto t0 = std::chrono::steady_clock::now();
  const FieldIndex index(f);
  const auto t1 = std::chrono::steady_clock::now();

  Eigen::AlignedBox2d extent;
  for (const Row& row : f.rows) {
    for (const auto& p : row_footprint(row)) extent.extend(p);
  }
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(extent.min().x(), extent.max().x());
  std::uniform_real_distribution<double> uy(extent.min().y(), extent.max().y());
  constexpr int kQueries = 100000;
  std::vector<Eigen::Vector2d> points(kQueries);
  for (auto& p : points) p = {ux(rng), uy(rng)};

  int hits = 0, ray_hits = 0;
  const auto t2 = std::chrono::steady_clock::now();
  for (const auto& p : points) hits += index.at(p).has_value();
  const auto t3 = std::chrono::steady_clock::now();
  for (const auto& p : points) {
    ray_hits += index.cast({p.x(), p.y(), 30.0}, {0.05, -0.03, -1.0}).has_value();
  }
  const auto t4 = std::chrono::steady_clock::now();

  const auto ms = [](auto a, auto b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  };
  std::cout << "index of 5000 rows x 50 panels built in " << ms(t0, t1) << " ms; " << kQueries
            << " point lookups in " << ms(t2, t3) << " ms (" << hits << " on a panel), " << kQueries
            << " ray casts in " << ms(t3, t4) << " ms (" << ray_hits << " hits)\n";
  RecordProperty("point_lookups_ms", std::to_string(ms(t2, t3)));
  RecordProperty("ray_casts_ms", std::to_string(ms(t3, t4)));
  // A second for each at -O3; an instrumented build is given its slowdown on top.
  const double limit_ms = 1000.0 * sunfleet::test::time_scale();
  EXPECT_LT(ms(t2, t3), limit_ms);
  EXPECT_LT(ms(t3, t4), limit_ms);
  // The panels cover about 1 m² of each 1.02 m × 5 m of rows: hits are a fraction of the area.
  EXPECT_GT(hits, kQueries / 5);
  EXPECT_LT(hits, kQueries / 2);

  // The index agrees with a scan of every row and panel polygon.
  for (int q = 0; q < 300; ++q) {
    const auto fast = index.at(points[q]);
    const auto slow = brute_force_at(f, points[q]);
    ASSERT_EQ(fast.has_value(), slow.has_value()) << points[q].transpose();
    if (fast) {
      EXPECT_EQ(fast->id, *slow);
    }
  }
}

}  // namespace
}  // namespace sunfleet::field
