#include <gtest/gtest.h>

#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>

#include "sunfleet/field/io.hpp"
#include "sunfleet/vehicle/geofence.hpp"

namespace sunfleet::vehicle {
namespace {

using Eigen::Vector2d;

/// 30 m × 20 m with a 10 m wide notch open to the north between x = 10 and 20 m, from
/// y = 8 m up: the same shape as data/field_u.json.
Geofence u_shape() {
  return Geofence({{0, 0}, {30, 0}, {30, 20}, {20, 20}, {20, 8}, {10, 8}, {10, 20}, {0, 20}});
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

TEST(FieldLimits, TakesGeofenceZonesHomeAndAltitudeFromTheField) {
  const FieldLimits f =
      field_limits(field::load_field(std::filesystem::path(SUNFLEET_TEST_DATA_DIR) / "field_u.json"));
  ASSERT_TRUE(f.geofence.bounded());
  EXPECT_EQ(f.geofence.vertices().size(), 8U);
  EXPECT_FALSE(f.geofence.contains(Vector2d(15, 15)));
  EXPECT_EQ(f.home, Vector2d(2, 2));
  EXPECT_EQ(f.geofence.altitude().min_m, 1.0);
  EXPECT_EQ(f.geofence.altitude().max_m, 40.0);
  ASSERT_EQ(f.geofence.no_fly_zones().size(), 1U);
  EXPECT_EQ(f.geofence.no_fly_zone_at(Vector2d(26, 14)), 0U);
  EXPECT_FALSE(f.geofence.no_fly_zone_at(Vector2d(23, 14)));
  EXPECT_FALSE(f.geofence.no_fly_zone_at(Vector2d(24, 14))) << "a zone's edge may be flown along";
}

TEST(Geofence, RejectsDegenerateNoFlyZones) {
  try {
    Geofence({{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {}, {{{1, 1}, {2, 2}}});
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no-fly zone 0 needs at least 3 vertices"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sunfleet::vehicle
