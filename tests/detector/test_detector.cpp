#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "scenes.hpp"
#include "sunfleet/detector/detector.hpp"
#include "sunfleet/field/generate.hpp"
#include "sunfleet/renderer/renderer.hpp"

namespace sunfleet::detector {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using field::AnomalyClass;

constexpr double kDeg = M_PI / 180.0;
/// The vehicle's shipped JPEG quality: the station detects on decoded frames.
constexpr int kJpegQuality = 90;
/// A detection names a truth anomaly when its centre lies within this of the anomaly's image
/// rectangle, px.
constexpr int kMatchMargin = 4;
constexpr std::array<AnomalyClass, 4> kClasses{AnomalyClass::soiling, AnomalyClass::crack, AnomalyClass::bird,
                                               AnomalyClass::hot_spot};

/// The frame as the station gets it: the visible image through JPEG, the thermal one as mono8.
Image as_received(const renderer::Frame& f) {
  std::vector<std::uint8_t> jpeg;
  cv::imencode(".jpg", f.visible, jpeg, {cv::IMWRITE_JPEG_QUALITY, kJpegQuality});
  return {.visible = cv::imdecode(jpeg, cv::IMREAD_COLOR),
          .thermal = f.thermal,
          .thermal_min_c = f.thermal_min_c,
          .thermal_max_c = f.thermal_max_c};
}

struct Projected {
  const field::Anomaly* anomaly;
  cv::Rect box;     ///< of the projected corners, px
  bool whole;       ///< every corner inside the image
};

std::vector<Projected> project_truth(const field::GeneratedField& g, const camera::Intrinsics& in,
                                     const camera::Pose& pose) {
  std::vector<Projected> out;
  const cv::Rect image(0, 0, in.width, in.height);
  for (const auto& a : g.truth.anomalies) {
    const field::Panel panel = field::panel(g.field, a.panel);
    std::vector<cv::Point2f> corners;
    for (const Vector2d& k : {Vector2d(-0.5, -0.5), Vector2d(0.5, -0.5), Vector2d(0.5, 0.5), Vector2d(-0.5, 0.5)}) {
      if (const auto px = camera::project(in, pose, panel.point(a.position + k.cwiseProduct(a.size)))) {
        corners.emplace_back(static_cast<float>(px->x()), static_cast<float>(px->y()));
      }
    }
    if (corners.size() != 4) continue;
    const cv::Rect box = cv::boundingRect(corners);
    if ((box & image).empty()) continue;
    const cv::Rect inner(2, 2, in.width - 4, in.height - 4);
    out.push_back({&a, box, (box & inner) == box});
  }
  return out;
}

bool names(const Detection& d, const Projected& t) {
  if (d.anomaly_class != t.anomaly->anomaly_class) return false;
  const cv::Rect grown(t.box.x - kMatchMargin, t.box.y - kMatchMargin, t.box.width + 2 * kMatchMargin,
                       t.box.height + 2 * kMatchMargin);
  return grown.contains(cv::Point(static_cast<int>(d.centre_px.x()), static_cast<int>(d.centre_px.y())));
}

struct Tally {
  int truths = 0, found = 0, detections = 0, correct = 0;
  double recall() const { return truths ? static_cast<double>(found) / truths : 1.0; }
  double precision() const { return detections ? static_cast<double>(correct) / detections : 1.0; }
};

cv::Scalar colour_of(AnomalyClass c) {
  switch (c) {
    case AnomalyClass::soiling: return {0, 200, 255};
    case AnomalyClass::crack: return {255, 0, 255};
    case AnomalyClass::bird: return {0, 255, 0};
    case AnomalyClass::hot_spot: return {0, 0, 255};
    case AnomalyClass::other: break;
  }
  return {255, 255, 255};
}

cv::Mat overlay(const Image& image, const std::vector<Detection>& found, const std::vector<Projected>& truth) {
  cv::Mat out = image.visible.clone();
  for (const auto& t : truth) cv::drawMarker(out, (t.box.tl() + t.box.br()) / 2, cv::Scalar(255, 255, 255), cv::MARKER_CROSS, 8, 1);
  for (const auto& d : found) {
    cv::rectangle(out, cv::Rect(d.box.x - 2, d.box.y - 2, d.box.width + 4, d.box.height + 4), colour_of(d.anomaly_class), 1);
    cv::putText(out, std::string(field::to_string(d.anomaly_class)).substr(0, 4), d.box.tl() + cv::Point(0, -4),
                cv::FONT_HERSHEY_PLAIN, 0.8, colour_of(d.anomaly_class));
  }
  return out;
}

struct Poses {
  std::vector<Vector3d> attitudes{{0.0, 0.0, 0.0}, {4 * kDeg, -5 * kDeg, 0.6}, {-6 * kDeg, 3 * kDeg, 1.7},
                                  {2 * kDeg, 6 * kDeg, -0.9}, {-3 * kDeg, -3 * kDeg, 3.0}};
};

TEST(Detector, FindsAndClassifiesRenderedAnomaliesAtEveryResolution) {
  const Detector detector;
  const Poses poses;
  std::map<double, std::map<AnomalyClass, Tally>> by_gsd;
  int frames = 0, saved = 0;
  for (const std::uint64_t seed : {11U, 12U, 13U}) {
    const field::GeneratedField g = field::generate(3, 8, 30, seed);
    renderer::Settings settings;
    settings.seed = seed;
    const renderer::Renderer renderer(g.field, g.truth, settings);
    const camera::Intrinsics& in = settings.intrinsics;
    for (const double gsd : {0.01, 0.02, 0.03}) {
      // Frames centred on panels with anomalies, each from another attitude and offset.
      for (std::size_t k = 0; k < 6; ++k) {
        const field::Anomaly& target = g.truth.anomalies[(k * 5 + static_cast<std::size_t>(gsd * 100)) % g.truth.anomalies.size()];
        const Vector3d& attitude = poses.attitudes[(k + seed) % poses.attitudes.size()];
        const Vector2d offset(0.3 * std::cos(1.3 * static_cast<double>(k)), 0.3 * std::sin(1.3 * static_cast<double>(k)));
        const camera::Pose pose = test::over_panel(g.field, target.panel, in, gsd, attitude, offset);
        const renderer::Motion motion{.velocity_mps = {2.5 * std::cos(attitude.z()), 2.5 * std::sin(attitude.z()), 0.0},
                                      .angular_rate_radps = {0.1, -0.08, 0.05}};
        const Image image = as_received(renderer.render(pose, motion, k));
        const std::vector<Detection> found = detector.detect(image);
        const std::vector<Projected> truth = project_truth(g, in, pose);
        auto& tally = by_gsd[gsd];
        for (const auto& t : truth) {
          if (!t.whole) continue;
          auto& c = tally[t.anomaly->anomaly_class];
          ++c.truths;
          c.found += std::any_of(found.begin(), found.end(), [&](const Detection& d) { return names(d, t); });
        }
        for (const auto& d : found) {
          auto& c = tally[d.anomaly_class];
          ++c.detections;
          c.correct += std::any_of(truth.begin(), truth.end(), [&](const Projected& t) { return names(d, t); });
          EXPECT_GT(d.confidence, 0.0);
          EXPECT_LE(d.confidence, 1.0);
        }
        if (k == 0 && seed == 11U) {
          test::save_artifact("detect_overlay_" + std::to_string(static_cast<int>(gsd * 100)) + "cm",
                              overlay(image, found, truth));
          ++saved;
        }
        ++frames;
      }
    }
  }
  std::map<AnomalyClass, Tally> all;
  std::printf("%d frames; per class: precision / recall (detections, truths)\n", frames);
  std::printf("%-9s %-22s %-22s %-22s %-22s\n", "GSD", "SOILING", "CRACK", "BIRD", "HOT_SPOT");
  for (const auto& [gsd, tallies] : by_gsd) {
    std::printf("%-9s", (std::to_string(static_cast<int>(gsd * 100)) + " cm/px").c_str());
    for (const AnomalyClass c : kClasses) {
      const Tally t = tallies.count(c) ? tallies.at(c) : Tally{};
      std::printf(" %.2f / %.2f (%3d, %3d) ", t.precision(), t.recall(), t.detections, t.truths);
      auto& a = all[c];
      a.truths += t.truths;
      a.found += t.found;
      a.detections += t.detections;
      a.correct += t.correct;
    }
    std::printf("\n");
  }
  for (const AnomalyClass c : kClasses) {
    const Tally& t = all[c];
    std::printf("%-9s precision %.3f recall %.3f\n", std::string(field::to_string(c)).c_str(), t.precision(), t.recall());
    EXPECT_GE(t.truths, 10) << field::to_string(c);
    EXPECT_GT(t.precision(), 0.9) << field::to_string(c);
    EXPECT_GT(t.recall(), 0.9) << field::to_string(c);
  }
  EXPECT_EQ(saved, 3);
}

TEST(Detector, CleanFieldGivesNoDetection) {
  const Detector detector;
  const Poses poses;
  const field::GeneratedField g = field::generate(3, 8, 0, 5);
  const renderer::Renderer renderer(g.field, g.truth, renderer::Settings{});
  const camera::Intrinsics& in = renderer.settings().intrinsics;
  int k = 0;
  for (const double gsd : {0.01, 0.02, 0.03}) {
    for (const Vector3d& attitude : poses.attitudes) {
      const camera::Pose pose = test::over_panel(g.field, {2, 3 + k % 4}, in, gsd, attitude, {0.0, 1.0});
      const Image image = as_received(renderer.render(pose, {.velocity_mps = {3.0, 0.0, 0.0}, .angular_rate_radps = {}},
                                                      static_cast<std::uint64_t>(k)));
      const auto found = detector.detect(image);
      EXPECT_TRUE(found.empty()) << "gsd " << gsd << " attitude " << attitude.transpose() << ": " << found.size()
                                 << " detections, first " << field::to_string(found.front().anomaly_class) << " at "
                                 << found.front().centre_px.transpose();
      if (!found.empty()) test::save_artifact("detect_false_" + std::to_string(k), overlay(image, found, {}));
      ++k;
    }
  }
}

TEST(Detector, RejectsImagesItCannotRead) {
  const Detector detector;
  EXPECT_THROW(detector.detect({}), std::invalid_argument);
  const Image grey{.visible = cv::Mat(48, 64, CV_8UC1, cv::Scalar(0)), .thermal = {}, .thermal_min_c = 0, .thermal_max_c = 1};
  EXPECT_THROW(detector.detect(grey), std::invalid_argument);
  const Image small_thermal{.visible = cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(0)),
                            .thermal = cv::Mat(24, 32, CV_8UC1, cv::Scalar(0)),
                            .thermal_min_c = 0,
                            .thermal_max_c = 100};
  EXPECT_THROW(detector.detect(small_thermal), std::invalid_argument);
  EXPECT_THROW(Detector({.crack_elongation = 0.5}), std::invalid_argument);
}

}  // namespace
}  // namespace sunfleet::detector
