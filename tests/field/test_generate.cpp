// generate(): reproducible, complete, inside its own limits and physically sensible.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <sstream>

#include "sunfleet/field/generate.hpp"
#include "sunfleet/field/io.hpp"

namespace sunfleet::field {
namespace {

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("sunfleet-field-" + std::to_string(::getpid()) + "-" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(Generate, TheSameSeedWritesTheSameFilesAndAnotherSeedOtherAnomalies) {
  const auto a = scratch("seed-a"), b = scratch("seed-b");
  write_generated(a, generate(6, 20, 30, 42));
  write_generated(b, generate(6, 20, 30, 42));
  EXPECT_EQ(slurp(a / "field.json"), slurp(b / "field.json"));
  EXPECT_EQ(slurp(a / "truth.json"), slurp(b / "truth.json"));
  EXPECT_FALSE(slurp(a / "truth.json").empty());
  const GeneratedField other = generate(6, 20, 30, 43);
  EXPECT_NE(to_json(other.truth).dump(), nlohmann::json::parse(slurp(a / "truth.json")).dump());
  // What was written loads back to the same field and truth.
  const Field loaded = load_field(a / "field.json");
  EXPECT_EQ(to_json(loaded), to_json(generate(6, 20, 30, 42).field));
  EXPECT_EQ(to_json(load_truth(a / "truth.json", loaded)), to_json(generate(6, 20, 30, 42).truth));
  std::filesystem::remove_all(a);
  std::filesystem::remove_all(b);
}

TEST(Generate, EveryClassAppearsWhenThereAreFourAnomalies) {
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    std::set<AnomalyClass> classes;
    for (const Anomaly& a : generate(3, 5, 4, seed).truth.anomalies)
      classes.insert(a.anomaly_class);
    EXPECT_EQ(classes, (std::set<AnomalyClass>{AnomalyClass::soiling, AnomalyClass::crack,
                                               AnomalyClass::bird, AnomalyClass::hot_spot}))
        << "seed " << seed;
  }
}

TEST(Generate, PanelsLieInsideTheFenceAndOutsideTheNoFlyZoneAndHomeIsClear) {
  for (const auto& [rows, panels] : {std::pair{1, 1}, std::pair{4, 12}, std::pair{57, 23}}) {
    const Field f = generate(rows, panels, 0, 5).field;
    // The fence is an axis-aligned rectangle: compare corner coordinates directly.
    Eigen::AlignedBox2d fence;
    for (const auto& v : f.geofence) fence.extend(v);
    ASSERT_EQ(f.no_fly_zones.size(), 1u);
    for (std::size_t r = 0; r < f.rows.size(); ++r) {
      for (int k = 1; k <= f.rows[r].panels; ++k) {
        const Panel p = panel(f, {static_cast<int>(r) + 1, k});
        for (const auto& corner : p.footprint()) {
          EXPECT_GE(corner.x() - fence.min().x(), 15.0 - 1e-9);
          EXPECT_GE(corner.y() - fence.min().y(), 15.0 - 1e-9);
          EXPECT_GE(fence.max().x() - corner.x(), 15.0 - 1e-9);
          EXPECT_GE(fence.max().y() - corner.y(), 15.0 - 1e-9);
        }
        EXPECT_FALSE(interiors_meet(p.footprint(), f.no_fly_zones[0])) << to_string(p.id);
      }
    }
    EXPECT_TRUE(fence.contains(f.home.head<2>()));
    EXPECT_FALSE(contains(f.no_fly_zones[0], f.home.head<2>()));
    EXPECT_TRUE(validate(f).empty()) << validate(f).front();
  }
}

TEST(Generate, RowsNeitherOverlapNorShadeEachOtherAtTwentyDegreesSun) {
  const Field f = generate(60, 30, 0, 1).field;
  std::size_t neighbours = 0;
  for (std::size_t i = 0; i < f.rows.size(); ++i) {
    const Polygon a = row_footprint(f.rows[i]);
    for (std::size_t j = i + 1; j < f.rows.size(); ++j) {
      const Polygon b = row_footprint(f.rows[j]);
      const Polygon common = intersect_convex(a, b);
      EXPECT_TRUE(common.empty() || std::abs(signed_area(common)) < 1e-9) << i << " " << j;
      // The row behind (north, same column) must be beyond the shadow of this row's top edge
      // with the sun due south at 20° elevation.
      if (f.rows[j].origin.x() == f.rows[i].origin.x() &&
          f.rows[j].origin.y() > f.rows[i].origin.y() &&
          f.rows[j].origin.y() - f.rows[i].origin.y() < 6.0) {
        const Eigen::AlignedBox3d front = row_bounds(f.rows[i]);
        // The sun's ray over the top edge comes down to the next row's low edge height
        // (z_top − h) / tan 20° further north; the low edge must stand beyond that.
        const double tan_sun = std::tan(20.0 * std::numbers::pi / 180.0);
        const double reach = (front.max().z() - f.rows[j].height) / tan_sun;
        const double aisle = f.rows[j].origin.y() - front.max().y();
        EXPECT_GT(aisle, reach) << "rows " << i + 1 << " and " << j + 1;
        ++neighbours;
      }
    }
  }
  EXPECT_GT(neighbours, 50u);
  EXPECT_TRUE(validate(f).empty());
}

TEST(Generate, ALargeFieldIsRoughlySquareAndValid) {
  const auto t0 = std::chrono::steady_clock::now();
  const GeneratedField g = generate(5000, 50, 200, 9);
  const auto t1 = std::chrono::steady_clock::now();
  const auto problems = validate(g.field);
  const auto t2 = std::chrono::steady_clock::now();
  EXPECT_TRUE(problems.empty()) << problems.front();
  EXPECT_TRUE(validate(g.truth, g.field).empty());
  Eigen::AlignedBox2d extent;
  for (const Row& row : g.field.rows) {
    for (const auto& p : row_footprint(row)) extent.extend(p);
  }
  const double aspect = extent.sizes().x() / extent.sizes().y();
  const auto ms = [](auto a, auto b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  };
  std::cout << "5000 x 50 field: " << extent.sizes().x() << " m x " << extent.sizes().y()
            << " m, generated in " << ms(t0, t1) << " ms, validated in " << ms(t1, t2) << " ms\n";
  EXPECT_GT(aspect, 0.5);
  EXPECT_LT(aspect, 2.0);
}

TEST(Generate, AnomaliesAreShapedByClassOnAMillimetreGridAndApart) {
  const GeneratedField g = generate(4, 6, 60, 11);
  ASSERT_EQ(g.truth.anomalies.size(), 60u);
  EXPECT_TRUE(validate(g.truth, g.field).empty()) << validate(g.truth, g.field).front();
  std::map<PanelId, std::vector<const Anomaly*>> by_panel;
  std::set<std::string> ids;
  for (const Anomaly& a : g.truth.anomalies) {
    ids.insert(a.id);
    by_panel[a.panel].push_back(&a);
    for (const double x : {a.position.x(), a.position.y(), a.size.x(), a.size.y()}) {
      EXPECT_NEAR(x * 1000.0, std::round(x * 1000.0), 1e-6) << a.id;
    }
    EXPECT_GE(a.severity, 0.2);
    EXPECT_LE(a.severity, 1.0);
    const Eigen::Vector2d lo = a.position - a.size / 2.0, hi = a.position + a.size / 2.0;
    EXPECT_GE(lo.minCoeff(), -1e-9) << a.id;
    EXPECT_LE(hi.x(), 1.0 + 1e-9) << a.id;
    EXPECT_LE(hi.y(), 2.0 + 1e-9) << a.id;
    switch (a.anomaly_class) {
      case AnomalyClass::soiling:
        EXPECT_LE(a.position.y(), 2.0 / 3.0 + 1e-9) << a.id << " sand sits in the lower third";
        break;
      case AnomalyClass::crack:
        EXPECT_GE(a.size.maxCoeff() / a.size.minCoeff(), 5.0) << a.id << " a crack is thin";
        break;
      case AnomalyClass::bird: {
        const double to_edge = std::min({lo.x(), lo.y(), 1.0 - hi.x(), 2.0 - hi.y()});
        EXPECT_LE(to_edge, 0.05 + 1e-9) << a.id << " droppings gather at an edge";
        break;
      }
      case AnomalyClass::hot_spot:
        EXPECT_LE(a.size.maxCoeff(), 0.2 + 1e-9) << a.id << " about one cell";
        break;
      case AnomalyClass::other:
        ADD_FAILURE() << a.id << " OTHER is never generated";
    }
  }
  EXPECT_EQ(ids.size(), 60u);
  EXPECT_EQ(*ids.begin(), "a01");
  for (const auto& [id, list] : by_panel) {
    for (std::size_t i = 0; i < list.size(); ++i) {
      for (std::size_t j = i + 1; j < list.size(); ++j) {
        const Eigen::Vector2d gap = (list[i]->position - list[j]->position).cwiseAbs() -
                                    (list[i]->size + list[j]->size) / 2.0;
        EXPECT_GE(gap.maxCoeff(), 0.05 - 1e-9) << list[i]->id << " and " << list[j]->id;
      }
    }
  }
}

TEST(Generate, RejectsImpossibleRequestsByName) {
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("nothing thrown");
  };
  EXPECT_EQ(message([] { generate(0, 5, 1, 1); }), "generate: rows must be in [1, 100000], got 0");
  EXPECT_EQ(message([] { generate(2, -1, 1, 1); }),
            "generate: panels per row must be in [1, 10000], got -1");
  EXPECT_EQ(message([] { generate(2, 2, -3, 1); }),
            "generate: anomalies must be 0 or more, got -3");
  EXPECT_THROW(generate(1, 1, 200, 1), std::runtime_error);
  EXPECT_NE(message([] { generate(1, 1, 200, 1); }).find("no room for anomaly"), std::string::npos);
}

}  // namespace
}  // namespace sunfleet::field
