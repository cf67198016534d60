#pragma once
// The detector scored frame by frame on fields of a family (field::generate_varied), drawn by the
// real renderer and passed through the vehicle's JPEG: per class precision, recall and the
// localisation of the detections on the panel, and every detection's confidence beside whether
// it was right (the reliability curve). What the detector's trainer calibrates on, and what
// test_detector and bench_vision report.
//
// A truth anomaly counts when one of its parts (the piece on one panel it touches) lies whole in
// the frame; it is found when a detection of its class has its centre within the image rectangle,
// grown by kMatchMargin px, of any of its parts in view (issue 11: the truth holds an anomaly that
// crosses a panel's edge once, and the scorer matches a report on any panel it touches, as
// sunfleet-station score matches a mission's reports). A detection is right when it names any part of an anomaly
// of its class in view, whole or not; detections the inspector drops at the image border
// (inspection::locate) are not counted.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "sunfleet/camera/camera.hpp"
#include "sunfleet/detector/detector.hpp"
#include "sunfleet/field/generate.hpp"
#include "sunfleet/renderer/renderer.hpp"

namespace sunfleet::detector::evaluation {

/// A camera above panel `id`'s centre (moved by `offset`, m, on the ground) at the height that
/// gives `gsd` (m/px) there for a level camera, turned to `attitude` (roll, pitch, yaw; rad).
inline camera::Pose over_panel(const field::Field& field, field::PanelId id, const camera::Intrinsics& intrinsics,
                               double gsd, const Eigen::Vector3d& attitude,
                               const Eigen::Vector2d& offset = Eigen::Vector2d::Zero()) {
  const field::Panel panel = field::panel(field, id);
  const Eigen::Vector3d centre = panel.point({0.5 * panel.width, 0.5 * panel.length});
  const double height = camera::range_for_gsd(intrinsics, gsd, panel.plane().normal);
  return {.position = centre + Eigen::Vector3d(offset.x(), offset.y(), height), .attitude = attitude};
}

inline constexpr std::array<field::AnomalyClass, 4> kClasses{field::AnomalyClass::soiling, field::AnomalyClass::crack,
                                                             field::AnomalyClass::bird, field::AnomalyClass::hot_spot};
/// The vehicle's shipped JPEG quality: the station detects on decoded frames.
inline constexpr int kJpegQuality = 90;
inline constexpr int kMatchMargin = 4;  ///< px
inline constexpr int kBorderPx = 2;     ///< inspection::InspectorConfig::border_px

/// The frame as the station gets it: the visible image through JPEG, the thermal one as mono8.
inline detector::Image as_received(const renderer::Frame& f) {
  std::vector<std::uint8_t> jpeg;
  cv::imencode(".jpg", f.visible, jpeg, {cv::IMWRITE_JPEG_QUALITY, kJpegQuality});
  return {.visible = cv::imdecode(jpeg, cv::IMREAD_COLOR),
          .thermal = f.thermal,
          .thermal_min_c = f.thermal_min_c,
          .thermal_max_c = f.thermal_max_c};
}

/// How far strayed() takes a field's looks from its family's: every colour end by up to this
/// many grey levels per channel, opacity and crack width by up to this share. A forest trained on
/// the family's own looks only learns their exact colours; one trained on them strayed learns what
/// the classes have in common. The trainer strays the development family, and nothing else.
inline constexpr double kColourStray = 25.0, kShareStray = 0.3;

/// `family` with the looks of one field strayed from it (kColourStray); the same salt, so the
/// same layouts.
inline field::Variety strayed(const field::Variety& family, std::uint64_t seed) {
  field::Variety v = family;
  cv::RNG rng(seed ^ family.salt);
  const auto colour = [&](Eigen::Vector3d& c) {
    for (int k = 0; k < 3; ++k) c[k] = std::clamp(c[k] + rng.uniform(-kColourStray, kColourStray), 0.0, 255.0);
  };
  for (Eigen::Vector3d* c : {&v.sand_from, &v.sand_to, &v.crack_from, &v.crack_to, &v.dropping_from, &v.dropping_to, &v.nest_from, &v.nest_to}) {
    colour(*c);
  }
  const auto share = [&](field::Range& r, double most) {
    r.lo = std::clamp(r.lo * (1.0 + rng.uniform(-kShareStray, kShareStray)), 0.0, most);
    r.hi = std::clamp(r.hi * (1.0 + rng.uniform(-kShareStray, kShareStray)), r.lo, most);
  };
  share(v.sand_opacity, 1.0);
  share(v.crack_width_m, 1.0);
  return v;
}

/// The looks of the fields for_each_frame() draws: their family's, or strayed() from them field
/// by field. Not explicit: where a family is given, its own looks are meant.
struct Looks {
  Looks(const field::Variety& family, bool strayed = false) : family(family), strayed(strayed) {}
  field::Variety family;
  bool strayed = false;
  field::Variety of(std::uint64_t seed) const { return strayed ? evaluation::strayed(family, seed) : family; }
};

/// The families the detector is reported on (bench_vision, tests/detector), each over
/// kReportFields fields of 24 panels and 40 anomalies, every anomaly seen at 2 and 3 cm/px: a
/// pair of fields varies too much from seed to seed to tell 0.02 apart.
struct ReportFamily {
  const char* name;
  Looks looks;
  std::uint64_t first_seed;
};
inline constexpr int kReportFields = 6;
inline std::vector<ReportFamily> report_families() {
  return {{"development (tuned on)", field::development_variety(), 101},
          {"development, looks strayed (validation)", {field::development_variety(), true}, 3001},
          {"held-out evaluation family", field::evaluation_variety(), 9001}};
}

/// One part of a truth anomaly as the frame shows it.
struct Projected {
  const field::Anomaly* anomaly = nullptr;
  field::Panel panel;
  Eigen::Vector2d centre_uv;  ///< of the part, on `panel`, m
  cv::Rect box;               ///< of its projected corners, px
  bool whole = false;         ///< every corner inside the image
};

inline std::vector<Projected> project_truth(const field::Field& field, const field::Truth& truth,
                                            const camera::Intrinsics& in, const camera::Pose& pose) {
  std::vector<Projected> out;
  const cv::Rect image(0, 0, in.width, in.height);
  const cv::Rect inner(kBorderPx + 1, kBorderPx + 1, in.width - 2 * kBorderPx - 2, in.height - 2 * kBorderPx - 2);
  for (const auto& a : truth.anomalies) {
    for (const field::AnomalyOnPanel& part : field::panels_touched(field, a)) {
      const field::Panel panel = field::panel(field, part.panel);
      const Eigen::AlignedBox2d rect =
          Eigen::AlignedBox2d(part.position - 0.5 * a.size, part.position + 0.5 * a.size)
              .intersection(Eigen::AlignedBox2d(Eigen::Vector2d::Zero(), Eigen::Vector2d(panel.width, panel.length)));
      std::vector<cv::Point2f> corners;
      for (const auto k : {Eigen::AlignedBox2d::BottomLeft, Eigen::AlignedBox2d::BottomRight,
                           Eigen::AlignedBox2d::TopRight, Eigen::AlignedBox2d::TopLeft}) {
        if (const auto px = camera::project(in, pose, panel.point(rect.corner(k)))) {
          corners.emplace_back(static_cast<float>(px->x()), static_cast<float>(px->y()));
        }
      }
      if (corners.size() != 4) continue;
      const cv::Rect box = cv::boundingRect(corners);
      if ((box & image).empty()) continue;
      out.push_back({&a, panel, rect.center(), box, (box & inner) == box});
    }
  }
  return out;
}

inline bool names(const detector::Detection& d, const Projected& t) {
  if (d.anomaly_class != t.anomaly->anomaly_class) return false;
  const cv::Rect grown(t.box.x - kMatchMargin, t.box.y - kMatchMargin, t.box.width + 2 * kMatchMargin,
                       t.box.height + 2 * kMatchMargin);
  return grown.contains(cv::Point(static_cast<int>(d.centre_px.x()), static_cast<int>(d.centre_px.y())));
}

struct Tally {
  int truths = 0, found = 0, detections = 0, correct = 0;
  std::vector<double> errors_m;  ///< of the found parts: nearest right detection to the part's centre
  double recall() const { return truths ? static_cast<double>(found) / truths : 1.0; }
  double precision() const { return detections ? static_cast<double>(correct) / detections : 1.0; }
  double median_error_m() const {
    if (errors_m.empty()) return std::nan("");
    std::vector<double> e = errors_m;
    std::nth_element(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(e.size() / 2), e.end());
    return e[e.size() / 2];
  }
  void add(const Tally& o) {
    truths += o.truths;
    found += o.found;
    detections += o.detections;
    correct += o.correct;
    errors_m.insert(errors_m.end(), o.errors_m.begin(), o.errors_m.end());
  }
};

struct Evaluation {
  std::map<double, std::map<field::AnomalyClass, Tally>> by_gsd;
  std::map<field::AnomalyClass, Tally> all;
  std::vector<std::pair<double, bool>> confidences;  ///< every counted detection: confidence, right
  std::map<field::AnomalyClass, std::vector<std::pair<double, bool>>> confidences_by_class;  ///< the same by class
  int frames = 0;
  /// Per shape of the truth: parts in view, parts found.
  std::map<std::string, std::pair<int, int>> by_shape;
  /// Parts in view that were missed, by their class and what was detected there instead
  /// (`other`: nothing).
  std::map<std::pair<field::AnomalyClass, field::AnomalyClass>, int> confusion;
};

/// Where the camera looks from in one evaluation frame: above the anomaly's part at `gsd`, off
/// centre, rolled and pitched a few degrees, flying at a few m/s and turning.
struct Shot {
  camera::Pose pose;
  renderer::Motion motion;
};

inline Shot shot_of(const field::Field& field, const field::Anomaly& a, const camera::Intrinsics& in, double gsd,
                    std::uint64_t k) {
  constexpr double kDeg = M_PI / 180.0;
  const double t = static_cast<double>(k);
  const Eigen::Vector3d attitude(6.0 * kDeg * std::sin(1.7 * t), 6.0 * kDeg * std::cos(2.3 * t), std::fmod(0.9 * t, 2.0 * M_PI) - M_PI);
  const field::Panel panel = field::panel(field, a.panel);
  const Eigen::Vector2d towards = (panel.point(a.position) - panel.point({0.5 * panel.width, 0.5 * panel.length})).head<2>();
  const Eigen::Vector2d offset = towards + 0.25 * Eigen::Vector2d(std::cos(1.3 * t), std::sin(1.3 * t));
  const double speed = 2.0 + std::fmod(t, 3.0);
  return {.pose = over_panel(field, a.panel, in, gsd, attitude, offset),
          .motion = {.velocity_mps = {speed * std::cos(attitude.z()), speed * std::sin(attitude.z()), 0.0},
                     .angular_rate_radps = {0.1 * std::sin(t), -0.08, 0.05}}};
}

/// Scores one frame into `e`, anomaly by anomaly (see the top of this file).
inline void score_frame(const field::Field& field, const field::Truth& truth, const camera::Intrinsics& in,
                        const camera::Pose& pose, double gsd, const std::vector<detector::Detection>& found,
                        Evaluation& e) {
  const std::vector<Projected> parts = project_truth(field, truth, in, pose);
  auto& tally = e.by_gsd[gsd];
  const cv::Rect inner(kBorderPx, kBorderPx, in.width - 2 * kBorderPx, in.height - 2 * kBorderPx);
  for (const field::Anomaly& a : truth.anomalies) {
    const auto of_a = [&](const Projected& t) { return t.anomaly == &a; };
    if (std::none_of(parts.begin(), parts.end(), [&](const Projected& t) { return of_a(t) && t.whole; })) continue;
    auto& c = tally[a.anomaly_class];
    ++c.truths;
    double best = std::numeric_limits<double>::infinity();
    field::AnomalyClass instead = field::AnomalyClass::other;
    for (const auto& t : parts) {
      if (!of_a(t)) continue;
      for (const auto& d : found) {
        detector::Detection as_truth = d;
        as_truth.anomaly_class = a.anomaly_class;
        if (!names(as_truth, t)) continue;
        if (d.anomaly_class != a.anomaly_class) {
          instead = d.anomaly_class;
        } else if (const auto hit = camera::intersect(in, pose, d.centre_px, t.panel.plane())) {
          best = std::min(best, (t.panel.uv(*hit) - t.centre_uv).norm());
        }
      }
    }
    const bool hit = std::isfinite(best);
    c.found += hit;
    if (hit) c.errors_m.push_back(best);
    if (!hit) ++e.confusion[{a.anomaly_class, instead}];
    auto& s = e.by_shape[std::string(field::to_string(a.anomaly_class)) + "/" + std::string(field::to_string(a.shape))];
    ++s.first;
    s.second += hit;
  }
  for (const auto& d : found) {
    if ((d.box & inner) != d.box) continue;
    auto& c = tally[d.anomaly_class];
    ++c.detections;
    const bool right = std::any_of(parts.begin(), parts.end(), [&](const Projected& t) { return names(d, t); });
    c.correct += right;
    e.confidences.emplace_back(d.confidence, right);
    e.confidences_by_class[d.anomaly_class].emplace_back(d.confidence, right);
  }
  ++e.frames;
}

/// One evaluation frame: the field it shows, where from, and the frame as the station gets it.
struct Sample {
  const field::GeneratedField& generated;
  const camera::Intrinsics& intrinsics;
  const Shot& shot;
  double gsd;
  const detector::Image& image;
};

/// What the frames of for_each_frame() show: the fields' anomalies, or the same views of the
/// fields clean (what a detector must not report: frames, gaps, glints, ground at a row's side).
enum class Drawn { anomalies, nothing };

/// Calls `see` with frames of `fields` fields with `looks` (seeds first_seed, first_seed + 1,
/// ...), each anomaly seen once at every GSD of `gsds`. With Drawn::nothing the frames show the
/// fields without their anomalies, and the Sample's truth is empty.
inline void for_each_frame(const Looks& looks, std::uint64_t first_seed, int fields,
                           const std::vector<double>& gsds, int anomalies_per_field,
                           const std::function<void(const Sample&)>& see, Drawn drawn = Drawn::anomalies) {
  for (int f = 0; f < fields; ++f) {
    const std::uint64_t seed = first_seed + static_cast<std::uint64_t>(f);
    const field::GeneratedField g = field::generate_varied(3, 8, anomalies_per_field, seed, looks.of(seed));
    field::GeneratedField shown = g;
    if (drawn == Drawn::nothing) shown.truth.anomalies.clear();
    renderer::Settings settings;
    settings.seed = seed;
    const renderer::Renderer renderer(shown.field, shown.truth, settings);
    const camera::Intrinsics& in = settings.intrinsics;
    std::uint64_t k = seed * 1000;
    for (const double gsd : gsds) {
      for (const field::Anomaly& a : g.truth.anomalies) {
        const Shot s = shot_of(g.field, a, in, gsd, ++k);
        const detector::Image image = as_received(renderer.render(s.pose, s.motion, k));
        see({shown, in, s, gsd, image});
      }
    }
  }
}

using Detect = std::function<std::vector<detector::Detection>(const detector::Image&)>;

/// The detections of `detect` scored on frames as for_each_frame() draws them.
inline Evaluation evaluate(const Detect& detect, const Looks& looks, std::uint64_t first_seed, int fields,
                           const std::vector<double>& gsds, int anomalies_per_field = 40,
                           const std::function<void(const detector::Image&, const std::vector<detector::Detection>&,
                                                    const std::vector<Projected>&)>& look = {}) {
  Evaluation e;
  for_each_frame(looks, first_seed, fields, gsds, anomalies_per_field, [&](const Sample& s) {
    const auto found = detect(s.image);
    const field::GeneratedField& g = s.generated;
    score_frame(g.field, g.truth, s.intrinsics, s.shot.pose, s.gsd, found, e);
    if (look) look(s.image, found, project_truth(g.field, g.truth, s.intrinsics, s.shot.pose));
  });
  for (const auto& [gsd, tallies] : e.by_gsd) {
    for (const auto& [c, t] : tallies) e.all[c].add(t);
  }
  return e;
}

inline Evaluation evaluate(const detector::Detector& detector, const Looks& looks, std::uint64_t first_seed,
                           int fields, const std::vector<double>& gsds, int anomalies_per_field = 40,
                           const std::function<void(const detector::Image&, const std::vector<detector::Detection>&,
                                                    const std::vector<Projected>&)>& look = {}) {
  return evaluate([&](const detector::Image& image) { return detector.detect(image); }, looks, first_seed, fields, gsds,
                  anomalies_per_field, look);
}

/// Reliability of the confidences: for each bin [lo, hi) the detections in it and the share right.
struct Bin {
  double lo = 0.0, hi = 0.0;
  int count = 0, right = 0;
  double accuracy() const { return count ? static_cast<double>(right) / count : std::nan(""); }
};

inline std::vector<Bin> reliability(const std::vector<std::pair<double, bool>>& confidences,
                                    const std::vector<double>& edges = {0.0, 0.5, 0.7, 0.8, 0.9, 0.95, 1.0001}) {
  std::vector<Bin> bins;
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) bins.push_back({edges[i], edges[i + 1], 0, 0});
  for (const auto& [c, right] : confidences) {
    for (Bin& b : bins) {
      if (c >= b.lo && c < b.hi) {
        ++b.count;
        b.right += right;
      }
    }
  }
  return bins;
}

/// The detections at least `threshold` sure, and how many of them were right.
struct Confident {
  int detections = 0, right = 0;
  double share_right() const { return detections ? static_cast<double>(right) / detections : 1.0; }
};

inline Confident confident(const std::vector<std::pair<double, bool>>& confidences, double threshold) {
  Confident out;
  for (const auto& [c, ok] : confidences) {
    out.detections += c >= threshold;
    out.right += c >= threshold && ok;
  }
  return out;
}

}  // namespace sunfleet::detector::evaluation
