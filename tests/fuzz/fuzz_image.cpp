// Encoded images: the header probe, then sampling and reconstruction with a small max_pixels, so
// that a header declaring a huge image must be refused before decoding (the fuzzer's RSS limit
// turns a decoded image bomb into a failure). Accepted failures: ImageError for the bytes and
// connect2d::Error for points that cannot be reconstructed; a result must pass the invariant
// checker.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <string_view>

#include <opencv2/core/utility.hpp>

#include "connect2d/invariants.hpp"
#include "connect2d/sampling/sampling.hpp"

namespace {

namespace sampling = connect2d::sampling;

// 128 x 128: enough for every seed image, small enough that a decode stays cheap.
constexpr std::size_t max_pixels = 128 * 128;

// What the probe said about the bytes, which decoding must agree with.
enum class Header { fits, too_large, rejected };

void check(std::string_view bytes, const sampling::SamplingOptions& options, Header header) {
  try {
    const sampling::ImageReconstruction out = sampling::reconstruct_image(bytes, options);
    const sampling::ImageInfo& info = out.sampled.image;
    if (header != Header::fits) std::abort();
    if (info.width <= 0 || info.height <= 0 ||
        static_cast<std::size_t>(info.width) * static_cast<std::size_t>(info.height) > max_pixels)
      std::abort();
    if (out.sampled.points.size() > options.max_points) std::abort();
    const connect2d::InvariantReport report = connect2d::check_invariants(out.sampled.points, out.result);
    if (!report.ok()) {
      std::fprintf(stderr, "invariants: %s\n", report.summary().c_str());
      std::abort();
    }
  } catch (const sampling::ImageError& e) {
    if (header == Header::too_large && e.code() != sampling::ImageErrorCode::too_large) std::abort();
  } catch (const connect2d::Error&) {
    if (header != Header::fits) std::abort();
  }
}

}  // namespace

// OpenCV's thread pool off: one input at a time needs no workers, and worker threads alive at exit
// can make LeakSanitizer's final check fail ("Tracer caught signal 11"), a known intermittent
// fault of its stop-the-world step, with no leak involved.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cv::setNumThreads(0);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  Header header = Header::rejected;
  try {
    const sampling::ImageInfo info = sampling::probe(bytes);
    if (info.width <= 0 || info.height <= 0) std::abort();
    const std::size_t pixels = static_cast<std::size_t>(info.width) * static_cast<std::size_t>(info.height);
    header = pixels > max_pixels ? Header::too_large : Header::fits;
  } catch (const sampling::ImageError&) {
  }

  sampling::SamplingOptions silhouette;
  silhouette.max_pixels = max_pixels;
  silhouette.max_points = 2000;
  check(bytes, silhouette, header);

  sampling::SamplingOptions dark_largest = silhouette;
  dark_largest.invert = true;
  dark_largest.largest_only = true;
  check(bytes, dark_largest, header);

  sampling::SamplingOptions edges = silhouette;
  edges.method = sampling::Method::edges;
  check(bytes, edges, header);
  return 0;
}
