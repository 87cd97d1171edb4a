#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

extern char** environ;

namespace {

namespace fs = std::filesystem;

struct Outcome {
  int status = -1;  // exit status, or -1 when the process did not exit normally
  std::string out;
  std::string err;
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void spill(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::size_t line_count(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("connect2d-cli-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }

  fs::path file(const std::string& name, const std::string& content) const {
    const fs::path p = dir_ / name;
    spill(p, content);
    return p;
  }
  fs::path path(const std::string& name) const { return dir_ / name; }

  // Runs connect2d with `args`, standard input from `input`, and collects its output.
  Outcome run(const std::vector<std::string>& args, const std::string& input = "") const {
    const fs::path in = file("stdin", input);
    const fs::path out = dir_ / "stdout";
    const fs::path err = dir_ / "stderr";
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, in.c_str(), O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<std::string> storage = {CONNECT2D_CLI};
    storage.insert(storage.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& s : storage) argv.push_back(s.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    Outcome r;
    const int spawned = posix_spawn(&pid, CONNECT2D_CLI, &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (spawned != 0) {
      ADD_FAILURE() << "cannot start " << CONNECT2D_CLI;
      return r;
    }
    int wstatus = 0;
    waitpid(pid, &wstatus, 0);
    if (WIFEXITED(wstatus)) r.status = WEXITSTATUS(wstatus);
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }

  fs::path dir_;
};

const char* const kSquare = "0 0\n1 0\n1 1\n0 1\n";

TEST_F(Cli, ReconstructFilePrintsCompactJson) {
  const Outcome r = run({"reconstruct", file("square.txt", kSquare).string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty());
  EXPECT_EQ(line_count(r.out), 1u);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["curves"].size(), 1u);
  EXPECT_EQ(j["curves"][0]["indices"], nlohmann::json::parse("[0, 1, 2, 3]"));
  EXPECT_FALSE(j.contains("stages"));
}

TEST_F(Cli, ExampleStar) {
  const Outcome r = run({"reconstruct", std::string(CONNECT2D_TEST_DATA) + "/example-star.txt"});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["curves"].size(), 1u);
  EXPECT_EQ(j["curves"][0]["indices"].size(), 20u);
}

TEST_F(Cli, ExampleAnnulusHasAHole) {
  const Outcome r = run({"reconstruct", "--mode", "components", "--format", "geojson",
                         std::string(CONNECT2D_TEST_DATA) + "/example-annulus.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json g = nlohmann::json::parse(r.out);
  ASSERT_EQ(g["features"].size(), 1u) << "the hole is an inner ring of the outer boundary's Polygon";
  EXPECT_EQ(g["features"][0]["properties"]["role"], "outer");
  EXPECT_EQ(g["features"][0]["geometry"]["coordinates"].size(), 2u);
  EXPECT_EQ(g["features"][0]["properties"]["holes"].size(), 1u);
}

// A 24-bit bottom-up BMP, gray levels row by row from the top: the one format a test can write
// without an image library.
std::string bmp(const std::vector<std::vector<std::uint8_t>>& rows) {
  const std::size_t height = rows.size();
  const std::size_t width = rows.front().size();
  const std::size_t stride = (width * 3 + 3) / 4 * 4;
  std::string out(54 + stride * height, '\0');
  auto put = [&](std::size_t at, std::uint32_t v, int bytes) {
    for (int b = 0; b < bytes; ++b) out[at + b] = static_cast<char>((v >> (8 * b)) & 0xff);
  };
  out[0] = 'B';
  out[1] = 'M';
  put(2, static_cast<std::uint32_t>(out.size()), 4);
  put(10, 54, 4);
  put(14, 40, 4);
  put(18, static_cast<std::uint32_t>(width), 4);
  put(22, static_cast<std::uint32_t>(height), 4);
  put(26, 1, 2);
  put(28, 24, 2);
  for (std::size_t y = 0; y < height; ++y) {
    for (std::size_t x = 0; x < width; ++x) {
      for (int c = 0; c < 3; ++c) out[54 + (height - 1 - y) * stride + x * 3 + c] = static_cast<char>(rows[y][x]);
    }
  }
  return out;
}

// A bright square frame on black: one object with one hole, in pixel coordinates (y down).
std::string frame_bmp() {
  std::vector<std::vector<std::uint8_t>> rows(48, std::vector<std::uint8_t>(64, 0));
  for (std::size_t y = 8; y < 40; ++y) {
    for (std::size_t x = 12; x < 52; ++x) {
      if (y < 16 || y >= 32 || x < 20 || x >= 44) rows[y][x] = 255;
    }
  }
  return bmp(rows);
}

double ring_area2(const nlohmann::json& ring) {
  double sum = 0;
  for (std::size_t i = 0; i + 1 < ring.size(); ++i) {
    sum += (ring[i][0].get<double>() - ring[i + 1][0].get<double>()) * (ring[i][1].get<double>() + ring[i + 1][1].get<double>());
  }
  return sum;
}

TEST_F(Cli, ImageGeoJsonIsOnePolygonWoundAsWrittenInPixels) {
  const fs::path picture = file("frame.bmp", frame_bmp());
  const Outcome r = run({"image", "--method", "silhouette", "--format", "geojson", picture.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json g = nlohmann::json::parse(r.out);
  EXPECT_EQ(g["type"], "FeatureCollection");
  ASSERT_EQ(g["features"].size(), 1u);
  const nlohmann::json& rings = g["features"][0]["geometry"]["coordinates"];
  ASSERT_EQ(rings.size(), 2u);
  EXPECT_GT(ring_area2(rings[0]), 0) << "exterior counter-clockwise in the coordinates as written";
  EXPECT_LT(ring_area2(rings[1]), 0) << "hole clockwise in the coordinates as written";
  for (const nlohmann::json& p : rings[0]) {
    EXPECT_TRUE(p[1].get<double>() > 5 && p[1].get<double>() < 42) << "pixel rows, unflipped: " << p;
  }
  const Outcome json = run({"image", "--method", "silhouette", "--format", "json", picture.string()});
  ASSERT_EQ(json.status, 0) << json.err;
  EXPECT_TRUE(nlohmann::json::parse(json.out).contains("image"));
  EXPECT_EQ(run({"image", "--format", "svg", picture.string()}).status, 2);
}

TEST_F(Cli, StdinInput) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"reconstruct"}, {"reconstruct", "-"}}) {
    const Outcome r = run(args, "[[0,0],[1,0],[1,1],[0,1]]");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["curves"][0]["indices"].size(), 4u);
  }
}

// A file is read at its size in one go, standard input as it comes: both whole, past any buffer.
TEST_F(Cli, LargeFileAndStandardInputGiveTheSameCurve) {
  std::string text;
  constexpr int n = 9000;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * 3.14159265358979323846 * i / n;
    text += std::to_string(100 * std::cos(a)) + " " + std::to_string(60 * std::sin(a)) + "\n";
  }
  ASSERT_GT(text.size(), std::size_t{1} << 17);
  const Outcome from_file = run({"reconstruct", file("ellipse.txt", text).string()});
  const Outcome from_stdin = run({"reconstruct"}, text);
  ASSERT_EQ(from_file.status, 0) << from_file.err;
  ASSERT_EQ(from_stdin.status, 0) << from_stdin.err;
  const nlohmann::json a = nlohmann::json::parse(from_file.out), b = nlohmann::json::parse(from_stdin.out);
  EXPECT_EQ(a["stats"]["points"], n);
  EXPECT_EQ(a["curves"], b["curves"]);
  EXPECT_EQ(a["curves"][0]["indices"].size(), static_cast<std::size_t>(n));
}

TEST_F(Cli, PrettyIndents) {
  const Outcome r = run({"reconstruct", "--pretty"}, kSquare);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_GT(line_count(r.out), 10u);
  EXPECT_TRUE(nlohmann::json::accept(r.out));
}

TEST_F(Cli, StagesAddsStages) {
  const Outcome plain = run({"reconstruct"}, kSquare);
  const Outcome with = run({"reconstruct", "--stages"}, kSquare);
  ASSERT_EQ(with.status, 0) << with.err;
  EXPECT_FALSE(nlohmann::json::parse(plain.out).contains("stages"));
  const nlohmann::json j = nlohmann::json::parse(with.out);
  ASSERT_TRUE(j.contains("stages"));
  EXPECT_TRUE(j["stages"].contains("boundary_complex"));
}

TEST_F(Cli, DenoiseAddsFittedPositionsAndGeoJsonUsesThem) {
  // A noisy circle (fixed offsets): the fitted positions lie closer to it than the input.
  std::string text;
  std::vector<std::pair<double, double>> input;
  for (int k = 0; k < 120; ++k) {
    const double a = 2 * 3.14159265358979323846 * k / 120, r = 50 + ((k * 37) % 11 - 5) * 0.06;
    input.push_back({r * std::cos(a), r * std::sin(a)});
    text += std::to_string(input.back().first) + " " + std::to_string(input.back().second) + "\n";
  }
  const Outcome plain = run({"reconstruct"}, text);
  ASSERT_EQ(plain.status, 0) << plain.err;
  EXPECT_FALSE(nlohmann::json::parse(plain.out).contains("fitted"));
  const Outcome with = run({"reconstruct", "--denoise"}, text);
  ASSERT_EQ(with.status, 0) << with.err;
  const nlohmann::json j = nlohmann::json::parse(with.out);
  ASSERT_EQ(j["fitted"].size(), input.size());
  EXPECT_EQ(j["curves"], nlohmann::json::parse(plain.out)["curves"]);
  double before = 0, after = 0;
  for (std::size_t i = 0; i < input.size(); ++i) {
    before += std::abs(std::hypot(input[i].first, input[i].second) - 50);
    after += std::abs(std::hypot(j["fitted"][i][0].get<double>(), j["fitted"][i][1].get<double>()) - 50);
  }
  EXPECT_LT(after, 0.5 * before);
  const Outcome geo = run({"reconstruct", "--denoise", "--format", "geojson"}, text);
  ASSERT_EQ(geo.status, 0) << geo.err;
  const nlohmann::json ring = nlohmann::json::parse(geo.out)["features"][0]["geometry"]["coordinates"][0];
  const std::size_t first = j["curves"][0]["indices"][0];
  EXPECT_EQ(ring[0], j["fitted"][first]);
}

// A circle and two stray points: --noise decides whether they are outliers or on the curve.
TEST_F(Cli, NoiseDecidesWhetherStrayPointsAreOutliers) {
  std::string text;
  for (int k = 0; k < 200; ++k) {
    const double a = 2 * 3.14159265358979323846 * k / 200;
    text += std::to_string(100 * std::cos(a)) + " " + std::to_string(100 * std::sin(a)) + "\n";
  }
  text += "0 0\n0 260\n";
  for (const char* noise : {"", "auto"}) {
    std::vector<std::string> args = {"reconstruct"};
    if (*noise != 0) args.insert(args.end(), {"--noise", noise});
    const Outcome out = run(args, text);
    ASSERT_EQ(out.status, 0) << out.err;
    EXPECT_EQ(nlohmann::json::parse(out.out)["outliers"], nlohmann::json({200, 201})) << noise;
  }
  for (const char* noise : {"off", "100"}) {
    const Outcome out = run({"reconstruct", "--noise", noise}, text);
    ASSERT_EQ(out.status, 0) << out.err;
    const nlohmann::json j = nlohmann::json::parse(out.out);
    EXPECT_TRUE(j["outliers"].empty()) << noise;
    EXPECT_EQ(j["curves"][0]["indices"].size(), 202u) << noise;
  }
  const Outcome geo = run({"reconstruct", "--format", "geojson"}, text);
  ASSERT_EQ(geo.status, 0) << geo.err;
  const nlohmann::json features = nlohmann::json::parse(geo.out)["features"];
  EXPECT_EQ(features.back()["properties"]["role"], "outliers");
  EXPECT_EQ(features.back()["geometry"]["coordinates"], nlohmann::json::parse("[[0.0, 0.0], [0.0, 260.0]]"));
  for (const char* bad : {"loud", "0", "-1", "1e999", ""}) {
    const Outcome out = run({"reconstruct", "--noise", bad}, text);
    EXPECT_EQ(out.status, 2) << bad;
    EXPECT_NE(out.err.find("--noise"), std::string::npos) << out.err;
  }
}

TEST_F(Cli, OptionsAreApplied) {
  const Outcome r = run({"reconstruct", "--mode=components", "--delaunay", "subdiv2d"}, kSquare);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["stats"]["engine"], "subdiv2d");
}

// 79 points every 2 units along a quarter circle of radius 100: one stroke in Mode::curves.
std::string quarter_arc() {
  std::string text;
  for (int k = 0; k < 79; ++k) {
    const double t = k * 0.02;
    text += std::to_string(100 * std::cos(t)) + " " + std::to_string(100 * std::sin(t)) + "\n";
  }
  return text;
}

TEST_F(Cli, CurvesModeIsAccepted) {
  const Outcome r = run({"reconstruct", "--mode", "curves", "--no-times"}, kSquare);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  std::size_t covered = 0;
  for (const nlohmann::json& c : j["curves"]) {
    EXPECT_TRUE(c["closed"].is_boolean());
    covered += c["indices"].size();
  }
  EXPECT_EQ(covered + j["uncovered"].size(), 4u);
  EXPECT_EQ(run({"reconstruct", "--mode=curves", "--format", "geojson"}, kSquare).status, 0);
}

// Depends on the curves mode of the core: an arc is one open curve from one end to the other, in
// every output format.
TEST_F(Cli, CurvesModeArcIsOneOpenCurveInEveryFormat) {
  const fs::path arc = file("arc.txt", quarter_arc());
  const fs::path svg = path("arc.svg");
  const Outcome r = run({"reconstruct", "--mode", "curves", "--svg", svg.string(), arc.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["curves"].size(), 1u) << r.out;
  const nlohmann::json& curve = j["curves"][0];
  EXPECT_EQ(curve["closed"], false);
  std::vector<int> indices = curve["indices"].get<std::vector<int>>();
  ASSERT_EQ(indices.size(), 79u);
  if (indices.front() > indices.back()) std::reverse(indices.begin(), indices.end());
  for (int k = 0; k < 79; ++k) EXPECT_EQ(indices[static_cast<std::size_t>(k)], k) << "in order along the arc";

  const Outcome g = run({"reconstruct", "--mode", "curves", "--format", "geojson", arc.string()});
  ASSERT_EQ(g.status, 0) << g.err;
  const nlohmann::json feature = nlohmann::json::parse(g.out)["features"][0];
  EXPECT_EQ(feature["geometry"]["type"], "LineString");
  EXPECT_EQ(feature["geometry"]["coordinates"].size(), 79u);
  EXPECT_EQ(feature["properties"]["closed"], false);
  EXPECT_EQ(feature["properties"]["role"], "open");

  const std::string picture = slurp(svg);
  const std::size_t at = picture.find("<path id=\"curve-0\" class=\"curve open\"");
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(picture.substr(at, picture.find("/>", at) - at).find('Z'), std::string::npos);
  EXPECT_NE(picture.find("id=\"curve_ends\""), std::string::npos);
}

TEST_F(Cli, UnknownModeNamesTheModes) {
  const Outcome r = run({"reconstruct", "--mode", "strokes"}, kSquare);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err,
            "connect2d: invalid value 'strokes' for --mode (expected single, components or curves) "
            "(see connect2d --help)\n");
}

TEST_F(Cli, GeoJsonFormat) {
  const Outcome r = run({"reconstruct", "--format", "geojson", file("square.txt", kSquare).string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json g = nlohmann::json::parse(r.out);
  EXPECT_EQ(g["type"], "FeatureCollection");
  ASSERT_EQ(g["features"].size(), 1u);
  EXPECT_EQ(g["features"][0]["geometry"]["type"], "Polygon");
  EXPECT_EQ(g["features"][0]["geometry"]["coordinates"][0].size(), 5u);
}

TEST_F(Cli, SvgWritesAFile) {
  const fs::path svg = path("out.svg");
  const Outcome r = run({"reconstruct", "--stages", "--svg", svg.string()}, kSquare);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string text = slurp(svg);
  EXPECT_EQ(text.rfind("<svg", 0), 0u);
  EXPECT_NE(text.find("id=\"boundary_complex\""), std::string::npos);
  EXPECT_TRUE(nlohmann::json::accept(r.out)) << "JSON still goes to stdout";
}

TEST_F(Cli, OutputFile) {
  const fs::path out = path("result.json");
  const Outcome r = run({"reconstruct", "-o", out.string()}, kSquare);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(nlohmann::json::parse(slurp(out))["curves"].size(), 1u);
}

TEST_F(Cli, HelpAndVersion) {
  for (const std::vector<std::string>& args : {std::vector<std::string>{"--help"},
                                               {"-h"},
                                               {"reconstruct", "--help"},
                                               {"reconstruct", "-h"},
                                               {"--version"}}) {
    const Outcome r = run(args);
    EXPECT_EQ(r.status, 0) << args.back();
    EXPECT_FALSE(r.out.empty());
    EXPECT_TRUE(r.err.empty());
  }
  EXPECT_NE(run({"--help"}).out.find("reconstruct"), std::string::npos);
  EXPECT_NE(run({"reconstruct", "--help"}).out.find("--format"), std::string::npos);
  EXPECT_NE(run({"reconstruct", "--help"}).out.find("single|components|curves"), std::string::npos);
  EXPECT_NE(run({"reconstruct", "--help"}).out.find("open and closed curves, for strokes, scans and edge maps"),
            std::string::npos);
  EXPECT_EQ(run({"--version"}).out.rfind("connect2d ", 0), 0u);
}

TEST_F(Cli, UsageErrorsExitTwo) {
  const std::vector<std::vector<std::string>> cases = {
      {},
      {"frobnicate"},
      {"--bogus"},
      {"reconstruct", "--bogus"},
      {"reconstruct", "--mode", "sideways"},
      {"reconstruct", "--delaunay", "qhull"},
      {"reconstruct", "--format", "xml"},
      {"reconstruct", "--svg"},
      {"reconstruct", "--output"},
      {"reconstruct", "--stages=yes"},
      {"reconstruct", "a.txt", "b.txt"},
      {"reconstruct", "--svg", "-"},
  };
  for (const auto& args : cases) {
    const Outcome r = run(args, kSquare);
    const std::string shown = args.empty() ? "(none)" : args.back();
    EXPECT_EQ(r.status, 2) << shown;
    EXPECT_EQ(line_count(r.err), 1u) << shown << ": " << r.err;
    EXPECT_NE(r.err.find("see connect2d --help"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << shown;
  }
}

TEST_F(Cli, ParseErrorExitsThreeNamingFileAndLine) {
  const fs::path input = file("points.txt", "# two good points\n0 0\n1 0\n1.0 abc\n");
  const Outcome r = run({"reconstruct", input.string()});
  EXPECT_EQ(r.status, 3);
  EXPECT_EQ(line_count(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find(input.string() + ":4:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("expected two numbers"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST_F(Cli, NonFiniteInputExitsThree) {
  const Outcome r = run({"reconstruct", "-"}, "0 0\n1 0\nnan 1\n");
  EXPECT_EQ(r.status, 3);
  EXPECT_EQ(line_count(r.err), 1u);
  EXPECT_NE(r.err.find("<stdin>:3:"), std::string::npos) << r.err;
}

TEST_F(Cli, JsonErrorExitsThree) {
  const Outcome r = run({"reconstruct"}, R"({"points": [[0,0],[1,0],[0,"a"]]})");
  EXPECT_EQ(r.status, 3);
  EXPECT_EQ(line_count(r.err), 1u);
  EXPECT_NE(r.err.find("points[2][1]"), std::string::npos) << r.err;
}

TEST_F(Cli, CoreErrorsExitThree) {
  const fs::path collinear = file("line.txt", "0 0\n1 1\n2 2\n");
  const Outcome r = run({"reconstruct", collinear.string()});
  EXPECT_EQ(r.status, 3);
  EXPECT_EQ(line_count(r.err), 1u);
  EXPECT_EQ(r.err, "connect2d: " + collinear.string() + ": all points lie on one line\n");

  const Outcome few = run({"reconstruct"}, "0 0\n1 1\n");
  EXPECT_EQ(few.status, 3);
  EXPECT_NE(few.err.find("<stdin>: "), std::string::npos) << few.err;
  EXPECT_EQ(run({"reconstruct"}, "").status, 3);
}

TEST_F(Cli, IoErrorsExitFour) {
  const Outcome missing = run({"reconstruct", path("missing.txt").string()});
  EXPECT_EQ(missing.status, 4);
  EXPECT_EQ(line_count(missing.err), 1u);
  EXPECT_NE(missing.err.find("missing.txt"), std::string::npos);

  const Outcome directory = run({"reconstruct", dir_.string()});
  EXPECT_EQ(directory.status, 4) << directory.err;

  const std::string unwritable = (dir_ / "no-such-dir" / "out.json").string();
  const Outcome output = run({"reconstruct", "--output", unwritable}, kSquare);
  EXPECT_EQ(output.status, 4);
  EXPECT_EQ(line_count(output.err), 1u);
  EXPECT_NE(output.err.find(unwritable), std::string::npos);

  const Outcome svg = run({"reconstruct", "--svg", (dir_ / "no-such-dir" / "x.svg").string()}, kSquare);
  EXPECT_EQ(svg.status, 4);
}

}  // namespace
