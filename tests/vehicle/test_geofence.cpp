#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "sunfleet/vehicle/geofence.hpp"

namespace sunfleet::vehicle {
namespace {

using Eigen::Vector2d;

/// 30 m × 20 m with a 10 m wide notch open to the north between x = 10 and 20 m, from
/// y = 8 m up: the same shape as data/field_u.json.
Geofence u_shape() {
  return Geofence({{0, 0}, {30, 0}, {30, 20}, {20, 20}, {20, 8}, {10, 8}, {10, 20}, {0, 20}});
}

std::string error_of(const nlohmann::json& j) {
  try {
    field_limits_from_json(j, "field.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Geofence, ConvexPolygonContainsItsInteriorOnly) {
  const Geofence square({{0, 0}, {10, 0}, {10, 10}, {0, 10}});
  EXPECT_TRUE(square.contains(Vector2d(5, 5)));
  EXPECT_TRUE(square.contains(Vector2d(0.01, 9.99)));
  EXPECT_FALSE(square.contains(Vector2d(-0.01, 5)));
  EXPECT_FALSE(square.contains(Vector2d(5, 10.01)));
  EXPECT_FALSE(square.contains(Vector2d(20, 20)));
  // The winding does not matter.
  const Geofence clockwise({{0, 0}, {0, 10}, {10, 10}, {10, 0}});
  EXPECT_TRUE(clockwise.contains(Vector2d(5, 5)));
  EXPECT_FALSE(clockwise.contains(Vector2d(11, 5)));
}

TEST(Geofence, ConcavePolygonExcludesItsNotch) {
  const Geofence fence = u_shape();
  EXPECT_TRUE(fence.contains(Vector2d(5, 15)));    // west arm
  EXPECT_TRUE(fence.contains(Vector2d(25, 15)));   // east arm
  EXPECT_TRUE(fence.contains(Vector2d(15, 4)));    // the base that joins them
  EXPECT_FALSE(fence.contains(Vector2d(15, 15)));  // the notch
  EXPECT_FALSE(fence.contains(Vector2d(15, 8.1)));
  EXPECT_TRUE(fence.contains(Vector2d(15, 7.9)));
  // A ray from the notch crosses four edges: the even-odd count must still say outside.
  EXPECT_FALSE(fence.contains(Vector2d(12, 19.9)));
  EXPECT_FALSE(fence.contains(Vector2d(35, 5)));
}

TEST(Geofence, EdgesAndVerticesCountAsInside) {
  const Geofence fence = u_shape();
  EXPECT_TRUE(fence.contains(Vector2d(15, 8)));   // the notch's floor
  EXPECT_TRUE(fence.contains(Vector2d(20, 14)));  // its east wall
  EXPECT_TRUE(fence.contains(Vector2d(30, 20)));  // a vertex
  EXPECT_TRUE(fence.contains(Vector2d(0, 10)));
}

TEST(Geofence, UnboundedByDefault) {
  const Geofence none;
  EXPECT_FALSE(none.bounded());
  EXPECT_TRUE(none.contains(Vector2d(1e6, -1e6)));
  EXPECT_TRUE(none.altitude_ok(0.5));
  EXPECT_TRUE(none.altitude_ok(60.0));
  EXPECT_FALSE(none.altitude_ok(0.4));
  EXPECT_FALSE(none.altitude_ok(60.1));
}

TEST(Geofence, RejectsDegeneratePolygonsAndLimits) {
  EXPECT_THROW(Geofence({{0, 0}, {1, 0}}), std::invalid_argument);
  EXPECT_THROW(Geofence({{0, 0}, {1, 1}, {2, 2}}), std::invalid_argument);
  EXPECT_THROW(Geofence({{0, 0}, {1, 0}, {0, std::numeric_limits<double>::quiet_NaN()}}),
               std::invalid_argument);
  EXPECT_THROW(Geofence({{0, 0}, {1, 0}, {0, 1}}, {.min_m = 5.0, .max_m = 2.0}),
               std::invalid_argument);
}

TEST(FieldLimits, ReadsGeofenceHomeAndAltitudeAndIgnoresOtherKeys) {
  const FieldLimits f =
      load_field_limits(std::filesystem::path(SUNFLEET_TEST_DATA_DIR) / "field_u.json");
  ASSERT_TRUE(f.geofence.bounded());
  EXPECT_EQ(f.geofence.vertices().size(), 8U);
  EXPECT_FALSE(f.geofence.contains(Vector2d(15, 15)));
  ASSERT_TRUE(f.home.has_value());
  EXPECT_EQ(*f.home, Vector2d(2, 2));
  EXPECT_EQ(f.geofence.altitude().min_m, 1.0);
  EXPECT_EQ(f.geofence.altitude().max_m, 40.0);
}

TEST(FieldLimits, DefaultsWithoutOptionalKeys) {
  const FieldLimits f = field_limits_from_json(
      nlohmann::json::parse(R"({"geofence": [[0, 0], [4, 0], [0, 4]]})"), "field.json");
  EXPECT_FALSE(f.home.has_value());
  EXPECT_EQ(f.geofence.altitude().min_m, AltitudeLimits{}.min_m);
  EXPECT_EQ(f.geofence.altitude().max_m, AltitudeLimits{}.max_m);
}

TEST(FieldLimits, ErrorsNameTheFileAndTheKey) {
  using nlohmann::json;
  EXPECT_EQ(error_of(json::parse(R"({"rows": []})")), "field.json: key \"geofence\" is missing");
  const std::string vertex = error_of(json::parse(R"({"geofence": [[0, 0], [4, "x"], [0, 4]]})"));
  EXPECT_NE(vertex.find("field.json: key \"geofence[1]\""), std::string::npos) << vertex;
  const std::string few = error_of(json::parse(R"({"geofence": [[0, 0], [4, 0]]})"));
  EXPECT_NE(few.find("field.json: geofence needs at least 3 vertices"), std::string::npos) << few;
  const std::string home =
      error_of(json::parse(R"({"geofence": [[0, 0], [4, 0], [0, 4]], "home": [5, 5]})"));
  EXPECT_NE(home.find("key \"home\" [5, 5] is outside the geofence"), std::string::npos) << home;
  const std::string alt =
      error_of(json::parse(R"({"geofence": [[0, 0], [4, 0], [0, 4]], "altitude_limits": [3, 40]})"));
  EXPECT_NE(alt.find("key \"altitude_limits\" must be an object"), std::string::npos)
      << alt;
}

TEST(FieldLimits, UnreadableFilesAreNamed) {
  const auto dir = std::filesystem::temp_directory_path() / "sunfleet_test_geofence";
  std::filesystem::create_directories(dir);
  const auto broken = dir / "broken.json";
  std::ofstream(broken) << "{\"geofence\": [[0, 0], ";
  try {
    load_field_limits(broken);
    ADD_FAILURE() << "a truncated file was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(broken.string() + ": not valid JSON"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(load_field_limits(dir / "missing.json"), std::invalid_argument);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sunfleet::vehicle
