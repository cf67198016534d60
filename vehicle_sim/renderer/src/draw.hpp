#pragma once
// What the renderer's parts share: projecting field points into OpenCV's sub-pixel drawing
// coordinates, and the seeded randomness of shapes and frames.

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <random>
#include <string_view>
#include <vector>

#include "sunfleet/camera/camera.hpp"
#include "sunfleet/field/field.hpp"
#include "sunfleet/field/truth.hpp"
#include "sunfleet/renderer/renderer.hpp"

namespace sunfleet::renderer::detail {

/// Fractional bits of the vertices handed to OpenCV's drawing functions.
inline constexpr int kShift = 4;
inline constexpr double kOne = 1 << kShift;

/// One frame's camera.
struct View {
  camera::Intrinsics intrinsics;
  camera::Pose pose;

  /// Where `p` (m) is drawn: camera::project in OpenCV's fixed-point drawing coordinates, whose
  /// integers are pixel centres; nullopt behind the camera.
  std::optional<cv::Point> point(const Eigen::Vector3d& p) const {
    const auto px = camera::project(intrinsics, pose, p);
    if (!px) return std::nullopt;
    return cv::Point(static_cast<int>(std::lround((px->x() - 0.5) * kOne)),
                     static_cast<int>(std::lround((px->y() - 0.5) * kOne)));
  }
  /// Every point of `ps` drawn, or empty when one is behind the camera.
  std::vector<cv::Point> points(const std::vector<Eigen::Vector3d>& ps) const;
  /// Image length of one metre on the surface around `p` along `direction` (unit), px/m.
  double scale(const Eigen::Vector3d& p, const Eigen::Vector3d& direction) const;
};

/// A seeded random source; the same seed gives the same draws on every platform.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [lo, hi).
  double uniform(double lo = 0.0, double hi = 1.0) {
    return lo + (hi - lo) * static_cast<double>(engine_() >> 11) * 0x1.0p-53;
  }
  /// Standard normal (Box–Muller), drawn from uniform() for the same reason.
  double normal();

 private:
  std::mt19937_64 engine_;
};

/// A well-mixed seed from `seed` and `salt` (splitmix64), so neighbouring frame indices or
/// anomaly ids do not give correlated draws.
std::uint64_t mix(std::uint64_t seed, std::uint64_t salt);
std::uint64_t hash(std::string_view text);

/// Grey level of `celsius` in the thermal image of `settings` (may lie outside 0..255).
double thermal_level(const Settings& settings, double celsius);

/// Draws the ground (textured, with the panels' shadows) over the whole of `visible` and, when
/// not empty, `thermal`.
void draw_ground(const View& view, const std::vector<field::Panel>& panels, const Settings& settings,
                 const Temperatures& temperatures, cv::Mat& visible, cv::Mat& thermal);

/// Draws `anomaly`, which lies on `panel`, into `visible` and (when not empty) `thermal`. Its
/// shape comes from `seed` and the anomaly alone, so it is the same in every frame.
void draw_anomaly(const View& view, const field::Panel& panel, const field::Anomaly& anomaly,
                  std::uint64_t seed, const Settings& settings, const Temperatures& temperatures,
                  cv::Mat& visible, cv::Mat& thermal);

/// Averages `image` along the displacement `blur` (px), as a sensor integrates a moving scene.
void motion_blur(cv::Mat& image, const Eigen::Vector2d& blur);
/// A zero-mean Gaussian pattern of standard deviation `sigma` biased by 128, `size` large.
cv::Mat noise_pattern(cv::Size size, int channels, double sigma, std::uint64_t seed);
/// `image` × gain + the window of `pattern` at a seeded offset − 128, saturated.
void expose(cv::Mat& image, double gain, const cv::Mat& pattern, Random& random);

}  // namespace sunfleet::renderer::detail
