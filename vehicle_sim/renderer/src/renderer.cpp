#include "sunfleet/renderer/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <utility>

#include "draw.hpp"

namespace sunfleet::renderer {

namespace {

using detail::View;

/// Width of the aluminium frame around a panel's glass, m.
constexpr double kFrameWidth = 0.035;
/// Cells of a panel across its width and up its length (a 72-cell module).
constexpr int kCellsAcross = 6;
constexpr int kCellsUp = 12;
/// Height of the plane the culling footprint and the blur length are taken on, m: about the
/// panels' middle.
constexpr double kPanelLevel = 1.0;
/// How far a panel reaches from that plane horizontally and vertically, m: rows cull against
/// the footprint grown by it.
constexpr double kCullMargin = 3.0;

/// The noise patterns are this much larger than the image in each direction, px: frames take
/// windows at any of (margin + 1)² offsets.
constexpr int kNoiseMargin = 128;

const cv::Scalar kFrameColour(178, 182, 180);
const cv::Scalar kGlassColour(92, 50, 27);
const cv::Scalar kCellGapColour(116, 76, 50);

cv::Scalar scaled(const cv::Scalar& c, double k) { return {c[0] * k, c[1] * k, c[2] * k}; }

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("camera settings: " + what);
}

/// A panel as the camera sees it: frame, glass, cell gaps; its thermal image.
void draw_panel(const View& view, const field::Panel& panel, const Settings& settings,
                const Temperatures& temperatures, cv::Mat& visible, cv::Mat& thermal) {
  const auto c = panel.corners();
  const auto outline = view.points({c.begin(), c.end()});
  if (outline.empty()) return;
  const double w = panel.width, l = panel.length, f = kFrameWidth;
  const auto glass = view.points({panel.point({f, f}), panel.point({w - f, f}),
                                  panel.point({w - f, l - f}), panel.point({f, l - f})});
  if (glass.empty()) return;
  // Modules differ a little in tint and temperature.
  detail::Random tint(detail::mix(settings.seed, detail::hash(field::to_string(panel.id))));
  const double shade = tint.uniform(0.9, 1.1);
  cv::fillConvexPoly(visible, outline, kFrameColour, cv::LINE_AA, detail::kShift);
  cv::fillConvexPoly(visible, glass, scaled(kGlassColour, shade), cv::LINE_AA, detail::kShift);
  const cv::Scalar gap = scaled(kCellGapColour, shade);
  const auto line = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const auto pa = view.point(panel.point(a)), pb = view.point(panel.point(b));
    if (pa && pb) cv::line(visible, *pa, *pb, gap, 1, cv::LINE_AA, detail::kShift);
  };
  for (int i = 1; i < kCellsAcross; ++i) {
    const double u = f + (w - 2.0 * f) * i / kCellsAcross;
    line({u, f}, {u, l - f});
  }
  for (int j = 1; j < kCellsUp; ++j) {
    const double v = f + (l - 2.0 * f) * j / kCellsUp;
    line({f, v}, {w - f, v});
  }
  if (thermal.empty()) return;
  const double warm = tint.uniform(-1.0, 1.0);
  cv::fillConvexPoly(thermal, outline, cv::Scalar(detail::thermal_level(settings, temperatures.frame)),
                     cv::LINE_AA, detail::kShift);
  cv::fillConvexPoly(thermal, glass, cv::Scalar(detail::thermal_level(settings, temperatures.panel + warm)),
                     cv::LINE_AA, detail::kShift);
}

}  // namespace

namespace detail {

std::vector<cv::Point> View::points(const std::vector<Eigen::Vector3d>& ps) const {
  std::vector<cv::Point> out;
  out.reserve(ps.size());
  for (const auto& p : ps) {
    const auto q = point(p);
    if (!q) return {};
    out.push_back(*q);
  }
  return out;
}

double View::scale(const Eigen::Vector3d& p, const Eigen::Vector3d& direction) const {
  constexpr double kStep = 0.05;  // m
  const auto a = camera::project(intrinsics, pose, p);
  const auto b = camera::project(intrinsics, pose, p + kStep * direction);
  if (!a || !b) return 0.0;
  return (*b - *a).norm() / kStep;
}

double Random::normal() {
  const double u = 1.0 - uniform();  // (0, 1]
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * M_PI * uniform());
}

std::uint64_t mix(std::uint64_t seed, std::uint64_t salt) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (salt + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t hash(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

double thermal_level(const Settings& s, double celsius) {
  return 255.0 * (celsius - s.thermal_min_c) / (s.thermal_max_c - s.thermal_min_c);
}

}  // namespace detail

void validate(const Settings& s) {
  if (const auto bad = camera::problem(s.intrinsics)) require(false, "intrinsics: " + *bad);
  require(std::isfinite(s.exposure_s) && s.exposure_s >= 0.0 && s.exposure_s <= 0.1,
          "exposure_s must be in [0, 0.1] s, got " + std::to_string(s.exposure_s));
  require(std::isfinite(s.exposure_variation) && s.exposure_variation >= 0.0 && s.exposure_variation <= 0.5,
          "exposure_variation must be in [0, 0.5], got " + std::to_string(s.exposure_variation));
  require(std::isfinite(s.noise_sigma) && s.noise_sigma >= 0.0 && s.noise_sigma <= 50.0,
          "noise_sigma must be in [0, 50] grey levels, got " + std::to_string(s.noise_sigma));
  require(std::isfinite(s.thermal_min_c) && std::isfinite(s.thermal_max_c) && s.thermal_min_c < s.thermal_max_c,
          "thermal_min_c must be below thermal_max_c, got " + std::to_string(s.thermal_min_c) + " and " +
              std::to_string(s.thermal_max_c));
  require(std::isfinite(s.thermal_noise_c) && s.thermal_noise_c >= 0.0 && s.thermal_noise_c <= 10.0,
          "thermal_noise_c must be in [0, 10] °C, got " + std::to_string(s.thermal_noise_c));
}

Renderer::Renderer(field::Field field, field::Truth truth, Settings settings)
    : field_(std::move(field)), truth_(std::move(truth)), settings_(settings) {
  validate(settings_);
  if (const auto problems = field::validate(truth_, field_); !problems.empty()) {
    std::string all = "renderer: the truth does not fit the field:";
    for (const auto& p : problems) all += "\n  " + p;
    throw std::invalid_argument(all);
  }
  for (const field::Anomaly& a : truth_.anomalies) {
    // An anomaly crossing panels is drawn on each, from the same seed, in that panel's terms.
    for (const field::AnomalyOnPanel& part : field::panels_touched(field_, a)) {
      field::Anomaly here = a;
      here.position = part.position;
      anomalies_on_[part.panel].push_back(std::move(here));
    }
  }
  // What lies on the glass first, what lies on it after: a dropping on sand shows.
  const auto layer = [](field::AnomalyClass c) { return c == field::AnomalyClass::soiling ? 0 : 1; };
  for (auto& [id, list] : anomalies_on_) {
    std::stable_sort(list.begin(), list.end(), [&](const field::Anomaly& x, const field::Anomaly& y) {
      return layer(x.anomaly_class) < layer(y.anomaly_class);
    });
  }
  const cv::Size pattern_size(settings_.intrinsics.width + kNoiseMargin, settings_.intrinsics.height + kNoiseMargin);
  noise_visible_ = detail::noise_pattern(pattern_size, 3, settings_.noise_sigma, detail::mix(settings_.seed, 1));
  if (settings_.thermal) {
    const double sigma = settings_.thermal_noise_c * 255.0 / (settings_.thermal_max_c - settings_.thermal_min_c);
    noise_thermal_ = detail::noise_pattern(pattern_size, 1, sigma, detail::mix(settings_.seed, 2));
  }
}

std::vector<field::Panel> Renderer::panels_near(const camera::Pose& pose) const {
  const field::Plane level{.point = {0.0, 0.0, kPanelLevel}, .normal = Eigen::Vector3d::UnitZ()};
  const auto outline = camera::footprint(settings_.intrinsics, pose, level);
  Eigen::AlignedBox2d seen;
  if (outline) {
    for (const auto& p : *outline) seen.extend(p.head<2>());
    seen.min().array() -= kCullMargin;
    seen.max().array() += kCullMargin;
  } else {
    // The horizon is in view: every panel may be.
    seen = Eigen::AlignedBox2d(Eigen::Vector2d::Constant(-std::numeric_limits<double>::infinity()),
                               Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()));
  }
  std::vector<field::Panel> out;
  for (std::size_t r = 0; r < field_.rows.size(); ++r) {
    const field::Row& row = field_.rows[r];
    const Eigen::AlignedBox3d bounds = field::row_bounds(row);
    const Eigen::AlignedBox2d ground(bounds.min().head<2>(), bounds.max().head<2>());
    if (!ground.intersects(seen)) continue;
    int first = 0, last = row.panels - 1;
    if (outline) {
      // The panels whose start lies within the box's extent along the row, one either side.
      const Eigen::Vector2d axis = field::row_axis(row).head<2>();
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const Eigen::Vector2d& corner : {seen.corner(Eigen::AlignedBox2d::BottomLeft),
                                            seen.corner(Eigen::AlignedBox2d::BottomRight),
                                            seen.corner(Eigen::AlignedBox2d::TopLeft),
                                            seen.corner(Eigen::AlignedBox2d::TopRight)}) {
        const double s = (corner - row.origin).dot(axis);
        lo = std::min(lo, s);
        hi = std::max(hi, s);
      }
      const double pitch = field::panel_pitch(row);
      first = std::max(first, static_cast<int>(std::floor(lo / pitch)) - 1);
      last = std::min(last, static_cast<int>(std::ceil(hi / pitch)) + 1);
    }
    for (int i = first; i <= last; ++i) out.push_back(field::make_panel(row, static_cast<int>(r) + 1, i + 1));
  }
  std::sort(out.begin(), out.end(), [&](const field::Panel& a, const field::Panel& b) {
    return (a.point({0.5 * a.width, 0.5 * a.length}) - pose.position).squaredNorm() >
           (b.point({0.5 * b.width, 0.5 * b.length}) - pose.position).squaredNorm();
  });
  return out;
}

Frame Renderer::render(const camera::Pose& pose, const Motion& motion, std::uint64_t frame_index) const {
  const View view{.intrinsics = settings_.intrinsics, .pose = pose};
  const cv::Size size(settings_.intrinsics.width, settings_.intrinsics.height);
  Frame frame{.visible = cv::Mat(size, CV_8UC3),
              .thermal = settings_.thermal ? cv::Mat(size, CV_8UC1) : cv::Mat(),
              .thermal_min_c = settings_.thermal_min_c,
              .thermal_max_c = settings_.thermal_max_c};
  const std::vector<field::Panel> panels = panels_near(pose);
  detail::draw_ground(view, panels, settings_, temperatures_, frame.visible, frame.thermal);
  for (const field::Panel& panel : panels) {
    draw_panel(view, panel, settings_, temperatures_, frame.visible, frame.thermal);
    const auto on = anomalies_on_.find(panel.id);
    if (on == anomalies_on_.end()) continue;
    for (const field::Anomaly& a : on->second) {
      detail::draw_anomaly(view, panel, a, settings_.seed, settings_, temperatures_, frame.visible, frame.thermal);
    }
  }

  const Eigen::Vector2d blur = blur_px(pose, motion);
  detail::Random random(detail::mix(settings_.seed, frame_index + 1000));
  detail::motion_blur(frame.visible, blur);
  const double gain = std::exp(settings_.exposure_variation * random.normal());
  detail::expose(frame.visible, gain, noise_visible_, random);
  if (settings_.thermal) {
    // Thermal optics and detectors are softer than the visible camera's.
    cv::GaussianBlur(frame.thermal, frame.thermal, cv::Size(3, 3), 0.8);
    detail::motion_blur(frame.thermal, blur);
    detail::expose(frame.thermal, 1.0, noise_thermal_, random);
  }
  return frame;
}

Eigen::Vector2d Renderer::blur_px(const camera::Pose& pose, const Motion& motion) const {
  const camera::Intrinsics& in = settings_.intrinsics;
  const Eigen::Vector2d centre(in.cx, in.cy);
  const field::Plane level{.point = {0.0, 0.0, kPanelLevel}, .normal = Eigen::Vector3d::UnitZ()};
  const auto seen = camera::intersect(in, pose, centre, level);
  if (!seen) return Eigen::Vector2d::Zero();
  const double t = settings_.exposure_s;
  camera::Pose end{.position = pose.position + t * motion.velocity_mps, .attitude = pose.attitude};
  const double turn = motion.angular_rate_radps.norm() * t;
  if (turn > 0.0) {
    const Eigen::Matrix3d r = camera::world_from_frame(pose.attitude) *
                              Eigen::AngleAxisd(turn, motion.angular_rate_radps.normalized()).toRotationMatrix();
    const Eigen::Vector3d ypr = r.eulerAngles(2, 1, 0);
    end.attitude = {ypr.z(), ypr.y(), ypr.x()};
  }
  const auto moved = camera::project(in, end, *seen);
  if (!moved) return Eigen::Vector2d::Zero();
  return *moved - centre;
}

}  // namespace sunfleet::renderer
