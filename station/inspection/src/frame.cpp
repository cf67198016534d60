#include "sunfleet/inspection/frame.hpp"

#include <cmath>
#include <optional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace sunfleet::inspection {

namespace {

constexpr std::uint8_t kMarker = 0xFF, kSoi = 0xD8, kEoi = 0xD9;

std::string name(const Frame& f) {
  std::string n = "frame ";
  n += std::to_string(f.frame_seq);
  n += " of ";
  n += f.vehicle_id.empty() ? std::string("an unnamed vehicle") : f.vehicle_id;
  return n;
}

[[noreturn]] void bad(const Frame& f, const std::string& what) { throw BadFrame(name(f) + ": " + what); }

/// The size a JPEG's frame header (its SOFn segment) declares, read without decoding anything;
/// empty when no frame header comes before the image data. libjpeg allocates what the header
/// declares, so a frame that lies about its size is refused before it can cost gigabytes.
std::optional<cv::Size> jpeg_size(std::span<const std::uint8_t> bytes) {
  std::size_t at = 2;  // past SOI
  while (at + 1 < bytes.size()) {
    if (bytes[at] != kMarker) return std::nullopt;
    const std::uint8_t marker = bytes[at + 1];
    at += 2;
    if (marker == kMarker) {  // fill byte before a marker
      --at;
      continue;
    }
    if ((marker >= 0xD0 && marker <= 0xD7) || marker == 0x01) continue;  // no length field
    if (marker == kEoi || marker == 0xDA || at + 2 > bytes.size()) return std::nullopt;
    const std::size_t length = (std::size_t{bytes[at]} << 8) | bytes[at + 1];
    const bool frame_header = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (frame_header) {
      if (length < 7 || at + 7 > bytes.size()) return std::nullopt;
      return cv::Size((bytes[at + 5] << 8) | bytes[at + 6], (bytes[at + 3] << 8) | bytes[at + 4]);
    }
    if (length < 2) return std::nullopt;
    at += length;
  }
  return std::nullopt;
}

/// The image in `bytes` with `channels` channels (3: BGR, 1: grey), checked against the frame's size.
cv::Mat decode_channel(const Frame& f, const char* channel, const std::string& encoding,
                       std::span<const std::uint8_t> bytes, int channels) {
  const int w = f.intrinsics.width, h = f.intrinsics.height;
  const std::string what = std::string(channel) + " image";
  cv::Mat image;
  if (encoding == "jpeg") {
    if (!complete_jpeg(bytes)) {
      bad(f, what + " is not a complete JPEG (" + std::to_string(bytes.size()) +
                 " bytes; a JPEG starts with FF D8 and ends with FF D9): truncated or corrupt");
    }
    const auto declared = jpeg_size(bytes);
    if (!declared) bad(f, what + ": the JPEG has no frame header before its image data");
    if (declared->width != w || declared->height != h) {
      bad(f, what + ": the JPEG declares " + std::to_string(declared->width) + "x" + std::to_string(declared->height) +
                 " px, the frame announces " + std::to_string(w) + "x" + std::to_string(h));
    }
    const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<std::uint8_t*>(bytes.data()));
    image = cv::imdecode(raw, channels == 3 ? cv::IMREAD_COLOR : cv::IMREAD_GRAYSCALE);
    if (image.empty()) bad(f, what + ": the JPEG does not decode");
  } else if ((encoding == "rgb8" && channels == 3) || (encoding == "mono8" && channels == 1)) {
    const std::size_t expected = static_cast<std::size_t>(w) * h * channels;
    if (bytes.size() != expected) {
      bad(f, what + " (" + encoding + ") has " + std::to_string(bytes.size()) + " bytes, " + std::to_string(w) +
                 "x" + std::to_string(h) + " needs " + std::to_string(expected));
    }
    const cv::Mat raw(h, w, channels == 3 ? CV_8UC3 : CV_8UC1, const_cast<std::uint8_t*>(bytes.data()));
    if (channels == 3) {
      cv::cvtColor(raw, image, cv::COLOR_RGB2BGR);
    } else {
      image = raw.clone();
    }
  } else {
    bad(f, what + ": unknown encoding '" + encoding + "' (" + (channels == 3 ? "jpeg or rgb8" : "jpeg or mono8") +
               ")");
  }
  if (image.cols != w || image.rows != h) {
    bad(f, what + " is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) + " px, the frame announces " +
               std::to_string(w) + "x" + std::to_string(h));
  }
  return image;
}

}  // namespace

bool complete_jpeg(std::span<const std::uint8_t> bytes) {
  return bytes.size() >= 4 && bytes[0] == kMarker && bytes[1] == kSoi && bytes[bytes.size() - 2] == kMarker &&
         bytes[bytes.size() - 1] == kEoi;
}

detector::Image decode(const Frame& f) {
  if (const auto p = camera::problem(f.intrinsics)) bad(f, "intrinsics: " + *p);
  if (!f.pose.position.allFinite() || !f.pose.attitude.allFinite()) bad(f, "capture pose is not finite");
  if (!std::isfinite(f.stamp_s)) bad(f, "stamp is not finite");
  detector::Image image;
  image.visible = decode_channel(f, "visible", f.encoding, f.data, 3);
  if (!f.thermal_encoding.empty()) {
    if (!(std::isfinite(f.thermal_min_c) && std::isfinite(f.thermal_max_c) && f.thermal_max_c > f.thermal_min_c)) {
      bad(f, "thermal range must have max > min, got [" + std::to_string(f.thermal_min_c) + ", " +
                 std::to_string(f.thermal_max_c) + "] °C");
    }
    image.thermal = decode_channel(f, "thermal", f.thermal_encoding, f.thermal_data, 1);
    image.thermal_min_c = f.thermal_min_c;
    image.thermal_max_c = f.thermal_max_c;
  }
  return image;
}

report_store::Thumbnail thumbnail(const detector::Image& image, const cv::Rect& box, double confidence,
                                  int min_side_px) {
  const int side = std::max(min_side_px, 2 * std::max(box.width, box.height));
  const cv::Point centre(box.x + box.width / 2, box.y + box.height / 2);
  const cv::Rect crop = cv::Rect(centre.x - side / 2, centre.y - side / 2, side, side) &
                        cv::Rect(0, 0, image.visible.cols, image.visible.rows);
  const cv::Rect inside = (box & crop) - crop.tl();
  if (crop.empty() || inside.empty()) throw std::invalid_argument("thumbnail: the box lies outside the image");
  report_store::Thumbnail t{.jpeg = {},
                            .width_px = crop.width,
                            .height_px = crop.height,
                            .confidence = confidence,
                            .box = report_store::PixelBox{inside.x, inside.y, inside.width, inside.height},
                            .thermal = std::nullopt};
  cv::imencode(".jpg", image.visible(crop), t.jpeg, {cv::IMWRITE_JPEG_QUALITY, 85});
  if (!image.thermal.empty()) {
    report_store::ThermalCrop thermal{.png = {}, .min_c = image.thermal_min_c, .max_c = image.thermal_max_c};
    // Fast deflate: the crop is stored once per better sighting, on the ingest thread.
    cv::imencode(".png", image.thermal(crop), thermal.png, {cv::IMWRITE_PNG_COMPRESSION, 1});
    t.thermal = std::move(thermal);
  }
  return t;
}

}  // namespace sunfleet::inspection
