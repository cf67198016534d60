#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "scenes.hpp"
#include "sunfleet/field/generate.hpp"
#include "sunfleet/renderer/renderer.hpp"

namespace sunfleet::renderer {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kDeg = M_PI / 180.0;

struct Scene {
  field::GeneratedField generated = field::generate(4, 12, 40, 3);
  Renderer renderer{generated.field, generated.truth, Settings{}};
  Renderer clean{generated.field, {}, Settings{}};
  const camera::Intrinsics& in() const { return renderer.settings().intrinsics; }
};

const Scene& scene() {
  static const Scene s;
  return s;
}

/// The mean of `image` over a small square around `px`.
double mean_at(const cv::Mat& image, const Vector2d& px, int half = 1) {
  const cv::Rect r(static_cast<int>(px.x()) - half, static_cast<int>(px.y()) - half, 2 * half + 1, 2 * half + 1);
  const cv::Scalar m = cv::mean(image(r & cv::Rect(0, 0, image.cols, image.rows)));
  return (m[0] + m[1] + m[2]) / image.channels();
}

TEST(Renderer, PanelCornerIsWhereTheCameraProjectsIt) {
  const auto& s = scene();
  const field::Panel panel = field::panel(s.generated.field, {2, 5});
  const camera::Pose pose = test::over_panel(s.generated.field, panel.id, s.in(), 0.01, {2 * kDeg, -3 * kDeg, 0.3});
  const Frame f = s.clean.render(pose, {}, 0);
  cv::Mat grey;
  cv::cvtColor(f.visible, grey, cv::COLOR_BGR2GRAY);
  // Along the panel's low edge, from outside the corner inwards: the ground (sand), then the
  // bright frame, then the dark glass. The corner's pixel is the frame's.
  const Vector3d corner = panel.corners()[0];
  const auto at = camera::project(s.in(), pose, corner);
  ASSERT_TRUE(at);
  const auto inside = camera::project(s.in(), pose, panel.point({0.15, 0.15}));
  const auto glass_px = camera::project(s.in(), pose, panel.point({0.1, 0.1}));
  ASSERT_TRUE(inside && glass_px);
  const Vector2d in_dir = (*inside - *at).normalized();
  // The frame is 3.5 cm (3.5 px here) wide: 1.5 px inside the corner is frame, 8 px is glass.
  const double frame = mean_at(grey, *at + 1.5 * in_dir, 0);
  const double glass = mean_at(grey, *glass_px, 1);
  const double outside = mean_at(grey, *at - 3.0 * in_dir, 0);
  EXPECT_GT(frame, glass + 60.0) << "frame " << frame << " glass " << glass;
  EXPECT_GT(std::abs(frame - outside) + std::abs(outside - glass), 20.0);
  // The edge between frame and glass runs through where the projection puts the glass corner.
  const auto glass_corner = camera::project(s.in(), pose, panel.point({0.035, 0.035}));
  ASSERT_TRUE(glass_corner);
  EXPECT_GT(mean_at(grey, *glass_corner - 1.5 * in_dir, 0), mean_at(grey, *glass_corner + 1.5 * in_dir, 0) + 40.0);
  test::save_artifact("render_corner_1cm", f.visible);
}

/// Image rectangle around the anomaly's projected corners, grown by `margin` px.
cv::Rect projected_box(const camera::Intrinsics& in, const camera::Pose& pose, const field::Field& field,
                       const field::Anomaly& a, int margin) {
  const field::Panel panel = field::panel(field, a.panel);
  std::vector<cv::Point2f> corners;
  for (const Vector2d& k : {Vector2d(-0.5, -0.5), Vector2d(0.5, -0.5), Vector2d(0.5, 0.5), Vector2d(-0.5, 0.5)}) {
    if (const auto px = camera::project(in, pose, panel.point(a.position + k.cwiseProduct(a.size)))) {
      corners.emplace_back(static_cast<float>(px->x()), static_cast<float>(px->y()));
    }
  }
  cv::Rect r = cv::boundingRect(corners);
  return {r.x - margin, r.y - margin, r.width + 2 * margin, r.height + 2 * margin};
}

TEST(Renderer, AnomaliesAppearWhereTheTruthIs) {
  const auto& s = scene();
  int checked = 0;
  for (const field::Anomaly& a : s.generated.truth.anomalies) {
    if (a.anomaly_class == field::AnomalyClass::hot_spot || checked >= 12) continue;
    const field::Panel panel = field::panel(s.generated.field, a.panel);
    const camera::Pose pose = test::over_panel(s.generated.field, a.panel, s.in(), 0.015, {0.0, 0.0, 0.0});
    const auto px = camera::project(s.in(), pose, panel.point(a.position));
    ASSERT_TRUE(px);
    const Frame with = s.renderer.render(pose, {}, 1);
    const Frame without = s.clean.render(pose, {}, 1);
    cv::Mat diff;
    cv::absdiff(with.visible, without.visible, diff);
    // The same frame with and without the truth differs at the anomaly, and nowhere outside
    // the anomalies' rectangles.
    EXPECT_GT(mean_at(diff, *px, 2), 10.0) << a.id << " " << field::to_string(a.anomaly_class);
    for (const field::Anomaly& other : s.generated.truth.anomalies) {
      cv::rectangle(diff, projected_box(s.in(), pose, s.generated.field, other, 6), cv::Scalar::all(0), cv::FILLED);
    }
    double outside = 0.0;
    cv::minMaxLoc(diff.reshape(1), nullptr, &outside);
    EXPECT_EQ(outside, 0.0) << a.id;
    ++checked;
  }
  EXPECT_GE(checked, 8);
}

TEST(Renderer, HotSpotIsWarmerInTheThermalChannel) {
  const auto& s = scene();
  int checked = 0;
  for (const field::Anomaly& a : s.generated.truth.anomalies) {
    if (a.anomaly_class != field::AnomalyClass::hot_spot) continue;
    const field::Panel panel = field::panel(s.generated.field, a.panel);
    const camera::Pose pose = test::over_panel(s.generated.field, a.panel, s.in(), 0.03, {0.0, 0.0, 0.0});
    const Frame f = s.renderer.render(pose, {}, 2);
    ASSERT_FALSE(f.thermal.empty());
    const auto spot = camera::project(s.in(), pose, panel.point(a.position));
    // The same panel half a metre away from the spot along its length.
    const Vector2d away = a.position + Vector2d(0.0, a.position.y() > 1.0 ? -0.5 : 0.5);
    const auto healthy = camera::project(s.in(), pose, panel.point(away));
    ASSERT_TRUE(spot && healthy);
    const double per_level = (f.thermal_max_c - f.thermal_min_c) / 255.0;
    const double rise = (mean_at(f.thermal, *spot, 0) - mean_at(f.thermal, *healthy, 1)) * per_level;
    const Temperatures& t = s.renderer.temperatures();
    EXPECT_GT(rise, 0.6 * (t.hot_spot_min + a.severity * (t.hot_spot_max - t.hot_spot_min))) << a.id;
    // The visible image shows nothing of it.
    const Frame clean = s.clean.render(pose, {}, 2);
    cv::Mat diff;
    cv::absdiff(f.visible, clean.visible, diff);
    const cv::Rect around = projected_box(s.in(), pose, s.generated.field, a, 4) & cv::Rect(0, 0, diff.cols, diff.rows);
    EXPECT_EQ(cv::countNonZero(diff(around).reshape(1)), 0) << a.id;
    if (checked == 0) {
      cv::Mat colour;
      cv::applyColorMap(f.thermal, colour, cv::COLORMAP_INFERNO);
      test::save_artifact("render_thermal_hot_spot_3cm", colour);
      test::save_artifact("render_visible_hot_spot_3cm", f.visible);
    }
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

TEST(Renderer, SameSeedSameFrameOtherSeedOtherNoise) {
  const auto& s = scene();
  const camera::Pose pose = test::over_panel(s.generated.field, {3, 6}, s.in(), 0.02, {0.05, 0.03, 0.4});
  const Motion motion{.velocity_mps = {3.0, 0.5, 0.0}, .angular_rate_radps = {0.2, -0.1, 0.05}};
  const Renderer again(s.generated.field, s.generated.truth, Settings{});
  const Frame a = s.renderer.render(pose, motion, 5), b = again.render(pose, motion, 5);
  EXPECT_EQ(cv::norm(a.visible, b.visible, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.thermal, b.thermal, cv::NORM_INF), 0.0);
  // Another frame index: other noise and exposure, the same scene.
  const Frame c = s.renderer.render(pose, motion, 6);
  EXPECT_GT(cv::norm(a.visible, c.visible, cv::NORM_INF), 0.0);
  EXPECT_LT(cv::norm(a.visible, c.visible, cv::NORM_L1) / static_cast<double>(a.visible.total() * 3), 20.0);
  Settings other;
  other.seed = 99;
  const Frame d = Renderer(s.generated.field, s.generated.truth, other).render(pose, motion, 5);
  EXPECT_GT(cv::norm(a.visible, d.visible, cv::NORM_INF), 0.0);
}

/// Sharpness: the mean squared Laplacian of the grey image.
double sharpness(const cv::Mat& bgr) {
  cv::Mat grey, lap;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::Laplacian(grey, lap, CV_32F);
  const cv::Scalar m = cv::mean(lap.mul(lap));
  return m[0];
}

TEST(Renderer, BlurGrowsWithSpeed) {
  const auto& s = scene();
  Settings settings;
  settings.exposure_s = 0.02;
  settings.noise_sigma = 0.0;
  settings.exposure_variation = 0.0;
  const Renderer r(s.generated.field, s.generated.truth, settings);
  const camera::Pose pose = test::over_panel(s.generated.field, {2, 6}, s.in(), 0.01, {0.0, 0.0, 0.0});
  double last = 0.0, last_sharpness = 1e30;
  for (const double speed : {0.0, 1.0, 3.0, 5.0}) {
    const Motion m{.velocity_mps = {speed, 0.0, 0.0}, .angular_rate_radps = Vector3d::Zero()};
    const double length = r.blur_px(pose, m).norm();
    const double sharp = sharpness(r.render(pose, m, 0).visible);
    if (speed > 0.0) {
      EXPECT_GT(length, last) << speed;
      EXPECT_LT(sharp, last_sharpness) << speed;
    }
    last = length;
    last_sharpness = sharp;
  }
  // 5 m/s for 20 ms is 10 cm: 10 px at 1 cm/px.
  EXPECT_NEAR(last, 10.0, 1.0);
  // Turning blurs too.
  const Motion turning{.velocity_mps = Vector3d::Zero(), .angular_rate_radps = {0.0, 0.0, 1.0}};
  EXPECT_EQ(r.blur_px(pose, turning).norm(), 0.0) << "yaw about the image centre does not move it";
  const Motion rolling{.velocity_mps = Vector3d::Zero(), .angular_rate_radps = {1.0, 0.0, 0.0}};
  EXPECT_NEAR(r.blur_px(pose, rolling).norm(), s.in().fx * 0.02, 0.5);
  test::save_artifact("render_blur_5mps", r.render(pose, {.velocity_mps = {5.0, 0.0, 0.0}, .angular_rate_radps = {}}, 0).visible);
}

TEST(Renderer, FieldFromADroneAt3cmPerPixel) {
  const auto& s = scene();
  const camera::Pose pose = test::over_panel(s.generated.field, {2, 4}, s.in(), 0.03, {4 * kDeg, -6 * kDeg, 0.2},
                                             {0.0, 2.5});
  const Frame f = s.renderer.render(pose, {.velocity_mps = {3.0, 0.0, 0.0}, .angular_rate_radps = {0.05, 0.1, 0.0}}, 3);
  test::save_artifact("render_field_3cm", f.visible);
  cv::Mat colour;
  cv::applyColorMap(f.thermal, colour, cv::COLORMAP_INFERNO);
  test::save_artifact("render_field_3cm_thermal", colour);
  // Panels and ground both in view: dark blue glass and bright sand.
  cv::Mat hsv;
  cv::cvtColor(f.visible, hsv, cv::COLOR_BGR2HSV);
  cv::Mat glass, sand;
  cv::inRange(hsv, cv::Scalar(100, 80, 20), cv::Scalar(130, 255, 140), glass);
  cv::inRange(hsv, cv::Scalar(5, 40, 100), cv::Scalar(30, 255, 255), sand);
  EXPECT_GT(cv::countNonZero(glass), 20000);
  EXPECT_GT(cv::countNonZero(sand), 20000);
}

TEST(Renderer, RejectsSettingsItCannotRender) {
  const auto& s = scene();
  Settings bad;
  bad.thermal_min_c = 50.0;
  bad.thermal_max_c = 20.0;
  try {
    Renderer(s.generated.field, s.generated.truth, bad);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("thermal_min_c"), std::string::npos) << e.what();
  }
  Settings slow;
  slow.exposure_s = -1.0;
  EXPECT_THROW(Renderer(s.generated.field, s.generated.truth, slow), std::invalid_argument);
}

}  // namespace
}  // namespace sunfleet::renderer
