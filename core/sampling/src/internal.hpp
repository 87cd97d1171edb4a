// Pieces shared by the sampling methods.
#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "connect2d/sampling/sampling.hpp"

namespace connect2d::sampling::detail {

// The single-channel image the boundaries are found on: the alpha channel when it varies,
// otherwise gray. CV_8UC1 or CV_16UC1.
struct Field {
  cv::Mat values;
  double scale = 1;  // field units per unit of the 0..255 scale: 1 (8-bit) or 257 (16-bit)
  bool from_alpha = false;
};

// Buffers kept per thread between calls, so that repeated calls on images of one size (video
// frames, a server's requests) reuse memory instead of allocating and faulting in fresh
// multi-megabyte buffers every time. trim_scratch() releases them when they add up to more than
// kScratchLimit bytes (so a thread keeps at most that much after one very large image).
struct Scratch {
  cv::Mat decoded;  // the decoded picture
  cv::Mat field;    // gray or alpha (when not the frame itself), or the normalised mask
  cv::Mat guide;    // gray guide frame for masks
  cv::Mat mask;     // foreground mask; blurred gray for edges
  cv::Mat opened;   // clean-up; edge map
  cv::Mat smooth;   // silhouettes of noisy pictures: the smoothed field
  cv::Mat band;     // edges: the dilated edge map, thinned to centre lines
};
constexpr std::size_t kScratchLimit = std::size_t{64} << 20;
Scratch& scratch();
void trim_scratch();

// Otsu's threshold of an 8-bit single-channel image, as cv::threshold(THRESH_OTSU) computes it:
// foreground is above the returned value. Without writing an output image.
double otsu(const cv::Mat& gray8);

// Throws ImageError (unsupported_format for other types, empty for a zero-size frame). Uses
// scratch().field for the result when it is not the frame itself.
Field make_field(const cv::Mat& frame);

// The field on the 0..255 scale, 8-bit (the field itself when it is 8-bit).
cv::Mat field_8bit(const Field& field);

double default_spacing(int width, int height);

// Silhouette boundaries of `field`; with `is_mask`, the field is a 0/255 foreground mask, and
// `guide`, when given, the 8-bit gray frame it came from (see sample_mask).
SampledImage silhouette(const Field& field, const SamplingOptions& options, bool is_mask,
                        const cv::Mat* guide = nullptr);
SampledImage edges(const Field& field, const SamplingOptions& options);

// splitmix64 (Steele, Lea and Flood), so that the same seed gives the same points on every
// standard library (std:: distributions differ between them).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // Uniform in [0, n), n > 0, without modulo bias.
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);
    for (;;) {
      const std::uint64_t v = next();
      if (v < limit) return v % n;
    }
  }

 private:
  std::uint64_t state_;
};

// Fisher-Yates with Rng(seed).
void shuffle(std::vector<Point>& points, std::uint64_t seed);

inline double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace connect2d::sampling::detail
