// connect2d::sampling: from a picture of a shape to the unorganised points the geometry core
// reconstructs, and on to its closed boundaries.
//
// Coordinates are pixel coordinates, x right and y down, with the centre of pixel (i, j) at (i, j):
// pixel i covers [i - 0.5, i + 0.5]. Points are sub-pixel positions on the boundary, returned as an
// unorganised set (shuffled with the seed), so the geometry core, not the contour order, decides
// how they connect. Every step is deterministic: the same bytes and options give the same points.
//
// Decoding is guarded: probe() reads the declared size from the file header without decoding, so
// an image bomb is rejected (ImageErrorCode::too_large) before any pixel memory is allocated, and
// hostile bytes (truncated, zero-size, garbage) give an ImageError, never a crash.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "connect2d/reconstruct.hpp"
#include "connect2d/types.hpp"

namespace connect2d::sampling {

enum class Method {
  silhouette,  // boundaries of the foreground (alpha, or a threshold on gray), refined to sub-pixel
  edges,       // Canny edges merged into centre lines (the two sides of a thin stroke become one), thinned to one point per grid cell
};

const char* to_string(Method method);
std::optional<Method> parse_method(std::string_view name);

struct SamplingOptions {
  Method method = Method::silhouette;
  // Foreground level on the 0..255 scale (16-bit images are scaled to it): foreground is brighter
  // than this (darker with `invert`). Default: Otsu's threshold on gray, 127.5 on alpha.
  std::optional<double> threshold;
  // Dark objects on a light background.
  bool invert = false;
  // Keep only the largest object (the connected foreground region with the most pixels) and its holes.
  bool largest_only = false;
  // Distance between samples along the boundary, in pixels (at least 1). Default
  // max(2, min(width, height) / 200). Raised when the boundary would need more than max_points.
  std::optional<double> spacing;
  std::size_t max_points = 200000;  // at least 3
  // Canny hysteresis thresholds for Method::edges (gradient magnitude, L2, of the 0..255 image after
  // a light blur). Default: Otsu's threshold as the high one and half of it as the low one.
  std::optional<double> canny_low;
  std::optional<double> canny_high;
  // Seeds the shuffle of the points and the jitter of edge points.
  std::uint64_t seed = 0x5361'6d70'6c65'3244ULL;
  // Largest accepted image, width * height, checked on the declared size before decoding.
  std::size_t max_pixels = 40'000'000;
};

// What went wrong with an image. Stable names (to_string) for JSON and logs.
enum class ImageErrorCode {
  not_an_image,        // the bytes are not a known image format
  truncated,           // the file ends before its image data does
  unsupported_format,  // a known format, or a variant of one, that cannot be decoded here
  too_large,           // the declared width * height exceeds max_pixels
  empty,               // no bytes, a zero width or height, or nothing to sample (a blank picture)
  invalid_option,      // a SamplingOptions value is out of range
};

const char* to_string(ImageErrorCode code);

class ImageError : public std::runtime_error {
 public:
  ImageError(ImageErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ImageErrorCode code() const { return code_; }

 private:
  ImageErrorCode code_;
};

// Throws ImageError(invalid_option) naming the first bad value.
void validate(const SamplingOptions& options);

enum class ImageFormat { unknown, png, jpeg, bmp, tiff, webp };
const char* to_string(ImageFormat format);

struct ImageInfo {
  int width = 0;
  int height = 0;
  int channels = 0;   // as stored: 1 gray, 2 gray + alpha, 3 colour, 4 colour + alpha (palette: 3)
  int bit_depth = 0;  // bits per channel
  ImageFormat format = ImageFormat::unknown;  // unknown for decoded frames
  int scans = 0;      // JPEG: the number of scans (each decodes the whole image again); 0 otherwise
};

// The most scans a JPEG may have: a progressive JPEG's decoding time grows with its scans times
// its pixels, and common encoders write at most a few dozen.
constexpr int max_jpeg_scans = 64;

// The declared size and layout from the header of a PNG (IHDR), JPEG (SOFn), BMP, TIFF (first IFD)
// or WebP (VP8, VP8L, VP8X) file, without decoding. Also walks the file's structure (PNG chunks up
// to IEND, JPEG segments to the end of the scan, BMP pixel array size, RIFF size) so that truncated
// files are recognised before decoding. O(size of the file) at most, no allocation.
// Throws ImageError: not_an_image (a TIFF tag given twice included), truncated, unsupported_format
// (GIF, BigTIFF, ...) or empty.
ImageInfo probe(std::string_view encoded);

// Where the time went, in milliseconds.
struct SamplingTimes {
  double decode_ms = 0;  // probe and decode (0 for decoded frames)
  double mask_ms = 0;    // the foreground mask (threshold, clean-up) or the edge map (Canny)
  double sample_ms = 0;  // contours, sampling, sub-pixel refinement, shuffle; or grid thinning
};

struct SampledImage {
  ImageInfo image;
  Method method = Method::silhouette;
  std::vector<Point> points;  // pixel coordinates, unorganised
  double spacing = 0;         // the spacing used (after raising it for max_points)
  // Silhouette: the foreground level used, 0..255 scale (the given threshold, Otsu's, or 127.5 on
  // alpha); edges: Otsu's threshold the automatic Canny thresholds came from (0 when both were given).
  double threshold = 0;
  bool from_alpha = false;  // the foreground or edges came from the alpha channel
  double canny_low = 0;     // Method::edges: the thresholds used
  double canny_high = 0;
  std::size_t boundaries = 0;  // silhouette: boundary chains sampled (objects and holes)
  // Silhouette of a noisy picture (grain, pixel noise, a speckled mask): the sigma in pixels of the
  // Gaussian the field was smoothed with before thresholding, and the specks (objects and holes
  // too small to draw at the spacing) left unsampled. Both 0 for clean pictures.
  double smoothing = 0;
  std::size_t specks = 0;
  SamplingTimes times;
};

// Decoded pixels, without OpenCV types: rows of `width` pixels of `channels` interleaved samples
// (1 gray, 2 gray + alpha, 3 BGR, 4 BGRA), 8 or 16 bits each (native byte order), `stride` bytes
// apart (0: packed).
struct ImageView {
  const void* data = nullptr;
  int width = 0;
  int height = 0;
  int channels = 1;
  int bit_depth = 8;
  std::size_t stride = 0;
};

// probe(), the max_pixels check, then decoding (8- or 16-bit; gray, gray + alpha, BGR, BGRA, as
// stored; EXIF orientation is not applied, so coordinates refer to the pixels as stored) and
// sample(). Throws ImageError. Each thread keeps its decoding and mask buffers between calls (up
// to 64 MB), so repeated calls on images of one size allocate nothing large.
SampledImage sample_encoded(std::string_view encoded, const SamplingOptions& options = {});

// Samples a decoded frame. Throws ImageError (invalid_option; empty for a zero-size frame or one
// in which nothing is found).
SampledImage sample(const ImageView& frame, const SamplingOptions& options = {});

// The geometry options for pictures sampled with `method`: Mode::components for silhouettes, so
// that every object gets its own closed curve and every hole its own curve too; Mode::curves for
// edges, whose chains are strokes (a line drawing, a crease, a contour that leaves the picture) as
// often as outlines, and which closed curves would join across the gaps.
Options image_options(Method method = Method::silhouette);

struct ImageReconstruction {
  SampledImage sampled;          // image info, points, spacing
  Result result;                 // curves index sampled.points
  Mode mode = Mode::components;  // the mode the points were connected in
};

// Samples, then reconstructs with `geometry`, by default image_options(sampling.method). Throws
// ImageError for the image and connect2d::Error when the points cannot be reconstructed (all
// collinear, say).
ImageReconstruction reconstruct_image(std::string_view encoded, const SamplingOptions& sampling = {});
ImageReconstruction reconstruct_image(std::string_view encoded, const SamplingOptions& sampling,
                                      const Options& geometry);
ImageReconstruction reconstruct_image(const ImageView& frame, const SamplingOptions& sampling = {});
ImageReconstruction reconstruct_image(const ImageView& frame, const SamplingOptions& sampling,
                                      const Options& geometry);

}  // namespace connect2d::sampling
