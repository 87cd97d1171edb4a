// WebP through libwebp, as OpenCV's WebP decoder asks for it: BGRA when the picture has alpha,
// BGR otherwise. Animated WebP is refused by the probe.
#include <webp/decode.h>

#include "codecs.hpp"
#include "library.hpp"

#ifndef CONNECT2D_WEBP_SONAME
#error "CONNECT2D_WEBP_SONAME: the soname of the libwebp built against"
#endif

namespace connect2d::sampling::detail {
namespace {

struct Webp {
  // WebPGetFeatures() is an inline wrapper around this one, with the ABI version.
  decltype(&::WebPGetFeaturesInternal) get_features = nullptr;
  decltype(&::WebPDecodeBGRInto) decode_bgr = nullptr;
  decltype(&::WebPDecodeBGRAInto) decode_bgra = nullptr;
  std::string error;
};

const Webp& webp() {
  return load_once<Webp>(CONNECT2D_WEBP_SONAME, "WebP", [](Library& library, Webp& api) {
    api.get_features = library.get<decltype(api.get_features)>("WebPGetFeaturesInternal");
    api.decode_bgr = library.get<decltype(api.decode_bgr)>("WebPDecodeBGRInto");
    api.decode_bgra = library.get<decltype(api.decode_bgra)>("WebPDecodeBGRAInto");
  });
}

}  // namespace

void decode_webp(std::string_view bytes, cv::Mat& out) {
  const Webp& api = webp();
  const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());
  WebPBitstreamFeatures features{};
  const VP8StatusCode status = api.get_features(data, bytes.size(), &features, WEBP_DECODER_ABI_VERSION);
  if (status != VP8_STATUS_OK) fail_decode(ImageFormat::webp, "libwebp status " + std::to_string(status));
  out.create(features.height, features.width, features.has_alpha ? CV_8UC4 : CV_8UC3);
  const std::size_t size = out.step[0] * static_cast<std::size_t>(out.rows);
  const int stride = static_cast<int>(out.step[0]);
  const std::uint8_t* decoded = features.has_alpha
                                    ? api.decode_bgra(data, bytes.size(), out.data, size, stride)
                                    : api.decode_bgr(data, bytes.size(), out.data, size, stride);
  if (decoded != out.data) fail_decode(ImageFormat::webp);
}

}  // namespace connect2d::sampling::detail
