// Public entry points: decoding under limits, dispatch to the sampling methods, reconstruction.
#include <chrono>
#include <climits>
#include <cstdint>
#include <string>

#include <opencv2/imgproc.hpp>

#include "connect2d/sampling/opencv.hpp"
#include "connect2d/sampling/sampling.hpp"
#include "codecs/codecs.hpp"
#include "internal.hpp"

namespace connect2d::sampling {
namespace {

SampledImage sample_field(const detail::Field& field, const SamplingOptions& options, bool is_mask,
                          const cv::Mat* guide = nullptr) {
  SampledImage s = options.method == Method::edges && !is_mask
                       ? detail::edges(field, options)
                       : detail::silhouette(field, options, is_mask, guide);
  if (s.points.size() < 3) {
    throw ImageError(ImageErrorCode::empty,
                     "nothing to sample: no boundary found in the image (" + std::to_string(s.points.size()) +
                         " points; try another threshold, --invert or a smaller spacing)");
  }
  return s;
}

cv::Mat wrap(const ImageView& frame) {
  if (frame.data == nullptr || frame.width <= 0 || frame.height <= 0) {
    throw ImageError(ImageErrorCode::empty, "the image has a zero size");
  }
  if (frame.bit_depth != 8 && frame.bit_depth != 16) {
    throw ImageError(ImageErrorCode::unsupported_format, "only 8- and 16-bit images are supported, got " +
                                                             std::to_string(frame.bit_depth) + " bits");
  }
  if (frame.channels < 1 || frame.channels > 4) {
    throw ImageError(ImageErrorCode::unsupported_format, "images with " + std::to_string(frame.channels) +
                                                             " channels are not supported (1 to 4)");
  }
  const int type = CV_MAKETYPE(frame.bit_depth == 8 ? CV_8U : CV_16U, frame.channels);
  const std::size_t packed = static_cast<std::size_t>(frame.width) *
                             static_cast<std::size_t>(frame.channels) *
                             static_cast<std::size_t>(frame.bit_depth / 8);
  const std::size_t stride = frame.stride == 0 ? packed : frame.stride;
  if (stride < packed) throw ImageError(ImageErrorCode::invalid_option, "image stride smaller than a row");
  return cv::Mat(frame.height, frame.width, type, const_cast<void*>(frame.data), stride);
}

ImageReconstruction reconstruct_sampled(SampledImage sampled, const Options& geometry) {
  ImageReconstruction r;
  r.result = connect2d::reconstruct(sampled.points, geometry);
  r.sampled = std::move(sampled);
  r.mode = geometry.mode;
  return r;
}

}  // namespace

namespace {

// probe(), limits, decoding into `image` (reusing its buffer when the size and type match).
ImageInfo decode_into(std::string_view encoded, const SamplingOptions& options, cv::Mat& image) {
  validate(options);
  const ImageInfo info = probe(encoded);
  const std::uint64_t pixels =
      static_cast<std::uint64_t>(info.width) * static_cast<std::uint64_t>(info.height);
  if (pixels > options.max_pixels) {
    throw ImageError(ImageErrorCode::too_large,
                     std::string(to_string(info.format)) + " image of " + std::to_string(info.width) + "x" +
                         std::to_string(info.height) + " pixels exceeds the limit of " +
                         std::to_string(options.max_pixels) + " pixels");
  }
  if (info.scans > max_jpeg_scans) {
    throw ImageError(ImageErrorCode::too_large, "JPEG image with " + std::to_string(info.scans) +
                                                    " scans; at most " + std::to_string(max_jpeg_scans) +
                                                    " are decoded (each scan decodes the whole image again)");
  }
  if (encoded.size() > static_cast<std::size_t>(INT_MAX)) {
    throw ImageError(ImageErrorCode::too_large, "image files above 2 GiB are not supported");
  }
  try {
    detail::decode(encoded, info.format, image);
  } catch (const cv::Exception& e) {  // from cv::Mat::create: out of memory
    image.release();
    throw ImageError(ImageErrorCode::unsupported_format,
                     std::string("cannot decode this ") + to_string(info.format) + " image: " + e.err);
  } catch (...) {
    image.release();  // no half-decoded pixels left for the next call to mistake for a picture
    throw;
  }
  if (static_cast<std::uint64_t>(image.cols) * static_cast<std::uint64_t>(image.rows) > options.max_pixels) {
    throw ImageError(ImageErrorCode::too_large,
                     "decoded image exceeds the limit of " + std::to_string(options.max_pixels) + " pixels");
  }
  return info;
}

// Releases the per-thread buffers when a call leaves them too large, however it ends.
struct TrimScratch {
  ~TrimScratch() { detail::trim_scratch(); }
};

SampledImage sample_frame(const cv::Mat& frame, const SamplingOptions& options) {
  validate(options);
  const auto t0 = std::chrono::steady_clock::now();
  const detail::Field field = detail::make_field(frame);
  const double field_ms = detail::ms_since(t0);
  SampledImage s = sample_field(field, options, false);
  s.times.mask_ms += field_ms;
  s.image.channels = frame.channels();
  s.image.bit_depth = frame.depth() == CV_16U ? 16 : 8;
  return s;
}

}  // namespace

cv::Mat decode(std::string_view encoded, const SamplingOptions& options, ImageInfo* info_out) {
  cv::Mat image;
  const ImageInfo info = decode_into(encoded, options, image);
  if (info_out != nullptr) *info_out = info;
  return image;
}

SampledImage sample_encoded(std::string_view encoded, const SamplingOptions& options) {
  const TrimScratch trim;
  const auto t0 = std::chrono::steady_clock::now();
  cv::Mat& image = detail::scratch().decoded;
  const ImageInfo info = decode_into(encoded, options, image);
  const double decode_ms = detail::ms_since(t0);
  SampledImage s = sample_frame(image, options);
  s.image = info;
  s.image.width = image.cols;
  s.image.height = image.rows;
  s.times.decode_ms = decode_ms;
  return s;
}

SampledImage sample(const cv::Mat& frame, const SamplingOptions& options) {
  const TrimScratch trim;
  return sample_frame(frame, options);
}

SampledImage sample(const ImageView& frame, const SamplingOptions& options) {
  return sample(wrap(frame), options);
}

SampledImage sample_mask(const cv::Mat& mask, const SamplingOptions& options, const cv::Mat& guide) {
  const TrimScratch trim;
  validate(options);
  if (options.method != Method::silhouette) {
    throw ImageError(ImageErrorCode::invalid_option, "a foreground mask can only be sampled as a silhouette");
  }
  if (mask.type() != CV_8UC1) {
    throw ImageError(ImageErrorCode::unsupported_format, "a foreground mask must be 8-bit with one channel");
  }
  if (mask.empty()) throw ImageError(ImageErrorCode::empty, "the mask has a zero size");
  const auto t0 = std::chrono::steady_clock::now();
  cv::Mat gray;
  if (!guide.empty()) {
    if (guide.size() != mask.size()) {
      throw ImageError(ImageErrorCode::invalid_option, "the guide frame and the mask differ in size");
    }
    if (guide.type() == CV_8UC1) {
      gray = guide;
    } else if (guide.type() == CV_8UC3) {
      cv::cvtColor(guide, detail::scratch().guide, cv::COLOR_BGR2GRAY);
      gray = detail::scratch().guide;
    } else if (guide.type() == CV_8UC4) {
      cv::cvtColor(guide, detail::scratch().guide, cv::COLOR_BGRA2GRAY);
      gray = detail::scratch().guide;
    } else {
      throw ImageError(ImageErrorCode::unsupported_format, "the guide frame must be 8-bit gray, BGR or BGRA");
    }
  }
  detail::Field field;
  cv::compare(mask, 0, detail::scratch().field, cv::CMP_NE);  // 0 or 255
  field.values = detail::scratch().field;
  const double field_ms = detail::ms_since(t0);
  SampledImage s = sample_field(field, options, true, gray.empty() ? nullptr : &gray);
  s.times.mask_ms += field_ms;
  s.image.channels = 1;
  s.image.bit_depth = 8;
  return s;
}

ImageReconstruction reconstruct_image(std::string_view encoded, const SamplingOptions& sampling) {
  return reconstruct_image(encoded, sampling, image_options(sampling.method));
}

ImageReconstruction reconstruct_image(const ImageView& frame, const SamplingOptions& sampling) {
  return reconstruct_image(frame, sampling, image_options(sampling.method));
}

ImageReconstruction reconstruct_image(const cv::Mat& frame, const SamplingOptions& sampling) {
  return reconstruct_image(frame, sampling, image_options(sampling.method));
}

ImageReconstruction reconstruct_image(std::string_view encoded, const SamplingOptions& sampling,
                                      const Options& geometry) {
  return reconstruct_sampled(sample_encoded(encoded, sampling), geometry);
}

ImageReconstruction reconstruct_image(const ImageView& frame, const SamplingOptions& sampling,
                                      const Options& geometry) {
  return reconstruct_sampled(sample(frame, sampling), geometry);
}

ImageReconstruction reconstruct_image(const cv::Mat& frame, const SamplingOptions& sampling,
                                      const Options& geometry) {
  return reconstruct_sampled(sample(frame, sampling), geometry);
}

ImageReconstruction reconstruct_mask(const cv::Mat& mask, const SamplingOptions& sampling,
                                     const Options& geometry, const cv::Mat& guide) {
  return reconstruct_sampled(sample_mask(mask, sampling, guide), geometry);
}

}  // namespace connect2d::sampling
