#pragma once
// Finds panel anomalies in one camera frame with classic vision, and names their class:
// soiling (sand, dust), cracks and broken glass, bird nests and droppings in the visible image,
// hot spots in the co-registered thermal channel. Pure: images in, detections out; no DDS, no
// files, no state between frames.
//
// How: the panels' glass is the bluish, dark part of the image; the convex hull of each glass
// region is a panel (or a row of them) as it appears, including whatever lies on it. Inside the
// hulls, pixels that differ from the glass around them are candidates: much brighter and not
// warm in hue (white: cracks, droppings) or much warmer in hue (sand, nests). Connected regions
// are classified by shape (a crack is long and thin, droppings compact) and brightness (sand is
// bright, a nest dark). Hue is the weak cue at small sizes (JPEG keeps it at half resolution), so
// white regions are found by brightness first and what is warm but not white is sand or nest. In the thermal channel a hot spot is a region warmer than the panels'
// median temperature by a margin in °C. Thresholds are relative to the frame's own glass, so
// exposure changes do not move them.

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
};

/// Thresholds of the detector; grey levels are those of the 8-bit visible image.
struct DetectorConfig {
  int glass_blueness = 20;        ///< blue − red above which a pixel is panel glass, grey levels
  int min_panel_area_px = 120;    ///< glass regions smaller than this are not panels, px
  int frame_margin_px = 1;        ///< candidates this close to a panel's outline are its frame, px
  double bright_rise = 55.0;      ///< brightness above the glass's of white regions, grey levels
  double warm_rise = 45.0;        ///< (red − blue) above the glass's of sand and nests, grey levels
  double white_warmth = 110.0;    ///< (red − blue) above the glass's up to which a bright region is white
  double sand_brightness = 40.0;  ///< peak brightness above the glass's that tells sand from a nest
  double crack_elongation = 2.5;  ///< major / minor axis ratio from which a white region is a crack
  double min_area_px = 3.0;       ///< smallest region reported, px
  double hot_rise_c = 5.0;        ///< °C above the panels' median of a hot spot
  int merge_gap_px = 2;           ///< regions of one class closer than this are one anomaly, px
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
