// The ground: dry sand and gravel whose texture is fixed to the world (it moves with the view),
// darkened where the panels shade it.

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "draw.hpp"

namespace sunfleet::renderer::detail {

namespace {

/// The texture is evaluated every kCoarse px and interpolated between: the ground varies slowly
/// and the sensor noise supplies the grain.
constexpr int kCoarse = 8;
/// Where the sun is: towards the south-south-east, 55° up (unit vector towards it, world ENU).
const Eigen::Vector3d kToSun = Eigen::Vector3d(0.20, -0.54, 0.82).normalized();
/// Brightness of shaded ground relative to lit ground.
constexpr double kShadow = 0.58;
/// Mean brightness of the texture (it spans kMean ± 0.2).
constexpr double kMean = 0.8;
const cv::Scalar kSand(118, 158, 186);

/// Smooth value noise in [0, 1) on a unit lattice.
double value_noise(const Eigen::Vector2d& p, std::uint64_t seed) {
  const double fx = std::floor(p.x()), fy = std::floor(p.y());
  const auto at = [&](double x, double y) {
    const auto ix = static_cast<std::uint64_t>(static_cast<std::int64_t>(x));
    const auto iy = static_cast<std::uint64_t>(static_cast<std::int64_t>(y));
    return static_cast<double>(mix(mix(seed, ix), iy) >> 11) * 0x1.0p-53;
  };
  const auto smooth = [](double t) { return t * t * (3.0 - 2.0 * t); };
  const double tx = smooth(p.x() - fx), ty = smooth(p.y() - fy);
  const double a = at(fx, fy) + (at(fx + 1, fy) - at(fx, fy)) * tx;
  const double b = at(fx, fy + 1) + (at(fx + 1, fy + 1) - at(fx, fy + 1)) * tx;
  return a + (b - a) * ty;
}

/// Ground brightness at xy (m): patches of a few metres, tufts and stones of decimetres.
double texture(const Eigen::Vector2d& xy, std::uint64_t seed) {
  const double n = 0.5 * value_noise(xy / 3.0, seed) + 0.3 * value_noise(xy / 0.7, seed + 1) +
                   0.2 * value_noise(xy / 0.2, seed + 2);
  return kMean + 0.4 * (n - 0.5);
}

}  // namespace

void draw_ground(const View& view, const std::vector<field::Panel>& panels, const Settings& settings,
                 const Temperatures& temperatures, cv::Mat& visible, cv::Mat& thermal) {
  const cv::Size size = visible.size();
  const field::Plane ground{.point = Eigen::Vector3d::Zero(), .normal = Eigen::Vector3d::UnitZ()};
  const int cols = size.width / kCoarse + 1, rows = size.height / kCoarse + 1;
  cv::Mat coarse(rows, cols, CV_8UC1);
  const std::uint64_t seed = mix(settings.seed, 7);
  for (int j = 0; j < rows; ++j) {
    auto* out = coarse.ptr<std::uint8_t>(j);
    for (int i = 0; i < cols; ++i) {
      // Coarse sample i sits at the fine pixel centre resize() maps it to.
      const Eigen::Vector2d px((i + 0.5) * kCoarse, (j + 0.5) * kCoarse);
      const auto hit = camera::intersect(view.intrinsics, view.pose, px, ground);
      out[i] = cv::saturate_cast<std::uint8_t>(255.0 * (hit ? texture(hit->head<2>(), seed) : kMean));
    }
  }
  cv::Mat lit;
  cv::resize(coarse, lit, cv::Size(cols * kCoarse, rows * kCoarse), 0, 0, cv::INTER_LINEAR);
  lit = lit(cv::Rect(0, 0, size.width, size.height));

  cv::Mat shade(size, CV_8UC1, cv::Scalar(255));
  for (const field::Panel& panel : panels) {
    std::vector<Eigen::Vector3d> cast;
    for (const auto& c : panel.corners()) cast.push_back(c - kToSun * (c.z() / kToSun.z()));
    if (const auto pts = view.points(cast); !pts.empty()) {
      cv::fillConvexPoly(shade, pts, cv::Scalar(255.0 * kShadow), cv::LINE_AA, kShift);
    }
  }
  cv::Mat grey;
  cv::multiply(lit, shade, grey, 1.0 / 255.0);
  cv::cvtColor(grey, visible, cv::COLOR_GRAY2BGR);
  cv::multiply(visible, kSand, visible, 1.0 / 255.0);
  if (thermal.empty()) return;
  // Temperature linear in the brightness: shaded ground at its temperature, lit ground of mean
  // brightness at its own.
  const double g_shadow = 255.0 * kMean * kShadow, g_lit = 255.0 * kMean;
  const double t_shadow = thermal_level(settings, temperatures.shadow);
  const double t_lit = thermal_level(settings, temperatures.ground);
  const double alpha = (t_lit - t_shadow) / (g_lit - g_shadow);
  grey.convertTo(thermal, CV_8U, alpha, t_shadow - alpha * g_shadow);
}

}  // namespace sunfleet::renderer::detail
