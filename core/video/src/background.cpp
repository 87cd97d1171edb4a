#include "connect2d/video/background.hpp"

#include <vector>

#include <opencv2/core/utility.hpp>

namespace connect2d::video {

cv::Mat median_background(cv::VideoCapture& capture, std::int64_t start, std::int64_t end, int count,
                          const std::function<void(int read, int count)>& progress) {
  if (end - start < 3) return {};
  const std::int64_t n = std::min<std::int64_t>(count, end - start);
  std::vector<cv::Mat> frames;
  for (std::int64_t k = 0; k < n; ++k) {
    const std::int64_t frame = start + k * (end - start) / n;
    if (!capture.set(cv::CAP_PROP_POS_FRAMES, static_cast<double>(frame))) return {};
    cv::Mat image;
    if (!capture.read(image) || image.empty() || image.type() != CV_8UC3 ||
        (!frames.empty() && image.size() != frames.front().size())) {
      return {};
    }
    frames.push_back(std::move(image));
    if (progress) progress(static_cast<int>(frames.size()), static_cast<int>(n));
  }
  const cv::Size size = frames.front().size();
  cv::Mat median(size, CV_8UC3);
  cv::parallel_for_(cv::Range(0, size.height), [&](const cv::Range& rows) {
    std::vector<std::uint8_t> values(frames.size());
    const std::size_t mid = values.size() / 2;
    for (int y = rows.start; y < rows.end; ++y) {
      std::uint8_t* out = median.ptr<std::uint8_t>(y);
      for (int i = 0; i < size.width * 3; ++i) {
        for (std::size_t f = 0; f < frames.size(); ++f) values[f] = frames[f].ptr<std::uint8_t>(y)[i];
        std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
        out[i] = values[mid];
      }
    }
  });
  return median;
}

bool seek(cv::VideoCapture& capture, const std::string& input, std::int64_t start, bool moved) {
  if (start == 0 && !moved) return true;
  if (capture.set(cv::CAP_PROP_POS_FRAMES, static_cast<double>(start)) &&
      std::llround(capture.get(cv::CAP_PROP_POS_FRAMES)) == start) {
    return true;
  }
  const int backend = static_cast<int>(capture.get(cv::CAP_PROP_BACKEND));
  capture.release();
  if (!capture.open(input, backend)) return false;
  for (std::int64_t i = 0; i < start; ++i) {
    if (!capture.grab()) return false;
  }
  return true;
}

}  // namespace connect2d::video
