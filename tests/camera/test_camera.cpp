#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "sunfleet/camera/camera.hpp"
#include "sunfleet/camera/view.hpp"
#include "sunfleet/field/generate.hpp"
#include "sunfleet/field/index.hpp"

namespace sc = sunfleet::camera;

namespace {

const sc::Intrinsics kCamera = sc::from_fov(640, 480, 1.0);
const sunfleet::field::Plane kGround{.point = Eigen::Vector3d::Zero(), .normal = Eigen::Vector3d::UnitZ()};

TEST(Camera, LevelCameraLooksStraightDownWithTheImageTopForward) {
  const sc::Pose pose{.position = {0, 0, 10}, .attitude = {0, 0, 0}};
  EXPECT_TRUE(sc::ray(kCamera, pose, {320, 240}).isApprox(Eigen::Vector3d(0, 0, -1)));
  // Heading east: the top of the image is east, its right side south.
  EXPECT_GT(sc::ray(kCamera, pose, {320, 0}).x(), 0.1);
  EXPECT_LT(sc::ray(kCamera, pose, {640, 240}).y(), -0.1);
  const sc::Pose north{.position = {0, 0, 10}, .attitude = {0, 0, M_PI / 2}};
  EXPECT_GT(sc::ray(kCamera, north, {320, 0}).y(), 0.1);
}

TEST(Camera, ProjectionInvertsTheRayForTiltedPoses) {
  const sc::Pose pose{.position = {3, -2, 12}, .attitude = {0.12, -0.08, 2.1}};
  for (const Eigen::Vector2d& pixel : {Eigen::Vector2d(10, 20), Eigen::Vector2d(320, 240), Eigen::Vector2d(600, 470)}) {
    const auto hit = sc::intersect(kCamera, pose, pixel, kGround);
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->z(), 0.0, 1e-9);
    const auto back = sc::project(kCamera, pose, *hit);
    ASSERT_TRUE(back);
    EXPECT_NEAR((*back - pixel).norm(), 0.0, 1e-9);
  }
}

TEST(Camera, PointsBehindTheCameraDoNotProject) {
  const sc::Pose pose{.position = {0, 0, 10}, .attitude = {0, 0, 0}};
  EXPECT_FALSE(sc::project(kCamera, pose, {0, 0, 20}));
  const sunfleet::field::Plane above{.point = {0, 0, 15}, .normal = Eigen::Vector3d::UnitZ()};
  EXPECT_FALSE(sc::intersect(kCamera, pose, {320, 240}, above));
}

TEST(Camera, FootprintAndResolutionOfALevelCamera) {
  const double h = 16.0;
  const sc::Pose pose{.position = {0, 0, h}, .attitude = {0, 0, 0}};
  const auto corners = sc::footprint(kCamera, pose, kGround);
  ASSERT_TRUE(corners);
  // Across the image (640 px) is along −y for a drone heading east.
  EXPECT_NEAR(((*corners)[0] - (*corners)[1]).norm(), h * 640 / kCamera.fx, 1e-9);
  EXPECT_NEAR(((*corners)[1] - (*corners)[2]).norm(), h * 480 / kCamera.fy, 1e-9);
  EXPECT_NEAR(sc::gsd(kCamera, pose, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()), h / kCamera.fx, 1e-9);
  // A horizon in view has no footprint.
  EXPECT_FALSE(sc::footprint(kCamera, {.position = {0, 0, h}, .attitude = {0, 1.4, 0}}, kGround));
}

TEST(Camera, TiltedSurfaceStretchesThePixelAndRangeForGsdUndoesIt) {
  const double tilt = 25.0 * M_PI / 180.0;
  const Eigen::Vector3d normal(0.0, -std::sin(tilt), std::cos(tilt));
  const double wanted = 0.03;
  const double h = sc::range_for_gsd(kCamera, wanted, normal);
  const sc::Pose pose{.position = {0, 0, h}, .attitude = {0, 0, 0}};
  EXPECT_NEAR(sc::gsd(kCamera, pose, Eigen::Vector3d::Zero(), normal), wanted, 1e-6);
  EXPECT_TRUE(std::isinf(sc::gsd(kCamera, pose, Eigen::Vector3d::Zero(), -normal)));
}

TEST(Camera, GimbalKeepsOnlyTheYaw) {
  const sc::Pose pose = sc::mount_pose(sc::MountKind::gimbal, {1, 2, 3}, {0.2, -0.1, 0.7});
  EXPECT_EQ(pose.attitude, Eigen::Vector3d(0, 0, 0.7));
  EXPECT_EQ(sc::mount_pose(sc::MountKind::fixed, {1, 2, 3}, {0.2, -0.1, 0.7}).attitude,
            Eigen::Vector3d(0.2, -0.1, 0.7));
}

TEST(Camera, BadIntrinsicsAreNamed) {
  EXPECT_THROW(sc::from_fov(0, 480, 1.0), std::invalid_argument);
  EXPECT_THROW(sc::from_fov(640, 480, 3.2), std::invalid_argument);
  sc::Intrinsics bad = kCamera;
  bad.fx = -1;
  ASSERT_TRUE(sc::problem(bad));
  EXPECT_NE(sc::problem(bad)->find("fx"), std::string::npos);
  EXPECT_FALSE(sc::problem(kCamera));
}

/// Brute force: a panel is in view when a pixel of a fine grid over the image sees it.
TEST(PanelsInView, AgreeWithTheRaysOfTheImage) {
  const auto generated = sunfleet::field::generate(4, 12, 0, 1);
  const sunfleet::field::FieldIndex index(generated.field);
  for (const sc::Pose& pose : {sc::Pose{.position = {6, 7, 9}, .attitude = {0, 0, 0}},
                               sc::Pose{.position = {3, 12, 7}, .attitude = {0.1, -0.15, 0.8}}}) {
    std::set<sunfleet::field::PanelId> seen;
    for (double u = 0.5; u < kCamera.width; u += 4.0) {
      for (double v = 0.5; v < kCamera.height; v += 4.0) {
        if (const auto hit = index.cast(pose.position, sc::ray(kCamera, pose, {u, v}))) seen.insert(hit->panel.id);
      }
    }
    std::set<sunfleet::field::PanelId> listed, whole;
    for (const sc::PanelView& view : sc::panels_in_view(generated.field, kCamera, pose)) {
      listed.insert(view.id);
      if (view.whole) whole.insert(view.id);
      EXPECT_GT(view.gsd, 0.0);
      EXPECT_LT(view.gsd, 0.05);
    }
    EXPECT_EQ(listed, seen);
    EXPECT_FALSE(whole.empty());
    for (const auto id : whole) {
      for (const auto& corner : sunfleet::field::panel(generated.field, id).corners()) {
        const auto px = sc::project(kCamera, pose, corner);
        ASSERT_TRUE(px);
        EXPECT_TRUE(px->x() >= 0 && px->x() <= kCamera.width && px->y() >= 0 && px->y() <= kCamera.height);
      }
    }
  }
}

TEST(PanelsInView, NothingFromBehindTheRows) {
  const auto generated = sunfleet::field::generate(2, 4, 0, 1);
  // Below the panels, looking down: the panels face up, away from the camera.
  EXPECT_TRUE(sc::panels_in_view(generated.field, kCamera, {.position = {2, 1, 0.1}, .attitude = {0, 0, 0}}).empty());
  // High above but far to the side: nothing in the image.
  EXPECT_TRUE(sc::panels_in_view(generated.field, kCamera, {.position = {500, 500, 10}, .attitude = {0, 0, 0}}).empty());
}

}  // namespace
