// Header probing and hostile bytes: every ImageError code from crafted input, never a crash.
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "connect2d/sampling/opencv.hpp"
#include "connect2d/sampling/sampling.hpp"
#include "pictures.hpp"

namespace {

using namespace connect2d;
using namespace connect2d::test_pictures;
using sampling::ImageErrorCode;

cv::Mat picture(int channels = 1) {
  cv::Mat gray(120, 160, CV_8UC1, cv::Scalar(15));
  fill(gray, star({80, 60}, 50, 25, 5), cv::Scalar(240));
  if (channels == 1) return gray;
  cv::Mat out;
  cv::cvtColor(gray, out, channels == 3 ? cv::COLOR_GRAY2BGR : cv::COLOR_GRAY2BGRA);
  if (channels == 4) cv::insertChannel(gray, out, 3);  // an alpha channel that varies
  return out;
}

// The code of the ImageError `f` throws; fails the test when it throws nothing or something else.
template <typename F>
ImageErrorCode code_of(F&& f) {
  try {
    f();
  } catch (const sampling::ImageError& e) {
    EXPECT_NE(std::string(e.what()), "");
    return e.code();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "unexpected exception: " << e.what();
    return ImageErrorCode::invalid_option;
  }
  ADD_FAILURE() << "no exception";
  return ImageErrorCode::invalid_option;
}

ImageErrorCode sample_code(const std::string& bytes, const sampling::SamplingOptions& o = {}) {
  return code_of([&] { sampling::sample_encoded(bytes, o); });
}

void put_be32(std::string& s, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) s += static_cast<char>((v >> shift) & 0xff);
}

void put_chunk(std::string& s, const char* type, const std::string& data) {
  put_be32(s, static_cast<std::uint32_t>(data.size()));
  s += type;
  s += data;
  put_be32(s, 0);  // CRC, not checked by the probe
}

// A structurally complete PNG whose header declares width x height; its pixels are a few bytes.
std::string png_header(std::uint32_t width, std::uint32_t height) {
  std::string s("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  put_be32(ihdr, width);
  put_be32(ihdr, height);
  ihdr += std::string("\x08\x00\x00\x00\x00", 5);  // 8-bit gray, deflate, no interlace
  put_chunk(s, "IHDR", ihdr);
  put_chunk(s, "IDAT", std::string("\x78\x9c\x03\x00\x00\x00\x00\x01", 8));
  put_chunk(s, "IEND", "");
  return s;
}

TEST(Probe, ReadsEveryFormatWithoutDecoding) {
  struct Case {
    const char* extension;
    sampling::ImageFormat format;
    int channels;
  };
  const std::vector<Case> cases = {
      {".png", sampling::ImageFormat::png, 1},   {".png", sampling::ImageFormat::png, 4},
      {".jpg", sampling::ImageFormat::jpeg, 3},  {".jpg", sampling::ImageFormat::jpeg, 1},
      {".bmp", sampling::ImageFormat::bmp, 3},   {".tiff", sampling::ImageFormat::tiff, 3},
      {".tiff", sampling::ImageFormat::tiff, 1}, {".webp", sampling::ImageFormat::webp, 3},
      {".webp", sampling::ImageFormat::webp, 4},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(c.extension) + " with " + std::to_string(c.channels) + " channels");
    const std::string bytes = encode(picture(c.channels), c.extension);
    ASSERT_FALSE(bytes.empty());
    const sampling::ImageInfo info = sampling::probe(bytes);
    EXPECT_EQ(info.format, c.format);
    EXPECT_EQ(info.width, 160);
    EXPECT_EQ(info.height, 120);
    if (c.format != sampling::ImageFormat::bmp) {
      EXPECT_EQ(info.channels, c.channels);
    }
    EXPECT_EQ(info.bit_depth, 8);
    const auto r = sampling::reconstruct_image(bytes);
    EXPECT_EQ(r.result.curves.size(), 1u);
  }
  cv::Mat deep;
  picture().convertTo(deep, CV_16UC1, 257.0);
  EXPECT_EQ(sampling::probe(encode(deep)).bit_depth, 16);
  EXPECT_EQ(sampling::probe(encode(deep, ".tiff")).bit_depth, 16);
}

TEST(Errors, TruncatedPng) {
  const std::string png = encode(picture());
  EXPECT_EQ(sample_code(png.substr(0, png.size() / 2)), ImageErrorCode::truncated);
  EXPECT_EQ(sample_code(png.substr(0, png.size() - 1)), ImageErrorCode::truncated);  // inside IEND
  EXPECT_EQ(sample_code(png.substr(0, 20)), ImageErrorCode::truncated);              // inside IHDR
  EXPECT_EQ(sample_code(png.substr(0, 5)), ImageErrorCode::truncated);               // inside the signature
}

TEST(Errors, TruncatedJpeg) {
  const std::string jpeg = encode(picture(3), ".jpg");
  EXPECT_EQ(sample_code(jpeg.substr(0, jpeg.size() / 2)), ImageErrorCode::truncated);
  EXPECT_EQ(sample_code(jpeg.substr(0, jpeg.size() - 2)), ImageErrorCode::truncated);  // no end-of-image
  EXPECT_EQ(sample_code(jpeg.substr(0, 100)), ImageErrorCode::truncated);
}

TEST(Errors, JpegWithTooManyScans) {
  const std::string progressive = encode(picture(3), ".jpg", {cv::IMWRITE_JPEG_PROGRESSIVE, 1});
  const sampling::ImageInfo info = sampling::probe(progressive);
  EXPECT_GT(info.scans, 1);
  EXPECT_LE(info.scans, sampling::max_jpeg_scans);
  EXPECT_EQ(sampling::probe(encode(picture(3), ".jpg")).scans, 1);
  EXPECT_EQ(sampling::reconstruct_image(progressive).result.curves.size(), 1u);
  // The last scan repeated until there are more than the limit: each repeat would decode the
  // whole image again. Refused from the header walk, before decoding.
  const std::size_t last_scan = progressive.rfind("\xff\xda");
  const std::size_t end = progressive.rfind("\xff\xd9");
  ASSERT_NE(last_scan, std::string::npos);
  ASSERT_GT(end, last_scan);
  const std::string scan = progressive.substr(last_scan, end - last_scan);
  std::string many = progressive.substr(0, end);
  while (sampling::probe(many + "\xff\xd9").scans <= sampling::max_jpeg_scans) many += scan;
  many += "\xff\xd9";
  EXPECT_EQ(sample_code(many), ImageErrorCode::too_large);
}

// Little-endian TIFF written by OpenCV: the first IFD's entry for `tag` gets the number `as`.
std::string retag_tiff(std::string tiff, std::uint16_t tag, std::uint16_t as) {
  auto le16 = [&](std::size_t at) {
    return static_cast<std::uint16_t>(static_cast<unsigned char>(tiff[at]) | static_cast<unsigned char>(tiff[at + 1]) << 8);
  };
  const std::size_t ifd = le16(4) | static_cast<std::size_t>(le16(6)) << 16;
  for (std::size_t i = 0, n = le16(ifd); i < n; ++i) {
    const std::size_t e = ifd + 2 + 12 * i;
    if (le16(e) == tag) {
      tiff[e] = static_cast<char>(as & 0xff);
      tiff[e + 1] = static_cast<char>(as >> 8);
      return tiff;
    }
  }
  ADD_FAILURE() << "no tag " << tag;
  return tiff;
}

TEST(Errors, TiffTagGivenTwice) {
  const std::string tiff = encode(picture(1), ".tiff");
  ASSERT_EQ(tiff.substr(0, 2), "II");
  EXPECT_EQ(sampling::probe(tiff).width, 160);
  // Photometric interpretation (262) turned into a second image width (256).
  EXPECT_EQ(sample_code(retag_tiff(tiff, 262, 256)), ImageErrorCode::not_an_image);
  try {
    sampling::probe(retag_tiff(tiff, 262, 256));
  } catch (const sampling::ImageError& e) {
    EXPECT_NE(std::string(e.what()).find("tag 256 appears twice"), std::string::npos) << e.what();
  }
}

TEST(Errors, TruncatedOtherFormats) {
  for (const char* extension : {".bmp", ".tiff", ".webp"}) {
    SCOPED_TRACE(extension);
    const std::string bytes = encode(picture(3), extension);
    EXPECT_EQ(sample_code(bytes.substr(0, bytes.size() / 2)), ImageErrorCode::truncated);
  }
}

TEST(Errors, ZeroSize) {
  EXPECT_EQ(sample_code(""), ImageErrorCode::empty);
  EXPECT_EQ(sample_code(png_header(0, 100)), ImageErrorCode::empty);
  EXPECT_EQ(sample_code(png_header(100, 0)), ImageErrorCode::empty);
  std::string bmp = encode(picture(3), ".bmp");
  for (int i = 22; i < 26; ++i) bmp[static_cast<std::size_t>(i)] = 0;  // height 0
  EXPECT_EQ(sample_code(bmp), ImageErrorCode::empty);
  EXPECT_EQ(code_of([] { sampling::sample(cv::Mat()); }), ImageErrorCode::empty);
  EXPECT_EQ(code_of([] { sampling::sample(sampling::ImageView{}); }), ImageErrorCode::empty);
}

TEST(Errors, NotAnImage) {
  EXPECT_EQ(sample_code("hello, world\n"), ImageErrorCode::not_an_image);
  EXPECT_EQ(sample_code("0 0\n1 0\n1 1\n"), ImageErrorCode::not_an_image);
  std::string garbage;
  connect2d::sampling::SamplingOptions o;
  for (int i = 0; i < 4096; ++i) garbage += static_cast<char>((i * 7919 + 13) & 0xff);
  EXPECT_EQ(sample_code(garbage), ImageErrorCode::not_an_image);
  // A PNG signature followed by something else.
  EXPECT_EQ(sample_code(std::string("\x89PNG\r\n\x1a\n", 8) + std::string(64, 'x')),
            ImageErrorCode::not_an_image);
}

TEST(Errors, DeclaredSizeTooLargeIsRejectedBeforeDecoding) {
  const std::string bomb = png_header(100000, 100000);
  const sampling::ImageInfo info = sampling::probe(bomb);
  EXPECT_EQ(info.width, 100000);
  EXPECT_EQ(info.height, 100000);
  EXPECT_EQ(sample_code(bomb), ImageErrorCode::too_large);
  // The limit is the caller's: a small picture above a small limit is too large as well.
  sampling::SamplingOptions o;
  o.max_pixels = 1000;
  EXPECT_EQ(sample_code(encode(picture()), o), ImageErrorCode::too_large);
  EXPECT_EQ(code_of([&] { sampling::decode(encode(picture()), o); }), ImageErrorCode::too_large);
}

TEST(Errors, UnsupportedFormat) {
  EXPECT_EQ(sample_code(std::string("GIF89a\x10\x00\x10\x00\x80\x00\x00", 13)),
            ImageErrorCode::unsupported_format);
  EXPECT_EQ(sample_code("P5\n16 16\n255\n" + std::string(256, '\x7f')), ImageErrorCode::unsupported_format);
  // A well-formed header over pixel data the decoder rejects.
  EXPECT_EQ(sample_code(png_header(16, 16)), ImageErrorCode::unsupported_format);
  cv::Mat floats(20, 20, CV_32FC1, cv::Scalar(0.5));
  EXPECT_EQ(code_of([&] { sampling::sample(floats); }), ImageErrorCode::unsupported_format);
}

TEST(Errors, RejectedHeaderAfterADecodeOfTheSameSize) {
  // Decoding reuses the previous call's pixel buffer; a header the decoder rejects must not come
  // back as that earlier picture.
  cv::Mat gray(16, 16, CV_8UC1, cv::Scalar(0));
  fill(gray, disc({8, 8}, 5), cv::Scalar(255));
  EXPECT_NO_THROW(sampling::sample_encoded(encode(gray)));
  EXPECT_EQ(sample_code(png_header(16, 16)), ImageErrorCode::unsupported_format);
  EXPECT_NO_THROW(sampling::sample_encoded(encode(gray)));
}

TEST(Errors, InvalidOptions) {
  const std::string png = encode(picture());
  auto with = [](auto set) {
    sampling::SamplingOptions o;
    set(o);
    return o;
  };
  EXPECT_EQ(sample_code(png, with([](auto& o) { o.spacing = 0.5; })), ImageErrorCode::invalid_option);
  EXPECT_EQ(sample_code(png, with([](auto& o) { o.spacing = -3; })), ImageErrorCode::invalid_option);
  EXPECT_EQ(sample_code(png, with([](auto& o) { o.threshold = 300; })), ImageErrorCode::invalid_option);
  EXPECT_EQ(sample_code(png, with([](auto& o) { o.max_points = 2; })), ImageErrorCode::invalid_option);
  EXPECT_EQ(sample_code(png, with([](auto& o) { o.max_pixels = 0; })), ImageErrorCode::invalid_option);
  EXPECT_EQ(sample_code(png, with([](auto& o) {
                          o.canny_low = 200;
                          o.canny_high = 100;
                        })),
            ImageErrorCode::invalid_option);
  // Options are checked before the bytes.
  EXPECT_EQ(sample_code("", with([](auto& o) { o.spacing = 0; })), ImageErrorCode::invalid_option);
}

TEST(Errors, BlankPictureIsEmpty) {
  EXPECT_EQ(sample_code(encode(cv::Mat(50, 50, CV_8UC1, cv::Scalar(128)))), ImageErrorCode::empty);
  // A single speck removed by the clean-up leaves nothing either.
  cv::Mat speck = cv::Mat::zeros(50, 50, CV_8UC1);
  speck.at<std::uint8_t>(25, 25) = 255;
  EXPECT_EQ(sample_code(encode(speck)), ImageErrorCode::empty);
}

TEST(Errors, ErrorCodesHaveStableNames) {
  EXPECT_STREQ(sampling::to_string(ImageErrorCode::not_an_image), "not_an_image");
  EXPECT_STREQ(sampling::to_string(ImageErrorCode::truncated), "truncated");
  EXPECT_STREQ(sampling::to_string(ImageErrorCode::unsupported_format), "unsupported_format");
  EXPECT_STREQ(sampling::to_string(ImageErrorCode::too_large), "too_large");
  EXPECT_STREQ(sampling::to_string(ImageErrorCode::empty), "empty");
  EXPECT_STREQ(sampling::to_string(ImageErrorCode::invalid_option), "invalid_option");
}

// Every prefix of every format, and seeded byte corruptions: an ImageError or a result, nothing else.
TEST(Errors, HostileBytesNeverCrash) {
  sampling::SamplingOptions o;
  o.max_pixels = 1 << 20;
  std::uint64_t state = 0x1234;
  auto next = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return state >> 33;
  };
  for (const char* extension : {".png", ".jpg", ".bmp", ".tiff", ".webp"}) {
    SCOPED_TRACE(extension);
    const std::string bytes = encode(picture(3), extension);
    const std::size_t step = std::max<std::size_t>(1, bytes.size() / 300);
    for (std::size_t n = 0; n < bytes.size(); n += (n < 64 ? 1 : step)) {
      try {
        sampling::reconstruct_image(bytes.substr(0, n), o);
      } catch (const sampling::ImageError&) {
      } catch (const connect2d::Error&) {
      }
    }
    for (int round = 0; round < 200; ++round) {
      std::string corrupt = bytes;
      const std::size_t span = round % 2 == 0 ? std::min<std::size_t>(bytes.size(), 64) : bytes.size();
      for (int k = 0; k < 3; ++k) corrupt[next() % span] = static_cast<char>(next() & 0xff);
      try {
        sampling::reconstruct_image(corrupt, o);
      } catch (const sampling::ImageError&) {
      } catch (const connect2d::Error&) {
      }
    }
  }
}

}  // namespace
