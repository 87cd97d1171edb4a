// Clients that hold connections open without finishing their requests: they must not stall the
// probes, and a worker given such a request gets it back at the request deadline.
#include <algorithm>
#include <future>

#include "test_support.hpp"

namespace connect2d::server::test {
namespace {

using namespace std::chrono_literals;

// A POST whose head declares `length` bytes of body; the body is left to the caller.
std::string post_head(std::size_t length) {
  return "POST /v1/reconstruct HTTP/1.1\r\nHost: x\r\nConnection: close\r\nContent-Type: application/json\r\n"
         "Content-Length: " +
         std::to_string(length) + "\r\n\r\n";
}

// Sends one byte of `body` every `gap` until the server answers or closes, or the body is sent.
// Returns the answer and how many body bytes went out.
std::pair<std::string, std::size_t> trickle(int fd, const std::string& body, std::chrono::milliseconds gap) {
  std::size_t sent = 0;
  std::string answer;
  char buf[4096];
  while (sent < body.size()) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(gap.count())) > 0) {
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n > 0) answer.append(buf, static_cast<std::size_t>(n));
      break;
    }
    if (::send(fd, body.data() + sent, 1, MSG_NOSIGNAL) != 1) break;
    ++sent;
  }
  answer += read_until_close(fd, 10s);
  return {answer, sent};
}

TEST(SlowClients, TricklingBodyGets408AtTheRequestDeadline) {
  Config cfg;
  cfg.threads = 1;
  cfg.request_timeout = 1s;
  cfg.read_timeout = 5s;  // every byte arrives well within it: only the whole-request deadline ends this
  Running s(cfg);
  const std::string body = points_body(circle(8));
  const int fd = connect_raw(s.port());
  ASSERT_GE(fd, 0);
  send_all(fd, post_head(body.size()));
  const auto [answer, sent] = trickle(fd, body, 100ms);
  ::close(fd);
  EXPECT_EQ(status_of(answer), 408) << answer;
  EXPECT_EQ(body_of(answer)["error"]["code"], "request_timeout") << answer;
  EXPECT_LT(sent, body.size()) << "the server waited for the whole trickled body";
  // The worker is free again.
  auto c = s.client();
  auto r = post_json(c, "/v1/reconstruct", body);
  ASSERT_TRUE(r) << httplib::to_string(r.error());
  EXPECT_EQ(r->status, 200);
}

TEST(SlowClients, DeadlineGrowsWithTheDeclaredBody) {
  Config cfg;
  cfg.request_timeout = 1s;
  Running s(cfg);
  // 1.5 MiB declared: 1 s + 3 s. Sent in two halves 2 s apart, it arrives after the floor but
  // within its allowance, and is answered (as bad JSON, since it is padding) rather than 408.
  const std::string body(3u << 19, ' ');
  const int fd = connect_raw(s.port());
  ASSERT_GE(fd, 0);
  send_all(fd, post_head(body.size()) + body.substr(0, body.size() / 2));
  std::this_thread::sleep_for(2s);
  send_all(fd, body.substr(body.size() / 2));
  const std::string answer = read_until_close(fd, 20s);
  ::close(fd);
  EXPECT_EQ(status_of(answer), 400) << answer.substr(0, 300);
  EXPECT_NE(error_code(answer.substr(answer.find("\r\n\r\n") + 4)), "request_timeout") << answer.substr(0, 300);
}

TEST(SlowClients, ProbesAreAnsweredWhileEveryWorkerAndTheQueueAreHeld) {
  Config cfg;
  cfg.threads = 1;
  cfg.queue = 2;
  cfg.request_timeout = 30s;
  cfg.read_timeout = 30s;
  Running s(cfg);
  // One client holds the worker with a body it never finishes; two more fill the queue; many
  // more send a single byte of a request line each.
  std::vector<int> holders;
  for (int i = 0; i < 3; ++i) {
    const int fd = connect_raw(s.port());
    ASSERT_GE(fd, 0);
    send_all(fd, post_head(1000) + "{");
    holders.push_back(fd);
  }
  for (int i = 0; i < 2000 && s.server().in_flight() < 1; ++i) std::this_thread::sleep_for(5ms);
  ASSERT_GE(s.server().in_flight(), 1);
  for (int i = 0; i < 60; ++i) {
    const int fd = connect_raw(s.port());
    ASSERT_GE(fd, 0);
    send_all(fd, "G");
    holders.push_back(fd);
  }
  for (int round = 0; round < 5; ++round) {
    const std::string alive =
        raw_exchange(s.port(), "GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n", 2s);
    EXPECT_EQ(status_of(alive), 200) << alive;
    EXPECT_EQ(body_of(alive)["status"], "ok") << alive;
    const std::string ready = raw_exchange(s.port(), "GET /readyz HTTP/1.0\r\n\r\n", 2s);
    EXPECT_EQ(status_of(ready), 200) << ready;
    EXPECT_NE(ready.find("Connection: close"), std::string::npos) << ready;
  }
  // HEAD, keep-alive and a pipelined pair on one connection.
  const int fd = connect_raw(s.port());
  ASSERT_GE(fd, 0);
  send_all(fd, "HEAD /healthz HTTP/1.1\r\nHost: x\r\n\r\nGET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  const std::string both = read_until_close(fd, 2s);
  ::close(fd);
  EXPECT_EQ(count_of(both, "HTTP/1.1 200 OK"), 2u) << both;
  EXPECT_EQ(count_of(both, R"("status":"ok")"), 1u) << both;  // no body for HEAD
  EXPECT_EQ(both.back(), '}') << both;
  for (const int h : holders) ::close(h);
  // Work is served again once the holders are gone (and their places in the queue are freed).
  auto c = s.client();
  int status = 0;
  for (int i = 0; i < 100 && status != 200; ++i) {
    auto r = post_json(c, "/v1/reconstruct", points_body(circle(8)));
    ASSERT_TRUE(r) << httplib::to_string(r.error());
    status = r->status;
    if (status != 200) std::this_thread::sleep_for(50ms);
  }
  EXPECT_EQ(status, 200);
}

TEST(SlowClients, ComputingTimeIsBoundedPerRequest) {
  Config cfg;
  cfg.threads = 1;
  cfg.max_request_time = 20ms;
  Running s(cfg);
  auto c = s.client();
  // 150,000 points take well over 20 ms; the work stops at the next stage and the worker is free.
  auto slow = post_json(c, "/v1/reconstruct", points_body(flower(150000)));
  ASSERT_TRUE(slow);
  expect_error(slow, 422, "over_time_budget");
  auto quick = post_json(c, "/v1/reconstruct", points_body(circle(8)));
  ASSERT_TRUE(quick);
  EXPECT_EQ(quick->status, 200);
  auto m = c.Get("/metrics");
  ASSERT_TRUE(m);
  EXPECT_EQ(metric(m->body, "connect2d_http_rejections_total{reason=\"over_time_budget\"}"), 1);
}

TEST(SlowClients, PipelinedProbesKeepToTheRequestsPerConnection) {
  Config cfg;
  cfg.keep_alive_max_count = 100;
  Running s(cfg);
  // 150 pipelined probes: the first 100 are answered, the last of them with Connection: close, and
  // the connection closes. (So a client that never reads gets at most 100 small answers queued.)
  std::string pipelined;
  for (int i = 0; i < 150; ++i) pipelined += "GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n";
  const std::string answers = raw_exchange(s.port(), pipelined);
  EXPECT_EQ(count_of(answers, "HTTP/1.1 200 OK"), 100u);
  EXPECT_EQ(count_of(answers, "Connection: close"), 1u);
  const auto last = answers.rfind("HTTP/1.1 200 OK");
  ASSERT_NE(last, std::string::npos);
  EXPECT_NE(answers.find("Connection: close", last), std::string::npos);
}

TEST(SlowClients, UnusualProbesGoThroughTheFullParser) {
  Running s;
  // A body, a query, another method are not for the fast path; each still gets the answer the
  // full parser gives.
  const std::string with_body = raw_exchange(
      s.port(), "GET /healthz HTTP/1.1\r\nHost: x\r\nContent-Length: 2\r\nConnection: close\r\n\r\n{}");
  EXPECT_EQ(status_of(with_body), 200) << with_body;
  const std::string query = raw_exchange(s.port(), "GET /healthz?x=1 HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(status_of(query), 200) << query;
  const std::string post = raw_exchange(s.port(), "POST /healthz HTTP/1.1\r\nHost: x\r\nContent-Length: 0\r\n\r\n");
  EXPECT_EQ(status_of(post), 405) << post;
  // A probe answered on the fast path is counted and logged as any request is.
  auto c = s.client();
  const std::string series = "connect2d_http_requests_total{route=\"/healthz\",status=\"200\"}";
  auto before = c.Get("/metrics");
  ASSERT_TRUE(before);
  const std::size_t lines = s.log_lines().size();
  const std::string fast = raw_exchange(s.port(), "GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(status_of(fast), 200) << fast;
  auto after = c.Get("/metrics");
  ASSERT_TRUE(after);
  EXPECT_EQ(metric(after->body, series), metric(before->body, series) + 1);
  const std::vector<std::string> log = s.log_lines();
  ASSERT_GT(log.size(), lines);
  EXPECT_TRUE(std::any_of(log.begin() + static_cast<std::ptrdiff_t>(lines), log.end(),
                          [](const std::string& l) { return l.find(" GET /healthz 200 ") != std::string::npos; }));
}

TEST(SlowClients, ProbeTimeAndQueueWaitAreInTheLatencyMetrics) {
  Config cfg;
  cfg.threads = 1;
  Running s(cfg);
  // A request that waits behind a slow one has the wait in its recorded duration.
  const std::string slow_body = points_body(flower(60000));
  auto slow = std::async(std::launch::async, [&] {
    auto c = s.client();
    return post_json(c, "/v1/reconstruct", slow_body);
  });
  for (int i = 0; i < 2000 && s.server().in_flight() < 1; ++i) std::this_thread::sleep_for(5ms);
  ASSERT_GE(s.server().in_flight(), 1);
  const auto t0 = std::chrono::steady_clock::now();
  const std::string answer = raw_exchange(s.port(), "GET /metrics HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n", 120s);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(status_of(answer), 200);
  ASSERT_TRUE(slow.get());
  const std::vector<std::string> lines = s.log_lines();
  double logged_ms = -1;
  for (const std::string& line : lines) {
    if (line.find(" GET /metrics 200 ") == std::string::npos) continue;
    const auto at = line.find(" 200 ") + 5;
    logged_ms = std::stod(line.substr(at));
  }
  ASSERT_GE(logged_ms, 0) << "no log line for the queued request";
  // The logged time covers most of the wait (the rest is the connection's way to the queue).
  EXPECT_GT(logged_ms / 1000.0, waited * 0.5) << "waited " << waited << " s, logged " << logged_ms << " ms";
}

}  // namespace
}  // namespace connect2d::server::test
