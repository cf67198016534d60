// The anomalies as they look. Shapes are made in panel coordinates (m) from a seed of the
// anomaly's own, so they stay the same from frame to frame and at every resolution, and are
// projected like everything else.

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "draw.hpp"

namespace sunfleet::renderer::detail {

namespace {

const cv::Scalar kSand(70, 160, 215);
const cv::Scalar kCrack(228, 232, 236);
const cv::Scalar kShattered(128, 100, 84);
const cv::Scalar kDropping(232, 238, 240);
const cv::Scalar kNest(38, 68, 98);
const cv::Scalar kTwigDark(24, 44, 66);
const cv::Scalar kTwigLight(52, 86, 118);

/// Soft edge of sand and of a hot spot, m.
constexpr double kSoftEdge = 0.025;
/// Line width of a crack, m (at least one pixel is drawn).
constexpr double kCrackWidth = 0.012;

struct Shape {
  const View& view;
  const field::Panel& panel;

  std::vector<cv::Point> outline(const std::vector<Eigen::Vector2d>& uv) const {
    std::vector<Eigen::Vector3d> world;
    world.reserve(uv.size());
    for (const auto& p : uv) world.push_back(panel.point(p));
    return view.points(world);
  }
};

/// An irregular closed outline around `centre` with semi-axes `radii` (m, panel coordinates):
/// an ellipse whose radius wobbles by a few harmonics.
std::vector<Eigen::Vector2d> blob(const Eigen::Vector2d& centre, const Eigen::Vector2d& radii, double wobble,
                                  Random& random) {
  constexpr int kVertices = 24;
  double amplitude[3], phase[3];
  for (int h = 0; h < 3; ++h) {
    amplitude[h] = random.uniform(0.0, wobble);
    phase[h] = random.uniform(0.0, 2.0 * M_PI);
  }
  std::vector<Eigen::Vector2d> out;
  for (int k = 0; k < kVertices; ++k) {
    const double a = 2.0 * M_PI * k / kVertices;
    double r = 1.0;
    for (int h = 0; h < 3; ++h) r += amplitude[h] * std::cos((h + 2) * a + phase[h]);
    out.emplace_back(centre.x() + radii.x() * r * std::cos(a), centre.y() + radii.y() * r * std::sin(a));
  }
  return out;
}

/// The image rectangle around `pts` (fixed point) grown by `margin` px, clipped to `size`.
cv::Rect region(const std::vector<cv::Point>& pts, int margin, cv::Size size) {
  cv::Rect r = cv::boundingRect(pts);
  r = cv::Rect(r.x / static_cast<int>(kOne) - margin - 1, r.y / static_cast<int>(kOne) - margin - 1,
               r.width / static_cast<int>(kOne) + 2 * margin + 3, r.height / static_cast<int>(kOne) + 2 * margin + 3);
  return r & cv::Rect(cv::Point(0, 0), size);
}

/// A soft-edged mask (0..255) of `pts` over `roi`: filled, then blurred by `sigma` px.
cv::Mat soft_mask(const std::vector<cv::Point>& pts, const cv::Rect& roi, double sigma) {
  cv::Mat mask(roi.size(), CV_8UC1, cv::Scalar(0));
  std::vector<cv::Point> local;
  for (const auto& p : pts) local.emplace_back(p.x - roi.x * static_cast<int>(kOne), p.y - roi.y * static_cast<int>(kOne));
  cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{local}, cv::Scalar(255), cv::LINE_AA, kShift);
  if (sigma > 0.3) cv::GaussianBlur(mask, mask, cv::Size(0, 0), sigma);
  return mask;
}

/// image = image × (1 − a) + colour × a with a = mask × opacity / 255, over `roi`.
void blend(cv::Mat& image, const cv::Rect& roi, const cv::Mat& mask, const cv::Scalar& colour, double opacity) {
  for (int y = 0; y < roi.height; ++y) {
    auto* px = image.ptr<cv::Vec3b>(roi.y + y) + roi.x;
    const auto* m = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < roi.width; ++x) {
      const double a = m[x] * opacity / 255.0;
      for (int c = 0; c < 3; ++c) px[x][c] = cv::saturate_cast<std::uint8_t>(px[x][c] * (1.0 - a) + colour[c] * a);
    }
  }
}

void sand(const Shape& shape, const field::Anomaly& a, double px_per_m, Random& random, cv::Mat& visible) {
  const auto pts = shape.outline(blob(a.position, 0.4 * a.size, 0.06, random));
  if (pts.empty()) return;
  const double sigma = kSoftEdge * px_per_m;
  const cv::Rect roi = region(pts, static_cast<int>(std::ceil(3.0 * sigma)), visible.size());
  if (roi.empty()) return;
  blend(visible, roi, soft_mask(pts, roi, sigma), kSand, 0.55 + 0.4 * a.severity);
}

/// A jagged line along the anomaly's long side with a few branches; shattered glass (severity
/// 0.7 and more) has more branches and a crazed, lighter area around them.
void crack(const Shape& shape, const field::Anomaly& a, double px_per_m, Random& random, cv::Mat& visible) {
  const bool along_u = a.size.x() >= a.size.y();
  const Eigen::Vector2d axis = along_u ? Eigen::Vector2d::UnitX() : Eigen::Vector2d::UnitY();
  const Eigen::Vector2d across(-axis.y(), axis.x());
  const double length = 0.9 * a.size.maxCoeff(), width = a.size.minCoeff();
  const auto point = [&](double s, double t) { return Eigen::Vector2d(a.position + s * axis + t * across); };
  const bool shattered = a.severity >= 0.7;
  if (shattered) {
    const auto halo = shape.outline({point(-0.5 * length, -0.4 * width), point(0.5 * length, -0.4 * width),
                                     point(0.5 * length, 0.4 * width), point(-0.5 * length, 0.4 * width)});
    if (!halo.empty()) cv::fillConvexPoly(visible, halo, kShattered, cv::LINE_AA, kShift);
  }
  constexpr int kSegments = 9;
  std::vector<Eigen::Vector2d> main;
  for (int k = 0; k <= kSegments; ++k) {
    main.push_back(point(length * (static_cast<double>(k) / kSegments - 0.5), random.uniform(-0.3, 0.3) * width));
  }
  std::vector<std::vector<Eigen::Vector2d>> lines{main};
  const int branches = shattered ? 6 : 2;
  for (int b = 0; b < branches; ++b) {
    const Eigen::Vector2d& from = main[1 + static_cast<std::size_t>(random.uniform(0.0, kSegments - 1.0))];
    const double s = random.uniform(0.04, 0.1) * (random.uniform() < 0.5 ? -1.0 : 1.0);
    const double side = random.uniform() < 0.5 ? -1.0 : 1.0;
    const Eigen::Vector2d mid = from + 0.5 * s * axis + side * random.uniform(0.1, 0.25) * width * across;
    Eigen::Vector2d end = from + s * axis + side * random.uniform(0.25, 0.4) * width * across;
    // Branches stay within the anomaly's rectangle.
    const Eigen::Vector2d offset = end - a.position;
    const double along = std::clamp(offset.dot(axis), -0.5 * length, 0.5 * length);
    const double lateral = std::clamp(offset.dot(across), -0.45 * width, 0.45 * width);
    end = point(along, lateral);
    lines.push_back({from, mid, end});
  }
  const int thickness = std::max(1, static_cast<int>(std::lround(kCrackWidth * px_per_m)));
  for (const auto& line : lines) {
    if (const auto pts = shape.outline(line); !pts.empty()) {
      cv::polylines(visible, std::vector<std::vector<cv::Point>>{pts}, false, kCrack, thickness, cv::LINE_AA, kShift);
    }
  }
}

/// Droppings: a white splash with smaller splashes around it. A nest: brown twigs in a heap.
void bird(const Shape& shape, const field::Anomaly& a, Random& random, cv::Mat& visible) {
  const double side = a.size.minCoeff();
  const auto fill = [&](const std::vector<Eigen::Vector2d>& uv, const cv::Scalar& colour) {
    if (const auto pts = shape.outline(uv); !pts.empty()) {
      cv::fillPoly(visible, std::vector<std::vector<cv::Point>>{pts}, colour, cv::LINE_AA, kShift);
    }
  };
  if (random.uniform() < 0.7) {
    fill(blob(a.position, Eigen::Vector2d::Constant(0.38 * side), 0.12, random), kDropping);
    const int splashes = 3 + static_cast<int>(random.uniform(0.0, 4.0));
    for (int k = 0; k < splashes; ++k) {
      const double angle = random.uniform(0.0, 2.0 * M_PI), distance = random.uniform(0.3, 0.4) * side;
      const Eigen::Vector2d at = a.position + distance * Eigen::Vector2d(std::cos(angle), std::sin(angle));
      fill(blob(at, Eigen::Vector2d::Constant(random.uniform(0.06, 0.1) * side), 0.1, random), kDropping);
    }
    return;
  }
  fill(blob(a.position, Eigen::Vector2d::Constant(0.45 * side), 0.1, random), kNest);
  for (int k = 0; k < 14; ++k) {
    const double angle = random.uniform(0.0, M_PI), r = random.uniform(0.0, 0.3) * side;
    const double spin = random.uniform(0.0, 2.0 * M_PI);
    const Eigen::Vector2d mid = a.position + r * Eigen::Vector2d(std::cos(spin), std::sin(spin));
    const Eigen::Vector2d half = 0.13 * side * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    const auto pts = shape.outline({mid - half, mid + half});
    if (pts.size() == 2) cv::line(visible, pts[0], pts[1], k % 2 == 0 ? kTwigDark : kTwigLight, 1, cv::LINE_AA, kShift);
  }
}

/// A hot spot shows only in the thermal image: a cell-sized patch warmer than the panel.
void hot_spot(const Shape& shape, const field::Anomaly& a, double px_per_m, const Settings& settings,
              const Temperatures& temperatures, Random& random, cv::Mat& thermal) {
  if (thermal.empty()) return;
  const auto pts = shape.outline(blob(a.position, 0.42 * a.size, 0.05, random));
  if (pts.empty()) return;
  const double sigma = 0.6 * kSoftEdge * px_per_m;
  const cv::Rect roi = region(pts, static_cast<int>(std::ceil(3.0 * sigma)), thermal.size());
  if (roi.empty()) return;
  const double rise = temperatures.hot_spot_min + a.severity * (temperatures.hot_spot_max - temperatures.hot_spot_min);
  const double levels = thermal_level(settings, rise) - thermal_level(settings, 0.0);
  cv::Mat warm;
  soft_mask(pts, roi, sigma).convertTo(warm, CV_8U, levels / 255.0);
  cv::Mat target = thermal(roi);
  cv::add(target, warm, target);
}

}  // namespace

void draw_anomaly(const View& view, const field::Panel& panel, const field::Anomaly& anomaly, std::uint64_t seed,
                  const Settings& settings, const Temperatures& temperatures, cv::Mat& visible, cv::Mat& thermal) {
  Random random(mix(seed, hash(anomaly.id)));
  const Shape shape{.view = view, .panel = panel};
  const Eigen::Vector3d centre = panel.point(anomaly.position);
  const double px_per_m = 0.5 * (view.scale(centre, panel.u_axis) + view.scale(centre, panel.v_axis));
  if (!(px_per_m > 0.0)) return;
  switch (anomaly.anomaly_class) {
    case field::AnomalyClass::soiling:
      sand(shape, anomaly, px_per_m, random, visible);
      return;
    case field::AnomalyClass::crack:
      crack(shape, anomaly, px_per_m, random, visible);
      return;
    case field::AnomalyClass::bird:
      bird(shape, anomaly, random, visible);
      return;
    case field::AnomalyClass::hot_spot:
      hot_spot(shape, anomaly, px_per_m, settings, temperatures, random, thermal);
      return;
    case field::AnomalyClass::other:
      // No look of its own (the field generator never makes one): not drawn.
      return;
  }
}

}  // namespace sunfleet::renderer::detail
