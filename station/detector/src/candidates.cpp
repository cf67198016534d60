// Candidates: where a frame differs from its panels' glass, and what each region looks like.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "sunfleet/detector/stages.hpp"

namespace sunfleet::detector {

namespace {

/// Glass is at most this share of bright_rise brighter than the mean of the bluish pixels.
constexpr double kDarkRise = 0.5;

/// A quadrilateral completed from a hull may be at most this much larger than the hull: a corner
/// hidden, not half the panel.
constexpr double kMostCompleted = 1.3;

/// A cut corner of a panel is restored when at least this large, px.
constexpr int kLeastCut = 3;

/// Pixels this close to a panel's outline are at its border (sand drifts lie there), px.
constexpr int kBorderPx = 3;

/// Other candidates this close to a visible one are its neighbourhood, px.
constexpr int kNearPx = 8;

/// The panel whose glass has hull `hull`: a panel is a quadrilateral in the image, so the hull's
/// four longest sides, extended to meet, give it whole when something on a corner hides the
/// glass there. None when the hull does not look like a cut quadrilateral.
std::optional<std::vector<cv::Point>> completed(const std::vector<cv::Point>& hull) {
  std::vector<cv::Point> approx;
  cv::approxPolyDP(hull, approx, 1.5, true);
  const std::size_t n = approx.size();
  if (n <= 4) return std::nullopt;
  std::vector<std::pair<double, std::size_t>> sides;
  for (std::size_t i = 0; i < n; ++i) sides.emplace_back(cv::norm(approx[(i + 1) % n] - approx[i]), i);
  std::partial_sort(sides.begin(), sides.begin() + 4, sides.end(), std::greater<>());
  std::vector<std::size_t> longest;
  for (int k = 0; k < 4; ++k) longest.push_back(sides[static_cast<std::size_t>(k)].second);
  std::sort(longest.begin(), longest.end());
  std::vector<cv::Point> quad;
  for (std::size_t k = 0; k < 4; ++k) {
    const std::size_t i = longest[k], j = longest[(k + 1) % 4];
    const cv::Point2d a0 = approx[i], a1 = approx[(i + 1) % n], b0 = approx[j], b1 = approx[(j + 1) % n];
    const cv::Point2d da = a1 - a0, db = b1 - b0;
    const double cross = da.x * db.y - da.y * db.x;
    if (std::abs(cross) < 1e-6 * cv::norm(da) * cv::norm(db)) return std::nullopt;
    const double t = ((b0 - a0).x * db.y - (b0 - a0).y * db.x) / cross;
    const cv::Point2d p = a0 + t * da;
    quad.emplace_back(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
  }
  const double area = cv::contourArea(quad);
  // Against the polygon it extends, not the hull: its sides are chords of the hull's, so a
  // quadrilateral that restores a corner may still be a little smaller than the hull.
  if (!cv::isContourConvex(quad) || area < cv::contourArea(approx) || area > kMostCompleted * cv::contourArea(hull)) {
    return std::nullopt;
  }
  return quad;
}

/// Marks in `restored` the corners that `whole` (what completed() made of `hull`) adds to it:
/// those cut by at least kLeastCut px, after an opening that takes away the slivers of a pixel's
/// width where a side through the hull's vertices passes outside it, and a clean corner's
/// rounding by blur.
void restore_corners(const std::vector<cv::Point>& hull, const std::vector<cv::Point>& whole, cv::Mat& restored) {
  const cv::Rect roi = cv::boundingRect(whole) & cv::Rect(0, 0, restored.cols, restored.rows);
  if (roi.empty()) return;
  cv::Mat added(roi.size(), CV_8UC1, cv::Scalar(0));
  std::vector<cv::Point> w, h;
  for (const auto& p : whole) w.push_back(p - roi.tl());
  for (const auto& p : hull) h.push_back(p - roi.tl());
  cv::fillConvexPoly(added, w, cv::Scalar(255));
  cv::fillConvexPoly(added, h, cv::Scalar(0));
  cv::morphologyEx(added, added, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2, 2)));
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(added, labels, stats, centroids, 8);
  for (int k = 1; k < n; ++k) {
    if (stats.at<int>(k, cv::CC_STAT_AREA) >= kLeastCut) restored(roi).setTo(255, labels == k);
  }
}

/// The median grey level of `values` over `mask`; −1 when the mask is empty.
int median_of(const cv::Mat& values, const cv::Mat& mask) {
  const int channels[] = {0};
  const int bins[] = {256};
  const float range[] = {0.0F, 256.0F};
  const float* ranges[] = {range};
  cv::Mat hist;
  cv::calcHist(&values, 1, channels, mask, hist, 1, bins, ranges);
  const double half = 0.5 * cv::sum(hist)[0];
  if (half <= 0.0) return -1;
  double seen = 0.0;
  int median = 0;
  for (; median < 255 && (seen += hist.at<float>(median)) < half; ++median) {
  }
  return median;
}

/// What the regions of one kind are measured on.
struct Channels {
  Kind kind = Kind::white;
  const cv::Mat& level;   ///< CV_8UC1: brightness (visible) or grey levels above the panel (hot)
  double level_offset;    ///< subtracted from `level`: the glass's brightness, or 0
  double level_scale;     ///< multiplies it: 1, or °C per grey level
  const cv::Mat* warmth;  ///< CV_16SC1 red − blue; null for hot regions
  double warmth_offset;   ///< the glass's
  const cv::Mat& border;  ///< CV_8UC1: next to a panel's outline
  const cv::Mat& restored;  ///< CV_8UC1: in a corner restore_corners() gave back to its panel
};

/// Regions of `mask` (8-connected) of at least `min_area` px, measured on `ch`. Traced as
/// contours, which costs in proportion to the candidates, not the image.
void regions(const cv::Mat& mask, const Channels& ch, double min_area, std::vector<Candidate>& out) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  cv::Mat inside;
  const int last_x = mask.cols - 1, last_y = mask.rows - 1;
  for (const auto& contour : contours) {
    const cv::Rect box = cv::boundingRect(contour);
    if (box.area() < min_area) continue;
    inside.create(box.size(), CV_8UC1);
    inside.setTo(0);
    cv::drawContours(inside, std::vector<std::vector<cv::Point>>{contour}, 0, cv::Scalar(255), cv::FILLED, cv::LINE_8,
                     cv::noArray(), 0, -box.tl());
    // Moments of the region's pixels, each a unit square (hence the 1/12 below).
    double n = 0.0, filled = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, syy = 0.0, sxy = 0.0;
    double sum = 0.0, sum2 = 0.0, peak = -std::numeric_limits<double>::infinity(), wsum = 0.0, wsum2 = 0.0, texture = 0.0,
           border = 0.0, restored = 0.0;
    for (int y = 0; y < box.height; ++y) {
      const int iy = box.y + y;
      const std::uint8_t* in = inside.ptr<std::uint8_t>(y);
      const std::uint8_t* m = mask.ptr<std::uint8_t>(iy) + box.x;
      const std::uint8_t* v = ch.level.ptr<std::uint8_t>(iy) + box.x;
      const std::uint8_t* below = ch.level.ptr<std::uint8_t>(std::min(iy + 1, last_y)) + box.x;
      const std::uint8_t* edge = ch.border.ptr<std::uint8_t>(iy) + box.x;
      const std::uint8_t* corner = ch.restored.ptr<std::uint8_t>(iy) + box.x;
      const std::int16_t* w = ch.warmth ? ch.warmth->ptr<std::int16_t>(iy) + box.x : nullptr;
      for (int x = 0; x < box.width; ++x) {
        if (!in[x]) continue;
        filled += 1.0;
        if (!m[x]) continue;
        const double px = x + 0.5, py = y + 0.5;
        n += 1.0;
        sx += px;
        sy += py;
        sxx += px * px;
        syy += py * py;
        sxy += px * py;
        sum += v[x];
        sum2 += static_cast<double>(v[x]) * v[x];
        peak = std::max(peak, static_cast<double>(v[x]));
        const int right = box.x + x < last_x ? v[x + 1] : v[x];
        texture += std::abs(right - v[x]) + std::abs(below[x] - v[x]);
        border += edge[x] != 0;
        restored += corner[x] != 0;
        if (w) {
          wsum += w[x];
          wsum2 += static_cast<double>(w[x]) * w[x];
        }
      }
    }
    if (n < min_area) continue;
    const double mx = sx / n, my = sy / n;
    const double cxx = sxx / n - mx * mx + 1.0 / 12.0, cyy = syy / n - my * my + 1.0 / 12.0, cxy = sxy / n - mx * my;
    const double mid = 0.5 * (cxx + cyy), spread = std::sqrt(0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
    std::vector<cv::Point> hull;
    cv::convexHull(contour, hull);
    const double mean = sum / n;
    const double level_mean = ch.level_scale * (mean - ch.level_offset);
    const double level_peak = ch.level_scale * (peak - ch.level_offset);
    Candidate c{.kind = ch.kind, .box = box, .centre = {box.x + mx, box.y + my}, .area = n, .features = {}};
    auto& f = c.features;
    f[f_kind] = static_cast<float>(ch.kind);
    f[f_log_area] = static_cast<float>(std::log(n));
    f[f_log_elongation] = static_cast<float>(0.5 * std::log((mid + spread) / std::max(mid - spread, 1e-9)));
    // Pixels a polygon through pixel centres covers: its area plus half its perimeter plus one.
    f[f_solidity] = static_cast<float>(std::min(1.0, n / (cv::contourArea(hull) + 0.5 * cv::arcLength(hull, true) + 1.0)));
    f[f_filled] = static_cast<float>(n / filled);
    f[f_width] = static_cast<float>(2.0 * n / std::max(cv::arcLength(contour, true), 1.0));
    f[f_border] = static_cast<float>(border / n);
    f[f_restored] = static_cast<float>(restored / n);
    f[f_level_mean] = static_cast<float>(level_mean);
    f[f_level_peak] = static_cast<float>(level_peak);
    f[f_level_std] = static_cast<float>(ch.level_scale * std::sqrt(std::max(0.0, sum2 / n - mean * mean)));
    f[f_level_fill] = static_cast<float>(level_mean / std::max(level_peak, 1e-3));
    f[f_texture] = static_cast<float>(ch.level_scale * texture / (2.0 * n));
    if (ch.warmth) {
      f[f_relative_texture] = static_cast<float>(texture / (2.0 * n) / std::max(mean, 1.0));
      f[f_relative_std] = static_cast<float>(std::sqrt(std::max(0.0, sum2 / n - mean * mean)) / std::max(mean, 1.0));
      const double wm = wsum / n;
      f[f_warmth_mean] = static_cast<float>(wm - ch.warmth_offset);
      f[f_warmth_std] = static_cast<float>(std::sqrt(std::max(0.0, wsum2 / n - wm * wm)));
    }
    out.push_back(c);
  }
}

void check(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("detector: " + what);
}

}  // namespace

std::vector<Candidate> candidates(const Image& image, const DetectorConfig& c) {
  check(image.visible.type() == CV_8UC3 && !image.visible.empty(), "the visible image must be CV_8UC3");
  const bool thermal = !image.thermal.empty();
  if (thermal) {
    check(image.thermal.type() == CV_8UC1 && image.thermal.size() == image.visible.size(),
          "the thermal image must be CV_8UC1 of the visible image's size");
    check(image.thermal_min_c < image.thermal_max_c, "thermal_min_c must be below thermal_max_c");
  }

  cv::Mat bgr[3];
  cv::split(image.visible, bgr);
  const cv::Mat &b = bgr[0], &g = bgr[1], &r = bgr[2];
  cv::Mat brightness;
  cv::max(b, g, brightness);
  cv::max(brightness, r, brightness);
  // Glass is bluish and dark. Hue alone would join neighbouring panels across the thin bright
  // frames between them, since JPEG keeps colour at half the resolution of brightness.
  cv::Mat bluish, glass, dark;
  cv::subtract(b, r, bluish);  // saturates at 0
  cv::threshold(bluish, glass, c.glass_blueness, 255, cv::THRESH_BINARY);
  if (cv::countNonZero(glass) == 0) return {};
  cv::compare(brightness, cv::mean(brightness, glass)[0] + kDarkRise * c.bright_rise, dark, cv::CMP_LT);
  cv::bitwise_and(glass, dark, glass);

  // Each glass region is a panel as it appears, with what lies on it.
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(glass, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::Mat panels(glass.size(), CV_8UC1, cv::Scalar(0));
  // The corners restore_corners() gives back to the panels, apart: a candidate there is measured
  // by its share in them (f_restored), since blur rounds clean corners too, most where an
  // inter-panel gap meets a row's side.
  cv::Mat restored(glass.size(), CV_8UC1, cv::Scalar(0));
  std::vector<std::vector<cv::Point>> outlines;
  std::vector<cv::Point> hull;
  for (const auto& contour : contours) {
    if (cv::contourArea(contour) < c.min_panel_area_px) continue;
    cv::convexHull(contour, hull);
    // A panel cut by the image's edge is not completed: its missing corner is out of view.
    const cv::Rect reach = cv::boundingRect(hull);
    if (reach.x > 1 && reach.y > 1 && reach.br().x < glass.cols - 1 && reach.br().y < glass.rows - 1) {
      if (const auto whole = completed(hull)) restore_corners(hull, *whole, restored);
    }
    cv::fillConvexPoly(panels, hull, cv::Scalar(255));
    outlines.push_back(hull);
  }
  panels |= restored;
  if (c.frame_margin_px > 0) {
    const int k = 2 * c.frame_margin_px + 1;
    cv::erode(panels, panels, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k)));
  }
  cv::Mat on_glass;
  cv::bitwise_and(glass, panels, on_glass);
  if (cv::countNonZero(on_glass) == 0) return {};
  cv::Mat border;
  cv::erode(panels, border, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * kBorderPx + 1, 2 * kBorderPx + 1)));
  cv::subtract(panels, border, border);

  cv::Mat warmth;  // r − b, signed
  cv::subtract(r, b, warmth, cv::noArray(), CV_16S);
  const double glass_brightness = cv::mean(brightness, on_glass)[0];
  const double glass_warmth = cv::mean(warmth, on_glass)[0];

  const cv::Mat close = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  cv::Mat warm, white, neutral;
  cv::compare(brightness, glass_brightness + c.bright_rise, white, cv::CMP_GT);
  cv::compare(warmth, glass_warmth + c.white_warmth, neutral, cv::CMP_LE);
  cv::bitwise_and(white, neutral, white);
  cv::bitwise_and(white, panels, white);
  cv::compare(warmth, glass_warmth + c.warm_rise, warm, cv::CMP_GT);
  cv::bitwise_and(warm, panels, warm);
  // Not the fringe of a white region either: there JPEG's coarse colour mixes white into the glass.
  cv::Mat fringe;
  cv::dilate(white, fringe, cv::Mat());
  warm.setTo(0, fringe);
  cv::morphologyEx(white, white, cv::MORPH_CLOSE, close);
  cv::morphologyEx(warm, warm, cv::MORPH_CLOSE, close);

  std::vector<Candidate> out;
  regions(white, {Kind::white, brightness, glass_brightness, 1.0, &warmth, glass_warmth, border, restored}, c.min_area_px, out);
  // Panel frames and glints are light grey; cracks and droppings are white.
  std::erase_if(out, [&](const Candidate& k) { return k.features[f_level_peak] < c.white_peak; });
  regions(warm, {Kind::warm, brightness, glass_brightness, 1.0, &warmth, glass_warmth, border, restored}, c.min_area_px, out);
  // What lies around a region tells a piece of a crack net from a lone dot of a dropping.
  for (Candidate& a : out) {
    const cv::Rect near(a.box.x - kNearPx, a.box.y - kNearPx, a.box.width + 2 * kNearPx, a.box.height + 2 * kNearPx);
    double count = 0.0, area = 0.0;
    for (const Candidate& b : out) {
      if (&a == &b || (near & b.box).empty()) continue;
      count += 1.0;
      area += b.area;
    }
    a.features[f_near_count] = static_cast<float>(count);
    a.features[f_near_area] = static_cast<float>(std::log1p(area));
  }

  if (thermal) {
    const double per_c = 255.0 / (image.thermal_max_c - image.thermal_min_c);
    cv::Mat hot(image.thermal.size(), CV_8UC1, cv::Scalar(0));
    cv::Mat rise_levels(image.thermal.size(), CV_8UC1, cv::Scalar(0));
    const cv::Rect whole(0, 0, image.thermal.cols, image.thermal.rows);
    // Each panel against its own temperature: the median over its glass, which a hot spot (even
    // a whole substring, a third of it) hardly moves. But where most of a panel is hot (two or
    // three substrings, the whole module) its median is the hot level, so no panel is taken as
    // warmer than the median panel of the frame (the cooler of two).
    struct Glass {
      cv::Rect roi;
      cv::Mat mask;
      int median;
    };
    std::vector<Glass> glasses;
    for (const auto& outline : outlines) {
      const cv::Rect roi = cv::boundingRect(outline) & whole;
      if (roi.empty()) continue;
      cv::Mat mine(roi.size(), CV_8UC1, cv::Scalar(0));
      std::vector<cv::Point> local;
      for (const auto& p : outline) local.push_back(p - roi.tl());
      cv::fillConvexPoly(mine, local, cv::Scalar(255));
      cv::bitwise_and(mine, panels(roi), mine);
      cv::Mat its_glass;
      cv::bitwise_and(mine, on_glass(roi), its_glass);
      const int median = median_of(image.thermal(roi), its_glass);
      if (median >= 0) glasses.push_back({roi, mine, median});
    }
    std::vector<int> medians;
    for (const Glass& g : glasses) medians.push_back(g.median);
    const auto middle = medians.begin() + static_cast<std::ptrdiff_t>((medians.size() - 1) / 2);  // the lower of two
    std::nth_element(medians.begin(), middle, medians.end());
    for (const Glass& g : glasses) {
      cv::Mat above;
      cv::subtract(image.thermal(g.roi), cv::Scalar(std::min(g.median, *middle)), above);  // saturates at 0
      cv::Mat hot_here;
      cv::threshold(above, hot_here, c.hot_rise_c * per_c, 255, cv::THRESH_BINARY);
      cv::bitwise_and(hot_here, g.mask, hot_here);
      hot_here.copyTo(hot(g.roi), hot_here);
      above.copyTo(rise_levels(g.roi), g.mask);
    }
    regions(hot, {Kind::hot, rise_levels, 0.0, 1.0 / per_c, nullptr, 0.0, border, restored}, c.min_hot_area_px, out);
  }
  return out;
}

}  // namespace sunfleet::detector
