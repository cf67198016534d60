#include "sunfleet/detector/detector.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

namespace sunfleet::detector {

namespace {

using field::AnomalyClass;

/// What the visible image says about the glass of the panels in view.
struct Background {
  double brightness = 0.0;  ///< mean of max(b, g, r) over the glass, grey levels
  double warmth = 0.0;      ///< mean of r − b over the glass, grey levels
};

/// A connected region of candidate pixels with what classification needs.
struct Region {
  cv::Rect box;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< px, pixel centres at +0.5
  double area = 0.0;                                  ///< px
  double elongation = 1.0;                            ///< major / minor axis
  double mean = 0.0;                                  ///< of the measured channel over the region
  double peak = 0.0;                                  ///< its maximum
  double spread = 0.0;                                ///< its standard deviation
  double solidity = 1.0;   ///< pixels / pixels the convex hull covers
};


/// Glass is at most this share of bright_rise brighter than the mean of the bluish pixels.
constexpr double kDarkRise = 0.5;

/// A quadrilateral completed from a hull may be at most this much larger than the hull: a corner
/// hidden, not half the panel.
constexpr double kMostCompleted = 1.3;

/// The panel whose glass has hull `hull`: a panel is a quadrilateral in the image, so the hull's
/// four longest sides, extended to meet, give it whole when something on a corner hides the
/// glass there. The hull itself when it does not look like a cut quadrilateral.
std::vector<cv::Point> completed(const std::vector<cv::Point>& hull) {
  std::vector<cv::Point> approx;
  cv::approxPolyDP(hull, approx, 1.5, true);
  const std::size_t n = approx.size();
  if (n <= 4) return hull;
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
    if (std::abs(cross) < 1e-6 * cv::norm(da) * cv::norm(db)) return hull;
    const double t = ((b0 - a0).x * db.y - (b0 - a0).y * db.x) / cross;
    const cv::Point2d p = a0 + t * da;
    quad.emplace_back(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
  }
  const double area = cv::contourArea(quad);
  if (!cv::isContourConvex(quad) || area < cv::contourArea(hull) || area > kMostCompleted * cv::contourArea(hull)) return hull;
  return quad;
}

double squash(double x) { return 1.0 / (1.0 + std::exp(-x)); }

/// A region's class within its colour group and how clearly: `margin` > 0 is clear, in units
/// of the thresholds' own scales.
struct Verdict {
  bool primary = false;  ///< white: a crack rather than a dropping; warm: sand rather than a nest
  double margin = 0.0;
};

/// A white region is a crack when it is lines: long and narrow, or a net, star or crazed patch
/// whose pixels fill little of its hull and are dimmer on average than at their brightest (thin
/// lines lose brightness to their neighbours). Otherwise a solid, evenly white splash: a dropping.
Verdict white_verdict(const Region& r, const Background& bg, const DetectorConfig& c) {
  const double elongated = std::log(r.elongation / c.crack_elongation) / std::log(1.5);
  const double hollow = (c.crack_solidity - r.solidity) / 0.08;
  const double peak = std::max(r.peak - bg.brightness, 1.0);
  const double dim = (c.crack_fill - (r.mean - bg.brightness) / peak) / 0.08;
  const double lines = std::max(elongated, 0.5 * (hollow + dim));
  return {.primary = lines > 0.0, .margin = std::abs(lines)};
}

/// A warm region is sand when it is bright (sand lies on the glass as a light layer), a nest when
/// darker than the glass around it.
Verdict warm_verdict(const Region& r, const Background& bg, const DetectorConfig& c) {
  const double mean = (r.mean - bg.brightness - c.sand_brightness) / 10.0;
  const double peak = (r.peak - bg.brightness - c.sand_peak) / 15.0;
  const double sand = 0.5 * (mean + peak);
  return {.primary = sand > 0.0, .margin = std::abs(sand)};
}

/// The probability that a detection of class `c` with `margin` (see Verdict; for hot spots the
/// rise above the threshold in its units) and `area` px is right: a logistic in the margin and
/// the log of the area, fitted per class on frames of the development family of fields
/// (field::development_variety, tests/detector), never on the held-out one.
double calibrated(AnomalyClass c, double margin, double area) {
  struct Fit {
    double margin, log_area, offset;
  };
  Fit f{0.0, 0.0, 0.0};
  switch (c) {
    case AnomalyClass::soiling: f = {-0.110, 1.013, -2.059}; break;
    case AnomalyClass::crack: f = {0.219, 1.445, -2.432}; break;
    case AnomalyClass::bird: f = {3.327, 1.375, -4.017}; break;
    case AnomalyClass::hot_spot: f = {1.280, 1.501, 0.324}; break;
    case AnomalyClass::other: break;
  }
  return squash(f.margin * margin + f.log_area * std::log(std::max(area, 1.0)) + f.offset);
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

/// Regions of `mask` (8-connected) of at least `min_area` px; `values` is the channel measured
/// over each. Traced as contours, which costs in proportion to the candidates, not the image.
std::vector<Region> regions(const cv::Mat& mask, const cv::Mat& values, double min_area) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  std::vector<Region> out;
  cv::Mat inside;
  for (const auto& contour : contours) {
    Region r;
    r.box = cv::boundingRect(contour);
    inside.create(r.box.size(), CV_8UC1);
    inside.setTo(0);
    cv::drawContours(inside, std::vector<std::vector<cv::Point>>{contour}, 0, cv::Scalar(255), cv::FILLED,
                     cv::LINE_8, cv::noArray(), 0, -r.box.tl());
    // Moments of the region's pixels, each a unit square (hence the 1/12 below).
    double n = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, syy = 0.0, sxy = 0.0, sum = 0.0, sum2 = 0.0, peak = 0.0;
    for (int y = 0; y < r.box.height; ++y) {
      const std::uint8_t* in = inside.ptr<std::uint8_t>(y);
      const std::uint8_t* m = mask.ptr<std::uint8_t>(r.box.y + y) + r.box.x;
      const std::uint8_t* v = values.ptr<std::uint8_t>(r.box.y + y) + r.box.x;
      for (int x = 0; x < r.box.width; ++x) {
        if (!in[x] || !m[x]) continue;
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
      }
    }
    if (n < min_area) continue;
    const double mx = sx / n, my = sy / n;
    const double cxx = sxx / n - mx * mx + 1.0 / 12.0, cyy = syy / n - my * my + 1.0 / 12.0, cxy = sxy / n - mx * my;
    const double mid = 0.5 * (cxx + cyy), spread = std::sqrt(0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
    r.area = n;
    r.centre = {r.box.x + mx, r.box.y + my};
    r.elongation = std::sqrt((mid + spread) / std::max(mid - spread, 1e-9));
    r.mean = sum / n;
    r.peak = peak;
    r.spread = std::sqrt(std::max(0.0, sum2 / n - r.mean * r.mean));
    std::vector<cv::Point> hull;
    cv::convexHull(contour, hull);
    // Pixels a polygon through pixel centres covers: its area plus half its perimeter plus one.
    r.solidity = std::min(1.0, n / (cv::contourArea(hull) + 0.5 * cv::arcLength(hull, true) + 1.0));
    out.push_back(r);
  }
  return out;
}

Detection detection(AnomalyClass c, const Region& r, double confidence) {
  return {.anomaly_class = c, .box = r.box, .centre_px = r.centre, .area_px = r.area, .confidence = confidence};
}

/// Joins detections of one class whose boxes come within `gap` px: pieces of one anomaly
/// (droppings with their splashes, a crack broken by blur).
std::vector<Detection> merge(std::vector<Detection> in, int gap) {
  bool merged = true;
  while (merged) {
    merged = false;
    for (std::size_t i = 0; i < in.size() && !merged; ++i) {
      const cv::Rect grown(in[i].box.x - gap, in[i].box.y - gap, in[i].box.width + 2 * gap, in[i].box.height + 2 * gap);
      for (std::size_t j = i + 1; j < in.size(); ++j) {
        if (in[j].anomaly_class != in[i].anomaly_class || (grown & in[j].box).empty()) continue;
        Detection& a = in[i];
        const Detection& b = in[j];
        const double area = a.area_px + b.area_px;
        a.centre_px = (a.centre_px * a.area_px + b.centre_px * b.area_px) / area;
        a.area_px = area;
        a.box |= b.box;
        a.confidence = std::max(a.confidence, b.confidence);
        a.delta_t_c = std::max(a.delta_t_c, b.delta_t_c);
        in.erase(in.begin() + static_cast<std::ptrdiff_t>(j));
        merged = true;
        break;
      }
    }
  }
  return in;
}

void check(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("detector: " + what);
}

}  // namespace

Detector::Detector(DetectorConfig config) : config_(config) {
  const DetectorConfig& c = config_;
  check(c.glass_blueness > 0 && c.glass_blueness < 255, "glass_blueness must be in (0, 255)");
  check(c.min_panel_area_px > 0, "min_panel_area_px must be positive");
  check(c.frame_margin_px >= 0 && c.frame_margin_px < 50, "frame_margin_px must be in [0, 50)");
  check(c.bright_rise > 0.0 && c.bright_rise < 255.0, "bright_rise must be in (0, 255)");
  check(c.warm_rise > 0.0 && c.warm_rise < 510.0, "warm_rise must be in (0, 510)");
  check(c.white_warmth > 0.0 && c.white_warmth < 510.0, "white_warmth must be in (0, 510)");
  check(std::isfinite(c.sand_brightness), "sand_brightness must be finite");
  check(c.crack_elongation > 1.0, "crack_elongation must be above 1");
  check(c.crack_solidity > 0.0 && c.crack_solidity < 1.0, "crack_solidity must be in (0, 1)");
  check(c.crack_fill > 0.0 && c.crack_fill < 1.0, "crack_fill must be in (0, 1)");
  check(c.white_peak >= c.bright_rise, "white_peak must be at least bright_rise");
  check(std::isfinite(c.sand_peak), "sand_peak must be finite");
  check(c.min_confidence >= 0.0 && c.min_confidence < 1.0, "min_confidence must be in [0, 1)");
  check(c.min_hot_area_px >= 1.0, "min_hot_area_px must be at least 1");
  check(c.min_area_px >= 1.0, "min_area_px must be at least 1");
  check(c.hot_rise_c > 0.0 && std::isfinite(c.hot_rise_c), "hot_rise_c must be positive");
  check(c.merge_gap_px >= 0, "merge_gap_px must not be negative");
}

std::vector<Detection> Detector::detect(const Image& image) const {
  const DetectorConfig& c = config_;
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

  // Each glass region is a panel as it appears, with what lies on it: its hull, or the rectangle
  // around it when the hull nearly is one (a corner under sand shows no glass but is the panel's).
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(glass, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::Mat panels(glass.size(), CV_8UC1, cv::Scalar(0));
  std::vector<std::vector<cv::Point>> outlines;
  std::vector<cv::Point> hull;
  for (const auto& contour : contours) {
    if (cv::contourArea(contour) < c.min_panel_area_px) continue;
    cv::convexHull(contour, hull);
    // A panel cut by the image's edge is not completed: its missing corner is out of view.
    const cv::Rect reach = cv::boundingRect(hull);
    if (reach.x > 1 && reach.y > 1 && reach.br().x < glass.cols - 1 && reach.br().y < glass.rows - 1) hull = completed(hull);
    cv::fillConvexPoly(panels, hull, cv::Scalar(255));
    outlines.push_back(hull);
  }
  if (c.frame_margin_px > 0) {
    const int k = 2 * c.frame_margin_px + 1;
    cv::erode(panels, panels, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k)));
  }
  cv::Mat on_glass;
  cv::bitwise_and(glass, panels, on_glass);
  if (cv::countNonZero(on_glass) == 0) return {};

  cv::Mat warmth;  // r − b, signed
  cv::subtract(r, b, warmth, cv::noArray(), CV_16S);
  const Background bg{.brightness = cv::mean(brightness, on_glass)[0], .warmth = cv::mean(warmth, on_glass)[0]};

  const cv::Mat close = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  cv::Mat warm, white, neutral;
  cv::compare(brightness, bg.brightness + c.bright_rise, white, cv::CMP_GT);
  cv::compare(warmth, bg.warmth + c.white_warmth, neutral, cv::CMP_LE);
  cv::bitwise_and(white, neutral, white);
  cv::bitwise_and(white, panels, white);
  cv::compare(warmth, bg.warmth + c.warm_rise, warm, cv::CMP_GT);
  cv::bitwise_and(warm, panels, warm);
  // Not the fringe of a white region either: there JPEG's coarse colour mixes white into the glass.
  cv::Mat fringe;
  cv::dilate(white, fringe, cv::Mat());
  warm.setTo(0, fringe);
  cv::morphologyEx(white, white, cv::MORPH_CLOSE, close);
  cv::morphologyEx(warm, warm, cv::MORPH_CLOSE, close);

  std::vector<Detection> out;
  for (const Region& region : regions(white, brightness, c.min_area_px)) {
    // Panel frames and glints are light grey; cracks and droppings are white.
    if (region.peak - bg.brightness < c.white_peak) continue;
    const Verdict v = white_verdict(region, bg, c);
    out.push_back(detection(v.primary ? AnomalyClass::crack : AnomalyClass::bird, region,
                            calibrated(v.primary ? AnomalyClass::crack : AnomalyClass::bird, v.margin, region.area)));
  }
  for (const Region& region : regions(warm, brightness, c.min_area_px)) {
    const Verdict v = warm_verdict(region, bg, c);
    out.push_back(detection(v.primary ? AnomalyClass::soiling : AnomalyClass::bird, region,
                            calibrated(v.primary ? AnomalyClass::soiling : AnomalyClass::bird, v.margin, region.area)));
  }

  if (thermal) {
    const double per_c = 255.0 / (image.thermal_max_c - image.thermal_min_c);
    cv::Mat hot(image.thermal.size(), CV_8UC1, cv::Scalar(0));
    cv::Mat rise_levels(image.thermal.size(), CV_8UC1, cv::Scalar(0));
    const cv::Rect whole(0, 0, image.thermal.cols, image.thermal.rows);
    for (const auto& outline : outlines) {
      // Each panel against its own temperature: the median over its glass, which a hot spot
      // (even a whole substring, a third of it) hardly moves.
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
      if (median < 0) continue;
      cv::Mat above;
      cv::subtract(image.thermal(roi), cv::Scalar(median), above);  // saturates at 0
      cv::Mat hot_here;
      cv::threshold(above, hot_here, c.hot_rise_c * per_c, 255, cv::THRESH_BINARY);
      cv::bitwise_and(hot_here, mine, hot_here);
      hot_here.copyTo(hot(roi), hot_here);
      above.copyTo(rise_levels(roi), mine);
    }
    for (const Region& region : regions(hot, rise_levels, c.min_hot_area_px)) {
      const double rise_c = region.peak / per_c;
      Detection d = detection(AnomalyClass::hot_spot, region,
                              calibrated(AnomalyClass::hot_spot, (rise_c - c.hot_rise_c) / c.hot_rise_c, region.area));
      d.delta_t_c = rise_c;
      out.push_back(d);
    }
  }

  out = merge(std::move(out), c.merge_gap_px);
  std::erase_if(out, [&](const Detection& d) { return d.confidence < c.min_confidence; });
  std::sort(out.begin(), out.end(), [](const Detection& x, const Detection& y) { return x.confidence > y.confidence; });
  return out;
}

}  // namespace sunfleet::detector
