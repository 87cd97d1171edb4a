// POST /v1/reconstruct/image with images made here by OpenCV; its answers match `connect2d image`.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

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
  // Dark on light (invert), as a JPEG, with an explicit spacing; and a BMP.
  auto jpeg = c.Post("/v1/reconstruct/image?spacing=3&invert=true", encode(disc(200, 60, true), ".jpg"), "image/jpeg");
  ASSERT_TRUE(jpeg);
  ASSERT_EQ(jpeg->status, 200) << jpeg->body;
  expect_disc(jpeg->body, 200, 60);
  EXPECT_EQ(json::parse(jpeg->body)["spacing"], 3.0);
  EXPECT_EQ(json::parse(jpeg->body)["image"]["format"], "jpeg");
  auto bmp = c.Post("/v1/reconstruct/image", encode(disc(), ".bmp"), "image/bmp");
  ASSERT_TRUE(bmp);
  ASSERT_EQ(bmp->status, 200) << bmp->body;
  expect_disc(bmp->body, 200, 60);
}

// A bright ring: one object with one hole.
cv::Mat ring_image() {
  cv::Mat img = disc(240, 100);
  cv::circle(img, {120, 120}, 50, cv::Scalar(0), cv::FILLED);
  return img;
}

TEST(Image, RingGivesAnOuterCurveAndAHole) {
  Running s;
  auto c = s.client();
  const cv::Mat img = ring_image();
  auto r = c.Post("/v1/reconstruct/image", encode(img, ".png"), "image/png");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(json::parse(r->body)["curves"].size(), 2u);
  auto single = c.Post("/v1/reconstruct/image?mode=single", encode(img, ".png"), "image/png");
  ASSERT_TRUE(single);
  ASSERT_EQ(single->status, 200);
  EXPECT_EQ(json::parse(single->body)["curves"].size(), 1u);
}

TEST(Image, GeoJsonByQueryOrAcceptIsOnePolygonWithItsHole) {
  Running s;
  auto c = s.client();
  const std::string png = encode(ring_image(), ".png");
  auto q = c.Post("/v1/reconstruct/image?format=geojson", png, "image/png");
  auto a = c.Post("/v1/reconstruct/image", httplib::Headers{{"Accept", "application/geo+json"}}, png, "image/png");
  for (const auto* r : {&q, &a}) {
    ASSERT_TRUE(*r);
    ASSERT_EQ((*r)->status, 200) << (*r)->body;
    EXPECT_EQ((*r)->get_header_value("Content-Type"), "application/geo+json");
    const json doc = json::parse((*r)->body);
    ASSERT_EQ(doc["features"].size(), 1u);
    EXPECT_EQ(doc["features"][0]["geometry"]["coordinates"].size(), 2u) << "the hole is an inner ring";
  }
  EXPECT_EQ(q->body, a->body);
  auto j = c.Post("/v1/reconstruct/image?format=json", httplib::Headers{{"Accept", "application/geo+json"}}, png,
                  "image/png");
  ASSERT_TRUE(j);
  EXPECT_EQ(j->get_header_value("Content-Type"), "application/json");
  expect_error(c.Post("/v1/reconstruct/image?format=svg", png, "image/png"), 400, "invalid_parameter");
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

TEST(Image, BadBytesAre400WithTheSamplingCode) {
  Running s;
  auto c = s.client();
  const std::string png = encode(disc(), ".png");
  expect_error(c.Post("/v1/reconstruct/image", png.substr(0, png.size() / 2), "image/png"), 400, "truncated");
  expect_error(c.Post("/v1/reconstruct/image", png.substr(0, 20), "image/png"), 400, "truncated");
  expect_error(c.Post("/v1/reconstruct/image", std::string("not an image at all"), "image/png"), 400,
               "not_an_image");
  expect_error(c.Post("/v1/reconstruct/image", std::string(), "image/png"), 400, "empty");
  // A blank picture has nothing to sample.
  const cv::Mat blank(100, 100, CV_8UC1, cv::Scalar(255));
  expect_error(c.Post("/v1/reconstruct/image", encode(blank, ".png"), "image/png"), 400, "empty");
  // A known format that cannot be decoded here, sent under an image media type.
  expect_error(c.Post("/v1/reconstruct/image", std::string("GIF89a header and no more"), "image/png"),
               415, "unsupported_format");
  // The format is read from the bytes, whatever image type the request declares.
  auto r = c.Post("/v1/reconstruct/image", png, "image/jpeg");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(json::parse(r->body)["image"]["format"], "png");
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
  expect_error(r, 413, "too_large");
  EXPECT_NE(json::parse(r->body)["error"]["message"].get<std::string>().find("100000"), std::string::npos) << r->body;
  // The limit is the server's --max-image-pixels.
  Config cfg;
  cfg.max_image_pixels = 100 * 100;
  Running limited(cfg);
  auto l = limited.client();
  expect_error(l.Post("/v1/reconstruct/image", encode(disc(), ".png"), "image/png"), 413, "too_large");
  auto small = l.Post("/v1/reconstruct/image", encode(disc(100, 30), ".png"), "image/png");
  ASSERT_TRUE(small);
  EXPECT_EQ(small->status, 200) << small->body;
  auto ok = c.Get("/healthz");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
}

TEST(Image, BadParametersNameTheParameter) {
  Running s;
  auto c = s.client();
  const std::string png = encode(disc(), ".png");
  for (const std::string query :
       {"spacing=0", "spacing=0.5", "spacing=abc", "threshold=300", "threshold=-1", "invert=maybe",
        "largest_only=2", "mode=all", "method=contour", "max_points=2", "max_points=1.5", "seed=-1", "seed=x",
        "canny_low=-1", "canny_high=0", "canny_low=nan"}) {
    auto r = c.Post("/v1/reconstruct/image?" + query, png, "image/png");
    expect_error(r, 400, "invalid_parameter");
    ASSERT_TRUE(r);
    EXPECT_EQ(json::parse(r->body)["error"]["details"]["parameter"], query.substr(0, query.find('='))) << query;
  }
  // Unknown names (the command line's spellings among them) and empty values are refused, not ignored.
  for (const std::string query : {"largest-only=true", "max-points=10", "Invert=true", "color=red", "invert=",
                                  "largest_only=", "times=", "format=", "spacing=3&invert"}) {
    auto r = c.Post("/v1/reconstruct/image?" + query, png, "image/png");
    expect_error(r, 400, "invalid_parameter");
    ASSERT_TRUE(r);
    const json details = json::parse(r->body)["error"]["details"];
    const std::string last = query.substr(query.rfind('&') + 1);
    EXPECT_EQ(details["parameter"], last.substr(0, last.find('='))) << query;
    EXPECT_EQ(details["accepted"].size(), 13u) << query;
  }
  auto dashed = c.Post("/v1/reconstruct/image?largest-only=true", png, "image/png");
  ASSERT_TRUE(dashed);
  EXPECT_NE(dashed->body.find("largest_only here"), std::string::npos) << dashed->body;
  auto r = c.Post("/v1/reconstruct/image?method=edges&canny_low=80&canny_high=40", png, "image/png");
  expect_error(r, 400, "invalid_parameter");
  ASSERT_TRUE(r);
  EXPECT_EQ(json::parse(r->body)["error"]["details"]["parameter"], "canny_low");
}

TEST(Image, ParametersReachTheSampler) {
  Running s;
  auto c = s.client();
  cv::Mat two = disc(240, 70);
  cv::circle(two, {30, 30}, 15, cv::Scalar(255), cv::FILLED);
  const std::string png = encode(two, ".png");
  auto all = c.Post("/v1/reconstruct/image", png, "image/png");
  ASSERT_TRUE(all);
  ASSERT_EQ(all->status, 200) << all->body;
  EXPECT_EQ(json::parse(all->body)["curves"].size(), 2u);
  auto largest = c.Post("/v1/reconstruct/image?largest_only=true&spacing=4", png, "image/png");
  ASSERT_TRUE(largest);
  ASSERT_EQ(largest->status, 200) << largest->body;
  const json doc = json::parse(largest->body);
  EXPECT_EQ(doc["curves"].size(), 1u);
  EXPECT_EQ(doc["spacing"], 4.0);
  EXPECT_EQ(doc["sampling"]["method"], "silhouette");
  auto edges = c.Post("/v1/reconstruct/image?method=edges&canny_low=20&canny_high=60&seed=7", png, "image/png");
  ASSERT_TRUE(edges);
  ASSERT_EQ(edges->status, 200) << edges->body;
  const json e = json::parse(edges->body);
  EXPECT_EQ(e["sampling"]["method"], "edges");
  EXPECT_EQ(e["sampling"]["canny"], json::array({20.0, 60.0}));
  auto inverted = c.Post("/v1/reconstruct/image?invert=1&threshold=127.5", encode(disc(200, 60, true), ".png"),
                         "image/png");
  ASSERT_TRUE(inverted);
  ASSERT_EQ(inverted->status, 200) << inverted->body;
  expect_disc(inverted->body, 200, 60);
  EXPECT_EQ(json::parse(inverted->body)["sampling"]["threshold"], 127.5);
}

// Edge maps are strokes as often as outlines: method=edges connects in curves mode unless mode says
// otherwise; silhouettes in components mode. The answer names the mode used.
TEST(Image, ModeDefaultsToCurvesForEdges) {
  Running s;
  auto c = s.client();
  const std::string png = encode(disc(), ".png");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "components"},
      {"method=silhouette", "components"},
      {"method=edges", "curves"},
      {"method=edges&mode=components", "components"},
      {"mode=curves", "curves"},
      {"method=edges&mode=single", "single"},
  };
  for (const auto& [query, mode] : cases) {
    auto r = c.Post("/v1/reconstruct/image?times=false&" + query, png, "image/png");
    ASSERT_TRUE(r) << query;
    ASSERT_EQ(r->status, 200) << query << ": " << r->body;
    EXPECT_EQ(json::parse(r->body)["mode"], mode) << query;
  }
  auto bad = c.Post("/v1/reconstruct/image?mode=strokes", png, "image/png");
  expect_error(bad, 400, "invalid_parameter");
  ASSERT_TRUE(bad);
  const json error = json::parse(bad->body)["error"];
  EXPECT_EQ(error["message"], "query parameter 'mode' must be single, components or curves");
  EXPECT_EQ(error["details"]["allowed"], json({"single", "components", "curves"}));
}

// stages=true: the intermediate graphs, their edges indexing "points", as for point lists.
TEST(Image, StagesIndexTheSampledPoints) {
  Running s;
  auto c = s.client();
  const std::string png = encode(disc(), ".png");
  auto plain = c.Post("/v1/reconstruct/image?mode=single", png, "image/png");
  auto staged = c.Post("/v1/reconstruct/image?mode=single&stages=true", png, "image/png");
  ASSERT_TRUE(plain && staged);
  ASSERT_EQ(staged->status, 200) << staged->body;
  const json a = json::parse(plain->body), b = json::parse(staged->body);
  EXPECT_FALSE(a.contains("stages"));
  ASSERT_TRUE(b.contains("stages"));
  EXPECT_EQ(b["curves"], a["curves"]);
  const std::size_t n = b["points"].size();
  for (const char* key : {"boundary_complex", "enclosing_boundary", "inflated_boundary"}) {
    ASSERT_TRUE(b["stages"].contains(key)) << key;
    EXPECT_GE(b["stages"][key].size(), n / 2) << key;
    for (const auto& e : b["stages"][key]) {
      EXPECT_LT(e[0].get<std::size_t>(), n);
      EXPECT_LT(e[1].get<std::size_t>(), n);
    }
  }
  auto bad = c.Post("/v1/reconstruct/image?stages=maybe", png, "image/png");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
}

TEST(Image, OpenApiListsTheParameters) {
  Running s;
  auto c = s.client();
  auto r = c.Get("/openapi.json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  std::vector<std::string> names;
  const json doc = json::parse(r->body);
  for (const auto& p : doc["paths"]["/v1/reconstruct/image"]["post"]["parameters"]) names.push_back(p["name"]);
  EXPECT_EQ(names, (std::vector<std::string>{"method", "mode", "threshold", "invert", "largest_only", "spacing",
                                             "max_points", "canny_low", "canny_high", "seed", "stages", "times",
                                             "format", "Accept"}));
}

TEST(Image, WithoutTimesEqualPicturesGetEqualBytes) {
  Running s;
  auto c = s.client();
  const std::string png = encode(disc(), ".png");
  auto a = c.Post("/v1/reconstruct/image?times=false", png, "image/png");
  auto b = c.Post("/v1/reconstruct/image?times=false", png, "image/png");
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->status, 200) << a->body;
  const json doc = json::parse(a->body);
  EXPECT_FALSE(doc["stats"].contains("times_ms"));
  EXPECT_FALSE(doc["sampling"].contains("times_ms"));
  EXPECT_EQ(a->body, b->body);
  auto timed = c.Post("/v1/reconstruct/image", png, "image/png");
  ASSERT_TRUE(timed);
  EXPECT_TRUE(json::parse(timed->body)["sampling"].contains("times_ms"));
}

TEST(Image, ServerMaxPointsBoundsTheSamples) {
  Config cfg;
  cfg.max_points = 100;
  Running limited(cfg);
  auto l = limited.client();
  const std::string png = encode(disc(), ".png");
  auto r = l.Post("/v1/reconstruct/image?spacing=1", png, "image/png");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const json doc = json::parse(r->body);
  EXPECT_LE(doc["points"].size(), 100u);
  EXPECT_GT(doc["spacing"].get<double>(), 1.0);
  auto over = l.Post("/v1/reconstruct/image?max_points=101", png, "image/png");
  expect_error(over, 400, "invalid_parameter");
}

// The answer without what depends on the clock.
json without_times(json doc) {
  if (doc.contains("stats")) doc["stats"].erase("times_ms");
  if (doc.contains("sampling")) doc["sampling"].erase("times_ms");
  return doc;
}

// `connect2d image ARGS FILE`'s standard output.
std::string run_cli(const std::string& args, const std::string& file) {
  const std::string command = std::string("'") + CONNECT2D_CLI_BIN + "' image " + args + " '" + file + "'";
  FILE* pipe = ::popen(command.c_str(), "r");
  EXPECT_NE(pipe, nullptr) << command;
  if (pipe == nullptr) return "";
  std::string out;
  char buf[65536];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  const int status = ::pclose(pipe);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command << " exited with " << status;
  return out;
}

TEST(Image, SameJsonAsTheCommandLine) {
  cv::Mat img = disc(240, 90);
  cv::circle(img, {120, 120}, 40, cv::Scalar(0), cv::FILLED);
  cv::rectangle(img, {10, 10}, {40, 30}, cv::Scalar(255), cv::FILLED);
  const std::string png = encode(img, ".png");
  char path[] = "/tmp/connect2d_image_test_XXXXXX";
  const int fd = ::mkstemp(path);
  ASSERT_GE(fd, 0);
  ::close(fd);
  {
    std::ofstream out(path, std::ios::binary);
    out.write(png.data(), static_cast<std::streamsize>(png.size()));
  }
  Running s;
  auto c = s.client();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", ""},
      {"--spacing 3 --seed 11 --largest-only", "spacing=3&seed=11&largest_only=true"},
      {"--mode single --threshold 100 --max-points 500", "mode=single&threshold=100&max_points=500"},
      {"--method edges --canny-low 30 --canny-high 90", "method=edges&canny_low=30&canny_high=90"},
      {"--method edges --mode components", "method=edges&mode=components"},
      {"--mode curves", "mode=curves"},
      {"--format geojson", "format=geojson"},
      {"--stages --mode single", "stages=true&mode=single"},
  };
  for (const auto& [flags, query] : cases) {
    const std::string cli = run_cli(flags, path);
    auto r = c.Post("/v1/reconstruct/image" + (query.empty() ? "" : "?" + query), png, "image/png");
    ASSERT_TRUE(r) << query;
    ASSERT_EQ(r->status, 200) << query << ": " << r->body;
    const json from_cli = without_times(json::parse(cli));
    const json from_server = without_times(json::parse(r->body));
    EXPECT_GT(from_cli.contains("points") ? from_cli["points"].size() : from_cli["features"].size() * 100, 10u)
        << flags;
    EXPECT_EQ(from_server, from_cli) << flags << " / " << query;
  }
  std::remove(path);
}

}  // namespace
}  // namespace connect2d::server::test
