// The anomalies as they look. Shapes are made in panel coordinates (m) from a seed of the
// anomaly's own, so they stay the same from frame to frame, at every resolution and on every
// panel an anomaly crosses, and are projected like everything else.

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "draw.hpp"

namespace sunfleet::renderer::detail {

namespace {

using field::Shape;
using Poly = std::vector<Eigen::Vector2d>;

// The renderer's looks of each kind, BGR; a truth's `look` overrides them.
const cv::Scalar kSand(70, 160, 215);
const cv::Scalar kCrack(228, 232, 236);
const cv::Scalar kShattered(128, 100, 84);
const cv::Scalar kDropping(232, 238, 240);
const cv::Scalar kNest(38, 68, 98);

/// Soft edge of sand and of a hot spot, m.
constexpr double kSoftEdge = 0.025;
/// Line width of a crack, m (at least one pixel is drawn).
constexpr double kCrackWidth = 0.012;

/// What every shape needs: where it is drawn and how.
struct Canvas {
  const View& view;
  const field::Panel& panel;
  double px_per_m = 0.0;
  cv::Mat& visible;

  std::vector<cv::Point> outline(const Poly& uv) const {
    std::vector<Eigen::Vector3d> world;
    world.reserve(uv.size());
    for (const auto& p : uv) world.push_back(panel.point(p));
    return view.points(world);
  }
  void fill(const Poly& uv, const cv::Scalar& colour) const {
    if (const auto pts = outline(uv); !pts.empty()) {
      cv::fillPoly(visible, std::vector<std::vector<cv::Point>>{pts}, colour, cv::LINE_AA, kShift);
    }
  }
  void line(const Poly& uv, const cv::Scalar& colour, int thickness) const {
    if (const auto pts = outline(uv); !pts.empty()) {
      cv::polylines(visible, std::vector<std::vector<cv::Point>>{pts}, false, colour, thickness, cv::LINE_AA, kShift);
    }
  }
};

cv::Scalar colour_of(const field::Anomaly& a, const cv::Scalar& fallback) {
  if (!a.look.colour) return fallback;
  return {a.look.colour->z(), a.look.colour->y(), a.look.colour->x()};  // RGB in the truth, BGR here
}

Eigen::Vector2d dir(double angle) { return {std::cos(angle), std::sin(angle)}; }

/// An irregular closed outline around `centre` with semi-axes `radii` (m, panel coordinates):
/// an ellipse whose radius wobbles by a few harmonics.
Poly blob(const Eigen::Vector2d& centre, const Eigen::Vector2d& radii, double wobble, Random& random) {
  constexpr int kVertices = 24;
  double amplitude[3], phase[3];
  for (int h = 0; h < 3; ++h) {
    amplitude[h] = random.uniform(0.0, wobble);
    phase[h] = random.uniform(0.0, 2.0 * M_PI);
  }
  Poly out;
  for (int k = 0; k < kVertices; ++k) {
    const double a = 2.0 * M_PI * k / kVertices;
    double r = 1.0;
    for (int h = 0; h < 3; ++h) r += amplitude[h] * std::cos((h + 2) * a + phase[h]);
    out.emplace_back(centre.x() + radii.x() * r * std::cos(a), centre.y() + radii.y() * r * std::sin(a));
  }
  return out;
}

/// The anomaly's rectangle in panel coordinates, m.
Eigen::AlignedBox2d box_of(const field::Anomaly& a) { return {a.position - 0.5 * a.size, a.position + 0.5 * a.size}; }

/// How far from `from` along `direction` (unit) the box reaches, m.
double reach(const Eigen::AlignedBox2d& box, const Eigen::Vector2d& from, const Eigen::Vector2d& direction) {
  double t = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 2; ++k) {
    if (std::abs(direction[k]) < 1e-12) continue;
    const double edge = direction[k] > 0.0 ? box.max()[k] : box.min()[k];
    t = std::min(t, (edge - from[k]) / direction[k]);
  }
  return std::max(0.0, t);
}

/// A jagged crack from `from` along `direction` for `length` m, its kinks up to `jag` × length
/// aside, clamped to the box.
Poly jagged(const Eigen::Vector2d& from, const Eigen::Vector2d& direction, double length, double jag,
            const Eigen::AlignedBox2d& box, Random& random) {
  const int segments = std::clamp(static_cast<int>(length / 0.04), 3, 12);
  const Eigen::Vector2d across(-direction.y(), direction.x());
  Poly out{from};
  for (int k = 1; k <= segments; ++k) {
    const double s = length * k / segments;
    const double aside = k == segments ? 0.0 : random.uniform(-jag, jag) * length;
    Eigen::Vector2d p = from + s * direction + aside * across;
    p = p.cwiseMax(box.min()).cwiseMin(box.max());
    out.push_back(p);
  }
  return out;
}

/// Branches off `trunk`: `count` of them at 20–65° from its direction, 20–50 % of its length,
/// each with a twig of its own when `depth` > 1.
void branch(const Poly& trunk, int count, int depth, const Eigen::AlignedBox2d& box, Random& random,
            std::vector<Poly>& lines) {
  if (trunk.size() < 3) return;
  const Eigen::Vector2d along = trunk.back() - trunk.front();
  const double length = along.norm();
  if (length < 1e-6) return;
  const double heading = std::atan2(along.y(), along.x());
  for (int b = 0; b < count; ++b) {
    const std::size_t at = 1 + static_cast<std::size_t>(random.uniform(0.0, static_cast<double>(trunk.size() - 2)));
    const double turn = random.uniform(0.35, 1.13) * (random.uniform() < 0.5 ? -1.0 : 1.0);
    const Eigen::Vector2d d = dir(heading + turn);
    const double l = std::min(random.uniform(0.2, 0.5) * length, reach(box, trunk[at], d));
    if (l < 0.01) continue;
    Poly twig = jagged(trunk[at], d, l, 0.08, box, random);
    if (depth > 1) branch(twig, 1, depth - 1, box, random, lines);
    lines.push_back(std::move(twig));
  }
}

/// The lines of a crack of each shape, m on the panel.
std::vector<Poly> crack_lines(const field::Anomaly& a, Shape shape, Random& random) {
  const Eigen::AlignedBox2d box = box_of(a);
  std::vector<Poly> lines;
  const auto through_centre = [&](double angle) {
    const Eigen::Vector2d d = dir(angle);
    const double back = 0.95 * reach(box, a.position, -d), ahead = 0.95 * reach(box, a.position, d);
    return jagged(a.position - back * d, d, back + ahead, 0.05, box, random);
  };
  switch (shape) {
    case Shape::line:
    case Shape::branching: {
      Poly trunk = through_centre(a.angle);
      branch(trunk, shape == Shape::line ? static_cast<int>(random.uniform(0.0, 2.0)) : 3 + static_cast<int>(random.uniform(0.0, 4.0)),
             shape == Shape::line ? 1 : 2, box, random, lines);
      lines.push_back(std::move(trunk));
      return lines;
    }
    case Shape::star: {
      // An impact: rays from a point, joined here and there by rings of the spider web.
      const int rays = 5 + static_cast<int>(random.uniform(0.0, 5.0));
      const double spin = random.uniform(0.0, 2.0 * M_PI);
      std::vector<Poly> spokes;
      for (int k = 0; k < rays; ++k) {
        const Eigen::Vector2d d = dir(spin + 2.0 * M_PI * (k + random.uniform(-0.25, 0.25)) / rays);
        const double l = random.uniform(0.6, 0.98) * reach(box, a.position, d);
        if (l > 0.005) spokes.push_back(jagged(a.position, d, l, 0.06, box, random));
      }
      const double ring = random.uniform(0.25, 0.5);
      for (std::size_t k = 0; k + 1 < spokes.size(); k += 1 + static_cast<std::size_t>(random.uniform(0.0, 2.0))) {
        const auto on = [&](const Poly& s) { return s.front() + ring * (s.back() - s.front()); };
        lines.push_back({on(spokes[k]), on(spokes[k + 1])});
      }
      lines.insert(lines.end(), spokes.begin(), spokes.end());
      return lines;
    }
    case Shape::shattered: {
      // Broken glass: a net of cracks between random points, each joined to its two nearest.
      const double area = a.size.prod();
      const int n = std::clamp(static_cast<int>(area / 0.004), 6, 40);
      Poly pts;
      for (int k = 0; k < n; ++k) {
        pts.emplace_back(random.uniform(box.min().x(), box.max().x()), random.uniform(box.min().y(), box.max().y()));
      }
      for (std::size_t k = 0; k < pts.size(); ++k) {
        std::vector<std::pair<double, std::size_t>> by_distance;
        for (std::size_t l = 0; l < pts.size(); ++l) {
          if (l != k) by_distance.emplace_back((pts[l] - pts[k]).squaredNorm(), l);
        }
        std::partial_sort(by_distance.begin(), by_distance.begin() + 2, by_distance.end());
        for (int m = 0; m < 2; ++m) lines.push_back({pts[k], pts[by_distance[static_cast<std::size_t>(m)].second]});
      }
      return lines;
    }
    default:
      return lines;
  }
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

/// Sand or dust over `uv`, soft-edged.
void soft_patch(const Canvas& c, const Poly& uv, double soft_m, const cv::Scalar& colour, double opacity) {
  const auto pts = c.outline(uv);
  if (pts.empty()) return;
  const double sigma = soft_m * c.px_per_m;
  const cv::Rect roi = region(pts, static_cast<int>(std::ceil(3.0 * sigma)), c.visible.size());
  if (roi.empty()) return;
  blend(c.visible, roi, soft_mask(pts, roi, sigma), colour, opacity);
}

/// Which sides of the panel (low v, high v, start u, end u) the anomaly's rectangle lies
/// against, within 2 cm.
std::array<bool, 4> against(const field::Anomaly& a, const field::Panel& panel) {
  constexpr double kNear = 0.02;
  const Eigen::AlignedBox2d b = box_of(a);
  return {b.min().y() <= kNear, b.max().y() >= panel.length - kNear, b.min().x() <= kNear,
          b.max().x() >= panel.width - kNear};
}

void soiling(const Canvas& c, const field::Anomaly& a, Shape shape, Random& random) {
  const cv::Scalar colour = colour_of(a, kSand);
  const double opacity = a.look.opacity > 0.0 ? a.look.opacity : 0.55 + 0.4 * a.severity;
  switch (shape) {
    case Shape::streak: {
      // Run-off: a band along `angle` that narrows towards its ends.
      const Eigen::AlignedBox2d box = box_of(a);
      const Eigen::Vector2d d = dir(a.angle), across(-d.y(), d.x());
      const double back = 0.9 * reach(box, a.position, -d), ahead = 0.9 * reach(box, a.position, d);
      const double width = random.uniform(0.1, 0.22) * (back + ahead);
      Poly left, right;
      constexpr int kSteps = 10;
      for (int k = 0; k <= kSteps; ++k) {
        const double s = -back + (back + ahead) * k / kSteps;
        const double taper = std::sin(M_PI * (0.1 + 0.8 * k / kSteps));
        const double half = 0.5 * width * taper * random.uniform(0.8, 1.2);
        left.push_back(a.position + s * d + half * across);
        right.push_back(a.position + s * d - half * across);
      }
      left.insert(left.end(), right.rbegin(), right.rend());
      soft_patch(c, left, 0.5 * kSoftEdge, colour, opacity);
      return;
    }
    case Shape::drift: {
      // Against the edges it lies on: a blob centred on that edge or corner, cut by the
      // rectangle, so it is straight along the frame and ragged on the glass.
      const auto side = against(a, c.panel);
      const Eigen::AlignedBox2d box = box_of(a);
      Eigen::Vector2d anchor = a.position, radii = 0.45 * a.size;
      if (side[0] || side[1]) {
        anchor.y() = side[0] ? box.min().y() : box.max().y();
        radii.y() = a.size.y();
      }
      if (side[2] || side[3]) {
        anchor.x() = side[2] ? box.min().x() : box.max().x();
        radii.x() = a.size.x();
      }
      soft_patch(c, blob(anchor, radii, 0.12, random), 0.6 * kSoftEdge, colour, opacity);
      return;
    }
    default:
      soft_patch(c, blob(a.position, 0.4 * a.size, random.uniform(0.04, 0.16), random), kSoftEdge, colour, opacity);
      return;
  }
}

void crack(const Canvas& c, const field::Anomaly& a, Shape shape, Random& random) {
  const double width = a.look.line_width_m > 0.0 ? a.look.line_width_m : kCrackWidth;
  const int thickness = std::max(1, static_cast<int>(std::lround(width * c.px_per_m)));
  if (shape == Shape::shattered) {
    // The crazed glass between the cracks scatters light: lighter, greyer than the glass.
    const Eigen::AlignedBox2d box = box_of(a);
    c.fill({box.corner(Eigen::AlignedBox2d::BottomLeft), box.corner(Eigen::AlignedBox2d::BottomRight),
            box.corner(Eigen::AlignedBox2d::TopRight), box.corner(Eigen::AlignedBox2d::TopLeft)},
           kShattered);
  }
  const cv::Scalar colour = colour_of(a, kCrack);
  for (const Poly& line : crack_lines(a, shape, random)) c.line(line, colour, thickness);
}

/// Droppings: a white splash with smaller splashes around it. A nest: brown twigs in a heap.
void bird(const Canvas& c, const field::Anomaly& a, Shape shape, Random& random) {
  const double side = a.size.minCoeff();
  if (shape == Shape::dropping) {
    const cv::Scalar colour = colour_of(a, kDropping);
    c.fill(blob(a.position, 0.38 * a.size, 0.12, random), colour);
    const int splashes = 3 + static_cast<int>(random.uniform(0.0, 4.0));
    for (int k = 0; k < splashes; ++k) {
      const double angle = random.uniform(0.0, 2.0 * M_PI), distance = random.uniform(0.3, 0.4);
      const Eigen::Vector2d at = a.position + distance * a.size.cwiseProduct(dir(angle));
      c.fill(blob(at, Eigen::Vector2d::Constant(random.uniform(0.06, 0.1) * side), 0.1, random), colour);
    }
    return;
  }
  const cv::Scalar colour = colour_of(a, kNest);
  c.fill(blob(a.position, 0.45 * a.size, 0.1, random), colour);
  const int thickness = a.look.line_width_m > 0.0 ? std::max(1, static_cast<int>(std::lround(a.look.line_width_m * c.px_per_m))) : 1;
  for (int k = 0; k < 14; ++k) {
    const double angle = random.uniform(0.0, M_PI), r = random.uniform(0.0, 0.3);
    const double spin = random.uniform(0.0, 2.0 * M_PI);
    const Eigen::Vector2d mid = a.position + r * a.size.cwiseProduct(dir(spin));
    const Eigen::Vector2d half = 0.13 * side * dir(angle);
    c.line({mid - half, mid + half}, k % 2 == 0 ? 0.6 * colour : 1.3 * colour, thickness);
  }
}

/// A hot spot shows only in the thermal image: a cell-sized warm patch, or a whole bypassed
/// substring of cells evenly warm.
void hot_spot(const Canvas& c, const field::Anomaly& a, Shape shape, const Settings& settings,
              const Temperatures& temperatures, Random& random, cv::Mat& thermal) {
  if (thermal.empty()) return;
  const Eigen::AlignedBox2d box = box_of(a);
  const Poly uv = shape == Shape::substring
                      ? Poly{box.corner(Eigen::AlignedBox2d::BottomLeft), box.corner(Eigen::AlignedBox2d::BottomRight),
                             box.corner(Eigen::AlignedBox2d::TopRight), box.corner(Eigen::AlignedBox2d::TopLeft)}
                      : blob(a.position, 0.42 * a.size, 0.05, random);
  const auto pts = c.outline(uv);
  if (pts.empty()) return;
  const double sigma = 0.6 * kSoftEdge * c.px_per_m;
  const cv::Rect roi = region(pts, static_cast<int>(std::ceil(3.0 * sigma)), thermal.size());
  if (roi.empty()) return;
  const double rise = a.rise_c > 0.0 ? a.rise_c
                                     : temperatures.hot_spot_min + a.severity * (temperatures.hot_spot_max - temperatures.hot_spot_min);
  const double levels = thermal_level(settings, rise) - thermal_level(settings, 0.0);
  cv::Mat warm;
  soft_mask(pts, roi, sigma).convertTo(warm, CV_8U, levels / 255.0);
  cv::Mat target = thermal(roi);
  cv::add(target, warm, target);
}

/// The shape drawn for an anomaly whose truth names none: the looks of the first renderer.
Shape default_shape(const field::Anomaly& a, Random& random) {
  switch (a.anomaly_class) {
    case field::AnomalyClass::soiling: return Shape::blob;
    case field::AnomalyClass::crack: return a.severity >= 0.7 ? Shape::shattered : Shape::line;
    case field::AnomalyClass::bird: return random.uniform() < 0.7 ? Shape::dropping : Shape::nest;
    case field::AnomalyClass::hot_spot: return Shape::cell;
    case field::AnomalyClass::other: break;
  }
  return Shape::unspecified;
}

/// Runs `draw` so that it changes `visible` and `thermal` only inside `clip` (panel
/// coordinates): the part of an anomaly on one of the panels it crosses.
void clipped(const Canvas& c, const Eigen::AlignedBox2d& clip, cv::Mat& thermal, const std::function<void()>& draw) {
  const auto pts = c.outline({clip.corner(Eigen::AlignedBox2d::BottomLeft), clip.corner(Eigen::AlignedBox2d::BottomRight),
                              clip.corner(Eigen::AlignedBox2d::TopRight), clip.corner(Eigen::AlignedBox2d::TopLeft)});
  if (pts.empty()) return;
  const cv::Mat visible_before = c.visible.clone();
  const cv::Mat thermal_before = thermal.empty() ? cv::Mat() : thermal.clone();
  draw();
  cv::Mat outside(c.visible.size(), CV_8UC1, cv::Scalar(255));
  cv::fillPoly(outside, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(0), cv::LINE_8, kShift);
  visible_before.copyTo(c.visible, outside);
  if (!thermal.empty()) thermal_before.copyTo(thermal, outside);
}

}  // namespace

void draw_anomaly(const View& view, const field::Panel& panel, const field::Anomaly& anomaly, std::uint64_t seed,
                  const Settings& settings, const Temperatures& temperatures, cv::Mat& visible, cv::Mat& thermal) {
  Random random(mix(seed, hash(anomaly.id)));
  const Eigen::Vector3d centre = panel.point(anomaly.position);
  const double px_per_m = 0.5 * (view.scale(centre, panel.u_axis) + view.scale(centre, panel.v_axis));
  if (!(px_per_m > 0.0)) return;
  const Canvas canvas{.view = view, .panel = panel, .px_per_m = px_per_m, .visible = visible};
  const Shape shape = anomaly.shape != Shape::unspecified ? anomaly.shape : default_shape(anomaly, random);
  // A truth that names no shape names no direction either: its crack runs along its long side.
  const field::Anomaly& a = anomaly;
  field::Anomaly along_long_side;
  if (anomaly.shape == Shape::unspecified && anomaly.size.y() > anomaly.size.x()) {
    along_long_side = anomaly;
    along_long_side.angle = 0.5 * M_PI;
  }
  const field::Anomaly& drawn = along_long_side.id.empty() ? a : along_long_side;
  const auto draw = [&] {
    switch (anomaly.anomaly_class) {
      case field::AnomalyClass::soiling: soiling(canvas, drawn, shape, random); return;
      case field::AnomalyClass::crack: crack(canvas, drawn, shape, random); return;
      case field::AnomalyClass::bird: bird(canvas, drawn, shape, random); return;
      case field::AnomalyClass::hot_spot:
        hot_spot(canvas, drawn, shape, settings, temperatures, random, thermal);
        return;
      case field::AnomalyClass::other:
        // No look of its own (the field generator never makes one): not drawn.
        return;
    }
  };
  // Only the part on this panel, and within the rectangle the truth says it covers.
  const Eigen::AlignedBox2d on_panel(Eigen::Vector2d::Zero(), Eigen::Vector2d(panel.width, panel.length));
  const Eigen::AlignedBox2d box = box_of(anomaly);
  const Eigen::AlignedBox2d clip = box.intersection(on_panel);
  if (clip.isEmpty()) return;
  const bool whole = on_panel.contains(box.min() - Eigen::Vector2d::Constant(kSoftEdge)) &&
                     on_panel.contains(box.max() + Eigen::Vector2d::Constant(kSoftEdge));
  if (whole && shape != Shape::drift) {
    draw();
  } else {
    clipped(canvas, clip, thermal, draw);
  }
}

}  // namespace sunfleet::renderer::detail
