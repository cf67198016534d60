#pragma once
// A rendered camera frame encoded as the CameraFrame topic carries it.

#include <cstdint>
#include <string>
#include <vector>

#include "sunfleet/renderer/renderer.hpp"

namespace sunfleet::vehicle {

struct EncodedFrame {
  std::vector<std::uint8_t> visible;  ///< JPEG
  /// "mono8" (the raw grey levels, row by row) or "jpeg"; empty without a thermal channel.
  std::string thermal_encoding;
  std::vector<std::uint8_t> thermal;
};

/// The visible image as JPEG of `jpeg_quality` (1..100) and the thermal channel, when the frame
/// has one, as `thermal_encoding` ("mono8" or "jpeg"). Throws std::runtime_error when OpenCV
/// cannot encode, std::invalid_argument for an unknown thermal encoding.
EncodedFrame encode(const renderer::Frame& frame, int jpeg_quality, const std::string& thermal_encoding);

}  // namespace sunfleet::vehicle
