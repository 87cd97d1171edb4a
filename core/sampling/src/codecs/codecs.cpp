#include "codecs.hpp"

#include "connect2d/sampling/opencv.hpp"

namespace connect2d::sampling::detail {

void decode(std::string_view bytes, ImageFormat format, cv::Mat& out) {
  switch (format) {
    case ImageFormat::png:
      return decode_png(bytes, out);
    case ImageFormat::jpeg:
      return decode_jpeg(bytes, out);
    case ImageFormat::bmp:
      return decode_bmp(bytes, out);
    case ImageFormat::tiff:
      return decode_tiff(bytes, out);
    case ImageFormat::webp:
      return decode_webp(bytes, out);
    case ImageFormat::unknown:
      break;
  }
  fail_decode(format);
}

void fail_decode(ImageFormat format, const std::string& why) {
  std::string message = std::string("cannot decode this ") + to_string(format) + " image";
  message += why.empty() ? " (corrupt data or an unsupported variant of the format)" : ": " + why;
  throw ImageError(ImageErrorCode::unsupported_format, message);
}

}  // namespace connect2d::sampling::detail

namespace connect2d::sampling {

std::vector<unsigned char> encode_png(const cv::Mat& image) {
  return detail::encode_png(image);
}

}  // namespace connect2d::sampling
