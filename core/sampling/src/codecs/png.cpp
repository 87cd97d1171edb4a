// PNG through libpng, with the transformations OpenCV's PNG decoder asks for, so that the pixels
// are those of cv::imdecode(IMREAD_UNCHANGED): palette and RGB as BGR (BGRA when a tRNS chunk
// gives transparency), gray + alpha as BGRA, gray as one channel (below 8 bits expanded), 16 bits
// kept.
#include <csetjmp>
#include <cstdint>
#include <cstring>
#include <vector>

#include <png.h>

#include "codecs.hpp"
#include "library.hpp"

#ifndef CONNECT2D_PNG_SONAME
#error "CONNECT2D_PNG_SONAME: the soname of the libpng built against"
#endif

namespace connect2d::sampling::detail {
namespace {

// clang-format off
#define CONNECT2D_PNG_FUNCTIONS(X) \
  X(png_create_read_struct) X(png_create_write_struct) X(png_create_info_struct) \
  X(png_destroy_read_struct) X(png_destroy_write_struct) X(png_set_longjmp_fn) X(png_set_read_fn) \
  X(png_set_write_fn) X(png_get_io_ptr) X(png_error) X(png_read_info) X(png_get_IHDR) \
  X(png_get_tRNS) X(png_set_swap) X(png_set_strip_alpha) X(png_set_tRNS_to_alpha) \
  X(png_set_palette_to_rgb) X(png_set_expand_gray_1_2_4_to_8) X(png_set_bgr) X(png_set_gray_to_rgb) \
  X(png_set_rgb_to_gray) X(png_set_interlace_handling) X(png_read_update_info) X(png_read_image) \
  X(png_read_end) X(png_set_IHDR) X(png_write_info) X(png_write_rows) X(png_write_end) \
  X(png_set_compression_level)
// clang-format on
CONNECT2D_CODEC_LIBRARY(Png, png, CONNECT2D_PNG_SONAME, "PNG", CONNECT2D_PNG_FUNCTIONS)

struct Source {
  const Png* api;
  std::string_view bytes;
  std::size_t at = 0;
};

void read_bytes(png_structp s, png_bytep out, png_size_t length) {
  auto* source = static_cast<Source*>(png().png_get_io_ptr(s));
  if (source->bytes.size() - source->at < length)
    source->api->png_error(s, "the file ends inside the image data");
  std::memcpy(out, source->bytes.data() + source->at, length);
  source->at += length;
}

// The steps between setjmp() and the last libpng call: only trivially destructible objects live
// here, so that libpng's longjmp() on an error skips no destructor. False on an error, which
// libpng has already reported on standard error.
bool read_image(const Png& api, png_structp s, png_infop info, png_infop end, cv::Mat& out,
                std::vector<png_bytep>& rows) {
  if (setjmp(*api.png_set_longjmp_fn(s, ::longjmp, sizeof(std::jmp_buf))) != 0) return false;
  api.png_read_info(s, info);
  png_uint_32 width = 0;
  png_uint_32 height = 0;
  int bit_depth = 0;
  int colour = 0;
  api.png_get_IHDR(s, info, &width, &height, &bit_depth, &colour, nullptr, nullptr, nullptr);
  int channels = 1;
  if (colour == PNG_COLOR_TYPE_RGB || colour == PNG_COLOR_TYPE_PALETTE) {
    png_bytep trans = nullptr;
    int transparent = 0;
    png_color_16p trans_values = nullptr;
    api.png_get_tRNS(s, info, &trans, &transparent, &trans_values);
    channels = transparent > 0 ? 4 : 3;
  } else if (colour == PNG_COLOR_TYPE_GRAY_ALPHA || colour == PNG_COLOR_TYPE_RGB_ALPHA) {
    channels = 4;
  }
  out.create(static_cast<int>(height), static_cast<int>(width),
             CV_MAKETYPE(bit_depth == 16 ? CV_16U : CV_8U, channels));
  if (bit_depth == 16) api.png_set_swap(s);  // PNG stores big-endian samples
  if (channels < 4) {
    api.png_set_strip_alpha(s);
  } else {
    api.png_set_tRNS_to_alpha(s);
  }
  if (colour == PNG_COLOR_TYPE_PALETTE) api.png_set_palette_to_rgb(s);
  if ((colour & PNG_COLOR_MASK_COLOR) == 0 && bit_depth < 8) api.png_set_expand_gray_1_2_4_to_8(s);
  if ((colour & PNG_COLOR_MASK_COLOR) != 0 && channels > 1) {
    api.png_set_bgr(s);
  } else if (channels > 1) {
    api.png_set_gray_to_rgb(s);
  } else {
    api.png_set_rgb_to_gray(s, 1, 0.299, 0.587);
  }
  api.png_set_interlace_handling(s);
  api.png_read_update_info(s, info);
  for (int y = 0; y < out.rows; ++y) rows[static_cast<std::size_t>(y)] = out.ptr(y);
  api.png_read_image(s, rows.data());
  api.png_read_end(s, end);
  return true;
}

void write_bytes(png_structp s, png_bytep data, png_size_t length) {
  auto* sink = static_cast<std::vector<unsigned char>*>(png().png_get_io_ptr(s));
  sink->insert(sink->end(), data, data + length);
}

void flush(png_structp) {}

// As read_image, for writing.
bool write_image(const Png& api, png_structp s, png_infop info, const cv::Mat& image,
                 std::vector<png_bytep>& rows) {
  if (setjmp(*api.png_set_longjmp_fn(s, ::longjmp, sizeof(std::jmp_buf))) != 0) return false;
  const int colour = image.channels() == 1   ? PNG_COLOR_TYPE_GRAY
                     : image.channels() == 3 ? PNG_COLOR_TYPE_RGB
                                             : PNG_COLOR_TYPE_RGB_ALPHA;
  api.png_set_IHDR(s, info, static_cast<png_uint_32>(image.cols), static_cast<png_uint_32>(image.rows),
                   image.depth() == CV_16U ? 16 : 8, colour, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                   PNG_FILTER_TYPE_DEFAULT);
  // The fastest level, as cv::imencode's default: the pictures are embedded in SVG, not archived.
  api.png_set_compression_level(s, 1);
  api.png_write_info(s, info);
  if (image.channels() > 1) api.png_set_bgr(s);
  if (image.depth() == CV_16U) api.png_set_swap(s);
  for (int y = 0; y < image.rows; ++y)
    rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(image.ptr(y));
  api.png_write_rows(s, rows.data(), static_cast<png_uint_32>(image.rows));
  api.png_write_end(s, info);
  return true;
}

std::uint32_t be32(std::string_view b, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
  return v;
}

}  // namespace

void decode_png(std::string_view bytes, cv::Mat& out) {
  const Png& api = png();
  png_structp s = api.png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (s == nullptr) fail_decode(ImageFormat::png, "out of memory");
  png_infop info = api.png_create_info_struct(s);
  png_infop end = api.png_create_info_struct(s);
  struct Destroy {
    const Png& api;
    png_structp s;
    png_infop info;
    png_infop end;
    ~Destroy() { api.png_destroy_read_struct(&s, &info, &end); }
  } destroy{api, s, info, end};
  if (info == nullptr || end == nullptr) fail_decode(ImageFormat::png, "out of memory");
  Source source{&api, bytes};
  api.png_set_read_fn(s, &source, read_bytes);
  // One pointer per row, allocated before libpng may jump out: the height of the IHDR chunk,
  // which the probe has read and checked.
  std::vector<png_bytep> rows(be32(bytes, 20));
  if (!read_image(api, s, info, end, out, rows)) fail_decode(ImageFormat::png);
}

}  // namespace connect2d::sampling::detail

namespace connect2d::sampling::detail {

std::vector<unsigned char> encode_png(const cv::Mat& image) {
  const int depth = image.depth();
  const int channels = image.channels();
  if ((depth != CV_8U && depth != CV_16U) || (channels != 1 && channels != 3 && channels != 4) ||
      image.empty()) {
    throw ImageError(ImageErrorCode::unsupported_format,
                     "PNG output needs an 8- or 16-bit image with 1, 3 or 4 channels");
  }
  const Png& api = png();
  png_structp s = api.png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (s == nullptr) throw ImageError(ImageErrorCode::unsupported_format, "cannot encode PNG: out of memory");
  png_infop info = api.png_create_info_struct(s);
  struct Destroy {
    const Png& api;
    png_structp s;
    png_infop info;
    ~Destroy() { api.png_destroy_write_struct(&s, &info); }
  } destroy{api, s, info};
  std::vector<unsigned char> out;
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.rows));
  api.png_set_write_fn(s, &out, write_bytes, flush);
  if (info == nullptr || !write_image(api, s, info, image, rows)) {
    throw ImageError(ImageErrorCode::unsupported_format, "cannot encode PNG");
  }
  return out;
}

}  // namespace connect2d::sampling::detail
