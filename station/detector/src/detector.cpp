#include "sunfleet/detector/detector.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "sunfleet/detector/stages.hpp"

namespace sunfleet::detector {

namespace {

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
  check(c.white_peak >= c.bright_rise, "white_peak must be at least bright_rise");
  check(c.min_confidence >= 0.0 && c.min_confidence < 1.0, "min_confidence must be in [0, 1)");
  check(c.min_hot_area_px >= 1.0, "min_hot_area_px must be at least 1");
  check(c.min_area_px >= 1.0, "min_area_px must be at least 1");
  check(c.hot_rise_c > 0.0 && std::isfinite(c.hot_rise_c), "hot_rise_c must be positive");
  check(c.merge_gap_px >= 0, "merge_gap_px must not be negative");
}

std::vector<Detection> Detector::detect(const Image& image) const { return detect_with(image, config_, trained_model()); }

}  // namespace sunfleet::detector
