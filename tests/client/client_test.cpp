// connect2d::client against a live connect2d-server (the same results as the local library,
// tokens, failover, several threads) and against stub servers (retries, Retry-After, timeouts,
// typed errors, broken answers).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "connect2d/client/client.hpp"
#include "connect2d/io/json.hpp"
#include "connect2d/sampling/json.hpp"
#include "connect2d/testing/daemon.hpp"
#include "connect2d/testing/shapes.hpp"
#include "pictures.hpp"
#include "results.hpp"
#include "stub.hpp"

namespace {

using namespace connect2d;
using connect2d::test_client::dead_url;
using connect2d::test_client::Stub;
using connect2d::test_results::expect_same;
using std::chrono::milliseconds;
namespace shapes = connect2d::testing;
using connect2d::testing::Daemon;

std::vector<Point> star_points() {
  return shapes::shuffle(shapes::sample_uniform(shapes::random_star(7, 6), 90), 3).points;
}

client::ClientOptions options_for(std::vector<std::string> servers) {
  client::ClientOptions o;
  o.servers = std::move(servers);
  o.initial_backoff = milliseconds(1);  // the tests count retries, they need not wait for them
  o.max_backoff = milliseconds(4);
  return o;
}

// One daemon for the tests that only need a working server.
class LiveServer : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { daemon_ = std::make_unique<Daemon>(CONNECT2D_SERVER_BINARY); }
  static void TearDownTestSuite() { daemon_.reset(); }
  static std::string url() { return daemon_->url(); }
  static std::unique_ptr<Daemon> daemon_;
};
std::unique_ptr<Daemon> LiveServer::daemon_;

TEST_F(LiveServer, ReconstructGivesTheLocalResult) {
  const client::Client c(options_for({url()}));
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::vector<Point> points = shapes::dense_curve(300 + 50 * seed, seed).points;
    points.push_back(points[5]);  // a duplicate
    Options o;
    o.mode = seed % 3 == 0 ? Mode::single : seed % 3 == 1 ? Mode::components : Mode::curves;
    o.stages = seed % 2 == 0;
    const Result local = reconstruct(points, o);
    const Result remote = c.reconstruct(points, o, false);
    expect_same(local, remote, false);
    EXPECT_EQ(remote.duplicates.size(), 1u);
    EXPECT_EQ(remote.stats.times.total_ms, 0.0);
    // With times, the server's own.
    EXPECT_GT(c.reconstruct(points, o, true).stats.times.total_ms, 0.0);
  }
}

TEST_F(LiveServer, CoordinatesReachTheServerExactly) {
  // Doubles whose shortest text is long, tiny and huge: any rounding on the way would show in
  // the duplicates (two points 1 ulp apart are distinct) or the boundary length.
  std::vector<Point> points = star_points();
  for (Point& p : points) p = {p.x / 3 + 1e-9, p.y * 1e10 / 7};
  points.push_back({std::nextafter(points[0].x, 10.0), points[0].y});
  points.push_back({-0.0, points[1].y});
  const Result local = reconstruct(points);
  expect_same(local, client::Client(options_for({url()})).reconstruct(points, {}, false), false);
}

// Depends on the curves mode of the core: a quarter circle (radius 100, a point every 2 units) and
// an isolated point are two open curves, one of 79 points and one of one, and come back as they are.
TEST_F(LiveServer, OpenCurvesComeBackAsTheyAre) {
  std::vector<Point> points;
  for (int k = 0; k < 79; ++k) points.push_back({100 * std::cos(k * 0.02), 100 * std::sin(k * 0.02)});
  points.push_back({300, 300});
  Options o;
  o.mode = Mode::curves;
  const Result local = reconstruct(points, o);
  const Result remote = client::Client(options_for({url()})).reconstruct(points, o, false);
  expect_same(local, remote, false);
  std::vector<std::size_t> open_sizes;
  for (const Curve& c : remote.curves) {
    if (!c.closed) open_sizes.push_back(c.indices.size());
  }
  std::sort(open_sizes.begin(), open_sizes.end());
  EXPECT_EQ(open_sizes, (std::vector<std::size_t>{1, 79}));
}

using namespace connect2d::test_pictures;

std::string shapes_png() {
  cv::Mat image(150, 220, CV_8UC3, cv::Scalar(25, 30, 35));
  fill(image, disc({70, 75}, 50), cv::Scalar(230, 230, 230));
  fill(image, disc({70, 75}, 18), cv::Scalar(25, 30, 35));
  fill(image, star({170, 70}, 40, 17, 5), cv::Scalar(210, 240, 220));
  return encode(image);
}

TEST_F(LiveServer, ImageGivesTheLocalReconstruction) {
  const client::Client c(options_for({url()}));
  const std::string png = shapes_png();
  std::vector<sampling::SamplingOptions> cases(4);
  cases[1].method = sampling::Method::edges;
  cases[2].largest_only = true;
  cases[2].spacing = 2.5;
  cases[3].threshold = 100;
  cases[3].max_points = 150;
  cases[3].seed = 99;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    SCOPED_TRACE("case " + std::to_string(k));
    for (const Mode mode : {Mode::components, Mode::single, Mode::curves}) {
      Options geometry = sampling::image_options();
      geometry.mode = mode;
      const sampling::ImageReconstruction local = sampling::reconstruct_image(png, cases[k], geometry);
      const sampling::ImageReconstruction remote = c.reconstruct_image(png, cases[k], mode, false);
      expect_same(local, remote, false);
      EXPECT_EQ(sampling::to_json(remote, false, false), sampling::to_json(local, false, false));
    }
    // Without a mode, the default for the method on both sides (curves for edges).
    const sampling::ImageReconstruction local = sampling::reconstruct_image(png, cases[k]);
    const sampling::ImageReconstruction remote = c.reconstruct_image(png, cases[k], std::nullopt, false);
    EXPECT_EQ(remote.mode, cases[k].method == sampling::Method::edges ? Mode::curves : Mode::components);
    expect_same(local, remote, false);
  }
  // With the intermediate graphs.
  Options staged = sampling::image_options();
  staged.stages = true;
  const sampling::ImageReconstruction local = sampling::reconstruct_image(png, cases[0], staged);
  const sampling::ImageReconstruction remote = c.reconstruct_image(png, cases[0], staged.mode, false, true);
  ASSERT_TRUE(local.result.stages && remote.result.stages);
  EXPECT_EQ(sampling::to_json(remote, true, false), sampling::to_json(local, true, false));
}

TEST_F(LiveServer, ImageErrorsAreTyped) {
  const client::Client c(options_for({url()}));
  try {
    c.reconstruct_image("this is no picture");
    FAIL() << "accepted";
  } catch (const client::ServerError& e) {
    EXPECT_EQ(e.status(), 400);
    EXPECT_EQ(e.code(), "not_an_image");
    EXPECT_FALSE(e.message().empty());
    EXPECT_EQ(e.server(), url());
  }
  const cv::Mat blank(40, 40, CV_8UC1, cv::Scalar(0));
  try {
    c.reconstruct_image(encode(blank));
    FAIL() << "accepted";
  } catch (const client::ServerError& e) {
    EXPECT_EQ(e.status(), 400);
    EXPECT_EQ(e.code(), "empty");
  }
}

TEST_F(LiveServer, GeometryErrorsAreTypedAndNotRetried) {
  std::atomic<int> retries{0};
  client::ClientOptions o = options_for({url()});
  o.on_retry = [&](const client::RetryEvent&) { ++retries; };
  const client::Client c(o);
  try {
    c.reconstruct({{0, 0}, {1, 1}, {2, 2}, {3, 3}});
    FAIL() << "accepted";
  } catch (const client::ServerError& e) {
    EXPECT_EQ(e.status(), 422);
    EXPECT_EQ(e.code(), "collinear");
    EXPECT_TRUE(e.details().is_object());
    EXPECT_NE(std::string(e.what()).find("422"), std::string::npos);
  }
  EXPECT_EQ(retries, 0);
  // NaN cannot be written in JSON; refused here as the local reconstruct() refuses it.
  try {
    c.reconstruct({{0, 0}, {1, 0}, {std::nan(""), 1}});
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::non_finite);
    EXPECT_EQ(e.index(), std::optional<Index>(2));
  }
}

TEST_F(LiveServer, HealthAndReadiness) {
  const client::Client c(options_for({url()}));
  const client::Probe h = c.health();
  EXPECT_TRUE(h.ok);
  EXPECT_EQ(h.status, 200);
  EXPECT_EQ(h.server, url());
  const client::Probe r = c.readiness();
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.status, 200);
  // The first server is down: the second answers.
  const client::Probe failover = client::Client(options_for({dead_url(), url()})).health();
  EXPECT_TRUE(failover.ok);
  EXPECT_EQ(failover.server, url());
  const client::Probe down = client::Client(options_for({dead_url()})).health();
  EXPECT_FALSE(down.ok);
  EXPECT_EQ(down.status, 0);
  EXPECT_EQ(down.message, "cannot connect");
}

TEST_F(LiveServer, FailoverFromADeadServer) {
  std::vector<client::RetryEvent> events;
  client::ClientOptions o = options_for({dead_url(), url()});
  o.on_retry = [&](const client::RetryEvent& e) { events.push_back(e); };
  const client::Client c(o);
  const std::vector<Point> points = star_points();
  const Result local = reconstruct(points);
  // Requests start at the next server in turn: half of them start at the dead one and fail over.
  for (int k = 0; k < 4; ++k) expect_same(local, c.reconstruct(points, {}, false), false);
  ASSERT_EQ(events.size(), 2u);
  for (const client::RetryEvent& e : events) {
    EXPECT_EQ(e.attempt, 1u);
    EXPECT_EQ(e.failed_server, o.servers[0]);
    EXPECT_EQ(e.next_server, url());
    EXPECT_EQ(e.reason, "cannot connect");
  }
}

TEST_F(LiveServer, SeveralThreadsShareOneClient) {
  const client::Client c(options_for({url(), url() + "/"}));
  const std::vector<Point> points = star_points();
  const nlohmann::json expected = io::to_json(reconstruct(points), false, false);
  std::atomic<int> good{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      for (int k = 0; k < 5; ++k) {
        if (io::to_json(c.reconstruct(points, {}, false), false, false) == expected) ++good;
      }
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(good, 20);
}

TEST(Token, AcceptedAndRefused) {
  Daemon daemon(CONNECT2D_SERVER_BINARY, {"--token", "s3cret"});
  const std::vector<Point> points = star_points();
  try {
    client::Client(options_for({daemon.url()})).reconstruct(points);
    FAIL() << "accepted without a token";
  } catch (const client::ServerError& e) {
    EXPECT_EQ(e.status(), 401);
    EXPECT_EQ(e.code(), "unauthorized");
  }
  client::ClientOptions wrong = options_for({daemon.url()});
  wrong.token = "guess";
  EXPECT_THROW(client::Client(wrong).reconstruct(points), client::ServerError);
  client::ClientOptions right = options_for({daemon.url()});
  right.token = "s3cret";
  const client::Client c(right);
  expect_same(reconstruct(points), c.reconstruct(points, {}, false), false);
  EXPECT_EQ(c.reconstruct_image(shapes_png()).result.curves.size(), 3u);
  // Health needs no token.
  EXPECT_TRUE(client::Client(options_for({daemon.url()})).health().ok);
}

TEST(Token, IsSentAsBearer) {
  Stub stub([](int, const httplib::Request&, httplib::Response& res) { res.status = 500; });
  client::ClientOptions o = options_for({stub.url()});
  o.token = "abc";
  EXPECT_THROW(client::Client(o).reconstruct(star_points()), client::ServerError);
  EXPECT_EQ(stub.authorizations(), std::vector<std::string>{"Bearer abc"});
}

// --- Retries -------------------------------------------------------------------------------

// The JSON the daemon would answer for `points`.
std::string answer_for(const std::vector<Point>& points) {
  return io::to_json(reconstruct(points), false, false).dump();
}

void busy(httplib::Response& res, int status, const char* retry_after) {
  res.status = status;
  if (retry_after != nullptr) res.set_header("Retry-After", retry_after);
  res.set_content(R"({"error": {"code": "queue_full", "message": "the server is busy; retry later", "details": {}}})",
                  "application/json");
}

TEST(Retries, A503ThenSuccessHonoursRetryAfter) {
  const std::vector<Point> points = star_points();
  const std::string answer = answer_for(points);
  Stub stub([&](int n, const httplib::Request&, httplib::Response& res) {
    if (n == 0) return busy(res, 503, "1");
    res.set_content(answer, "application/json");
  });
  std::vector<client::RetryEvent> events;
  client::ClientOptions o = options_for({stub.url()});
  o.on_retry = [&](const client::RetryEvent& e) { events.push_back(e); };
  const Result r = client::Client(o).reconstruct(points, {}, false);
  expect_same(reconstruct(points), r, false);
  EXPECT_EQ(stub.requests(), 2);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].reason, "HTTP 503: queue_full: the server is busy; retry later");
  // The backoff alone would be 1 ms; the server asked for a second.
  EXPECT_GE(events[0].pause, milliseconds(1000));
  EXPECT_LE(events[0].pause, milliseconds(1001));
}

TEST(Retries, RetryAfterIsCapped) {
  const std::vector<Point> points = star_points();
  const std::string answer = answer_for(points);
  Stub stub([&](int n, const httplib::Request&, httplib::Response& res) {
    if (n == 0) return busy(res, 503, "3600");
    res.set_content(answer, "application/json");
  });
  std::vector<client::RetryEvent> events;
  client::ClientOptions o = options_for({stub.url()});
  o.max_retry_after = milliseconds(20);
  o.on_retry = [&](const client::RetryEvent& e) { events.push_back(e); };
  EXPECT_NO_THROW(client::Client(o).reconstruct(points));
  ASSERT_EQ(events.size(), 1u);
  EXPECT_LE(events[0].pause, milliseconds(21));
}

TEST(Retries, GatewayErrorsWithExponentialBackoff) {
  const std::vector<Point> points = star_points();
  const std::string answer = answer_for(points);
  Stub stub([&](int n, const httplib::Request&, httplib::Response& res) {
    if (n == 0) return busy(res, 502, nullptr);
    if (n == 1) return busy(res, 504, nullptr);
    if (n == 2) return busy(res, 503, nullptr);
    res.set_content(answer, "application/json");
  });
  std::vector<client::RetryEvent> events;
  client::ClientOptions o = options_for({stub.url()});
  o.initial_backoff = milliseconds(2);
  o.max_backoff = milliseconds(5);
  o.on_retry = [&](const client::RetryEvent& e) { events.push_back(e); };
  EXPECT_NO_THROW(client::Client(o).reconstruct(points));
  EXPECT_EQ(stub.requests(), 4);
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].pause, milliseconds(2));
  EXPECT_EQ(events[1].pause, milliseconds(4));
  EXPECT_EQ(events[2].pause, milliseconds(5));  // capped by max_backoff
  EXPECT_EQ(events[1].reason.substr(0, 8), "HTTP 504");
}

TEST(Retries, AttemptsAreBounded) {
  Stub stub([](int, const httplib::Request&, httplib::Response& res) { busy(res, 503, nullptr); });
  client::ClientOptions o = options_for({stub.url()});
  o.max_attempts = 3;
  try {
    client::Client(o).reconstruct(star_points());
    FAIL() << "succeeded";
  } catch (const client::UnavailableError& e) {
    EXPECT_EQ(e.attempts(), 3u);
    EXPECT_EQ(e.last_status(), 503);
    EXPECT_NE(e.last_failure().find("queue_full"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("no server answered after 3 attempts"), std::string::npos) << e.what();
  }
  EXPECT_EQ(stub.requests(), 3);
  // The default: 2 x servers + 2.
  Stub other([](int, const httplib::Request&, httplib::Response& res) { busy(res, 503, nullptr); });
  EXPECT_THROW(client::Client(options_for({stub.url(), other.url()})).reconstruct(star_points()),
               client::UnavailableError);
  EXPECT_EQ(stub.requests() + other.requests(), 3 + 6);
  EXPECT_EQ(other.requests(), 3);  // in turn
}

TEST(Retries, RefusalsAreNotRetried) {
  Stub stub([](int, const httplib::Request&, httplib::Response& res) {
    res.status = 413;
    res.set_content(R"({"error": {"code": "too_many_points", "message": "at most 10", "details": {"max_points": 10}}})",
                    "application/json");
  });
  try {
    client::Client(options_for({stub.url()})).reconstruct(star_points());
    FAIL() << "succeeded";
  } catch (const client::ServerError& e) {
    EXPECT_EQ(e.status(), 413);
    EXPECT_EQ(e.code(), "too_many_points");
    EXPECT_EQ(e.message(), "at most 10");
    EXPECT_EQ(e.details()["max_points"], 10);
  }
  EXPECT_EQ(stub.requests(), 1);
}

TEST(Timeouts, ASlowServerIsAbandonedAndRetried) {
  Stub stub([&](int, const httplib::Request&, httplib::Response& res) {
    stub.hold();
    res.set_content("{}", "application/json");
  });
  client::ClientOptions o = options_for({stub.url()});
  o.read_timeout = milliseconds(150);
  o.max_attempts = 2;
  try {
    client::Client(o).reconstruct(star_points());
    FAIL() << "succeeded";
  } catch (const client::UnavailableError& e) {
    EXPECT_EQ(e.last_status(), 0);
    EXPECT_NE(e.last_failure().find("no complete answer"), std::string::npos) << e.last_failure();
  }
  stub.release();
  EXPECT_EQ(stub.requests(), 2);
}

// --- URLs and broken answers ----------------------------------------------------------------

TEST(Urls, PrefixIsKept) {
  const std::vector<Point> points = star_points();
  const std::string answer = answer_for(points);
  Stub stub([&](int, const httplib::Request&, httplib::Response& res) { res.set_content(answer, "application/json"); });
  client::Client c(options_for({stub.url() + "/connect2d/"}));
  EXPECT_NO_THROW(c.reconstruct(points));
  c.health();
  EXPECT_EQ(stub.paths(), (std::vector<std::string>{"/connect2d/v1/reconstruct", "/connect2d/healthz"}));
}

TEST(Urls, MalformedOnesAreRefused) {
  EXPECT_THROW(client::Client(options_for({})), std::invalid_argument);
  EXPECT_THROW(client::Client(options_for({"127.0.0.1:8080"})), std::invalid_argument);
  EXPECT_THROW(client::Client(options_for({"ftp://host"})), std::invalid_argument);
  EXPECT_THROW(client::Client(options_for({"http://"})), std::invalid_argument);
  EXPECT_THROW(client::Client(options_for({"http://:80"})), std::invalid_argument);
  const client::ServerUrl u = client::parse_server_url("https://example.org:8443/a/b//");
  EXPECT_EQ(u.origin, "https://example.org:8443");
  EXPECT_EQ(u.prefix, "/a/b");
  EXPECT_EQ(u.text, "https://example.org:8443/a/b//");
}

TEST(Options, ThoseTheServerCannotReceiveAreRefused) {
  Stub stub([](int, const httplib::Request&, httplib::Response& res) { res.status = 500; });
  const client::Client c(options_for({stub.url()}));
  Options o;
  o.prune = false;
  EXPECT_THROW(c.reconstruct(star_points(), o), std::invalid_argument);
  o = Options{};
  o.seed = 1;
  EXPECT_THROW(c.reconstruct(star_points(), o), std::invalid_argument);
  EXPECT_EQ(stub.requests(), 0);
}

TEST(BrokenAnswers, AreProtocolErrors) {
  const std::vector<Point> points = star_points();
  Stub stub([&](int n, const httplib::Request&, httplib::Response& res) {
    if (n == 0) return res.set_content("<html>hello</html>", "text/html");
    if (n == 1) return res.set_content(R"({"curves": [{"closed": true, "indices": [0, 1, 90]}]})", "application/json");
    if (n == 2) return res.set_content(R"({"curves": 3})", "application/json");
    res.status = 404;
    res.set_content("<html>not here</html>", "text/html");
  });
  const client::Client c(options_for({stub.url()}));
  EXPECT_THROW(c.reconstruct(points), client::ProtocolError);
  try {
    c.reconstruct(points);  // index 90 of 90 points
    FAIL() << "accepted";
  } catch (const client::ProtocolError& e) {
    EXPECT_NE(std::string(e.what()).find("curves[0].indices[2]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(c.reconstruct(points), client::ProtocolError);
  try {
    c.reconstruct(points);
    FAIL() << "accepted";
  } catch (const client::ServerError& e) {
    EXPECT_EQ(e.status(), 404);
    EXPECT_EQ(e.code(), "http_404");
  }
}

}  // namespace
