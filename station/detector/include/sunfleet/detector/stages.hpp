#pragma once
// The detector's two stages, apart so that the tool which trains its classifier (train/) runs
// the very code the station does. First, candidates: regions of a frame that differ from the
// panels' glass, in the visible image (white: cracks, droppings, crazed glass; warm: sand,
// nests) or in the thermal one (warmer than their own panel, or the frame's median one), each
// measured by its shape, texture and colour, or its shape and heat. Second, a model: random forests that name each
// candidate's class (or none) from those measures, and per class a map from the forest's vote
// share to the probability that a detection is right. Pure: images in, detections out.

#include <array>
#include <map>
#include <vector>

#include "sunfleet/detector/detector.hpp"

namespace sunfleet::detector {

enum class Kind { white = 0, warm = 1, hot = 2 };

/// What a candidate is measured by. Visible candidates (white, warm) and hot ones share the
/// shape measures; brightness and warmth are the visible image's, relative to the frame's glass,
/// grey levels; heat is °C above the candidate's own panel.
enum Feature : std::size_t {
  f_kind,            ///< Kind
  f_log_area,        ///< log of the pixels
  f_log_elongation,  ///< log of major / minor axis
  f_solidity,        ///< pixels / pixels of the convex hull
  f_filled,          ///< pixels / pixels inside the outer outline (holes lower it)
  f_width,           ///< mean width, 2 × pixels / perimeter, px
  f_border,          ///< share of the pixels next to the panel's outline
  f_restored,        ///< share of the pixels in a corner that completing the panel's outline restored
  f_level_mean,      ///< white, warm: brightness rise; hot: heat, °C
  f_level_peak,      ///< its maximum
  f_level_std,       ///< its standard deviation
  f_level_fill,      ///< mean / peak
  f_warmth_mean,     ///< visible: (red − blue) rise
  f_warmth_std,      ///< visible: its standard deviation
  f_texture,         ///< visible: mean absolute difference of brightness between neighbours
  f_relative_texture,  ///< visible: f_texture / the region's mean brightness (a nest's twigs, whatever its colour)
  f_relative_std,      ///< visible: brightness std / its mean
  f_near_count,      ///< visible: other visible candidates within kNearPx of its box
  f_near_area,       ///< visible: log of 1 + their pixels (a splash among splashes, a piece of a net)
  kFeatures
};

struct Candidate {
  Kind kind = Kind::white;
  cv::Rect box;                                       ///< px
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< px, pixel centres at +0.5
  double area = 0.0;                                  ///< px
  std::array<float, kFeatures> features{};
};

/// The candidates of `image`, visible ones first. Throws as Detector::detect.
std::vector<Candidate> candidates(const Image& image, const DetectorConfig& config);

/// A random forest of axis-aligned binary trees, as trained by cv::ml::RTrees and exported.
struct Forest {
  struct Node {
    int feature = -1;  ///< a leaf when negative
    float threshold = 0.0F;  ///< to the left when the feature is at most this
    int left = 0, right = 0;
    int label = 0;  ///< of a leaf: the class, an index of `labels`
  };
  std::vector<int> roots;
  std::vector<Node> nodes;
  std::vector<field::AnomalyClass> labels;  ///< `other`: not an anomaly

  /// The share of the trees voting for each label.
  std::vector<double> votes(const std::array<float, kFeatures>& x) const;
};

/// From a forest's vote share to the probability that a detection of one class is right: an
/// increasing step function fitted on frames the forest was not trained on.
struct Calibration {
  std::vector<float> upper;        ///< vote share each step ends at, increasing
  std::vector<float> probability;  ///< of each step

  /// The identity when empty (before calibration).
  double operator()(double share) const;
};

struct Model {
  Forest visible;  ///< white and warm candidates: soiling, crack, bird or nothing
  Forest thermal;  ///< hot candidates: hot spot or nothing
  std::map<field::AnomalyClass, Calibration> calibration;
};

/// The anomalies in `image` as `model` names them, most confident first.
std::vector<Detection> detect_with(const Image& image, const DetectorConfig& config, const Model& model);

/// The model trained on the development family at build time (train/).
const Model& trained_model();

}  // namespace sunfleet::detector
