// POST /v1/reconstruct/image with images made here by OpenCV.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "silhouette.hpp"
#include "test_support.hpp"

namespace connect2d::server::test {
namespace {

std::string encode(const cv::Mat& img, const char* ext) {
  std::vector<unsigned char> buf;
  EXPECT_TRUE(cv::imencode(ext, img, buf));
  return std::string(buf.begin(), buf.end());
}

cv::Mat disc(int size = 200, int radius = 60, bool dark_on_light = false) {
  cv::Mat img(size, size, CV_8UC1, cv::Scalar(dark_on_light ? 255 : 0));
  cv::circle(img, {size / 2, size / 2}, radius, cv::Scalar(dark_on_light ? 0 : 255), cv::FILLED);
  return img;
}

void expect_disc(const std::string& body, int size, int radius) {
  const json doc = json::parse(body);
  EXPECT_EQ(doc["image"]["width"], size);
  EXPECT_EQ(doc["image"]["height"], size);
  ASSERT_EQ(doc["curves"].size(), 1u) << body.substr(0, 500);
  EXPECT_TRUE(doc["curves"][0]["closed"].get<bool>());
  const auto& pts = doc["points"];
  ASSERT_GT(pts.size(), 50u);
  EXPECT_EQ(doc["curves"][0]["indices"].size() + doc["uncovered"].size() + doc["duplicates"].size(), pts.size());
  for (const auto& p : pts) {
    const double r = std::hypot(p[0].get<double>() - size / 2.0, p[1].get<double>() - size / 2.0);
    EXPECT_NEAR(r, radius, 2.5);
  }
}

TEST(Image, FilledDiscGivesOneClosedCurve) {
  Running s;
  auto c = s.client();
  auto r = c.Post("/v1/reconstruct/image", encode(disc(), ".png"), "image/png");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  expect_disc(r->body, 200, 60);
  // Dark on light, as a JPEG and a BMP, and with an explicit spacing.
  auto jpeg = c.Post("/v1/reconstruct/image?spacing=3", encode(disc(200, 60, true), ".jpg"), "image/jpeg");
  ASSERT_TRUE(jpeg);
  ASSERT_EQ(jpeg->status, 200) << jpeg->body;
  expect_disc(jpeg->body, 200, 60);
  EXPECT_EQ(json::parse(jpeg->body)["image"]["spacing"], 3.0);
  auto bmp = c.Post("/v1/reconstruct/image", encode(disc(), ".bmp"), "image/bmp");
  ASSERT_TRUE(bmp);
  ASSERT_EQ(bmp->status, 200) << bmp->body;
  expect_disc(bmp->body, 200, 60);
}

TEST(Image, RingGivesAnOuterCurveAndAHole) {
  Running s;
  auto c = s.client();
  cv::Mat img = disc(240, 100);
  cv::circle(img, {120, 120}, 50, cv::Scalar(0), cv::FILLED);
  auto r = c.Post("/v1/reconstruct/image", encode(img, ".png"), "image/png");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(json::parse(r->body)["curves"].size(), 2u);
  auto single = c.Post("/v1/reconstruct/image?mode=single", encode(img, ".png"), "image/png");
  ASSERT_TRUE(single);
  ASSERT_EQ(single->status, 200);
  EXPECT_EQ(json::parse(single->body)["curves"].size(), 1u);
}

TEST(Image, AlphaChannelDecidesTheForeground) {
  Running s;
  auto c = s.client();
  cv::Mat rgba(200, 200, CV_8UC4, cv::Scalar(40, 40, 40, 0));
  cv::circle(rgba, {100, 100}, 60, cv::Scalar(40, 40, 40, 255), cv::FILLED);  // same colour, opaque disc
  auto r = c.Post("/v1/reconstruct/image", encode(rgba, ".png"), "image/png");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  expect_disc(r->body, 200, 60);
}

TEST(Image, MultipartFileField) {
  Running s;
  auto c = s.client();
  httplib::MultipartFormDataItems items = {{"image", encode(disc(), ".png"), "disc.png", "image/png"}};
  auto r = c.Post("/v1/reconstruct/image", items);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  expect_disc(r->body, 200, 60);
  httplib::MultipartFormDataItems wrong = {{"picture", encode(disc(), ".png"), "disc.png", "image/png"}};
  expect_error(c.Post("/v1/reconstruct/image", wrong), 400, "missing_field");
}

TEST(Image, TruncatedPngIs400) {
  Running s;
  auto c = s.client();
  const std::string png = encode(disc(), ".png");
  expect_error(c.Post("/v1/reconstruct/image", png.substr(0, png.size() / 2), "image/png"), 400, "invalid_image");
  expect_error(c.Post("/v1/reconstruct/image", png.substr(0, 20), "image/png"), 400, "invalid_image");
  expect_error(c.Post("/v1/reconstruct/image", std::string("not an image at all"), "image/png"), 400,
               "invalid_image");
  expect_error(c.Post("/v1/reconstruct/image", png, "image/jpeg"), 400, "invalid_image");
  expect_error(c.Post("/v1/reconstruct/image", std::string(), "image/png"), 400, "invalid_image");
}

TEST(Image, HugeDeclaredSizeIs413BeforeDecoding) {
  Running s;
  auto c = s.client();
  // A PNG whose header declares 100000 x 100000 pixels (10 GP), followed by nothing useful.
  std::string png = encode(disc(16, 5), ".png");
  auto put32 = [&](std::size_t at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) png[at + static_cast<std::size_t>(k)] = static_cast<char>((v >> (24 - 8 * k)) & 0xFF);
  };
  put32(16, 100000);
  put32(20, 100000);
  auto r = c.Post("/v1/reconstruct/image", png, "image/png");
  expect_error(r, 413, "image_too_large");
  EXPECT_EQ(json::parse(r->body)["error"]["details"]["width"], 100000);
  auto ok = c.Get("/healthz");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
}

TEST(Image, BadParametersAndBlankImages) {
  Running s;
  auto c = s.client();
  const std::string png = encode(disc(), ".png");
  expect_error(c.Post("/v1/reconstruct/image?spacing=0", png, "image/png"), 400, "invalid_parameter");
  expect_error(c.Post("/v1/reconstruct/image?spacing=abc", png, "image/png"), 400, "invalid_parameter");
  expect_error(c.Post("/v1/reconstruct/image?threshold=300", png, "image/png"), 400, "invalid_parameter");
  expect_error(c.Post("/v1/reconstruct/image?invert=maybe", png, "image/png"), 400, "invalid_parameter");
  expect_error(c.Post("/v1/reconstruct/image?mode=all", png, "image/png"), 400, "invalid_parameter");
  const cv::Mat blank(100, 100, CV_8UC1, cv::Scalar(255));
  expect_error(c.Post("/v1/reconstruct/image", encode(blank, ".png"), "image/png"), 422, "too_few_points");
  Config cfg;
  cfg.max_points = 100;
  Running limited(cfg);
  auto l = limited.client();
  expect_error(l.Post("/v1/reconstruct/image?spacing=0.5", png, "image/png"), 413, "too_many_points");
}

TEST(ImageHeaders, DeclaredDimensionsOfEveryFormat) {
  const cv::Mat img(30, 70, CV_8UC3, cv::Scalar(1, 2, 3));
  for (const auto& [ext, format] : std::vector<std::pair<const char*, ImageFormat>>{
           {".png", ImageFormat::png}, {".jpg", ImageFormat::jpeg}, {".bmp", ImageFormat::bmp},
           {".tiff", ImageFormat::tiff}, {".webp", ImageFormat::webp}}) {
    const std::string bytes = encode(img, ext);
    ASSERT_EQ(sniff_format(bytes), format) << ext;
    const auto d = declared_dimensions(bytes, format);
    ASSERT_TRUE(d) << ext;
    EXPECT_EQ(d->width, 70u) << ext;
    EXPECT_EQ(d->height, 30u) << ext;
    for (std::size_t cut : {std::size_t{0}, std::size_t{5}, std::size_t{11}})
      EXPECT_FALSE(declared_dimensions(bytes.substr(0, cut), format)) << ext << " cut at " << cut;
  }
}

}  // namespace
}  // namespace connect2d::server::test
