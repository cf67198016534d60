// Geolocation: pixels of a tilted camera back onto the tilted panels.

#include <gtest/gtest.h>

#include "sunfleet/camera/camera.hpp"
#include "sunfleet/field/generate.hpp"
#include "sunfleet/field/index.hpp"
#include "sunfleet/inspection/geolocate.hpp"

namespace {

namespace sf = sunfleet::field;
namespace sc = sunfleet::camera;
using sunfleet::inspection::geolocate;

const sc::Intrinsics kCamera = sc::from_fov(640, 480, 1.0);

TEST(Geolocate, APixelFromARolledAndPitchedCameraLandsOnItsPanelWithin2cm) {
  const sf::GeneratedField g = sf::generate(3, 6, 0, 1);
  const sf::FieldIndex index(g.field);
  // Over row 2 at about 4 m above the panels, banked and pitched as in a turn in wind.
  const sc::Pose pose{.position = {3.4, 5.9, 5.0}, .attitude = {0.09, -0.07, 0.35}};
  int checked = 0;
  for (const int i : {1, 2, 3, 4, 5}) {
    const sf::Panel panel = sf::make_panel(g.field.rows[1], 2, i);
    for (const Eigen::Vector2d& uv : {Eigen::Vector2d(0.5, 1.0), Eigen::Vector2d(0.1, 0.2), Eigen::Vector2d(0.93, 1.85)}) {
      const auto pixel = sc::project(kCamera, pose, panel.point(uv));
      ASSERT_TRUE(pixel);
      if (pixel->x() < 0 || pixel->y() < 0 || pixel->x() > kCamera.width || pixel->y() > kCamera.height) continue;
      const auto hit = geolocate(index, kCamera, pose, *pixel);
      ASSERT_TRUE(hit) << sf::to_string(panel.id) << " uv " << uv.transpose();
      EXPECT_EQ(hit->id, panel.id);
      EXPECT_LT((hit->uv - uv).norm(), 0.02);
      EXPECT_LT((hit->point - panel.point(uv)).norm(), 0.02);
      ++checked;
    }
  }
  EXPECT_GE(checked, 9) << "the pose should see most of the row";
}

TEST(Geolocate, ANavigationErrorOfRtkClassMovesTheHitByLessThanItsOwnSize) {
  // The capture pose is the drone's estimate: 1 cm and 0.1 deg off the true one at 4 m range
  // should move the hit by about 1 cm + 4 m x 1.7 mrad, well under the merge tolerance.
  const sf::GeneratedField g = sf::generate(2, 4, 0, 1);
  const sf::FieldIndex index(g.field);
  const sc::Pose truth{.position = {2.0, 0.9, 5.0}, .attitude = {0.05, 0.04, 0.0}};
  const sc::Pose estimate{.position = truth.position + Eigen::Vector3d(0.007, -0.007, 0.0),
                          .attitude = truth.attitude + Eigen::Vector3d(0.0012, -0.0012, 0.0012)};
  const sf::Panel panel = sf::make_panel(g.field.rows[0], 1, 2);
  const Eigen::Vector3d p = panel.point({0.4, 1.2});
  const auto pixel = sc::project(kCamera, truth, p);
  ASSERT_TRUE(pixel);
  const auto hit = geolocate(index, kCamera, estimate, *pixel);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->id, panel.id);
  EXPECT_LT((hit->point - p).norm(), 0.03);
}

TEST(Geolocate, PixelsOnTheGroundBetweenRowsFindNoPanel) {
  const sf::GeneratedField g = sf::generate(2, 4, 0, 1);
  const sf::FieldIndex index(g.field);
  const sc::Pose pose{.position = {2.0, 3.8, 4.0}, .attitude = {0.0, 0.0, 0.0}};
  // Straight down into the aisle between row 1 (y 0..1.8) and row 2 (y 5..6.8).
  EXPECT_FALSE(geolocate(index, kCamera, pose, {320, 240}));
}

}  // namespace
