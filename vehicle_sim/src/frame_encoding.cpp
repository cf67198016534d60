#include "sunfleet/vehicle/frame_encoding.hpp"

#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

namespace sunfleet::vehicle {

EncodedFrame encode(const renderer::Frame& frame, int jpeg_quality, const std::string& thermal_encoding) {
  if (thermal_encoding != "mono8" && thermal_encoding != "jpeg") {
    throw std::invalid_argument("unknown thermal encoding \"" + thermal_encoding + "\" (mono8 or jpeg)");
  }
  const std::vector<int> quality{cv::IMWRITE_JPEG_QUALITY, jpeg_quality};
  EncodedFrame out;
  if (!cv::imencode(".jpg", frame.visible, out.visible, quality)) throw std::runtime_error("JPEG encoding failed");
  if (frame.thermal.empty()) return out;
  out.thermal_encoding = thermal_encoding;
  if (thermal_encoding == "jpeg") {
    if (!cv::imencode(".jpg", frame.thermal, out.thermal, quality)) throw std::runtime_error("thermal JPEG encoding failed");
  } else {
    out.thermal.assign(frame.thermal.datastart, frame.thermal.dataend);
  }
  return out;
}

}  // namespace sunfleet::vehicle
