// `connect2d video` on a video generated at test time (MJPG in AVI, which OpenCV writes and reads
// without external codecs): a filled shape moving and changing shape over a static background.
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "pictures.hpp"
#include "spawn.hpp"

namespace {

using namespace connect2d::test_pictures;
using connect2d::test_cli::CliTest;
using connect2d::test_cli::Outcome;
using connect2d::test_cli::slurp;

constexpr int kWidth = 320;
constexpr int kHeight = 240;
constexpr int kFrames = 40;
constexpr double kFps = 25;

// The shape in frame i of n: an ellipse that moves right along a wave, breathes and turns.
Polygon shape(int i, int n) {
  const double t = static_cast<double>(i) / n;
  const cv::Point2d c(kWidth * (0.25 + 0.5 * t), kHeight * (0.5 + 0.15 * std::sin(2 * M_PI * t)));
  const double a = kWidth * 0.12 * (1 + 0.3 * std::sin(4 * M_PI * t));
  const double b = kHeight * 0.15 * (1 + 0.3 * std::cos(2 * M_PI * t));
  const double turn = M_PI * t;
  Polygon p;
  for (int k = 0; k < 360; ++k) {
    const double u = 2 * M_PI * k / 360;
    const double x = a * std::cos(u);
    const double y = b * std::sin(u);
    p.push_back(
        {c.x + x * std::cos(turn) - y * std::sin(turn), c.y + x * std::sin(turn) + y * std::cos(turn)});
  }
  return p;
}

cv::Mat background() {
  cv::Mat bg(kHeight, kWidth, CV_8UC3);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      bg.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<std::uint8_t>(40 + 30 * x / kWidth),
                                         static_cast<std::uint8_t>(50 + 20 * y / kHeight),
                                         static_cast<std::uint8_t>(60 + ((x / 16 + y / 16) % 2) * 15));
    }
  }
  return bg;
}

// Writes the video; `coverage` draws anti-aliased by area (slower), otherwise hard-edged.
bool write_video(const std::string& path, int frames, bool coverage = true) {
  cv::VideoWriter writer(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), kFps, {kWidth, kHeight}, true);
  if (!writer.isOpened()) return false;
  const cv::Mat bg = background();
  for (int i = 0; i < frames; ++i) {
    cv::Mat f = bg.clone();
    fill(f, shape(i, frames), cv::Scalar(210, 220, 230), coverage ? Render::coverage : Render::hard);
    writer.write(f);
  }
  return true;
}

struct Frame {
  long long frame = -1;
  double time_ms = -1;
  std::size_t curves = 0;
  double area = 0;  // of the largest curve
  cv::Point2d centroid;
};

Frame parse_frame(const std::string& line) {
  const nlohmann::json j = nlohmann::json::parse(line);
  Frame f;
  f.frame = j.at("frame").get<long long>();
  f.time_ms = j.at("time_ms").get<double>();
  f.curves = j.at("curves").size();
  const nlohmann::json& points = j.at("points");
  for (const nlohmann::json& c : j.at("curves")) {
    EXPECT_TRUE(c.at("closed").get<bool>());
    Polygon p;
    for (const nlohmann::json& i : c.at("indices")) {
      const nlohmann::json& q = points.at(i.get<std::size_t>());
      p.push_back({q.at(0).get<double>(), q.at(1).get<double>()});
    }
    double twice = 0;
    cv::Point2d m(0, 0);
    for (std::size_t k = 0; k < p.size(); ++k) {
      const cv::Point2d& u = p[k];
      const cv::Point2d& v = p[(k + 1) % p.size()];
      const double cross = u.x * v.y - v.x * u.y;
      twice += cross;
      m += (u + v) * cross;
    }
    const double area = std::abs(twice) / 2;
    if (area > f.area && twice != 0) {
      f.area = area;
      f.centroid = m * (1.0 / (3 * twice));
    }
  }
  return f;
}

std::vector<Frame> parse_lines(const std::string& text) {
  std::vector<Frame> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) {
      ADD_FAILURE() << "last line not terminated";
      break;
    }
    out.push_back(parse_frame(text.substr(pos, end - pos)));
    pos = end + 1;
  }
  return out;
}

cv::Point2d centroid_of(const Polygon& p) {
  double twice = 0;
  cv::Point2d m(0, 0);
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double cross = p[k].x * p[(k + 1) % p.size()].y - p[(k + 1) % p.size()].x * p[k].y;
    twice += cross;
    m += (p[k] + p[(k + 1) % p.size()]) * cross;
  }
  return m * (1.0 / (3 * twice));
}

class Video : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    video_ = path("moving.avi").string();
    ASSERT_TRUE(write_video(video_, kFrames)) << "cannot write an MJPG video";
    ASSERT_TRUE(cv::imwrite(path("empty.png").string(), background()));
  }

  // Runs `connect2d video` into out.ndjson and returns its frames.
  std::vector<Frame> run_video(std::vector<std::string> args, Outcome* outcome = nullptr) {
    std::vector<std::string> all = {"video", video_, "--out", path("out.ndjson").string(), "--quiet"};
    all.insert(all.end(), args.begin(), args.end());
    const Outcome r = run(all);
    if (outcome != nullptr) *outcome = r;
    EXPECT_EQ(r.status, 0) << r.err;
    return parse_lines(slurp(path("out.ndjson")));
  }

  // Every frame from `first` to `last` - 1 in order, with the drawn shape as its largest curve.
  void expect_shapes(const std::vector<Frame>& frames, int first, int last, double area_tolerance = 0.10,
                     double centroid_tolerance = 3.0) {
    ASSERT_EQ(frames.size(), static_cast<std::size_t>(last - first));
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const Frame& f = frames[k];
      const int i = first + static_cast<int>(k);
      SCOPED_TRACE("frame " + std::to_string(i));
      EXPECT_EQ(f.frame, i);
      EXPECT_NEAR(f.time_ms, i * 1000.0 / kFps, 1e-3);
      const Polygon truth = shape(i, kFrames);
      const double area = polygon_area(truth);
      EXPECT_NEAR(f.area, area, area_tolerance * area);
      const cv::Point2d c = centroid_of(truth);
      EXPECT_LT(std::hypot(f.centroid.x - c.x, f.centroid.y - c.y), centroid_tolerance);
    }
  }

  std::string video_;
};

TEST_F(Video, ThresholdEveryFrameInOrder) {
  const std::vector<Frame> frames = run_video({"--threshold", "150"});
  expect_shapes(frames, 0, kFrames, 0.03, 0.5);
  for (const Frame& f : frames) EXPECT_EQ(f.curves, 1u);
}

TEST_F(Video, BackgroundSubtractionFromTheMedianBackground) {
  expect_shapes(run_video({}), 0, kFrames);
}

TEST_F(Video, BackgroundSubtractionFromAnImageOfTheEmptyScene) {
  expect_shapes(run_video({"--background", path("empty.png").string()}), 0, kFrames);
}

TEST_F(Video, BackgroundSubtractionLearningFromScratch) {
  // Without a starting model the first frame is all background, and a uniform object is slowly
  // absorbed; every frame is still there, in order.
  const std::vector<Frame> frames = run_video({"--background", "none"});
  ASSERT_EQ(frames.size(), static_cast<std::size_t>(kFrames));
  for (int i = 0; i < kFrames; ++i) EXPECT_EQ(frames[static_cast<std::size_t>(i)].frame, i);
  EXPECT_EQ(frames[0].curves, 0u);
}

TEST_F(Video, StartAndEnd) {
  expect_shapes(run_video({"--threshold", "150", "--start", "10", "--end", "20"}), 10, 20, 0.03, 0.5);
  expect_shapes(run_video({"--start", "33"}), 33, kFrames);
  expect_shapes(run_video({"--threshold", "150", "--end", "5"}), 0, 5, 0.03, 0.5);
  // A range past the end gives nothing, not an error.
  EXPECT_TRUE(run_video({"--threshold", "150", "--start", "38", "--end", "100"}).size() == 2u);
}

TEST_F(Video, ThreadsDoNotChangeTheOutput) {
  run_video({"--threads", "1"});
  const std::string one = slurp(path("out.ndjson"));
  run_video({"--threads", "3"});
  EXPECT_EQ(slurp(path("out.ndjson")), one);
}

TEST_F(Video, CurvesModeIsAccepted) {
  const std::vector<Frame> frames = run_video(
      {"--threshold", "150", "--mode", "curves", "--end", "3", "--overlay", path("overlay.avi").string()});
  EXPECT_EQ(frames.size(), 3u);
  EXPECT_NE(slurp(path("out.ndjson")).find("\"closed\":"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(path("overlay.avi")));
  const Outcome bad = run({"video", video_, "--out", path("bad.ndjson").string(), "--mode", "strokes"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("(expected single, components or curves)"), std::string::npos) << bad.err;
}

TEST_F(Video, StandardOutput) {
  const Outcome r = run({"video", video_, "--out", "-", "--threshold", "150", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(parse_lines(r.out).size(), static_cast<std::size_t>(kFrames));
  EXPECT_TRUE(r.err.empty());
}

TEST_F(Video, ProgressAndSummaryOnStandardError) {
  Outcome r;
  std::vector<std::string> args = {"video",       video_, "--out", path("out.ndjson").string(),
                                   "--threshold", "150"};
  r = run(args);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("40 frames in"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("fps"), std::string::npos) << r.err;
}

TEST_F(Video, Overlay) {
  Outcome r;
  const std::vector<std::string> args = {
      "video",       video_, "--out", path("out.ndjson").string(), "--overlay", path("overlay.mp4").string(),
      "--threshold", "150"};
  r = run(args);
  ASSERT_EQ(r.status, 0) << r.err;
  // mp4v when the video I/O has it, otherwise MJPG next to it (and a note on stderr).
  std::string written = path("overlay.mp4").string();
  if (!std::filesystem::exists(written)) {
    written = path("overlay.avi").string();
    EXPECT_NE(r.err.find("MJPG"), std::string::npos) << r.err;
  }
  cv::VideoCapture check(written);
  ASSERT_TRUE(check.isOpened()) << written;
  int frames = 0;
  cv::Mat f;
  while (check.read(f)) {
    EXPECT_EQ(f.cols, kWidth);
    EXPECT_EQ(f.rows, kHeight);
    ++frames;
  }
  EXPECT_EQ(frames, kFrames);
}

TEST_F(Video, InterruptLeavesACompleteFile) {
  const std::string longer = path("long.avi").string();
  ASSERT_TRUE(write_video(longer, 600, false));
  const std::string out = path("out.ndjson").string();
  const pid_t pid = start({"video", longer, "--out", out, "--threads", "1", "--quiet"});
  ASSERT_GT(pid, 0);
  // Wait for the first frames to be written, then press Ctrl-C.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    const std::string text = slurp(out);
    if (std::count(text.begin(), text.end(), '\n') >= 5) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, SIGINT);
  const Outcome r = wait(pid);
  EXPECT_TRUE(r.status == 130 || r.status == 0) << r.status << " " << r.err;
  const std::string text = slurp(out);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  const std::vector<Frame> frames = parse_lines(text);
  ASSERT_GE(frames.size(), 5u);
  for (std::size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(frames[i].frame, static_cast<long long>(i));
  if (r.status == 130) {
    EXPECT_LT(frames.size(), 600u);
  }
}

TEST_F(Video, Errors) {
  const std::string out = path("out.ndjson").string();
  EXPECT_EQ(run({"video", path("missing.avi").string(), "--out", out}).status, 4);
  connect2d::test_cli::spill(path("text.avi"), "not a video\n");
  // Probing an unknown file loads GStreamer plugins, some of which leak (libusb); that is not ours
  // to report when this runs under LeakSanitizer.
  const Outcome bad =
      run({"video", path("text.avi").string(), "--out", out}, "", {"LSAN_OPTIONS=detect_leaks=0"});
  EXPECT_EQ(bad.status, 3) << bad.err;
  EXPECT_EQ(run({"video", video_}).status, 2);  // no --out
  EXPECT_EQ(run({"video", video_, "--out", out, "--start", "5", "--end", "5"}).status, 2);
  EXPECT_EQ(run({"video", video_, "--out", out, "--threshold", "100", "--background", "none"}).status, 2);
  EXPECT_EQ(run({"video", video_, "--out", out, "--threads", "0"}).status, 2);
  EXPECT_EQ(run({"video", video_, "--out", out, "--spacing", "0.1"}).status, 2);
  EXPECT_EQ(run({"video", video_, "--out", path("no/such/dir/out.ndjson").string()}).status, 4);
  const Outcome help = run({"video", "--help"});
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("--overlay"), std::string::npos);
  EXPECT_NE(help.out.find("--server URL"), std::string::npos);
  EXPECT_NE(help.out.find("CONNECT2D_SERVER"), std::string::npos);
}

// Each line says the frame's size, gives the curves as the image JSON does (indices into "points")
// with a role each, and its coordinates as the reconstruction has them (they were rounded to 3
// decimals).
TEST_F(Video, LinesCarryTheFrameSizeRolesAndExactCoordinates) {
  run_video({"--threshold", "150", "--end", "5"});
  const std::string text = slurp(path("out.ndjson"));
  bool finer_than_milli = false;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const nlohmann::json j = nlohmann::json::parse(line);
    EXPECT_EQ(j.at("width"), kWidth);
    EXPECT_EQ(j.at("height"), kHeight);
    ASSERT_FALSE(j.at("curves").empty()) << line;
    for (const nlohmann::json& c : j.at("curves")) {
      EXPECT_EQ(c.at("role"), "outer") << line;
      for (const nlohmann::json& i : c.at("indices")) EXPECT_LT(i.get<std::size_t>(), j.at("points").size());
    }
    for (const nlohmann::json& q : j.at("points")) {
      const double x = q.at(0).get<double>();
      if (std::abs(x * 1000 - std::round(x * 1000)) > 1e-6) finer_than_milli = true;
    }
  }
  EXPECT_TRUE(finer_than_milli) << text.substr(0, 400);
}

// Parts split with --start/--end used to differ from a whole run on every line (each part's
// background model learnt from its own first frame on): with models restarted every 10 frames and
// warmed up on the 4 before, three parts joined are the whole run, byte for byte.
TEST_F(Video, PartsJoinIntoTheWholeRun) {
  const std::vector<std::string> model = {"--reset-every", "10", "--warm-up", "4", "--quiet"};
  auto lines = [&](std::vector<std::string> range, const std::string& name) {
    std::vector<std::string> args = {"video", video_, "--out", path(name).string()};
    args.insert(args.end(), model.begin(), model.end());
    args.insert(args.end(), range.begin(), range.end());
    const Outcome r = run(args);
    EXPECT_EQ(r.status, 0) << r.err;
    return slurp(path(name));
  };
  const std::string whole = lines({}, "whole.ndjson");
  ASSERT_EQ(std::count(whole.begin(), whole.end(), '\n'), kFrames);
  // Cuts inside a block, inside a warm-up (frames 26-29 warm the model of block 30) and at its end.
  const std::string joined = lines({"--end", "13"}, "a.ndjson") + lines({"--start", "13", "--end", "27"}, "b.ndjson") +
                             lines({"--start", "27"}, "c.ndjson");
  EXPECT_EQ(joined, whole);
  expect_shapes(parse_lines(whole), 0, kFrames);
  EXPECT_EQ(run({"video", video_, "--out", path("x.ndjson").string(), "--reset-every", "10", "--warm-up", "10"}).status, 2);
}

// `--overlay /nonexistent/x.mp4` used to fail only on the first frame written, after the background
// estimate, with a dozen lines of OpenCV and GStreamer errors and a partial NDJSON left behind.
TEST_F(Video, OverlayPathCheckedBeforeAnyWork) {
  const std::string out = path("out.ndjson").string();
  const Outcome missing = run({"video", video_, "--out", out, "--overlay", path("no/such/dir/x.mp4").string()});
  EXPECT_EQ(missing.status, 4) << missing.err;
  EXPECT_EQ(std::count(missing.err.begin(), missing.err.end(), '\n'), 1) << missing.err;
  EXPECT_NE(missing.err.find("no/such/dir"), std::string::npos) << missing.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// A .gif overlay was silently written as MJPG to a .avi next to it, overwriting that file.
TEST_F(Video, OverlayExtensionWithoutAWriterIsRefused) {
  const std::string out = path("out.ndjson").string();
  connect2d::test_cli::spill(path("o.avi"), "keep");
  const Outcome gif = run({"video", video_, "--out", out, "--threshold", "150", "--overlay", path("o.gif").string()});
  EXPECT_EQ(gif.status, 2) << gif.err;
  EXPECT_NE(gif.err.find(".gif"), std::string::npos) << gif.err;
  EXPECT_EQ(slurp(path("o.avi")), "keep");
  EXPECT_FALSE(std::filesystem::exists(path("o.gif")));
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST_F(Video, InvertNeedsThreshold) {
  const Outcome r = run({"video", video_, "--out", path("out.ndjson").string(), "--invert"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--invert needs --threshold"), std::string::npos) << r.err;
  EXPECT_EQ(run({"video", video_, "--out", path("out.ndjson").string(), "--invert", "--threshold", "100",
                 "--quiet"}).status, 0);
}

// The background estimate takes seconds on a long video: it is announced before it starts, its end
// is reported, and nothing but our own lines reaches stderr.
TEST_F(Video, BackgroundEstimateIsAnnounced) {
  const Outcome r = run({"video", video_, "--out", path("out.ndjson").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.rfind("connect2d video: ", 0), 0u) << r.err;
  std::istringstream lines(r.err);
  for (std::string line; std::getline(lines, line);) EXPECT_EQ(line.rfind("connect2d video: ", 0), 0u) << line;
  const std::size_t announced = r.err.find("estimating the background from 25 frames");
  const std::size_t estimated = r.err.find("background estimated from 25 frames in ");
  EXPECT_NE(announced, std::string::npos) << r.err;
  EXPECT_LT(announced, estimated) << r.err;
  EXPECT_LT(estimated, r.err.find(" 40 frames in ")) << r.err;
}

// The estimate is made once with --save-background; a run (or a part) started from it with
// --background gives the lines of a run that estimates it, byte for byte.
TEST_F(Video, SavedBackgroundGivesTheLinesOfARunThatEstimatesIt) {
  const std::string whole = (run_video({}), slurp(path("out.ndjson")));
  const std::string saved = path("background.png").string();
  const Outcome estimate = run({"video", video_, "--save-background", saved});
  ASSERT_EQ(estimate.status, 0) << estimate.err;
  EXPECT_NE(estimate.err.find("wrote the background to " + saved), std::string::npos) << estimate.err;
  const cv::Mat background = cv::imread(saved, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(background.type(), CV_8UC3);
  EXPECT_EQ(background.size(), cv::Size(kWidth, kHeight));
  EXPECT_FALSE(std::filesystem::exists(path("out.ndjson.partial")));

  run_video({"--background", saved});
  EXPECT_EQ(slurp(path("out.ndjson")), whole);
  // Saving while processing gives the same file and the same lines.
  const std::string again = path("again.png").string();
  run_video({"--save-background", again});
  EXPECT_EQ(slurp(path("out.ndjson")), whole);
  EXPECT_EQ(slurp(again), slurp(saved));
  // A part started from it, as the Kubernetes Job runs parts, is that part of the whole run.
  const std::vector<std::string> model = {"--reset-every", "10", "--warm-up", "4"};
  std::vector<std::string> all = model;
  run_video(all);
  const std::string blocks = slurp(path("out.ndjson"));
  all.insert(all.end(), {"--start", "17", "--background", saved});
  run_video(all);
  const std::string part = slurp(path("out.ndjson"));
  ASSERT_FALSE(part.empty());
  EXPECT_EQ(blocks.substr(blocks.size() - part.size()), part);
  EXPECT_EQ(std::count(part.begin(), part.end(), '\n'), kFrames - 17);
}

TEST_F(Video, SaveBackgroundRefusesWhatItCannotWrite) {
  const Outcome jpeg = run({"video", video_, "--save-background", path("b.jpg").string()});
  EXPECT_EQ(jpeg.status, 2) << jpeg.err;
  EXPECT_NE(jpeg.err.find("must be a .png"), std::string::npos) << jpeg.err;
  const Outcome threshold =
      run({"video", video_, "--save-background", path("b.png").string(), "--threshold", "150"});
  EXPECT_EQ(threshold.status, 2) << threshold.err;
  const Outcome none = run({"video", video_, "--save-background", path("b.png").string(), "--background", "none"});
  EXPECT_EQ(none.status, 2) << none.err;
  const Outcome no_dir = run({"video", video_, "--save-background", path("no/dir/b.png").string()});
  EXPECT_EQ(no_dir.status, 4) << no_dir.err;
  EXPECT_NE(no_dir.err.find("no/dir"), std::string::npos) << no_dir.err;
  const Outcome neither = run({"video", video_});
  EXPECT_EQ(neither.status, 2) << neither.err;
  EXPECT_NE(neither.err.find("--out FILE is required"), std::string::npos) << neither.err;
  EXPECT_FALSE(std::filesystem::exists(path("b.png")));
}

// --format geojson: every line an RFC 7946 FeatureCollection with the frame's members, a Polygon
// per outer boundary through the same points as the JSON line's curve, closed and
// counter-clockwise as written.
TEST_F(Video, GeoJsonLinesAreFeatureCollectionsOfTheSameCurves) {
  const std::vector<std::string> args = {"--threshold", "150", "--end", "8"};
  run_video(args);
  const std::string json_text = slurp(path("out.ndjson"));
  std::vector<std::string> geo_args = {"video", video_, "--out", path("geo.ndjson").string(), "--quiet",
                                       "--format", "geojson"};
  geo_args.insert(geo_args.end(), args.begin(), args.end());
  const Outcome geo = run(geo_args);
  ASSERT_EQ(geo.status, 0) << geo.err;
  const std::string geo_text = slurp(path("geo.ndjson"));
  std::istringstream json_lines(json_text);
  std::istringstream geo_lines(geo_text);
  std::string json_line;
  std::string geo_line;
  int frames = 0;
  while (std::getline(json_lines, json_line)) {
    ASSERT_TRUE(std::getline(geo_lines, geo_line));
    const nlohmann::json j = nlohmann::json::parse(json_line);
    const nlohmann::json g = nlohmann::json::parse(geo_line);
    SCOPED_TRACE("frame " + std::to_string(frames));
    EXPECT_EQ(g.at("type"), "FeatureCollection");
    for (const char* key : {"frame", "time_ms", "width", "height"}) EXPECT_EQ(g.at(key), j.at(key)) << key;
    ASSERT_EQ(g.at("features").size(), j.at("curves").size());
    for (std::size_t k = 0; k < j.at("curves").size(); ++k) {
      const nlohmann::json& curve = j.at("curves")[k];
      const nlohmann::json& feature = g.at("features")[k];
      EXPECT_EQ(feature.at("type"), "Feature");
      EXPECT_EQ(feature.at("geometry").at("type"), "Polygon");
      const nlohmann::json& ring = feature.at("geometry").at("coordinates").at(0);
      ASSERT_EQ(ring.size(), curve.at("indices").size() + 1);
      EXPECT_EQ(ring.front(), ring.back());
      double twice_area = 0;
      for (std::size_t i = 0; i + 1 < ring.size(); ++i) {
        twice_area += ring[i][0].get<double>() * ring[i + 1][1].get<double>() -
                      ring[i + 1][0].get<double>() * ring[i][1].get<double>();
      }
      EXPECT_GT(twice_area, 0);
      // The same points, each ring position one of the curve's.
      std::vector<nlohmann::json> expected;
      for (const nlohmann::json& i : curve.at("indices")) expected.push_back(j.at("points")[i.get<std::size_t>()]);
      std::vector<nlohmann::json> written(ring.begin(), ring.end() - 1);
      std::sort(expected.begin(), expected.end());
      std::sort(written.begin(), written.end());
      EXPECT_EQ(written, expected);
    }
    ++frames;
  }
  EXPECT_EQ(frames, 8);
  EXPECT_FALSE(std::getline(geo_lines, geo_line));
#ifdef CONNECT2D_GEOJSON_CONSUMER
  // As a GIS reads them: valid geometries, windings, the union's area.
  const std::string report = path("consumer.txt").string();
  const int status = std::system((std::string(CONNECT2D_GEOJSON_CONSUMER) + " --lines " + path("geo.ndjson").string() +
                                  " > " + report + " 2>&1")
                                     .c_str());
  const std::string said = slurp(report);
  ASSERT_TRUE(WIFEXITED(status)) << said;
  if (WEXITSTATUS(status) == 77) {
    std::printf("shapely not found: the GeoJSON lines were not read by it\n");
  } else {
    EXPECT_EQ(WEXITSTATUS(status), 0) << said;
    EXPECT_EQ(std::count(said.begin(), said.end(), '\n'), 8) << said;
  }
#endif
}

#ifdef CONNECT2D_SERVER_BIN

// A connect2d-server on a free port for the test, stopped at the end.
class Daemon {
 public:
  Daemon(const std::filesystem::path& log, const std::vector<std::string>& extra = {}) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<std::string> storage = {CONNECT2D_SERVER_BIN, "--port", "0", "--log-format", "json"};
    storage.insert(storage.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (std::string& a : storage) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, CONNECT2D_SERVER_BIN, &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
    if (pid_ <= 0) return;
    // The first log line is {"address":"http://127.0.0.1:PORT","event":"listening",...}.
    const std::regex address("\"address\":\"(http://[^\"]*:[0-9]+)\"");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline) {
      const std::string text = slurp(log);
      const std::size_t eol = text.find('\n');
      std::smatch m;
      const std::string first = text.substr(0, eol);
      if (eol != std::string::npos && std::regex_search(first, m, address)) {
        url_ = m[1];
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  ~Daemon() { stop(); }
  void stop() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
  }
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  const std::string& url() const { return url_; }

 private:
  pid_t pid_ = -1;
  std::string url_;
};

// A port nothing listens on: bound for a moment to get a free one, then closed.
std::string dead_url() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  int port = 1;
  if (fd >= 0 && ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0) {
    port = ntohs(a.sin_port);
  }
  if (fd >= 0) ::close(fd);
  return "http://127.0.0.1:" + std::to_string(port);
}

class RemoteVideo : public Video {
 protected:
  // Same frames, same curve counts, largest curves' areas within `tolerance`.
  static void expect_similar(const std::vector<Frame>& local, const std::vector<Frame>& remote,
                             double tolerance) {
    ASSERT_EQ(remote.size(), local.size());
    for (std::size_t k = 0; k < local.size(); ++k) {
      SCOPED_TRACE("frame " + std::to_string(k));
      EXPECT_EQ(remote[k].frame, local[k].frame);
      EXPECT_NEAR(remote[k].time_ms, local[k].time_ms, 1e-3);
      EXPECT_EQ(remote[k].curves, local[k].curves);
      EXPECT_NEAR(remote[k].area, local[k].area, tolerance * local[k].area);
    }
  }
};

TEST_F(RemoteVideo, ThresholdMatchesTheLocalMode) {
  const Daemon daemon(path("server.log"));
  ASSERT_FALSE(daemon.url().empty()) << slurp(path("server.log"));
  const std::vector<Frame> local = run_video({"--threshold", "150"});
  const std::vector<Frame> remote = run_video({"--threshold", "150", "--server", daemon.url()});
  expect_shapes(remote, 0, kFrames, 0.03, 0.5);
  expect_similar(local, remote, 0.02);
}

TEST_F(RemoteVideo, BackgroundSubtractionWithFailover) {
  const Daemon daemon(path("server.log"));
  ASSERT_FALSE(daemon.url().empty()) << slurp(path("server.log"));
  const std::vector<Frame> local = run_video({});
  // One of the two servers is down: every frame still arrives, in order, from the other one.
  const std::vector<Frame> remote =
      run_video({"--server", dead_url(), "--server", daemon.url(), "--threads", "3"});
  expect_shapes(remote, 0, kFrames);
  expect_similar(local, remote, 0.02);
}

TEST_F(RemoteVideo, EmptyFramesHaveNoCurves) {
  const Daemon daemon(path("server.log"));
  ASSERT_FALSE(daemon.url().empty()) << slurp(path("server.log"));
  // Without a starting model the first frame is all background: no curves, and no error.
  const std::vector<Frame> frames = run_video({"--background", "none", "--end", "5", "--server", daemon.url()});
  ASSERT_EQ(frames.size(), 5u);
  EXPECT_EQ(frames[0].curves, 0u);
  EXPECT_EQ(slurp(path("out.ndjson")).find("error"), std::string::npos);
}

TEST_F(RemoteVideo, ServersFromTheEnvironmentAndStartEnd) {
  const Daemon daemon(path("server.log"));
  ASSERT_FALSE(daemon.url().empty()) << slurp(path("server.log"));
  const Outcome r = run({"video", video_, "--out", path("out.ndjson").string(), "--quiet", "--threshold", "150",
                         "--start", "10", "--end", "20"},
                        "", {"CONNECT2D_SERVER=" + daemon.url() + "/, " + dead_url()});
  ASSERT_EQ(r.status, 0) << r.err;
  expect_shapes(parse_lines(slurp(path("out.ndjson"))), 10, 20, 0.03, 0.5);
}

TEST_F(RemoteVideo, Token) {
  const Daemon daemon(path("server.log"), {"--token", "s3cret"});
  ASSERT_FALSE(daemon.url().empty()) << slurp(path("server.log"));
  const std::string out = path("out.ndjson").string();
  const Outcome refused = run({"video", video_, "--out", out, "--quiet", "--server", daemon.url()});
  EXPECT_EQ(refused.status, 4);
  EXPECT_NE(refused.err.find("401"), std::string::npos) << refused.err;
  EXPECT_TRUE(slurp(path("out.ndjson")).empty());
  const Outcome ok = run({"video", video_, "--out", out, "--quiet", "--threshold", "150", "--server", daemon.url()},
                         "", {"CONNECT2D_TOKEN=s3cret"});
  ASSERT_EQ(ok.status, 0) << ok.err;
  expect_shapes(parse_lines(slurp(path("out.ndjson"))), 0, kFrames, 0.03, 0.5);
  const Outcome flag = run({"video", video_, "--out", out, "--quiet", "--threshold", "150", "--end", "3",
                            "--server", daemon.url(), "--token", "s3cret"});
  EXPECT_EQ(flag.status, 0) << flag.err;
}

TEST_F(RemoteVideo, ServerGoneMidwayLeavesACompleteFile) {
  const std::string longer = path("long.avi").string();
  ASSERT_TRUE(write_video(longer, 400, false));
  Daemon daemon(path("server.log"));
  ASSERT_FALSE(daemon.url().empty()) << slurp(path("server.log"));
  const std::string out = path("out.ndjson").string();
  const pid_t pid = start({"video", longer, "--out", out, "--threshold", "150", "--threads", "2", "--quiet",
                           "--server", daemon.url()});
  ASSERT_GT(pid, 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    const std::string text = slurp(out);
    if (std::count(text.begin(), text.end(), '\n') >= 5) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  daemon.stop();
  const Outcome r = wait(pid);
  const std::string text = slurp(out);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  const std::vector<Frame> frames = parse_lines(text);
  for (std::size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(frames[i].frame, static_cast<long long>(i));
  if (frames.size() < 400u) {
    EXPECT_EQ(r.status, 4) << r.err;
    EXPECT_NE(r.err.find("no server answered"), std::string::npos) << r.err;
  } else {
    EXPECT_EQ(r.status, 0) << r.err;  // it finished before the server went away
  }
}

TEST_F(RemoteVideo, NoServerAnswers) {
  const std::string out = path("out.ndjson").string();
  const Outcome r = run({"video", video_, "--out", out, "--quiet", "--threshold", "150", "--server", dead_url(),
                         "--server", dead_url()});
  EXPECT_EQ(r.status, 4);
  EXPECT_NE(r.err.find("no server answered"), std::string::npos) << r.err;
  EXPECT_TRUE(slurp(path("out.ndjson")).empty());
  EXPECT_EQ(run({"video", video_, "--out", out, "--server", "127.0.0.1:8080"}).status, 2);
  EXPECT_EQ(run({"video", video_, "--out", out, "--server", "http://localhost", "--server-timeout", "0"}).status, 2);
  EXPECT_EQ(run({"video", video_, "--out", out, "--token", "x"}).status, 2);
}

#endif  // CONNECT2D_SERVER_BIN

}  // namespace
