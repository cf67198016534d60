#pragma once
// A camera frame as the station receives it (the CameraFrame topic's content without DDS), its
// decoding into images the detector reads, and thumbnails cut from it.

#include <cstdint>
#include <opencv2/core.hpp>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "sunfleet/camera/camera.hpp"
#include "sunfleet/detector/detector.hpp"
#include "sunfleet/report_store/report_store.hpp"

namespace sunfleet::inspection {

struct Frame {
  std::string vehicle_id;
  std::uint64_t frame_seq = 0;
  double stamp_s = 0.0;  ///< capture sim time, s
  camera::Pose pose;     ///< the camera's, from the drone's own estimate
  camera::Intrinsics intrinsics;
  std::string encoding;  ///< "jpeg" or "rgb8"
  std::vector<std::uint8_t> data;
  std::string thermal_encoding;  ///< "jpeg", "mono8" or empty: no thermal channel
  std::vector<std::uint8_t> thermal_data;
  double thermal_min_c = 0.0;  ///< °C of grey level 0
  double thermal_max_c = 0.0;  ///< °C of grey level 255
};

/// A frame that cannot be used; what() names the vehicle, the frame and what is wrong with it.
class BadFrame : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Whether `bytes` hold a whole JPEG: the start-of-image marker first and the end-of-image marker
/// last. A JPEG cut short in transit still decodes (libjpeg pads the missing rows with grey), so
/// its end is what tells.
bool complete_jpeg(std::span<const std::uint8_t> bytes);

/// The frame's visible image (BGR) and thermal channel, checked against what it announces: usable
/// intrinsics and a finite pose; a known encoding; a JPEG that is complete and decodes, a raw
/// image of exactly width × height pixels; the announced size; a thermal range with max > min.
/// Throws BadFrame otherwise.
detector::Image decode(const Frame& frame);

/// A square crop of `image` centred on `box`, side twice the box's longer side and at least
/// `min_side_px`, clipped to the image: the visible image as a JPEG, the thermal channel (when the
/// frame has one) as a lossless PNG with its scale, and the box in the crop's pixels;
/// `confidence` is the sighting's. Throws std::invalid_argument when the box lies outside the image.
report_store::Thumbnail thumbnail(const detector::Image& image, const cv::Rect& box, double confidence,
                                  int min_side_px = 64);

}  // namespace sunfleet::inspection
