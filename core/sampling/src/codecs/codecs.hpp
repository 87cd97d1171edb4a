// Decoders of the accepted picture formats, and a PNG encoder.
//
// Each format is decoded by its reference library (libpng, libjpeg-turbo, libtiff, libwebp; BMP
// here), opened on first use (library.hpp), into the pixels and type cv::imdecode(IMREAD_UNCHANGED)
// gives: 8- or 16-bit, 1, 3 or 4 channels, colour as BGR(A), rows top-down. OpenCV's own codec
// module is not used: Debian's libopencv-imgcodecs links GDAL, which brings about 140 libraries and
// 160 MB to every installation of the daemon for formats it never accepts.
//
// The caller has probed the bytes (probe.cpp) and checked the pixel and JPEG scan limits: the
// decoders trust the declared size no further than their libraries do.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "connect2d/sampling/sampling.hpp"

namespace connect2d::sampling::detail {

// Decodes `bytes`, probed as `format`, into `out` (whose buffer is reused when the size and type
// match). Throws ImageError(unsupported_format) when the format's library cannot be loaded or the
// data cannot be decoded; `out` is then unspecified.
void decode(std::string_view bytes, ImageFormat format, cv::Mat& out);

void decode_png(std::string_view bytes, cv::Mat& out);
void decode_jpeg(std::string_view bytes, cv::Mat& out);
void decode_tiff(std::string_view bytes, cv::Mat& out);
void decode_webp(std::string_view bytes, cv::Mat& out);
void decode_bmp(std::string_view bytes, cv::Mat& out);

// The ImageError decoders throw for data their library refuses: "cannot decode this PNG image"
// followed by `why` when it is known.
[[noreturn]] void fail_decode(ImageFormat format, const std::string& why = {});

// PNG of an 8- or 16-bit image with 1 (gray), 3 (BGR) or 4 (BGRA) channels, through libpng.
// Throws ImageError(unsupported_format) for other types or when libpng cannot be loaded.
std::vector<unsigned char> encode_png(const cv::Mat& image);

}  // namespace connect2d::sampling::detail
