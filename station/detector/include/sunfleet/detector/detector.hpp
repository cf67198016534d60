#pragma once
// Finds panel anomalies in one camera frame with classic vision, and names their class:
// soiling (sand, dust), cracks and broken glass, bird nests and droppings in the visible image,
// hot spots in the co-registered thermal channel. Pure: images in, detections out; no DDS, no
// files, no state between frames.
//
// How (stages.hpp): the panels' glass is the bluish, dark part of the image. Each glass region
// is a panel as it appears: its convex hull, with a corner restored from the quadrilateral the
// panel is where something on it hides the glass there (a cut more than blur's rounding).
// Inside, pixels that differ from the glass are
// candidates: much brighter and not warm in hue (white: cracks, droppings, crazed glass) or much
// warmer in hue (sand, nests); in the thermal channel, pixels warmer by a margin in °C than their
// own panel's median temperature, or than the frame's median panel's where that is cooler (a
// panel mostly hot). Thresholds are relative to the frame's own glass, so
// exposure changes do not move them.
//
// A candidate is named by what it is, from its shape (area, elongation, solidity, holes, width,
// where on the panel), texture and colour together, or its shape and heat: by random forests
// trained at build time on frames the project's renderer draws of the development family of
// fields (train/), never the held-out one. The forest may also say "nothing" (a glint, a frame).
//
// Confidence is the probability that the detection is right: the forest's vote share mapped by
// an increasing step function fitted, per class, on development frames the forest was not
// trained on.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "sunfleet/field/truth.hpp"

namespace sunfleet::detector {

/// One frame as the station decodes it from a CameraFrame sample.
struct Image {
  cv::Mat visible;  ///< CV_8UC3, BGR (OpenCV's order)
  /// CV_8UC1, the same size as `visible`; empty when the frame has no thermal channel.
  cv::Mat thermal;
  double thermal_min_c = 0.0;  ///< temperature of grey level 0, °C
  double thermal_max_c = 0.0;  ///< temperature of grey level 255, °C
};

struct Detection {
  field::AnomalyClass anomaly_class = field::AnomalyClass::other;
  cv::Rect box;  ///< px, in the image
  /// Sub-pixel centroid of the detected region, px (pixel (0, 0)'s centre is (0.5, 0.5), as in
  /// common/camera).
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  double area_px = 0.0;     ///< pixels in the region
  double confidence = 0.0;  ///< 0..1
  /// Hot spots: the region's hottest pixel above its panel's median over the glass (or the
  /// frame's median panel's, where that is cooler), °C (IEC TS 62446-3 classifies by the maximum
  /// temperature difference); 0 for the other classes.
  double delta_t_c = 0.0;
};

/// Thresholds of the detector; grey levels are those of the 8-bit visible image.
struct DetectorConfig {
  int glass_blueness = 20;        ///< blue − red above which a pixel is panel glass, grey levels
  int min_panel_area_px = 120;    ///< glass regions smaller than this are not panels, px
  int frame_margin_px = 1;        ///< candidates this close to a panel's outline are its frame, px
  double bright_rise = 55.0;      ///< brightness above the glass's of white regions, grey levels
  double warm_rise = 30.0;        ///< (red − blue) above the glass's of sand and nests, grey levels
  double white_warmth = 110.0;    ///< (red − blue) above the glass's up to which a bright region is white
  double white_peak = 75.0;       ///< peak brightness above the glass's of a white region, grey levels
  double min_area_px = 3.0;       ///< smallest region reported, px
  double hot_rise_c = 2.0;        ///< °C above its panel's median of a hot spot
  double min_hot_area_px = 5.0;   ///< smallest hot region reported, px
  int merge_gap_px = 2;           ///< regions of one class closer than this are one anomaly, px
  double min_confidence = 0.4;    ///< detections less likely than this to be right are dropped
};

class Detector {
 public:
  /// Throws std::invalid_argument naming a threshold that is not usable.
  explicit Detector(DetectorConfig config = {});

  /// The anomalies in `image`, most confident first. Throws std::invalid_argument for an image
  /// that is not CV_8UC3, or a thermal channel that is not CV_8UC1 of the same size with
  /// thermal_min_c < thermal_max_c.
  std::vector<Detection> detect(const Image& image) const;

  const DetectorConfig& config() const { return config_; }

 private:
  DetectorConfig config_;
};

}  // namespace sunfleet::detector
