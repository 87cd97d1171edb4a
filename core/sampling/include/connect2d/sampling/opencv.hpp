// cv::Mat entry points of connect2d::sampling, for callers that already use OpenCV (video frames,
// background-subtraction masks). The rest of the API is in sampling.hpp, free of OpenCV types.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "connect2d/sampling/sampling.hpp"

namespace connect2d::sampling {

// probe(), the max_pixels and JPEG scan checks, and decoding: 8- or 16-bit, 1 to 4 channels as
// stored (colour as BGR), the pixels cv::imdecode(IMREAD_UNCHANGED) gives. `info`, when given,
// receives the probed header. Throws ImageError.
cv::Mat decode(std::string_view encoded, const SamplingOptions& options = {}, ImageInfo* info = nullptr);

// PNG of an 8- or 16-bit gray, BGR or BGRA image, through libpng opened on first use as for
// decode(). Throws ImageError(unsupported_format) for other types or when libpng cannot be loaded.
std::vector<unsigned char> encode_png(const cv::Mat& image);

// A decoded frame: CV_8U or CV_16U with 1 (gray), 2 (gray + alpha), 3 (BGR) or 4 (BGRA) channels.
// Other types throw ImageError(unsupported_format).
SampledImage sample(const cv::Mat& frame, const SamplingOptions& options = {});

// A foreground mask (CV_8UC1, nonzero is foreground), such as a background subtractor's. Samples
// its boundaries like a silhouette whose field is the mask itself; threshold and invert are not
// used (options.method must be silhouette). With `guide`, the frame the mask was computed from
// (8-bit gray, BGR or BGRA, the mask's size), each sample is placed where the frame's brightness
// crosses the midpoint between its values just inside and just outside the mask, wherever those
// differ by 24 levels or more; elsewhere (colour-only contrast) on the mask's own boundary. Masks
// from background subtraction tend to spill a pixel or two over the object (colour bleeding in
// compressed video); the guide puts the boundary back on the object's edge.
SampledImage sample_mask(const cv::Mat& mask, const SamplingOptions& options = {},
                         const cv::Mat& guide = cv::Mat());

// As reconstruct_image(ImageView): `geometry` defaults to image_options(sampling.method).
ImageReconstruction reconstruct_image(const cv::Mat& frame, const SamplingOptions& sampling = {});
ImageReconstruction reconstruct_image(const cv::Mat& frame, const SamplingOptions& sampling,
                                      const Options& geometry);
ImageReconstruction reconstruct_mask(const cv::Mat& mask, const SamplingOptions& sampling = {},
                                     const Options& geometry = image_options(),
                                     const cv::Mat& guide = cv::Mat());

}  // namespace connect2d::sampling
