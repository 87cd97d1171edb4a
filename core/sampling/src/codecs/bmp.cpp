// BMP, decoded here with the rules of OpenCV's BMP decoder, so that the pixels and channels are
// those of cv::imdecode(IMREAD_UNCHANGED):
// - 1-, 4- and 8-bit palettes (RLE4 and RLE8 included) as BGR, or as one gray channel when every
//   palette entry is gray; pixels an RLE file skips (delta, end of line, end of bitmap) take the
//   first palette colour;
// - 16-bit as 5-5-5 or 5-6-5 (the only bit fields taken at 16 bits), 24-bit as BGR;
// - 32-bit as BGR, or BGRA through its bit masks with BI_BITFIELDS;
// - OS/2 (12-byte header) pictures as one gray channel, as OpenCV reads them.
#include <cstdint>
#include <cstring>
#include <vector>

#include "codecs.hpp"

namespace connect2d::sampling::detail {
namespace {

// OpenCV's fixed-point gray (utils.cpp): 0.299 R + 0.587 G + 0.114 B in 14 bits.
constexpr int kScale = 14;
constexpr int kRed = static_cast<int>(0.299 * (1 << kScale) + 0.5);
constexpr int kGreen = static_cast<int>(0.587 * (1 << kScale) + 0.5);
constexpr int kBlue = (1 << kScale) - kRed - kGreen;

std::uint8_t gray_of(int b, int g, int r) {
  return static_cast<std::uint8_t>((b * kBlue + g * kGreen + r * kRed + (1 << (kScale - 1))) >> kScale);
}

struct Colour {
  std::uint8_t b = 0, g = 0, r = 0;
};

enum Compression : std::uint32_t { rgb = 0, rle8 = 1, rle4 = 2, bitfields = 3 };

[[noreturn]] void fail(const std::string& why = {}) {
  fail_decode(ImageFormat::bmp, why);
}

// Reads the file front to back; running out of bytes fails the decode.
class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  void seek(std::size_t at) {
    if (at > bytes_.size()) fail("the file ends before its pixels");
    at_ = at;
  }
  const std::uint8_t* take(std::size_t n) {
    if (bytes_.size() - at_ < n) fail("the file ends inside its pixels");
    const auto* p = reinterpret_cast<const std::uint8_t*>(bytes_.data() + at_);
    at_ += n;
    return p;
  }
  std::uint8_t byte() { return *take(1); }
  std::uint8_t u8(std::size_t at) const { return static_cast<std::uint8_t>(get(at, 1)); }
  std::uint32_t le16(std::size_t at) const { return get(at, 2); }
  std::uint32_t le32(std::size_t at) const { return get(at, 4); }

 private:
  std::uint32_t get(std::size_t at, std::size_t n) const {
    if (at > bytes_.size() || bytes_.size() - at < n) fail("the file ends inside its header");
    std::uint32_t v = 0;
    for (std::size_t i = n; i-- > 0;) v = (v << 8) | static_cast<std::uint8_t>(bytes_[at + i]);
    return v;
  }

  std::string_view bytes_;
  std::size_t at_ = 0;
};

struct Header {
  int width = 0;
  int height = 0;  // rows, positive
  bool bottom_up = true;
  int bpp = 0;  // 15 for 5-5-5 at 16 bits
  std::uint32_t compression = rgb;
  std::uint32_t offset = 0;
  Colour palette[256];
  std::uint8_t gray_palette[256] = {};
  std::uint32_t mask[4] = {};  // R, G, B, A
  int shift[4] = {-1, -1, -1, -1};
  int channels = 3;
};

Header read_header(const Reader& in) {
  Header h;
  h.offset = in.le32(10);
  const std::uint32_t size = in.le32(14);
  bool colour = false;
  if (size >= 36) {
    const auto width = static_cast<std::int32_t>(in.le32(18));
    const auto height = static_cast<std::int32_t>(in.le32(22));
    h.bpp = static_cast<int>(in.le16(28));
    h.compression = in.le32(30);
    const std::uint32_t used = in.le32(46);
    if (h.bpp == 32 && h.compression == bitfields && size >= 56) {
      for (int c = 0; c < 4; ++c) {
        std::uint32_t m = h.mask[c] = in.le32(54 + 4 * static_cast<std::size_t>(c));
        if (m == 0) continue;
        h.shift[c] = 0;
        while ((m & 1) == 0) {
          m >>= 1;
          ++h.shift[c];
        }
      }
    }
    const bool valid =
        width > 0 && height != 0 &&
        ((h.compression == rgb && (h.bpp == 1 || h.bpp == 4 || h.bpp == 8 || h.bpp == 24 || h.bpp == 32)) ||
         ((h.bpp == 16 || h.bpp == 32) && (h.compression == rgb || h.compression == bitfields)) ||
         (h.bpp == 4 && h.compression == rle4) || (h.bpp == 8 && h.compression == rle8));
    if (!valid) fail("unsupported combination of bit depth and compression");
    h.width = width;
    h.bottom_up = height > 0;
    h.height = height > 0 ? height : -height;
    colour = true;
    const std::size_t after = 14 + std::size_t{size};
    if (h.bpp <= 8) {
      if (used > 256) fail("a palette of more than 256 colours");
      const std::uint32_t entries = used == 0 ? 1u << h.bpp : used;
      for (std::uint32_t i = 0; i < entries; ++i) {
        const std::uint32_t bgrx = in.le32(after + 4 * std::size_t{i});
        h.palette[i] = {static_cast<std::uint8_t>(bgrx), static_cast<std::uint8_t>(bgrx >> 8),
                        static_cast<std::uint8_t>(bgrx >> 16)};
      }
      colour = false;
      for (int i = 0; i < 1 << h.bpp; ++i)
        colour = colour || h.palette[i].b != h.palette[i].g || h.palette[i].b != h.palette[i].r;
    } else if (h.bpp == 16 && h.compression == bitfields) {
      const std::uint32_t red = in.le32(after);
      const std::uint32_t green = in.le32(after + 4);
      const std::uint32_t blue = in.le32(after + 8);
      if (blue == 0x1f && green == 0x3e0 && red == 0x7c00) {
        h.bpp = 15;
      } else if (!(blue == 0x1f && green == 0x7e0 && red == 0xf800)) {
        fail("16-bit bit fields other than 5-5-5 and 5-6-5");
      }
    } else if (h.bpp == 16) {
      h.bpp = 15;
    }
  } else if (size == 12) {
    h.width = static_cast<int>(in.le16(18));
    h.height = static_cast<int>(in.le16(20));
    h.bpp = static_cast<int>(in.le16(24));
    if (h.width == 0 || h.height == 0 ||
        !(h.bpp == 1 || h.bpp == 4 || h.bpp == 8 || h.bpp == 24 || h.bpp == 32)) {
      fail("unsupported OS/2 bitmap");
    }
    if (h.bpp <= 8) {
      for (std::uint32_t i = 0; i < 1u << h.bpp; ++i) {
        const std::size_t at = 26 + 3 * std::size_t{i};
        h.palette[i] = {in.u8(at), in.u8(at + 1), in.u8(at + 2)};
      }
    }
  } else {
    fail("unsupported header size");
  }
  h.channels = !colour ? 1 : h.bpp == 32 && h.compression != rgb ? 4 : 3;
  for (int i = 0; i < 256; ++i) h.gray_palette[i] = gray_of(h.palette[i].b, h.palette[i].g, h.palette[i].r);
  // OpenCV's BMP reader stops at 1 GiB of pixels.
  if (std::uint64_t(h.width) * std::uint64_t(h.height) * (h.channels == 1 ? 1u : 3u) >=
      (std::uint64_t{1} << 30)) {
    fail("1 GiB of pixels or more");
  }
  return h;
}

// Writes pixels in file order: rows from the first in the file (the bottom one for bottom-up files).
class Writer {
 public:
  Writer(const Header& h, cv::Mat& out) : h_(h), out_(out) {}
  bool done() const { return row_ >= h_.height; }
  int left_in_row() const { return h_.width - x_; }
  int x() const { return x_; }
  void put(const Colour& c, std::uint8_t gray) {
    std::uint8_t* p = pixel();
    if (h_.channels == 1) {
      *p = gray;
    } else {
      p[0] = c.b;
      p[1] = c.g;
      p[2] = c.r;
    }
    ++x_;
  }
  void put_index(unsigned index) { put(h_.palette[index], h_.gray_palette[index]); }
  void next_row() {
    x_ = 0;
    ++row_;
  }
  // OpenCV's FillUniColor: `count` pixels of the first palette colour, running on into the next
  // rows; reaching the end of a row moves to the next one even when nothing is left to fill.
  void fill(long long count) {
    do {
      const long long n = std::min<long long>(count, left_in_row());
      for (long long i = 0; i < n; ++i) put_index(0);
      count -= n;
      if (left_in_row() == 0) {
        next_row();
        if (done()) break;
      }
    } while (count > 0);
  }
  std::uint8_t* row_start() { return out_.ptr(h_.bottom_up ? h_.height - 1 - row_ : row_); }

 private:
  std::uint8_t* pixel() {
    return row_start() + static_cast<std::size_t>(x_) * static_cast<std::size_t>(h_.channels);
  }

  const Header& h_;
  cv::Mat& out_;
  int row_ = 0;
  int x_ = 0;
};

void read_rle8(const Header& h, Reader& in, Writer& w) {
  bool row_ended = false;  // the last run ended a row, which moved to the next one
  while (!w.done()) {
    const unsigned count = in.byte();
    const unsigned code = in.byte();
    if (count != 0) {
      if (static_cast<int>(count) > w.left_in_row()) fail("an RLE8 run crosses the end of a row");
      const bool ends_row = static_cast<int>(count) == w.left_in_row();
      for (unsigned i = 0; i < count; ++i) w.put_index(code);
      if (ends_row) w.next_row();
      row_ended = ends_row;
    } else if (code > 2) {
      if (static_cast<int>(code) > w.left_in_row()) fail("an RLE8 run crosses the end of a row");
      const std::uint8_t* indices = in.take((code + 1) & ~1u);
      for (unsigned i = 0; i < code; ++i) w.put_index(indices[i]);
      row_ended = false;
    } else {
      // End of row (0): the rest of the row, unless the last run has just moved to a new one; end
      // of bitmap (1): everything left; delta (2): dx pixels and dy rows.
      if (code != 0 || !row_ended || w.x() > 0) {
        long long skip = w.left_in_row();
        if (code == 1) skip += static_cast<long long>(h.height) * h.width;
        if (code == 2) {
          skip = in.byte();
          skip += static_cast<long long>(in.byte()) * h.width;
        }
        w.fill(skip);
      }
      row_ended = false;
    }
  }
}

void read_rle4(Reader& in, Writer& w) {
  while (!w.done()) {
    const unsigned count = in.byte();
    const unsigned code = in.byte();
    if (count != 0) {
      if (static_cast<int>(count) > w.left_in_row()) fail("an RLE4 run crosses the end of a row");
      for (unsigned i = 0; i < count; ++i) w.put_index(i % 2 == 0 ? code >> 4 : code & 15);
    } else if (code > 2) {
      if (static_cast<int>(code) > w.left_in_row()) fail("an RLE4 run crosses the end of a row");
      const std::uint8_t* indices = in.take((((code + 1) >> 1) + 1) & ~1u);
      for (unsigned i = 0; i < code; ++i) w.put_index(i % 2 == 0 ? indices[i / 2] >> 4 : indices[i / 2] & 15);
    } else {
      // End of row, end of bitmap and delta alike fill to the end of the row (a delta its dx
      // pixels; OpenCV ignores its dy), then go on.
      long long skip = w.left_in_row();
      if (code == 2) {
        skip = in.byte();
        in.byte();
      }
      w.fill(skip);
    }
  }
}

void read_rows(const Header& h, Reader& in, Writer& w) {
  const std::size_t pitch =
      ((static_cast<std::size_t>(h.width) * static_cast<std::size_t>(h.bpp == 15 ? 16 : h.bpp) + 7) / 8 + 3) &
      ~std::size_t{3};
  const bool colour = h.channels > 1;
  while (!w.done()) {
    const std::uint8_t* src = in.take(pitch);
    std::uint8_t* out = w.row_start();
    for (int x = 0; x < h.width; ++x) {
      int b = 0, g = 0, r = 0, a = 255;
      switch (h.bpp) {
        case 1:
        case 4:
        case 8: {
          const int per_byte = 8 / h.bpp;
          const unsigned index =
              (src[x / per_byte] >> (8 - h.bpp * (x % per_byte + 1))) & ((1u << h.bpp) - 1);
          const Colour& c = h.palette[index];
          b = c.b, g = c.g, r = c.r;
          if (!colour && h.bpp != 1) {
            *out++ = h.gray_palette[index];
            continue;
          }
          break;
        }
        case 15:
        case 16: {
          const unsigned v = src[2 * x] | (src[2 * x + 1] << 8);
          b = (v << 3) & 0xf8;
          g = h.bpp == 15 ? (v >> 2) & 0xf8 : (v >> 3) & 0xfc;
          r = h.bpp == 15 ? (v >> 7) & 0xf8 : (v >> 8) & 0xf8;
          break;
        }
        case 24:
          b = src[3 * x], g = src[3 * x + 1], r = src[3 * x + 2];
          break;
        default: {  // 32
          const std::uint8_t* p = src + 4 * x;
          b = p[0], g = p[1], r = p[2], a = p[3];
          if (h.channels == 4 && h.shift[0] >= 0 && h.shift[1] >= 0 && h.shift[2] >= 0) {
            const std::uint32_t v = p[0] | (p[1] << 8) | (p[2] << 16) | (std::uint32_t{p[3]} << 24);
            b = static_cast<std::uint8_t>((h.mask[2] & v) >> h.shift[2]);
            g = static_cast<std::uint8_t>((h.mask[1] & v) >> h.shift[1]);
            r = static_cast<std::uint8_t>((h.mask[0] & v) >> h.shift[0]);
            a = h.shift[3] >= 0 ? static_cast<std::uint8_t>((h.mask[3] & v) >> h.shift[3]) : 255;
          }
          break;
        }
      }
      if (!colour) {
        *out++ = gray_of(b, g, r);
        continue;
      }
      *out++ = static_cast<std::uint8_t>(b);
      *out++ = static_cast<std::uint8_t>(g);
      *out++ = static_cast<std::uint8_t>(r);
      if (h.channels == 4) *out++ = static_cast<std::uint8_t>(a);
    }
    w.next_row();
  }
}

}  // namespace

void decode_bmp(std::string_view bytes, cv::Mat& out) {
  Reader in(bytes);
  const Header h = read_header(in);
  out.create(h.height, h.width, CV_MAKETYPE(CV_8U, h.channels));
  in.seek(h.offset);
  Writer w(h, out);
  if (h.compression == rle8) {
    read_rle8(h, in, w);
  } else if (h.compression == rle4) {
    read_rle4(in, w);
  } else {
    read_rows(h, in, w);
  }
}

}  // namespace connect2d::sampling::detail
