// The hot spot's ΔT the detector measures against its panel's median, on frames the real renderer
// draws with a known rise (the truth's rise_c).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "sunfleet/detector/evaluation.hpp"
#include "scenes.hpp"
#include "sunfleet/detector/detector.hpp"
#include "sunfleet/field/generate.hpp"
#include "sunfleet/renderer/renderer.hpp"

namespace sunfleet::detector {
namespace {

constexpr double kDeg = M_PI / 180.0;

/// What a thermography report needs of ΔT to put a hot spot in the right IEC class.
constexpr double kToleranceC = 1.5;

TEST(DetectorDeltaT, AHotSpotsMeasuredDeltaTIsItsRenderedRiseWithinOneAndAHalfDegrees) {
  const Detector detector;
  struct Hot {
    field::Shape shape;
    Eigen::Vector2d position, size;  ///< on the panel, m
    double rise_c;
  };
  // Single cells across the 3 to 40 °C, one in a corner, and a whole substring.
  const std::vector<Hot> hots{{field::Shape::cell, {0.5, 1.0}, {0.155, 0.16}, 3.0},
                              {field::Shape::cell, {0.4, 1.2}, {0.155, 0.16}, 10.0},
                              {field::Shape::cell, {0.1125, 0.115}, {0.155, 0.16}, 20.0},
                              {field::Shape::cell, {0.6, 0.7}, {0.155, 0.16}, 40.0},
                              {field::Shape::substring, {0.19, 1.0}, {0.31, 1.93}, 15.0}};
  std::uint64_t k = 0;
  for (const Hot& h : hots) {
    field::GeneratedField g = field::generate(1, 3, 0, 1);
    g.truth.anomalies = {{.id = "h",
                          .anomaly_class = field::AnomalyClass::hot_spot,
                          .panel = {1, 2},
                          .position = h.position,
                          .size = h.size,
                          .severity = 0.5,
                          .shape = h.shape,
                          .angle = 0.0,
                          .rise_c = h.rise_c,
                          .look = {}}};
    renderer::Settings settings;
    settings.seed = 91;
    const renderer::Renderer renderer(g.field, g.truth, settings);
    const camera::Intrinsics& in = settings.intrinsics;
    for (const double gsd : {0.02, 0.03}) {
      // Rolled, pitched and moving, as a drone on a sweep line.
      const camera::Pose pose = test::over_panel(g.field, {1, 2}, in, gsd, {3 * kDeg, -4 * kDeg, 0.4}, {0.1, -0.1});
      const renderer::Motion motion{.velocity_mps = {3.0, 0.5, 0.0}, .angular_rate_radps = {0.05, -0.05, 0.02}};
      const Image image = evaluation::as_received(renderer.render(pose, motion, ++k));
      const std::vector<Detection> found = detector.detect(image);
      const std::string what = std::to_string(h.rise_c) + " °C at " + std::to_string(gsd) + " m/px";
      const auto hot = std::find_if(found.begin(), found.end(),
                                    [](const Detection& d) { return d.anomaly_class == field::AnomalyClass::hot_spot; });
      ASSERT_NE(hot, found.end()) << what << ": no hot spot found";
      EXPECT_NEAR(hot->delta_t_c, h.rise_c, kToleranceC) << what;
      std::cout << "rise " << h.rise_c << " °C at " << 100 * gsd << " cm/px: measured ΔT " << hot->delta_t_c << " °C\n";
      for (const Detection& d : found) {
        if (d.anomaly_class != field::AnomalyClass::hot_spot) {
          EXPECT_EQ(d.delta_t_c, 0.0) << what << ": not a hot spot";
        }
      }
    }
  }
}

}  // namespace
}  // namespace sunfleet::detector
