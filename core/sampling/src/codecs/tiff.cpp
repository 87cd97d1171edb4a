// TIFF through libtiff, read as OpenCV's TIFF decoder reads it, so that the pixels are those of
// cv::imdecode(IMREAD_UNCHANGED):
// - 1- and 8-bit samples (and anything but gray or RGB at 16 bits: palettes, YCbCr, CMYK) through
//   libtiff's RGBA interface, strip by strip or tile by tile, then as one gray channel (gray
//   pictures), BGR (palettes, 3 samples) or BGRA (4 samples);
// - 16-bit gray, RGB and RGBA samples as they are stored, colour as BGR(A).
// Other variants are refused as unsupported: samples of 2, 4, 10, 12, 14, 32 or 64 bits, signed or
// floating-point samples (which the samplers do not take either), 16-bit planes stored separately,
// and orientations other than top-left.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include <tiffio.h>

#include "codecs.hpp"
#include "library.hpp"

#ifndef CONNECT2D_TIFF_SONAME
#error "CONNECT2D_TIFF_SONAME: the soname of the libtiff built against"
#endif

namespace connect2d::sampling::detail {
namespace {

// clang-format off
#define CONNECT2D_TIFF_FUNCTIONS(X) \
  X(TIFFClientOpen) X(TIFFClose) X(TIFFGetField) X(TIFFIsTiled) X(TIFFRGBAImageOK) \
  X(TIFFReadRGBAStrip) X(TIFFReadRGBATile) X(TIFFReadEncodedStrip) X(TIFFReadEncodedTile) \
  X(TIFFComputeStrip) X(TIFFComputeTile)
// clang-format on
CONNECT2D_CODEC_LIBRARY(Tiff, tiff, CONNECT2D_TIFF_SONAME, "TIFF", CONNECT2D_TIFF_FUNCTIONS)

// The file in memory, for TIFFClientOpen.
struct Memory {
  std::string_view bytes;
  std::uint64_t at = 0;
};

tmsize_t read_bytes(thandle_t handle, void* out, tmsize_t length) {
  auto* m = static_cast<Memory*>(handle);
  if (length <= 0 || m->at >= m->bytes.size()) return 0;
  const std::size_t n = std::min<std::uint64_t>(static_cast<std::uint64_t>(length), m->bytes.size() - m->at);
  std::memcpy(out, m->bytes.data() + m->at, n);
  m->at += n;
  return static_cast<tmsize_t>(n);
}

tmsize_t write_bytes(thandle_t, void*, tmsize_t) {
  return 0;
}

toff_t seek(thandle_t handle, toff_t offset, int whence) {
  auto* m = static_cast<Memory*>(handle);
  std::uint64_t base = 0;
  if (whence == SEEK_CUR) base = m->at;
  if (whence == SEEK_END) base = m->bytes.size();
  if (offset > std::numeric_limits<std::uint64_t>::max() - base) return static_cast<toff_t>(-1);
  m->at = base + offset;
  return m->at;
}

int close_memory(thandle_t) {
  return 0;
}

toff_t size_of(thandle_t handle) {
  return static_cast<Memory*>(handle)->bytes.size();
}

int map(thandle_t handle, void** base, toff_t* size) {
  auto* m = static_cast<Memory*>(handle);
  *base = const_cast<char*>(m->bytes.data());
  *size = m->bytes.size();
  return 1;
}

void unmap(thandle_t, void*, toff_t) {}

// OpenCV's fixed-point gray (utils.cpp): 0.299 R + 0.587 G + 0.114 B in 14 bits.
constexpr int kScale = 14;
constexpr int kRed = static_cast<int>(0.299 * (1 << kScale) + 0.5);
constexpr int kGreen = static_cast<int>(0.587 * (1 << kScale) + 0.5);
constexpr int kBlue = (1 << kScale) - kRed - kGreen;

// One row of libtiff's RGBA raster (R, G, B, A bytes) into `channels` of `out`.
void from_rgba(const std::uint8_t* rgba, std::uint8_t* out, int width, int channels) {
  const std::uint8_t* const end = rgba + 4 * static_cast<std::size_t>(width);
  if (channels == 1) {
    for (; rgba != end; rgba += 4) {
      *out++ = static_cast<std::uint8_t>(
          (rgba[2] * kBlue + rgba[1] * kGreen + rgba[0] * kRed + (1 << (kScale - 1))) >> kScale);
    }
  } else if (channels == 3) {
    for (; rgba != end; rgba += 4, out += 3) {
      out[0] = rgba[2];
      out[1] = rgba[1];
      out[2] = rgba[0];
    }
  } else {
    for (; rgba != end; rgba += 4, out += 4) {
      out[0] = rgba[2];
      out[1] = rgba[1];
      out[2] = rgba[0];
      out[3] = rgba[3];
    }
  }
}

struct Layout {
  bool tiled = false;
  std::uint32_t tile_width = 0;
  std::uint32_t tile_height = 0;  // rows per strip for strips
};

// 1- and 8-bit samples and the variants OpenCV reads like them: libtiff's RGBA interface, which
// returns each strip or tile bottom-up.
bool read_rgba(const Tiff& api, TIFF* t, const Layout& l, cv::Mat& out) {
  char message[1024] = {};
  if (api.TIFFRGBAImageOK(t, message) == 0) fail_decode(ImageFormat::tiff, message);
  std::vector<std::uint32_t> raster(static_cast<std::size_t>(l.tile_width) * l.tile_height);
  for (int y = 0; y < out.rows; y += static_cast<int>(l.tile_height)) {
    const int rows = std::min(static_cast<int>(l.tile_height), out.rows - y);
    for (int x = 0; x < out.cols; x += static_cast<int>(l.tile_width)) {
      const int cols = std::min(static_cast<int>(l.tile_width), out.cols - x);
      const std::uint8_t* start = reinterpret_cast<const std::uint8_t*>(raster.data());
      if (l.tiled) {
        if (api.TIFFReadRGBATile(t, static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y),
                                 raster.data()) == 0)
          return false;
        // A tile at the bottom edge fills the raster from its bottom.
        start += std::size_t{l.tile_height - static_cast<std::uint32_t>(rows)} * l.tile_width * 4;
      } else if (api.TIFFReadRGBAStrip(t, static_cast<std::uint32_t>(y), raster.data()) == 0) {
        return false;
      }
      for (int i = 0; i < rows; ++i) {
        from_rgba(start + std::size_t{static_cast<std::uint32_t>(i)} * l.tile_width * 4,
                  out.ptr(y + rows - 1 - i) + static_cast<std::size_t>(x) * out.elemSize(), cols,
                  out.channels());
      }
    }
  }
  return true;
}

// 16-bit gray, RGB or RGBA samples, stored interleaved: as they are, colour as BGR(A).
bool read_16bit(const Tiff& api, TIFF* t, const Layout& l, int samples, cv::Mat& out) {
  const std::size_t row_bytes = std::size_t{l.tile_width} * static_cast<std::size_t>(samples) * 2;
  std::vector<std::uint16_t> buffer(row_bytes / 2 * l.tile_height);
  const tmsize_t buffer_bytes = static_cast<tmsize_t>(buffer.size() * 2);
  for (int y = 0; y < out.rows; y += static_cast<int>(l.tile_height)) {
    const int rows = std::min(static_cast<int>(l.tile_height), out.rows - y);
    for (int x = 0; x < out.cols; x += static_cast<int>(l.tile_width)) {
      const int cols = std::min(static_cast<int>(l.tile_width), out.cols - x);
      const auto ux = static_cast<std::uint32_t>(x);
      const auto uy = static_cast<std::uint32_t>(y);
      const tmsize_t read =
          l.tiled
              ? api.TIFFReadEncodedTile(t, api.TIFFComputeTile(t, ux, uy, 0, 0), buffer.data(), buffer_bytes)
              : api.TIFFReadEncodedStrip(t, api.TIFFComputeStrip(t, uy, 0), buffer.data(), buffer_bytes);
      if (read < 0) return false;
      for (int i = 0; i < rows; ++i) {
        const std::uint16_t* in = buffer.data() + row_bytes / 2 * static_cast<std::size_t>(i);
        auto* row =
            out.ptr<std::uint16_t>(y + i) + static_cast<std::size_t>(x) * static_cast<std::size_t>(samples);
        for (int k = 0; k < cols; ++k, in += samples, row += samples) {
          if (samples == 1) {
            row[0] = in[0];
            continue;
          }
          row[0] = in[2];
          row[1] = in[1];
          row[2] = in[0];
          if (samples == 4) row[3] = in[3];
        }
      }
    }
  }
  return true;
}

[[noreturn]] void refuse(const std::string& what) {
  throw ImageError(ImageErrorCode::unsupported_format, "TIFF " + what + " is not supported");
}

}  // namespace

void decode_tiff(std::string_view bytes, cv::Mat& out) {
  const Tiff& api = tiff();
  Memory memory{bytes};
  TIFF* t = api.TIFFClientOpen("picture", "r", &memory, read_bytes, write_bytes, seek, close_memory, size_of,
                               map, unmap);
  if (t == nullptr) fail_decode(ImageFormat::tiff);
  struct Close {
    const Tiff& api;
    TIFF* t;
    ~Close() { api.TIFFClose(t); }
  } close{api, t};

  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint16_t photometric = 0;
  if (api.TIFFGetField(t, TIFFTAG_IMAGEWIDTH, &width) == 0 ||
      api.TIFFGetField(t, TIFFTAG_IMAGELENGTH, &height) == 0 ||
      api.TIFFGetField(t, TIFFTAG_PHOTOMETRIC, &photometric) == 0) {
    fail_decode(ImageFormat::tiff, "no width, length or photometric interpretation");
  }
  const bool gray = photometric == PHOTOMETRIC_MINISWHITE || photometric == PHOTOMETRIC_MINISBLACK;
  std::uint16_t bits = 1;  // bi-level pictures may leave the tag out
  api.TIFFGetField(t, TIFFTAG_BITSPERSAMPLE, &bits);
  std::uint16_t samples = gray ? 1 : 3;
  api.TIFFGetField(t, TIFFTAG_SAMPLESPERPIXEL, &samples);
  std::uint16_t format = SAMPLEFORMAT_UINT;
  api.TIFFGetField(t, TIFFTAG_SAMPLEFORMAT, &format);
  std::uint16_t orientation = ORIENTATION_TOPLEFT;
  api.TIFFGetField(t, TIFFTAG_ORIENTATION, &orientation);
  std::uint16_t planar = PLANARCONFIG_CONTIG;
  api.TIFFGetField(t, TIFFTAG_PLANARCONFIG, &planar);

  if (photometric == PHOTOMETRIC_LOGLUV) refuse("LogLuv (high dynamic range)");
  if (format != SAMPLEFORMAT_UINT) refuse("with signed or floating-point samples");
  if (orientation != ORIENTATION_TOPLEFT) refuse("orientation " + std::to_string(orientation));
  if (samples == 0 || samples > 4) refuse("with " + std::to_string(samples) + " samples per pixel");
  // As OpenCV: deep samples of anything but gray or RGB(A) are read through the RGBA interface.
  if (bits > 8 && (photometric > PHOTOMETRIC_RGB || (samples != 1 && samples != 3 && samples != 4))) bits = 8;
  if (bits != 1 && bits != 8 && bits != 16) refuse("with " + std::to_string(bits) + " bits per sample");

  Layout layout;
  layout.tiled = api.TIFFIsTiled(t) != 0;
  layout.tile_width = width;
  if (layout.tiled) {
    if (api.TIFFGetField(t, TIFFTAG_TILEWIDTH, &layout.tile_width) == 0 ||
        api.TIFFGetField(t, TIFFTAG_TILELENGTH, &layout.tile_height) == 0) {
      fail_decode(ImageFormat::tiff, "a tiled picture without a tile size");
    }
  } else {
    api.TIFFGetField(t, TIFFTAG_ROWSPERSTRIP, &layout.tile_height);
  }
  if (layout.tile_width == 0) layout.tile_width = width;
  if (layout.tile_height == 0 || layout.tile_height > height) layout.tile_height = height;
  // As OpenCV: one tile or strip buffer stays below 1 GiB.
  if (layout.tile_width > (1u << 24) ||
      std::uint64_t{layout.tile_width} * layout.tile_height * 4 * (bits == 16 ? 2 : 1) >=
          (std::uint64_t{1} << 30)) {
    fail_decode(ImageFormat::tiff, "a tile or strip of 1 GiB or more");
  }

  bool read = false;
  if (bits == 16) {
    if (gray && samples != 1) refuse("16-bit gray with extra samples");
    if (planar != PLANARCONFIG_CONTIG && samples > 1) refuse("16-bit with separate planes");
    out.create(static_cast<int>(height), static_cast<int>(width), CV_MAKETYPE(CV_16U, samples));
    read = read_16bit(api, t, layout, samples, out);
  } else {
    const int channels = photometric == PHOTOMETRIC_PALETTE ? 3 : gray ? 1 : samples;
    if (channels == 2) refuse("with two colour samples");
    out.create(static_cast<int>(height), static_cast<int>(width), CV_MAKETYPE(CV_8U, channels));
    read = read_rgba(api, t, layout, out);
  }
  if (!read) fail_decode(ImageFormat::tiff);
}

}  // namespace connect2d::sampling::detail
