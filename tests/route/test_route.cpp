// The router: straight legs when they are clear, detours around the no-fly zones otherwise.
#include <gtest/gtest.h>

#include <sunfleet/field/generate.hpp>
#include <sunfleet/route/route.hpp>

namespace sr = sunfleet::route;
namespace sf = sunfleet::field;

namespace {

TEST(Router, GoesStraightWhenClearAndAroundAZoneOtherwise) {
  sf::Field f = sf::generate(2, 4, 0, 1).field;
  f.no_fly_zones = {{{0.0, -10.0}, {4.0, -10.0}, {4.0, -6.0}, {0.0, -6.0}}};
  const sr::Router router(f, 1.0);
  EXPECT_EQ(router.route({-5.0, -8.0}, {-5.0, 0.0}).size(), 1u);
  const auto path = router.route({-4.0, -8.0}, {8.0, -8.0});
  ASSERT_GE(path.size(), 2u);
  Eigen::Vector2d at(-4.0, -8.0);
  double length = 0.0;
  for (const Eigen::Vector2d& p : path) {
    EXPECT_FALSE(sr::segment_enters(f.no_fly_zones[0], at, p));
    length += (p - at).norm();
    at = p;
  }
  EXPECT_GT(length, 12.0);
  EXPECT_LT(length, 12.0 + 2 * (2.0 + 1.0) + 1.0);  // over the zone's half-height plus clearance, twice
  EXPECT_FALSE(router.clear({-4.0, -8.0}, {8.0, -8.0}));
  EXPECT_FALSE(router.clear({0.0, 0.0}, {100.0, 0.0}));                      // leaves the fence
  EXPECT_THROW(router.route({2.0, -8.0}, {8.0, -8.0}), std::runtime_error);  // starts inside the zone
}

}  // namespace
