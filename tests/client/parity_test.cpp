// The command line's remote mode: `connect2d reconstruct` and `connect2d image` with --server give
// the same output as without it, byte for byte with --no-times (JSON, GeoJSON, SVG); the same exit
// statuses for bad input; and `connect2d health`.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "connect2d/testing/daemon.hpp"
#include "connect2d/testing/shapes.hpp"
#include "pictures.hpp"
#include "spawn.hpp"
#include "stub.hpp"

namespace {

using connect2d::test_cli::CliTest;
using connect2d::test_cli::Outcome;
using connect2d::test_cli::slurp;
using connect2d::test_cli::spill;
using connect2d::test_client::dead_url;
using connect2d::testing::Daemon;
using namespace connect2d::test_pictures;

const std::string kData = CONNECT2D_TEST_DATA;

class Parity : public CliTest {
 protected:
  static void SetUpTestSuite() { daemon_ = std::make_unique<Daemon>(CONNECT2D_SERVER_BINARY); }
  static void TearDownTestSuite() { daemon_.reset(); }

  void SetUp() override {
    CliTest::SetUp();
    // Many points along a curve with coinciding ones, written with all their digits, a header and
    // comments: what the text parser reads must be what the server gets.
    connect2d::testing::Sample s = connect2d::testing::dense_curve(3000, 11);
    std::string text = "x y\n# generated\n";
    char line[96];
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      const connect2d::Point& p = s.points[i % 2900];
      std::snprintf(line, sizeof line, "%.17g, %.17g\r\n", p.x / 7, p.y / 3);
      text += line;
    }
    spill(path("dense.txt"), text);

    cv::Mat image(200, 260, CV_8UC3, cv::Scalar(30, 40, 50));
    fill(image, disc({90, 100}, 60), cv::Scalar(230, 230, 230));
    fill(image, disc({90, 100}, 22), cv::Scalar(30, 40, 50));
    fill(image, star({200, 90}, 45, 20, 5), cv::Scalar(220, 240, 200));
    spill(path("shapes.png"), encode(image));
    spill(path("shapes.bmp"), encode(image, ".bmp"));
    cv::Mat light(120, 160, CV_8UC1, cv::Scalar(235));
    fill(light, regular_polygon({80, 60}, 40, 6), cv::Scalar(20));
    spill(path("dark.jpg"), encode(light, ".jpg"));
  }

  // Replaces "{svg}" and "{out}" with files of the mode's own.
  std::vector<std::string> with_files(std::vector<std::string> args, const std::string& mode) const {
    for (std::string& a : args) {
      if (a == "{svg}") a = path(mode + ".svg").string();
      if (a == "{out}") a = path(mode + ".out").string();
      if (a.rfind("{dir}/", 0) == 0) a = path(a.substr(6)).string();
    }
    return args;
  }

  // Runs `args` locally and with --server; both must succeed (or fail) alike and write the same bytes.
  void expect_parity(const std::vector<std::string>& args, const std::string& input = "") {
    SCOPED_TRACE(::testing::PrintToString(args));
    std::vector<std::string> local = with_files(args, "local");
    std::vector<std::string> remote = with_files(args, "remote");
    local.push_back("--no-times");
    remote.insert(remote.end(), {"--no-times", "--server", daemon_->url()});
    std::remove(path("local.svg").c_str());
    std::remove(path("remote.svg").c_str());
    std::remove(path("local.out").c_str());
    std::remove(path("remote.out").c_str());
    const Outcome l = run(local, input);
    const Outcome r = run(remote, input);
    ASSERT_EQ(l.status, 0) << l.err;
    EXPECT_EQ(r.status, l.status) << r.err;
    EXPECT_EQ(r.err, l.err);
    EXPECT_EQ(r.out, l.out);
    EXPECT_EQ(slurp(path("remote.svg")), slurp(path("local.svg")));
    EXPECT_EQ(slurp(path("remote.out")), slurp(path("local.out")));
    if (l.out.empty()) {
      EXPECT_FALSE(slurp(path("local.out")).empty());
    }
  }

  // The exit status of `args` in both modes, which must agree.
  int status_in_both(const std::vector<std::string>& args, const std::string& input = "") {
    const Outcome l = run(args, input);
    std::vector<std::string> remote = args;
    remote.insert(remote.end(), {"--server", daemon_->url()});
    const Outcome r = run(remote, input);
    EXPECT_EQ(r.status, l.status) << "local: " << l.err << "remote: " << r.err;
    EXPECT_TRUE(r.out.empty());
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    return r.status;
  }

  static std::unique_ptr<Daemon> daemon_;
};
std::unique_ptr<Daemon> Parity::daemon_;

TEST_F(Parity, ReconstructJson) {
  expect_parity({"reconstruct", kData + "/example-star.txt"});
  expect_parity({"reconstruct", kData + "/example-annulus.json", "--mode", "components"});
  expect_parity({"reconstruct", "{dir}/dense.txt", "--delaunay", "subdiv2d", "-o", "{out}"});
  expect_parity({"reconstruct", "-"}, slurp(kData + "/example-annulus.json"));
}

TEST_F(Parity, ReconstructStagesAndSvg) {
  expect_parity({"reconstruct", kData + "/example-annulus.json", "--mode", "components", "--stages", "--svg", "{svg}"});
  expect_parity({"reconstruct", "{dir}/dense.txt", "--stages", "--pretty", "--svg", "{svg}", "-o", "{out}"});
}

TEST_F(Parity, ReconstructGeojson) {
  expect_parity({"reconstruct", kData + "/example-star.txt", "--format", "geojson"});
  expect_parity({"reconstruct", kData + "/example-annulus.json", "--format", "geojson", "--mode", "components",
                 "--svg", "{svg}"});
}

TEST_F(Parity, ReconstructCurves) {
  expect_parity({"reconstruct", "{dir}/dense.txt", "--mode", "curves", "--svg", "{svg}"});
  expect_parity({"reconstruct", kData + "/example-star.txt", "--mode", "curves", "--format", "geojson"});
}

TEST_F(Parity, ImageSilhouette) {
  expect_parity({"image", "{dir}/shapes.png", "--svg", "{svg}"});
  expect_parity({"image", "{dir}/shapes.png", "--largest-only", "--spacing", "3.5", "--seed", "5", "--mode", "single"});
  expect_parity({"image", "{dir}/shapes.bmp", "--svg", "{svg}"});  // the SVG re-encodes it as PNG, here
  expect_parity({"image", "{dir}/dark.jpg", "--invert", "--threshold", "100", "--svg", "{svg}", "--pretty"});
  expect_parity({"image", "-", "-o", "{out}"}, slurp(path("shapes.png")));
}

TEST_F(Parity, ImageGeojson) {
  expect_parity({"image", "{dir}/shapes.png", "--format", "geojson"});
  expect_parity({"image", "{dir}/shapes.png", "--method", "edges", "--format", "geojson", "--svg", "{svg}"});
}

TEST_F(Parity, ImageEdges) {
  expect_parity({"image", "{dir}/shapes.png", "--method", "edges", "--canny-low", "20", "--svg", "{svg}"});
  expect_parity({"image", "{dir}/shapes.png", "--method", "edges", "--mode", "components"});
  expect_parity({"image", "{dir}/shapes.png", "--stages", "--mode", "single"});
}

// Without --no-times only the times differ.
TEST_F(Parity, WithTimesOnlyTheTimesDiffer) {
  const auto without_times = [](std::string text) {
    nlohmann::json j = nlohmann::json::parse(text);
    EXPECT_TRUE(j["stats"].contains("times_ms"));
    j["stats"].erase("times_ms");
    if (j.contains("sampling")) {
      EXPECT_TRUE(j["sampling"].contains("times_ms"));
      j["sampling"].erase("times_ms");
    }
    return j;
  };
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"reconstruct", kData + "/example-annulus.json", "--stages"},
        std::vector<std::string>{"image", path("shapes.png").string()}}) {
    const Outcome l = run(args);
    std::vector<std::string> remote = args;
    remote.insert(remote.end(), {"--server", daemon_->url()});
    const Outcome r = run(remote);
    ASSERT_EQ(l.status, 0) << l.err;
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(without_times(r.out), without_times(l.out));
  }
}

TEST_F(Parity, BadInputGivesTheSameStatus) {
  EXPECT_EQ(status_in_both({"reconstruct", "-"}, "0 0\n1 1\n2 2\n3 3\n"), 3);  // collinear
  spill(path("garbage.png"), "certainly not a picture");
  EXPECT_EQ(status_in_both({"image", path("garbage.png").string()}), 3);
  spill(path("blank.png"), encode(cv::Mat(50, 50, CV_8UC1, cv::Scalar(0))));
  EXPECT_EQ(status_in_both({"image", path("blank.png").string()}), 3);
}

TEST_F(Parity, ServersFromTheEnvironment) {
  const Outcome l = run({"reconstruct", kData + "/example-star.txt", "--no-times"});
  const Outcome r = run({"reconstruct", kData + "/example-star.txt", "--no-times"}, "",
                        {"CONNECT2D_SERVER= " + dead_url() + " , " + daemon_->url() + "/"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, l.out);
}

TEST_F(Parity, NoServerAnswers) {
  const Outcome r = run({"reconstruct", kData + "/example-star.txt", "--server", dead_url(), "--server-timeout", "2"});
  EXPECT_EQ(r.status, 4);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("no server answered after 4 attempts"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  const Outcome i = run({"image", path("shapes.png").string(), "--server", dead_url(), "--server", dead_url()});
  EXPECT_EQ(i.status, 4);
  EXPECT_NE(i.err.find("no server answered after 6 attempts"), std::string::npos) << i.err;
}

TEST_F(Parity, UsageErrors) {
  const std::string star = kData + "/example-star.txt";
  EXPECT_EQ(run({"reconstruct", star, "--token", "x"}).status, 2);
  EXPECT_EQ(run({"reconstruct", star, "--server-timeout", "3"}).status, 2);
  EXPECT_EQ(run({"reconstruct", star, "--server", "localhost:8080"}).status, 2);
  EXPECT_EQ(run({"image", path("shapes.png").string(), "--server", daemon_->url(), "--server-timeout", "0"}).status, 2);
  EXPECT_EQ(run({"image", path("shapes.png").string(), "--server", daemon_->url(), "--spacing", "0.5"}).status, 2);
}

TEST_F(Parity, HelpDescribesTheRemoteMode) {
  for (const char* command : {"reconstruct", "image", "video"}) {
    const Outcome h = run({command, "--help"});
    EXPECT_EQ(h.status, 0);
    EXPECT_NE(h.out.find("--server URL"), std::string::npos) << command;
    EXPECT_NE(h.out.find("--server-timeout"), std::string::npos) << command;
    EXPECT_NE(h.out.find("--token"), std::string::npos) << command;
    EXPECT_NE(h.out.find("CONNECT2D_SERVER"), std::string::npos) << command;
    EXPECT_NE(h.out.find("Retry-After"), std::string::npos) << command;
  }
  const Outcome top = run({"--help"});
  EXPECT_NE(top.out.find("health"), std::string::npos);
}

class RemoteToken : public CliTest {};

TEST_F(RemoteToken, RefusedWithoutAndAcceptedWith) {
  Daemon daemon(CONNECT2D_SERVER_BINARY, {"--token", "s3cret"});
  const std::string star = kData + "/example-star.txt";
  const Outcome refused = run({"reconstruct", star, "--server", daemon.url()});
  EXPECT_EQ(refused.status, 4);
  EXPECT_NE(refused.err.find("401"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("unauthorized"), std::string::npos) << refused.err;
  EXPECT_TRUE(refused.out.empty());
  const Outcome local = run({"reconstruct", star, "--no-times"});
  const Outcome env = run({"reconstruct", star, "--no-times", "--server", daemon.url()}, "", {"CONNECT2D_TOKEN=s3cret"});
  EXPECT_EQ(env.status, 0) << env.err;
  EXPECT_EQ(env.out, local.out);
  const Outcome flag = run({"reconstruct", star, "--no-times"}, "",
                               {"CONNECT2D_SERVER=" + daemon.url(), "CONNECT2D_TOKEN=wrong"});
  EXPECT_EQ(flag.status, 4);
}

// --- connect2d health ----------------------------------------------------------------------

class Health : public CliTest {};

TEST_F(Health, OkWhenTheServerAnswers) {
  Daemon daemon(CONNECT2D_SERVER_BINARY, {"--token", "s3cret"});  // /healthz needs no token
  const Outcome ok = run({"health", "--server", daemon.url()});
  EXPECT_EQ(ok.status, 0) << ok.err;
  EXPECT_EQ(ok.out, "ok\n");
  EXPECT_TRUE(ok.err.empty());
  const Outcome ready = run({"health", "--ready"}, "", {"CONNECT2D_SERVER=" + daemon.url() + "," + dead_url()});
  EXPECT_EQ(ready.status, 0) << ready.err;
  EXPECT_EQ(ready.out, "ok\n");
}

TEST_F(Health, FailsInOneLine) {
  const std::string dead = dead_url();
  const Outcome down = run({"health", "--server", dead, "--timeout", "2"});
  EXPECT_EQ(down.status, 4);
  EXPECT_TRUE(down.out.empty());
  EXPECT_EQ(down.err, "connect2d: " + dead + ": not healthy: cannot connect\n");
  // Something that answers, but not 200.
  connect2d::test_client::Stub stub([](int, const httplib::Request&, httplib::Response& res) {
    res.status = 503;
    res.set_content(R"({"error": {"code": "draining", "message": "the server is shutting down", "details": {}}})",
                    "application/json");
  });
  const Outcome refused = run({"health"}, "", {"CONNECT2D_SERVER=" + stub.url()});
  EXPECT_EQ(refused.status, 4);
  EXPECT_EQ(refused.err, "connect2d: " + stub.url() + ": not healthy: HTTP 503: draining: the server is shutting down\n");
  EXPECT_EQ(stub.requests(), 1);  // no retries
}

TEST_F(Health, TimesOutOnAServerThatDoesNotAnswer) {
  connect2d::test_client::Stub stub([&](int, const httplib::Request&, httplib::Response& res) {
    stub.hold();
    res.set_content("{}", "application/json");
  });
  const Outcome slow = run({"health", "--server", stub.url(), "--timeout", "0.2"});
  stub.release();
  EXPECT_EQ(slow.status, 4);
  EXPECT_NE(slow.err.find("no complete answer"), std::string::npos) << slow.err;
}

TEST_F(Health, UsageErrors) {
  EXPECT_EQ(run({"health", "--server", "nohost"}).status, 2);
  EXPECT_EQ(run({"health", "--server", "http://a", "--server", "http://b"}).status, 2);
  EXPECT_EQ(run({"health", "--timeout", "-1"}).status, 2);
  EXPECT_EQ(run({"health", "extra"}).status, 2);
  const Outcome help = run({"health", "--help"});
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("HEALTHCHECK"), std::string::npos);
}

}  // namespace
