// A first, simple image front end: the silhouette of the foreground of an image, sampled as points
// along its outer and hole boundaries, in pixel coordinates (x right, y down).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "connect2d/types.hpp"

namespace connect2d::server {

enum class ImageFormat { png, jpeg, bmp, tiff, webp };

const char* media_type(ImageFormat format);
// image/png, image/jpeg, image/bmp, image/tiff, image/webp (parameters ignored, case-insensitive).
std::optional<ImageFormat> format_from_media_type(std::string_view media_type);
// From the magic bytes.
std::optional<ImageFormat> sniff_format(std::string_view bytes);

struct Dimensions {
  std::uint64_t width = 0;
  std::uint64_t height = 0;
};

// The size the file's header declares, read without decoding; nullopt when the header is missing,
// truncated or malformed.
std::optional<Dimensions> declared_dimensions(std::string_view bytes, ImageFormat format);

struct SilhouetteOptions {
  std::optional<double> spacing;   // px between samples; default: the larger side / 256, at least 2
  std::optional<int> threshold;    // 0..255 on gray (or alpha); default Otsu on gray, 128 on alpha
  bool invert = false;             // swap foreground and background
  std::size_t max_pixels = 0;      // width x height
  std::size_t max_points = 0;
};

struct Silhouette {
  int width = 0;
  int height = 0;
  double spacing = 0;
  std::size_t contours = 0;
  std::vector<Point> points;
};

// Checks the declared size against max_pixels (413), decodes (cv::imdecode), thresholds and samples.
// The foreground is the opaque part when the image has a varying alpha channel, otherwise the Otsu
// class that covers less of the image border. Throws ApiError: 400 invalid_image (not an image of
// `format`, truncated, undecodable), 413 image_too_large or too_many_points.
Silhouette extract_silhouette(std::string_view bytes, ImageFormat format, const SilhouetteOptions& options);

}  // namespace connect2d::server
