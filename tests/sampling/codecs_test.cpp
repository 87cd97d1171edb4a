// The picture decoders (core/sampling/src/codecs/) against OpenCV's: for every format and the
// variants users send, sampling::decode gives exactly the type, size and pixels of
// cv::imdecode(IMREAD_UNCHANGED), which the samplers were written and measured against.
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "connect2d/sampling/opencv.hpp"
#include "connect2d/sampling/sampling.hpp"
#include "pictures.hpp"

namespace {

using namespace connect2d;

// A picture whose every pixel differs from its neighbours (seeded noise) over a few flat shapes,
// so that a channel swapped, a row flipped or a rounding changed shows.
cv::Mat picture(int type, int width = 67, int height = 45) {
  cv::Mat m(height, width, type);
  cv::RNG rng(42);
  const double top = CV_MAT_DEPTH(type) == CV_16U ? 65535 : 255;
  rng.fill(m, cv::RNG::UNIFORM, 0, top + 1);
  cv::rectangle(m, {5, 5}, {30, 25}, cv::Scalar::all(top), cv::FILLED);
  cv::circle(m, {48, 28}, 12, cv::Scalar::all(0), cv::FILLED);
  return m;
}

std::string encode(const cv::Mat& image, const std::string& extension, const std::vector<int>& params = {}) {
  return test_pictures::encode(image, extension, params);
}

// sampling::decode and cv::imdecode agree on `bytes`; returns the decoded type.
int expect_same_as_opencv(const std::string& bytes, const std::string& what) {
  SCOPED_TRACE(what);
  const cv::Mat want =
      cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data())),
                   cv::IMREAD_UNCHANGED);
  EXPECT_FALSE(want.empty()) << "OpenCV cannot decode the test picture";
  cv::Mat got;
  try {
    got = sampling::decode(bytes);
  } catch (const sampling::ImageError& e) {
    ADD_FAILURE() << e.what();
    return -1;
  }
  EXPECT_EQ(got.type(), want.type()) << "channels " << got.channels() << " vs " << want.channels();
  EXPECT_EQ(got.size(), want.size());
  if (got.type() == want.type() && got.size() == want.size()) {
    EXPECT_EQ(cv::norm(got, want, cv::NORM_INF), 0.0);
  }
  return got.type();
}

TEST(Codecs, PngLikeOpenCV) {
  for (int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_16UC4}) {
    EXPECT_EQ(expect_same_as_opencv(encode(picture(type), ".png"), "PNG type " + std::to_string(type)), type);
  }
  // 1-bit gray, expanded to 8 bits.
  cv::Mat bilevel;
  cv::threshold(picture(CV_8UC1), bilevel, 128, 255, cv::THRESH_BINARY);
  EXPECT_EQ(expect_same_as_opencv(encode(bilevel, ".png", {cv::IMWRITE_PNG_BILEVEL, 1}), "PNG 1-bit"),
            CV_8UC1);
}

TEST(Codecs, JpegLikeOpenCV) {
  EXPECT_EQ(expect_same_as_opencv(encode(picture(CV_8UC1), ".jpg"), "gray"), CV_8UC1);
  EXPECT_EQ(expect_same_as_opencv(encode(picture(CV_8UC3), ".jpg"), "colour 4:2:0"), CV_8UC3);
  EXPECT_EQ(
      expect_same_as_opencv(encode(picture(CV_8UC3), ".jpg", {cv::IMWRITE_JPEG_OPTIMIZE, 1}), "optimised"),
      CV_8UC3);
  EXPECT_EQ(expect_same_as_opencv(encode(picture(CV_8UC3), ".jpg", {cv::IMWRITE_JPEG_PROGRESSIVE, 1}),
                                  "progressive"),
            CV_8UC3);
  EXPECT_EQ(expect_same_as_opencv(encode(picture(CV_8UC3, 640, 480), ".jpg", {cv::IMWRITE_JPEG_QUALITY, 40}),
                                  "large"),
            CV_8UC3);
  // Garbled entropy-coded data: libjpeg recovers, and both recover the same way.
  std::string garbled = encode(picture(CV_8UC3, 320, 240), ".jpg");
  for (std::size_t i = garbled.size() / 2; i < garbled.size() / 2 + 40; ++i)
    garbled[i] = static_cast<char>(0x5a);
  EXPECT_EQ(expect_same_as_opencv(garbled, "garbled scan"), CV_8UC3);
  // A scan overwritten with start-of-image markers: libjpeg fails only after the last row, and the
  // rows it has are kept.
  std::string markers = encode(picture(CV_8UC3, 160, 120), ".jpg");
  std::size_t from = markers.find("\xFF\xDA") + 20;
  from += (markers.size() - 2 - from) % 2;  // whole markers up to the end-of-image one
  for (std::size_t i = from; i + 2 < markers.size(); i += 2) {
    markers[i] = '\xFF';
    markers[i + 1] = '\xD8';
  }
  EXPECT_EQ(expect_same_as_opencv(markers, "markers in the scan"), CV_8UC3);
}

TEST(Codecs, TiffLikeOpenCV) {
  for (int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_16UC4}) {
    for (int compression : {1, 5, 8, 32773}) {  // none, LZW, deflate, PackBits
      const std::string what =
          "TIFF type " + std::to_string(type) + " compression " + std::to_string(compression);
      EXPECT_EQ(expect_same_as_opencv(
                    encode(picture(type), ".tiff", {cv::IMWRITE_TIFF_COMPRESSION, compression}), what),
                type);
    }
  }
  // Several strips: rows per strip below the height.
  EXPECT_EQ(expect_same_as_opencv(encode(picture(CV_8UC3, 300, 200), ".tiff"), "strips"), CV_8UC3);
  EXPECT_EQ(expect_same_as_opencv(encode(picture(CV_16UC1, 300, 200), ".tiff"), "16-bit strips"), CV_16UC1);
}

TEST(Codecs, WebpLikeOpenCV) {
  EXPECT_EQ(expect_same_as_opencv(encode(picture(CV_8UC3), ".webp", {cv::IMWRITE_WEBP_QUALITY, 80}), "lossy"),
            CV_8UC3);
  EXPECT_EQ(
      expect_same_as_opencv(encode(picture(CV_8UC3), ".webp", {cv::IMWRITE_WEBP_QUALITY, 101}), "lossless"),
      CV_8UC3);
  EXPECT_EQ(
      expect_same_as_opencv(encode(picture(CV_8UC4), ".webp", {cv::IMWRITE_WEBP_QUALITY, 101}), "alpha"),
      CV_8UC4);
  EXPECT_EQ(
      expect_same_as_opencv(encode(picture(CV_8UC4), ".webp", {cv::IMWRITE_WEBP_QUALITY, 60}), "lossy alpha"),
      CV_8UC4);
}

// ---- BMP, whose variants OpenCV does not all write: built here.

void put16(std::string& s, std::uint32_t v) {
  s += static_cast<char>(v & 0xff);
  s += static_cast<char>((v >> 8) & 0xff);
}

void put32(std::string& s, std::uint32_t v) {
  put16(s, v & 0xffff);
  put16(s, v >> 16);
}

struct Bmp {
  Bmp(int w, int h, int bits, std::uint32_t compressed = 0)
      : width(w), height(h), bpp(bits), compression(compressed) {}
  int width;
  int height;  // negative: top-down
  int bpp;
  std::uint32_t compression;
  std::vector<std::uint32_t> palette;  // 0x00RRGGBB
  std::vector<std::uint32_t> masks;    // R, G, B, A: written after the header (BI_BITFIELDS)
  std::uint32_t header = 40;           // 40, 108 (masks inside the header) or 12 (OS/2)
  std::string pixels;

  std::string bytes() const {
    std::string info;
    if (header == 12) {
      put32(info, 12);
      put16(info, static_cast<std::uint32_t>(width));
      put16(info, static_cast<std::uint32_t>(height));
      put16(info, 1);
      put16(info, static_cast<std::uint32_t>(bpp));
      for (std::uint32_t c : palette) {
        info += static_cast<char>(c & 0xff);
        info += static_cast<char>((c >> 8) & 0xff);
        info += static_cast<char>((c >> 16) & 0xff);
      }
    } else {
      put32(info, header);
      put32(info, static_cast<std::uint32_t>(width));
      put32(info, static_cast<std::uint32_t>(height));
      put16(info, 1);
      put16(info, static_cast<std::uint32_t>(bpp));
      put32(info, compression);
      put32(info, static_cast<std::uint32_t>(pixels.size()));
      put32(info, 2835);
      put32(info, 2835);
      put32(info, static_cast<std::uint32_t>(palette.size()));
      put32(info, 0);
      if (header == 108) {
        for (std::uint32_t m : masks) put32(info, m);
        while (info.size() < 108) info += '\0';
      }
      if (header == 40)
        for (std::uint32_t m : masks) put32(info, m);
      for (std::uint32_t c : palette) put32(info, c);
    }
    std::string file = "BM";
    put32(file, static_cast<std::uint32_t>(14 + info.size() + pixels.size()));
    put32(file, 0);
    put32(file, static_cast<std::uint32_t>(14 + info.size()));
    return file + info + pixels;
  }
};

// Rows of `bits` per pixel from the values of `pixel(x, y)`, padded to 4 bytes.
template <typename Pixel>
std::string rows(int width, int height, int bits, Pixel pixel) {
  std::string out;
  for (int y = 0; y < height; ++y) {
    std::string row;
    std::uint32_t acc = 0;
    int filled = 0;
    for (int x = 0; x < width; ++x) {
      const std::uint32_t v = pixel(x, y);
      if (bits >= 8) {
        for (int b = 0; b < bits / 8; ++b) row += static_cast<char>((v >> (8 * b)) & 0xff);
        continue;
      }
      acc = (acc << bits) | v;
      filled += bits;
      if (filled == 8) {
        row += static_cast<char>(acc);
        acc = 0;
        filled = 0;
      }
    }
    if (filled > 0) row += static_cast<char>(acc << (8 - filled));
    while (row.size() % 4 != 0) row += '\0';
    out += row;
  }
  return out;
}

std::uint32_t noise(int x, int y) {
  return static_cast<std::uint32_t>((x * 7919 + y * 104729 + x * y * 31) % 65521);
}

std::vector<std::uint32_t> colour_palette(int n) {
  std::vector<std::uint32_t> p;
  for (int i = 0; i < n; ++i) p.push_back(static_cast<std::uint32_t>((i * 40503u) & 0xffffff));
  return p;
}

std::vector<std::uint32_t> gray_palette(int n) {
  std::vector<std::uint32_t> p;
  for (int i = 0; i < n; ++i) {
    const std::uint32_t g = static_cast<std::uint32_t>(i * 255 / (n - 1));
    p.push_back(g | g << 8 | g << 16);
  }
  return p;
}

TEST(Codecs, BmpLikeOpenCV) {
  // What OpenCV writes: 8-bit gray palette, 24-bit, and 32-bit (read back as BGR).
  EXPECT_EQ(expect_same_as_opencv(encode(picture(CV_8UC1), ".bmp"), "gray"), CV_8UC1);
  EXPECT_EQ(expect_same_as_opencv(encode(picture(CV_8UC3), ".bmp"), "24-bit"), CV_8UC3);
  EXPECT_EQ(expect_same_as_opencv(encode(picture(CV_8UC4), ".bmp"), "32-bit"), CV_8UC3);

  const int w = 37;
  const int h = 23;
  for (int bits : {1, 4, 8}) {
    for (bool gray : {false, true}) {
      Bmp b{w, h, bits};
      b.palette = gray ? gray_palette(1 << bits) : colour_palette(1 << bits);
      b.pixels = rows(w, h, bits, [&](int x, int y) { return noise(x, y) % (1u << bits); });
      EXPECT_EQ(
          expect_same_as_opencv(b.bytes(), std::to_string(bits) + "-bit palette" + (gray ? ", gray" : "")),
          gray ? CV_8UC1 : CV_8UC3);
    }
  }
  // A short palette (fewer colours than the bit depth allows), top-down rows.
  Bmp short_palette{w, -h, 8};
  short_palette.palette = colour_palette(20);
  short_palette.pixels = rows(w, h, 8, [](int x, int y) { return noise(x, y) % 20; });
  EXPECT_EQ(expect_same_as_opencv(short_palette.bytes(), "short palette, top-down"), CV_8UC3);

  Bmp rgb555{w, h, 16};
  rgb555.pixels = rows(w, h, 16, [](int x, int y) { return noise(x, y) & 0x7fff; });
  EXPECT_EQ(expect_same_as_opencv(rgb555.bytes(), "16-bit 5-5-5"), CV_8UC3);
  Bmp rgb565{w, h, 16, 3};
  rgb565.masks = {0xf800, 0x7e0, 0x1f};
  rgb565.pixels = rows(w, h, 16, [](int x, int y) { return noise(x, y); });
  EXPECT_EQ(expect_same_as_opencv(rgb565.bytes(), "16-bit 5-6-5"), CV_8UC3);

  Bmp bgra{w, h, 32, 3};
  bgra.header = 108;
  bgra.masks = {0x00ff0000, 0x0000ff00, 0x000000ff, 0xff000000};
  bgra.pixels = rows(w, h, 32, [](int x, int y) {
    return noise(x, y) * 65537u + static_cast<std::uint32_t>(x) * 0x1000000u;
  });
  EXPECT_EQ(expect_same_as_opencv(bgra.bytes(), "32-bit bit fields with alpha"), CV_8UC4);

  Bmp os2{w, h, 24};
  os2.header = 12;
  os2.pixels = rows(w, h, 24, [](int x, int y) { return noise(x, y) * 257u; });
  EXPECT_EQ(expect_same_as_opencv(os2.bytes(), "OS/2 24-bit"), CV_8UC1);
}

TEST(Codecs, RleBmpLikeOpenCV) {
  const int w = 20;
  const int h = 6;
  // RLE8: runs, an absolute run, a run ending its row (whose end-of-line then means nothing),
  // an end-of-line mid-row, a delta, and the end of the bitmap with rows left to fill.
  Bmp rle8{w, h, 8, 1};
  rle8.palette = colour_palette(16);
  const unsigned char stream8[] = {5,  3,  0, 5, 1, 2, 3, 4,  5, 0, 10, 7, 0, 0,  // row 0: full, then EOL
                                   4,  9,  0, 0,                                  // row 1: 4 pixels, EOL
                                   2,  11, 0, 2, 3, 1, 6, 12, 0, 0,               // row 2: delta into row 3
                                   20, 13, 0, 1};                                 // row 4 full, end of bitmap
  rle8.pixels.assign(reinterpret_cast<const char*>(stream8), sizeof stream8);
  EXPECT_EQ(expect_same_as_opencv(rle8.bytes(), "RLE8"), CV_8UC3);
  rle8.palette = gray_palette(256);
  EXPECT_EQ(expect_same_as_opencv(rle8.bytes(), "RLE8 gray"), CV_8UC1);

  // RLE4: alternating runs, an odd absolute run, an end-of-line and a delta on every row.
  Bmp rle4{w, h, 4, 2};
  rle4.palette = colour_palette(16);
  std::string stream4;
  for (int y = 0; y < h; ++y) {
    const unsigned char row[] = {7, 0x1e, 0, 5, 0x23, 0x45, 0x60, 0, 0, 2, 3, 0, 3, 0x9a, 0, 0};
    stream4.append(reinterpret_cast<const char*>(row), sizeof row);
  }
  rle4.pixels = stream4;
  EXPECT_EQ(expect_same_as_opencv(rle4.bytes(), "RLE4"), CV_8UC3);
}

// Decoding leaves no buffer of an earlier picture behind as a result.
TEST(Codecs, AFailedDecodeAfterASuccessfulOneThrows) {
  const std::string good = encode(picture(CV_8UC3), ".png");
  ASSERT_NO_THROW(sampling::decode(good));
  std::string bad = good;
  for (std::size_t i = 60; i < bad.size() - 20; ++i) bad[i] = static_cast<char>(i * 13);
  EXPECT_THROW(sampling::decode(bad), sampling::ImageError);
}

TEST(Codecs, PngEncoderRoundTrips) {
  for (int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_16UC4}) {
    const cv::Mat image = picture(type);
    const std::vector<unsigned char> png = sampling::encode_png(image);
    const cv::Mat back = cv::imdecode(png, cv::IMREAD_UNCHANGED);
    ASSERT_EQ(back.type(), type);
    EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0) << type;
  }
  EXPECT_THROW(sampling::encode_png(cv::Mat(4, 4, CV_32FC1)), sampling::ImageError);
}

}  // namespace
