// What a real sensor does to the ideal image: motion blur, exposure gain, noise.

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>

#include "draw.hpp"

namespace sunfleet::renderer::detail {

namespace {

/// Most shifted copies a blur averages; longer blurs take copies farther apart.
constexpr int kMaxTaps = 16;

}  // namespace

void motion_blur(cv::Mat& image, const Eigen::Vector2d& blur) {
  const double length = blur.norm();
  if (length < 0.75) return;
  const int taps = std::min(kMaxTaps, static_cast<int>(std::ceil(length)) + 1);
  const int border = static_cast<int>(std::ceil(0.5 * length)) + 1;
  cv::Mat padded;
  cv::copyMakeBorder(image, padded, border, border, border, border, cv::BORDER_REPLICATE);
  cv::Mat sum(image.size(), CV_16UC(image.channels()), cv::Scalar::all(0));
  for (int k = 0; k < taps; ++k) {
    const Eigen::Vector2d shift = blur * (static_cast<double>(k) / (taps - 1) - 0.5);
    const cv::Rect window(border + static_cast<int>(std::lround(shift.x())),
                          border + static_cast<int>(std::lround(shift.y())), image.cols, image.rows);
    cv::add(sum, padded(window), sum, cv::noArray(), sum.type());
  }
  sum.convertTo(image, image.type(), 1.0 / taps);
}

cv::Mat noise_pattern(cv::Size size, int channels, double sigma, std::uint64_t seed) {
  cv::Mat normal(size, CV_32FC(channels));
  cv::RNG rng(seed);
  rng.fill(normal, cv::RNG::NORMAL, cv::Scalar::all(128.0), cv::Scalar::all(sigma));
  cv::Mat out;
  normal.convertTo(out, CV_8U);
  return out;
}

void expose(cv::Mat& image, double gain, const cv::Mat& pattern, Random& random) {
  const int x = static_cast<int>(random.uniform(0.0, pattern.cols - image.cols));
  const int y = static_cast<int>(random.uniform(0.0, pattern.rows - image.rows));
  cv::addWeighted(image, gain, pattern(cv::Rect(x, y, image.cols, image.rows)), 1.0, -128.0, image);
}

}  // namespace sunfleet::renderer::detail
