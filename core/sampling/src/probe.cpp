// Header parsing for probe(): declared sizes and structural checks, every read bounds-checked.
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "connect2d/sampling/sampling.hpp"

namespace connect2d::sampling {
namespace {

using Bytes = std::string_view;

[[noreturn]] void fail(ImageErrorCode code, const std::string& message) {
  throw ImageError(code, message);
}

std::uint8_t u8(Bytes b, std::size_t at) {
  return static_cast<std::uint8_t>(b[at]);
}

std::uint32_t be16(Bytes b, std::size_t at) {
  return (std::uint32_t{u8(b, at)} << 8) | u8(b, at + 1);
}

std::uint32_t be32(Bytes b, std::size_t at) {
  return (be16(b, at) << 16) | be16(b, at + 2);
}

std::uint32_t le16(Bytes b, std::size_t at) {
  return std::uint32_t{u8(b, at)} | (std::uint32_t{u8(b, at + 1)} << 8);
}

std::uint32_t le24(Bytes b, std::size_t at) {
  return le16(b, at) | (std::uint32_t{u8(b, at + 2)} << 16);
}

std::uint32_t le32(Bytes b, std::size_t at) {
  return le16(b, at) | (le16(b, at + 2) << 16);
}

bool starts_with(Bytes b, std::string_view prefix) {
  return b.size() >= prefix.size() && b.compare(0, prefix.size(), prefix) == 0;
}

// Whether the (short) input is a proper prefix of `signature`: a file cut inside its signature.
bool cut_signature(Bytes b, std::string_view signature) {
  return !b.empty() && b.size() < signature.size() && signature.compare(0, b.size(), b) == 0;
}

// Shared checks on a declared size.
void check_size(const char* format, std::uint64_t width, std::uint64_t height) {
  if (width == 0 || height == 0) {
    fail(ImageErrorCode::empty, std::string(format) + " image has a zero size (" + std::to_string(width) +
                                    "x" + std::to_string(height) + ")");
  }
  const std::uint64_t limit = static_cast<std::uint64_t>(std::numeric_limits<int>::max());
  if (width > limit || height > limit) {
    fail(ImageErrorCode::not_an_image, std::string("invalid ") + format + " header: size " +
                                           std::to_string(width) + "x" + std::to_string(height));
  }
}

constexpr std::string_view kPngSignature("\x89PNG\r\n\x1a\n", 8);

ImageInfo probe_png(Bytes b) {
  ImageInfo info;
  info.format = ImageFormat::png;
  if (b.size() < 8 + 8 + 13 + 4)
    fail(ImageErrorCode::truncated, "truncated PNG: the file ends inside its header");
  if (be32(b, 8) != 13 || b.compare(12, 4, "IHDR") != 0) {
    fail(ImageErrorCode::not_an_image, "invalid PNG: the first chunk is not a 13-byte IHDR");
  }
  const std::uint32_t width = be32(b, 16);
  const std::uint32_t height = be32(b, 20);
  const unsigned depth = u8(b, 24);
  const unsigned colour = u8(b, 25);
  check_size("PNG", width, height);
  bool valid_depth = false;
  switch (colour) {
    case 0:  // gray
      info.channels = 1;
      valid_depth = depth == 1 || depth == 2 || depth == 4 || depth == 8 || depth == 16;
      break;
    case 2:  // RGB
      info.channels = 3;
      valid_depth = depth == 8 || depth == 16;
      break;
    case 3:  // palette
      info.channels = 3;
      valid_depth = depth == 1 || depth == 2 || depth == 4 || depth == 8;
      break;
    case 4:  // gray + alpha
      info.channels = 2;
      valid_depth = depth == 8 || depth == 16;
      break;
    case 6:  // RGBA
      info.channels = 4;
      valid_depth = depth == 8 || depth == 16;
      break;
    default:
      break;
  }
  if (!valid_depth) {
    fail(ImageErrorCode::not_an_image,
         "invalid PNG: colour type " + std::to_string(colour) + " with bit depth " + std::to_string(depth));
  }
  info.width = static_cast<int>(width);
  info.height = static_cast<int>(height);
  info.bit_depth = static_cast<int>(depth);

  // Walk the chunks to IEND: a file cut anywhere before it is truncated.
  std::size_t pos = 8;
  bool image_data = false;
  for (;;) {
    if (b.size() - pos < 12) fail(ImageErrorCode::truncated, "truncated PNG: the file ends before IEND");
    const std::uint32_t length = be32(b, pos);
    if (length > 0x7fffffffu)
      fail(ImageErrorCode::not_an_image, "invalid PNG: a chunk length exceeds 2^31 - 1");
    if (b.size() - pos - 12 < length)
      fail(ImageErrorCode::truncated, "truncated PNG: the file ends inside a chunk");
    const std::string_view type = b.substr(pos + 4, 4);
    if (type == "IDAT") image_data = true;
    pos += 12 + std::size_t{length};
    if (type == "IEND") break;
  }
  if (!image_data) fail(ImageErrorCode::not_an_image, "invalid PNG: no image data (IDAT) before IEND");
  return info;
}

bool is_sof(unsigned marker) {
  return marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 && marker != 0xcc;
}

ImageInfo probe_jpeg(Bytes b) {
  ImageInfo info;
  info.format = ImageFormat::jpeg;
  bool have_frame = false;
  bool in_scan = false;
  std::size_t pos = 2;
  const std::size_t n = b.size();
  for (;;) {
    if (in_scan) {
      // Entropy-coded data: runs to the next marker that is neither a stuffed 0xFF00 nor a restart.
      for (;;) {
        const void* ff = pos < n ? std::memchr(b.data() + pos, 0xff, n - pos) : nullptr;
        if (ff == nullptr)
          fail(ImageErrorCode::truncated, "truncated JPEG: the file ends inside the image data");
        pos = static_cast<std::size_t>(static_cast<const char*>(ff) - b.data());
        if (pos + 1 >= n)
          fail(ImageErrorCode::truncated, "truncated JPEG: the file ends inside the image data");
        const unsigned next = u8(b, pos + 1);
        if (next == 0x00 || (next >= 0xd0 && next <= 0xd7) || next == 0xff) {
          pos += next == 0xff ? 1 : 2;
          continue;
        }
        break;
      }
      in_scan = false;
    }
    if (pos >= n || u8(b, pos) != 0xff) {
      if (pos >= n)
        fail(ImageErrorCode::truncated, "truncated JPEG: the file ends before the end-of-image marker");
      fail(ImageErrorCode::not_an_image, "invalid JPEG: expected a marker at byte " + std::to_string(pos));
    }
    while (pos < n && u8(b, pos) == 0xff) ++pos;  // fill bytes
    if (pos >= n)
      fail(ImageErrorCode::truncated, "truncated JPEG: the file ends before the end-of-image marker");
    const unsigned marker = u8(b, pos++);
    if (marker == 0xd9) break;                                           // EOI
    if (marker == 0x01 || (marker >= 0xd0 && marker <= 0xd8)) continue;  // no length
    if (n - pos < 2) fail(ImageErrorCode::truncated, "truncated JPEG: the file ends inside a segment header");
    const std::size_t length = be16(b, pos);
    if (length < 2) fail(ImageErrorCode::not_an_image, "invalid JPEG: a segment length below 2");
    if (n - pos < length) fail(ImageErrorCode::truncated, "truncated JPEG: the file ends inside a segment");
    if (is_sof(marker) && !have_frame) {
      if (length < 8) fail(ImageErrorCode::not_an_image, "invalid JPEG: a frame header shorter than 8 bytes");
      const unsigned precision = u8(b, pos + 2);
      const std::uint32_t height = be16(b, pos + 3);
      const std::uint32_t width = be16(b, pos + 5);
      const unsigned components = u8(b, pos + 7);
      if (width == 0) fail(ImageErrorCode::empty, "JPEG image has a zero width");
      if (height == 0) {
        fail(ImageErrorCode::unsupported_format,
             "JPEG image whose height is given later (DNL) is not supported");
      }
      if (components == 0) fail(ImageErrorCode::not_an_image, "invalid JPEG: a frame with no components");
      if (marker == 0xc3 || marker == 0xc7 || marker == 0xcb || marker == 0xcf) {
        fail(ImageErrorCode::unsupported_format, "lossless JPEG is not supported");
      }
      if (precision != 8) {
        fail(ImageErrorCode::unsupported_format,
             std::to_string(precision) + "-bit JPEG is not supported (8-bit only)");
      }
      info.width = static_cast<int>(width);
      info.height = static_cast<int>(height);
      info.channels = static_cast<int>(components);
      info.bit_depth = 8;
      have_frame = true;
    }
    if (marker == 0xda) {
      if (!have_frame) fail(ImageErrorCode::not_an_image, "invalid JPEG: image data before the frame header");
      in_scan = true;
      ++info.scans;
    }
    pos += length;
  }
  if (!have_frame)
    fail(ImageErrorCode::not_an_image, "invalid JPEG: no frame header before the end of the image");
  return info;
}

ImageInfo probe_bmp(Bytes b) {
  ImageInfo info;
  info.format = ImageFormat::bmp;
  if (b.size() < 14 + 16) fail(ImageErrorCode::truncated, "truncated BMP: the file ends inside its header");
  const std::uint32_t data_offset = le32(b, 10);
  const std::uint32_t header = le32(b, 14);
  std::int64_t width = 0;
  std::int64_t height = 0;
  std::uint32_t bpp = 0;
  std::uint32_t compression = 0;
  if (header == 12) {  // OS/2 BITMAPCOREHEADER
    width = le16(b, 18);
    height = le16(b, 20);
    bpp = le16(b, 24);
  } else if (header >= 40 && header <= 124) {
    if (b.size() < 14 + 40) fail(ImageErrorCode::truncated, "truncated BMP: the file ends inside its header");
    width = static_cast<std::int32_t>(le32(b, 18));
    height = static_cast<std::int32_t>(le32(b, 22));
    bpp = le16(b, 28);
    compression = le32(b, 30);
  } else {
    fail(ImageErrorCode::unsupported_format,
         "BMP with a " + std::to_string(header) + "-byte header is not supported");
  }
  if (width < 0) fail(ImageErrorCode::not_an_image, "invalid BMP: negative width");
  if (height < 0) height = -height;  // top-down rows
  check_size("BMP", static_cast<std::uint64_t>(width), static_cast<std::uint64_t>(height));
  if (bpp != 1 && bpp != 4 && bpp != 8 && bpp != 16 && bpp != 24 && bpp != 32) {
    fail(ImageErrorCode::unsupported_format,
         "BMP with " + std::to_string(bpp) + " bits per pixel is not supported");
  }
  if (compression > 3) {
    fail(ImageErrorCode::unsupported_format,
         "BMP compression " + std::to_string(compression) + " is not supported");
  }
  info.width = static_cast<int>(width);
  info.height = static_cast<int>(height);
  info.channels = bpp == 32 ? 4 : 3;
  info.bit_depth = 8;
  if (data_offset >= b.size())
    fail(ImageErrorCode::truncated, "truncated BMP: the file ends before its pixels");
  if (compression == 0 || compression == 3) {  // uncompressed rows: the size is known
    const std::uint64_t stride = (static_cast<std::uint64_t>(width) * bpp + 31) / 32 * 4;
    const std::uint64_t need = std::uint64_t{data_offset} + stride * static_cast<std::uint64_t>(height);
    if (need > b.size()) fail(ImageErrorCode::truncated, "truncated BMP: the file ends inside its pixels");
  }
  return info;
}

ImageInfo probe_tiff(Bytes b) {
  ImageInfo info;
  info.format = ImageFormat::tiff;
  const bool little = b[0] == 'I';
  auto r16 = [&](std::size_t at) { return little ? le16(b, at) : be16(b, at); };
  auto r32 = [&](std::size_t at) { return little ? le32(b, at) : be32(b, at); };
  if (b.size() < 8) fail(ImageErrorCode::truncated, "truncated TIFF: the file ends inside its header");
  const std::uint32_t magic = r16(2);
  if (magic == 43) fail(ImageErrorCode::unsupported_format, "BigTIFF is not supported");
  if (magic != 42) fail(ImageErrorCode::not_an_image, "invalid TIFF header");
  const std::size_t ifd = r32(4);
  if (ifd < 8) fail(ImageErrorCode::not_an_image, "invalid TIFF: the first IFD overlaps the header");
  if (ifd > b.size() || b.size() - ifd < 2)
    fail(ImageErrorCode::truncated, "truncated TIFF: the file ends before its first IFD");
  const std::size_t count = r16(ifd);
  if ((b.size() - ifd - 2) / 12 < count)
    fail(ImageErrorCode::truncated, "truncated TIFF: the file ends inside its first IFD");

  struct Field {
    std::uint32_t type = 0;
    std::uint32_t count = 0;
    std::size_t at = 0;  // offset of the 4-byte value field
    bool present = false;
  };
  Field width_f, height_f, bits_f, samples_f, strip_off, strip_len, tile_off, tile_len;
  std::vector<bool> seen(1u << 16);  // tags are 16-bit
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t e = ifd + 2 + 12 * i;
    // A tag given twice is invalid TIFF, and readers differ on which one counts (libtiff takes the
    // first): the size checked here could then differ from the size decoded.
    const std::uint32_t tag = r16(e);
    if (seen[tag]) fail(ImageErrorCode::not_an_image, "invalid TIFF: tag " + std::to_string(tag) + " appears twice in the first IFD");
    seen[tag] = true;
    Field f{r16(e + 2), r32(e + 4), e + 8, true};
    switch (r16(e)) {
      case 256:
        width_f = f;
        break;
      case 257:
        height_f = f;
        break;
      case 258:
        bits_f = f;
        break;
      case 277:
        samples_f = f;
        break;
      case 273:
        strip_off = f;
        break;
      case 279:
        strip_len = f;
        break;
      case 324:
        tile_off = f;
        break;
      case 325:
        tile_len = f;
        break;
      default:
        break;
    }
  }
  // The k-th value of a SHORT or LONG field (inline when it fits in 4 bytes).
  auto value = [&](const Field& f, std::size_t k) -> std::uint64_t {
    const std::size_t size = f.type == 3 ? 2 : f.type == 4 ? 4 : 0;
    if (size == 0)
      fail(ImageErrorCode::unsupported_format,
           "TIFF field of type " + std::to_string(f.type) + " where SHORT or LONG was expected");
    std::size_t base = f.at;
    if (std::uint64_t{f.count} * size > 4) {
      base = r32(f.at);
      if (base > b.size() || (b.size() - base) / size < f.count) {
        fail(ImageErrorCode::truncated, "truncated TIFF: the file ends inside a field");
      }
    }
    return size == 2 ? r16(base + k * 2) : r32(base + k * 4);
  };
  if (!width_f.present || !height_f.present || width_f.count == 0 || height_f.count == 0) {
    fail(ImageErrorCode::not_an_image, "invalid TIFF: no image width or length");
  }
  const std::uint64_t width = value(width_f, 0);
  const std::uint64_t height = value(height_f, 0);
  check_size("TIFF", width, height);
  info.width = static_cast<int>(width);
  info.height = static_cast<int>(height);
  info.channels = samples_f.present && samples_f.count > 0 ? static_cast<int>(value(samples_f, 0)) : 1;
  info.bit_depth = bits_f.present && bits_f.count > 0 ? static_cast<int>(value(bits_f, 0)) : 1;

  // Every strip (or tile) must lie inside the file.
  for (const auto& [off, len] : {std::pair{strip_off, strip_len}, std::pair{tile_off, tile_len}}) {
    if (!off.present) continue;
    if (!len.present || len.count != off.count) {
      fail(ImageErrorCode::not_an_image, "invalid TIFF: strip or tile offsets without matching byte counts");
    }
    for (std::size_t k = 0; k < off.count; ++k) {
      const std::uint64_t end = value(off, k) + value(len, k);
      if (end > b.size())
        fail(ImageErrorCode::truncated, "truncated TIFF: the file ends inside its image data");
    }
  }
  if (!strip_off.present && !tile_off.present)
    fail(ImageErrorCode::not_an_image, "invalid TIFF: no image data");
  return info;
}

ImageInfo probe_webp(Bytes b) {
  ImageInfo info;
  info.format = ImageFormat::webp;
  if (b.size() < 30) fail(ImageErrorCode::truncated, "truncated WebP: the file ends inside its header");
  const std::uint64_t riff = le32(b, 4);
  if (riff + 8 > b.size())
    fail(ImageErrorCode::truncated, "truncated WebP: the file is shorter than its RIFF size");
  const std::string_view chunk = b.substr(12, 4);
  std::uint64_t width = 0;
  std::uint64_t height = 0;
  info.bit_depth = 8;
  if (chunk == "VP8 ") {
    if (u8(b, 23) != 0x9d || u8(b, 24) != 0x01 || u8(b, 25) != 0x2a) {
      fail(ImageErrorCode::not_an_image, "invalid WebP: no VP8 start code");
    }
    width = le16(b, 26) & 0x3fff;
    height = le16(b, 28) & 0x3fff;
    info.channels = 3;
  } else if (chunk == "VP8L") {
    if (u8(b, 20) != 0x2f) fail(ImageErrorCode::not_an_image, "invalid WebP: no VP8L signature");
    const std::uint32_t bits = le32(b, 21);
    width = (bits & 0x3fff) + 1;
    height = ((bits >> 14) & 0x3fff) + 1;
    info.channels = (bits >> 28) & 1 ? 4 : 3;
  } else if (chunk == "VP8X") {
    const unsigned flags = u8(b, 20);
    if (flags & 0x02) fail(ImageErrorCode::unsupported_format, "animated WebP is not supported");
    width = std::uint64_t{le24(b, 24)} + 1;
    height = std::uint64_t{le24(b, 27)} + 1;
    info.channels = flags & 0x10 ? 4 : 3;
  } else {
    fail(ImageErrorCode::not_an_image, "invalid WebP: unknown first chunk");
  }
  check_size("WebP", width, height);
  info.width = static_cast<int>(width);
  info.height = static_cast<int>(height);
  return info;
}

}  // namespace

ImageInfo probe(std::string_view b) {
  if (b.empty()) fail(ImageErrorCode::empty, "no image data (0 bytes)");
  if (starts_with(b, kPngSignature)) return probe_png(b);
  if (starts_with(b, "\xff\xd8\xff")) return probe_jpeg(b);
  if (starts_with(b, "BM") && b.size() >= 18) {
    const std::uint32_t header = le32(b, 14);
    if (header == 12 || (header >= 40 && header <= 124)) return probe_bmp(b);
  }
  if (starts_with(b, std::string_view("II*\0", 4)) || starts_with(b, std::string_view("MM\0*", 4)) ||
      starts_with(b, std::string_view("II+\0", 4)) || starts_with(b, std::string_view("MM\0+", 4))) {
    return probe_tiff(b);
  }
  if (starts_with(b, "RIFF") && b.size() >= 12 && b.compare(8, 4, "WEBP") == 0) return probe_webp(b);
  if (cut_signature(b, kPngSignature) || cut_signature(b, "\xff\xd8\xff")) {
    fail(ImageErrorCode::truncated, "truncated image: the file ends inside its signature");
  }
  const char* other = nullptr;
  if (starts_with(b, "GIF87a") || starts_with(b, "GIF89a")) {
    other = "GIF";
  } else if (starts_with(b, std::string_view("\0\0\0\x0cjP  ", 8)) || starts_with(b, "\xff\x4f\xff\x51")) {
    other = "JPEG 2000";
  } else if (starts_with(b, "\x76\x2f\x31\x01")) {
    other = "OpenEXR";
  } else if (b.size() >= 12 && b.compare(4, 4, "ftyp") == 0) {
    other = "HEIF/AVIF (or another ISO media file)";
  } else if (starts_with(b, "8BPS")) {
    other = "Photoshop";
  } else if (starts_with(b, "#?RADIANCE") || starts_with(b, "#?RGBE")) {
    other = "Radiance HDR";
  } else if (b.size() >= 3 && b[0] == 'P' && b[1] >= '1' && b[1] <= '7' &&
             (b[2] == ' ' || b[2] == '\n' || b[2] == '\r' || b[2] == '\t')) {
    other = "PNM";
  }
  if (other != nullptr) {
    fail(ImageErrorCode::unsupported_format,
         std::string(other) + " images are not supported (PNG, JPEG, BMP, TIFF or WebP)");
  }
  fail(ImageErrorCode::not_an_image, "not an image: unknown format (expected PNG, JPEG, BMP, TIFF or WebP)");
}

}  // namespace connect2d::sampling
