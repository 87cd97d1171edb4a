#include <algorithm>
#include <array>
#include <cstdint>
#include <string>

#include <opencv2/imgproc.hpp>

#include "internal.hpp"

namespace connect2d::sampling::detail {

Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

void trim_scratch() {
  Scratch& s = scratch();
  const std::size_t bytes = s.decoded.total() * s.decoded.elemSize() + s.field.total() * s.field.elemSize() +
                            s.guide.total() * s.guide.elemSize() + s.mask.total() * s.mask.elemSize() +
                            s.opened.total() * s.opened.elemSize() +
                            s.smooth.total() * s.smooth.elemSize() + s.band.total() * s.band.elemSize();
  if (bytes > kScratchLimit) s = Scratch{};
}

double otsu(const cv::Mat& gray8) {
  CV_Assert(gray8.type() == CV_8UC1);
  std::array<std::uint64_t, 256> h{};
  for (int y = 0; y < gray8.rows; ++y) {
    const std::uint8_t* row = gray8.ptr<std::uint8_t>(y);
    for (int x = 0; x < gray8.cols; ++x) ++h[row[x]];
  }
  const double n = static_cast<double>(gray8.total());
  double mu = 0;
  for (int i = 0; i < 256; ++i) mu += i * static_cast<double>(h[static_cast<std::size_t>(i)]);
  mu /= n;
  double q1 = 0;
  double mu1 = 0;
  double best_sigma = 0;
  int best = 0;
  constexpr double kEps = 1.1920928955078125e-07;  // FLT_EPSILON, as OpenCV uses
  for (int i = 0; i < 256; ++i) {
    const double p = static_cast<double>(h[static_cast<std::size_t>(i)]) / n;
    mu1 *= q1;
    q1 += p;
    const double q2 = 1 - q1;
    if (std::min(q1, q2) < kEps || std::max(q1, q2) > 1 - kEps) continue;
    mu1 = (mu1 + i * p) / q1;
    const double mu2 = (mu - q1 * mu1) / q2;
    const double sigma = q1 * q2 * (mu1 - mu2) * (mu1 - mu2);
    if (sigma > best_sigma) {
      best_sigma = sigma;
      best = i;
    }
  }
  return best;
}

Field make_field(const cv::Mat& frame) {
  const int depth = frame.depth();
  const int channels = frame.channels();
  if (depth != CV_8U && depth != CV_16U) {
    throw ImageError(ImageErrorCode::unsupported_format,
                     "only 8- and 16-bit images are supported (this one has " +
                         std::to_string(frame.elemSize1() * 8) + "-bit " +
                         (depth == CV_32F || depth == CV_64F ? "floating-point" : "signed") + " samples)");
  }
  if (channels < 1 || channels > 4) {
    throw ImageError(ImageErrorCode::unsupported_format,
                     "images with " + std::to_string(channels) + " channels are not supported (1 to 4)");
  }
  if (frame.empty() || frame.rows == 0 || frame.cols == 0) {
    throw ImageError(ImageErrorCode::empty, "the image has a zero size");
  }
  Field f;
  f.scale = depth == CV_16U ? 257.0 : 1.0;
  cv::Mat& out = scratch().field;
  if (channels == 2 || channels == 4) {
    cv::extractChannel(frame, out, channels - 1);
    double lo = 0;
    double hi = 0;
    cv::minMaxLoc(out, &lo, &hi);
    if (lo < hi) {  // an alpha channel that is the same everywhere says nothing about the shape
      f.values = out;
      f.from_alpha = true;
      return f;
    }
  }
  switch (channels) {
    case 1:
      f.values = frame;
      return f;
    case 2:
      cv::extractChannel(frame, out, 0);
      break;
    case 3:
      cv::cvtColor(frame, out, cv::COLOR_BGR2GRAY);
      break;
    default:
      cv::cvtColor(frame, out, cv::COLOR_BGRA2GRAY);
      break;
  }
  f.values = out;
  return f;
}

cv::Mat field_8bit(const Field& field) {
  if (field.values.depth() == CV_8U) return field.values;
  cv::Mat out;
  field.values.convertTo(out, CV_8U, 1.0 / 257.0);
  return out;
}

double default_spacing(int width, int height) {
  return std::max(2.0, static_cast<double>(std::min(width, height)) / 200.0);
}

void shuffle(std::vector<Point>& points, std::uint64_t seed) {
  Rng rng(seed);
  for (std::size_t i = points.size(); i > 1; --i) {
    const std::size_t j = static_cast<std::size_t>(rng.below(i));
    std::swap(points[i - 1], points[j]);
  }
}

}  // namespace connect2d::sampling::detail
