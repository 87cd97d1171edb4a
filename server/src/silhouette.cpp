#include "silhouette.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "errors.hpp"

namespace connect2d::server {
namespace {

std::uint32_t be16(std::string_view b, std::size_t i) {
  return (static_cast<std::uint32_t>(static_cast<unsigned char>(b[i])) << 8) |
         static_cast<unsigned char>(b[i + 1]);
}
std::uint32_t be32(std::string_view b, std::size_t i) { return (be16(b, i) << 16) | be16(b, i + 2); }
std::uint32_t le16(std::string_view b, std::size_t i) {
  return static_cast<unsigned char>(b[i]) | (static_cast<std::uint32_t>(static_cast<unsigned char>(b[i + 1])) << 8);
}
std::uint32_t le32(std::string_view b, std::size_t i) { return le16(b, i) | (le16(b, i + 2) << 16); }
std::uint32_t le24(std::string_view b, std::size_t i) {
  return le16(b, i) | (static_cast<std::uint32_t>(static_cast<unsigned char>(b[i + 2])) << 16);
}

std::optional<Dimensions> png_dimensions(std::string_view b) {
  // Signature, then the IHDR chunk: length, "IHDR", width, height (big-endian).
  if (b.size() < 24 || b.substr(12, 4) != "IHDR") return std::nullopt;
  return Dimensions{be32(b, 16), be32(b, 20)};
}

std::optional<Dimensions> jpeg_dimensions(std::string_view b) {
  std::size_t i = 2;
  while (i + 4 <= b.size()) {
    if (static_cast<unsigned char>(b[i]) != 0xFF) return std::nullopt;
    const unsigned marker = static_cast<unsigned char>(b[i + 1]);
    if (marker == 0xFF) {  // fill byte
      ++i;
      continue;
    }
    if (marker == 0xD8 || marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // no length
      i += 2;
      continue;
    }
    if (marker == 0xD9 || marker == 0xDA) return std::nullopt;  // end of image or scan before a frame
    const std::size_t length = be16(b, i + 2);
    if (length < 2) return std::nullopt;
    const bool frame = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (frame) {
      if (i + 9 > b.size()) return std::nullopt;
      return Dimensions{be16(b, i + 7), be16(b, i + 5)};
    }
    i += 2 + length;
  }
  return std::nullopt;
}

std::optional<Dimensions> bmp_dimensions(std::string_view b) {
  if (b.size() < 26) return std::nullopt;
  const std::uint32_t header = le32(b, 14);
  if (header == 12) return Dimensions{le16(b, 18), le16(b, 20)};
  if (header < 40) return std::nullopt;
  const auto w = static_cast<std::int32_t>(le32(b, 18));
  const auto h = static_cast<std::int32_t>(le32(b, 22));  // negative: rows top-down
  return Dimensions{static_cast<std::uint64_t>(std::llabs(w)), static_cast<std::uint64_t>(std::llabs(h))};
}

std::optional<Dimensions> webp_dimensions(std::string_view b) {
  if (b.size() < 30) return std::nullopt;
  const std::string_view chunk = b.substr(12, 4);
  if (chunk == "VP8X") return Dimensions{le24(b, 24) + 1ull, le24(b, 27) + 1ull};
  if (chunk == "VP8L") {
    if (static_cast<unsigned char>(b[20]) != 0x2F) return std::nullopt;
    const std::uint32_t bits = le32(b, 21);
    return Dimensions{(bits & 0x3FFF) + 1ull, ((bits >> 14) & 0x3FFF) + 1ull};
  }
  if (chunk == "VP8 ") {
    if (static_cast<unsigned char>(b[23]) != 0x9D || static_cast<unsigned char>(b[24]) != 0x01 ||
        static_cast<unsigned char>(b[25]) != 0x2A)
      return std::nullopt;
    return Dimensions{le16(b, 26) & 0x3FFFu, le16(b, 28) & 0x3FFFu};
  }
  return std::nullopt;
}

std::optional<Dimensions> tiff_dimensions(std::string_view b) {
  if (b.size() < 8) return std::nullopt;
  const bool little = b[0] == 'I';
  auto u16 = [&](std::size_t i) { return little ? le16(b, i) : be16(b, i); };
  auto u32 = [&](std::size_t i) { return little ? le32(b, i) : be32(b, i); };
  if (u16(2) != 42) return std::nullopt;  // BigTIFF (43) is not read here
  const std::size_t ifd = u32(4);
  if (ifd + 2 > b.size()) return std::nullopt;
  const std::size_t count = u16(ifd);
  std::optional<std::uint64_t> width, height;
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t e = ifd + 2 + 12 * k;
    if (e + 12 > b.size()) return std::nullopt;
    const std::uint32_t tag = u16(e);
    const std::uint32_t type = u16(e + 2);
    if (tag != 256 && tag != 257) continue;
    std::uint64_t v;
    if (type == 3) {
      v = u16(e + 8);
    } else if (type == 4) {
      v = u32(e + 8);
    } else {
      return std::nullopt;
    }
    (tag == 256 ? width : height) = v;
  }
  if (!width || !height) return std::nullopt;
  return Dimensions{*width, *height};
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

[[noreturn]] void invalid_image(const std::string& message) {
  throw ApiError(400, "invalid_image", message);
}

// 8-bit gray and, when the image has one, its alpha channel.
void split_gray_alpha(const cv::Mat& decoded, cv::Mat& gray, cv::Mat& alpha) {
  cv::Mat img = decoded;
  if (img.depth() != CV_8U) {
    const double scale = img.depth() == CV_16U ? 1.0 / 257.0 : (img.depth() == CV_32F || img.depth() == CV_64F) ? 255.0 : 1.0;
    img.convertTo(img, CV_MAKETYPE(CV_8U, img.channels()), scale);
  }
  switch (img.channels()) {
    case 1:
      gray = img;
      break;
    case 2: {
      std::vector<cv::Mat> ch;
      cv::split(img, ch);
      gray = ch[0];
      alpha = ch[1];
      break;
    }
    case 3:
      cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
      break;
    case 4:
      cv::cvtColor(img, gray, cv::COLOR_BGRA2GRAY);
      cv::extractChannel(img, alpha, 3);
      break;
    default:
      invalid_image("unsupported number of channels: " + std::to_string(img.channels()));
  }
}

// Fraction of the border pixels that are set in `mask`.
double border_coverage(const cv::Mat& mask) {
  const int w = mask.cols, h = mask.rows;
  std::size_t on = 0, total = 0;
  auto visit = [&](int x, int y) {
    ++total;
    if (mask.at<unsigned char>(y, x) != 0) ++on;
  };
  for (int x = 0; x < w; ++x) {
    visit(x, 0);
    if (h > 1) visit(x, h - 1);
  }
  for (int y = 1; y + 1 < h; ++y) {
    visit(0, y);
    if (w > 1) visit(w - 1, y);
  }
  return total == 0 ? 0.0 : static_cast<double>(on) / static_cast<double>(total);
}

double perimeter(const std::vector<cv::Point>& c) {
  double length = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const cv::Point& a = c[i];
    const cv::Point& b = c[(i + 1) % c.size()];
    length += std::hypot(static_cast<double>(b.x - a.x), static_cast<double>(b.y - a.y));
  }
  return length;
}

// Points every `spacing` along the closed polyline `c`, starting at its first vertex.
void sample(const std::vector<cv::Point>& c, double spacing, std::vector<Point>& out) {
  double carry = 0;  // distance from the next sample to the start of the current segment
  for (std::size_t i = 0; i < c.size(); ++i) {
    const cv::Point& a = c[i];
    const cv::Point& b = c[(i + 1) % c.size()];
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double len = std::hypot(dx, dy);
    double t = carry;
    while (t < len) {
      out.push_back({a.x + dx * t / len, a.y + dy * t / len});
      t += spacing;
    }
    carry = t - len;
  }
}

}  // namespace

const char* media_type(ImageFormat format) {
  switch (format) {
    case ImageFormat::png: return "image/png";
    case ImageFormat::jpeg: return "image/jpeg";
    case ImageFormat::bmp: return "image/bmp";
    case ImageFormat::tiff: return "image/tiff";
    case ImageFormat::webp: return "image/webp";
  }
  return "application/octet-stream";
}

std::optional<ImageFormat> format_from_media_type(std::string_view type) {
  std::string t = lower(type.substr(0, type.find(';')));
  while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.pop_back();
  while (!t.empty() && (t.front() == ' ' || t.front() == '\t')) t.erase(t.begin());
  if (t == "image/png") return ImageFormat::png;
  if (t == "image/jpeg" || t == "image/jpg") return ImageFormat::jpeg;
  if (t == "image/bmp" || t == "image/x-ms-bmp") return ImageFormat::bmp;
  if (t == "image/tiff") return ImageFormat::tiff;
  if (t == "image/webp") return ImageFormat::webp;
  return std::nullopt;
}

std::optional<ImageFormat> sniff_format(std::string_view b) {
  if (b.size() >= 8 && b.substr(0, 8) == std::string_view("\x89PNG\r\n\x1a\n", 8)) return ImageFormat::png;
  if (b.size() >= 3 && b.substr(0, 3) == "\xFF\xD8\xFF") return ImageFormat::jpeg;
  if (b.size() >= 2 && b.substr(0, 2) == "BM") return ImageFormat::bmp;
  if (b.size() >= 4 && (b.substr(0, 4) == std::string_view("II*\0", 4) || b.substr(0, 4) == std::string_view("MM\0*", 4)))
    return ImageFormat::tiff;
  if (b.size() >= 12 && b.substr(0, 4) == "RIFF" && b.substr(8, 4) == "WEBP") return ImageFormat::webp;
  return std::nullopt;
}

std::optional<Dimensions> declared_dimensions(std::string_view bytes, ImageFormat format) {
  switch (format) {
    case ImageFormat::png: return png_dimensions(bytes);
    case ImageFormat::jpeg: return jpeg_dimensions(bytes);
    case ImageFormat::bmp: return bmp_dimensions(bytes);
    case ImageFormat::tiff: return tiff_dimensions(bytes);
    case ImageFormat::webp: return webp_dimensions(bytes);
  }
  return std::nullopt;
}

Silhouette extract_silhouette(std::string_view bytes, ImageFormat format, const SilhouetteOptions& options) {
  const auto sniffed = sniff_format(bytes);
  if (!sniffed || *sniffed != format)
    invalid_image(std::string("the body is not a valid ") + media_type(format) + " file");
  const auto declared = declared_dimensions(bytes, format);
  if (!declared) invalid_image(std::string("the ") + media_type(format) + " header is truncated or malformed");
  if (declared->width == 0 || declared->height == 0) invalid_image("the image declares a zero width or height");
  const std::uint64_t pixels = declared->width * declared->height;  // both < 2^32: no overflow
  if (pixels > options.max_pixels) {
    throw ApiError(413, "image_too_large",
                   "the image declares " + std::to_string(declared->width) + "x" + std::to_string(declared->height) +
                       " pixels; at most " + std::to_string(options.max_pixels) + " are accepted",
                   {{"width", declared->width}, {"height", declared->height}, {"max_pixels", options.max_pixels}});
  }

  cv::Mat decoded;
  try {
    const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
    decoded = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    const std::string what = e.what();
    if (what.find("CV_IO_MAX_IMAGE") != std::string::npos)
      throw ApiError(413, "image_too_large", "the image is larger than the decoder accepts",
                     {{"max_pixels", options.max_pixels}});
    invalid_image(std::string("the image cannot be decoded: ") + e.err);
  }
  if (decoded.empty()) invalid_image(std::string("the ") + media_type(format) + " data is truncated or corrupt");
  if (static_cast<std::uint64_t>(decoded.cols) * static_cast<std::uint64_t>(decoded.rows) > options.max_pixels)
    throw ApiError(413, "image_too_large", "the decoded image is larger than allowed",
                   {{"width", decoded.cols}, {"height", decoded.rows}, {"max_pixels", options.max_pixels}});

  cv::Mat gray, alpha;
  split_gray_alpha(decoded, gray, alpha);
  bool use_alpha = false;
  if (!alpha.empty()) {
    double lo = 0, hi = 0;
    cv::minMaxLoc(alpha, &lo, &hi);
    use_alpha = lo != hi;
  }

  cv::Mat mask;
  if (use_alpha) {
    cv::threshold(alpha, mask, options.threshold.value_or(127), 255, cv::THRESH_BINARY);
  } else {
    if (options.threshold) {
      cv::threshold(gray, mask, *options.threshold, 255, cv::THRESH_BINARY);
    } else {
      cv::threshold(gray, mask, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
    }
    // The foreground is the class that covers less of the border: dark on light or light on dark.
    if (border_coverage(mask) > 0.5) cv::bitwise_not(mask, mask);
  }
  if (options.invert) cv::bitwise_not(mask, mask);

  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(mask, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);

  Silhouette out;
  out.width = decoded.cols;
  out.height = decoded.rows;
  out.spacing = options.spacing.value_or(std::max(2.0, std::max(decoded.cols, decoded.rows) / 256.0));

  std::vector<double> lengths(contours.size());
  double expected = 0;
  for (std::size_t i = 0; i < contours.size(); ++i) {
    lengths[i] = perimeter(contours[i]);
    if (lengths[i] >= 3 * out.spacing) expected += lengths[i] / out.spacing + 1;
  }
  if (expected > static_cast<double>(options.max_points)) {
    throw ApiError(413, "too_many_points",
                   "sampling every " + std::to_string(out.spacing) + " px gives about " +
                       std::to_string(static_cast<std::uint64_t>(expected)) + " points; at most " +
                       std::to_string(options.max_points) + " are accepted (raise spacing)",
                   {{"points", static_cast<std::uint64_t>(expected)}, {"max_points", options.max_points}});
  }
  out.points.reserve(static_cast<std::size_t>(expected));
  for (std::size_t i = 0; i < contours.size(); ++i) {
    if (lengths[i] < 3 * out.spacing) continue;  // specks smaller than three samples
    sample(contours[i], out.spacing, out.points);
    ++out.contours;
  }
  return out;
}

}  // namespace connect2d::server
