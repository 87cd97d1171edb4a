// Bodies the server must refuse before reading them: chunked and compressed ones (cpp-httplib 0.11.4
// applies no payload limit to either), declared oversize bodies, request smuggling, huge heads.
#include <zlib.h>

#include "test_support.hpp"

namespace connect2d::server::test {
namespace {

Config small_limits() {
  Config cfg;
  cfg.max_body_bytes = 64 * 1024;
  return cfg;
}

// A request that needs a worker (the probes do not).
void expect_still_answering(const Running& s) {
  auto c = s.client();
  auto r = c.Get("/metrics");
  ASSERT_TRUE(r) << httplib::to_string(r.error());
  EXPECT_EQ(r->status, 200);
}

std::string gzip(const std::string& data) {
  z_stream z{};
  EXPECT_EQ(deflateInit2(&z, Z_BEST_COMPRESSION, Z_DEFLATED, 31, 9, Z_DEFAULT_STRATEGY), Z_OK);
  std::string out(deflateBound(&z, static_cast<uLong>(data.size())), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = static_cast<uInt>(data.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

TEST(Hostile, ChunkedBodyIsRefusedBeforeItIsRead) {
  Running s(small_limits());
  // Only the head is sent: the answer must come without waiting for any chunk.
  const auto t0 = std::chrono::steady_clock::now();
  const std::string raw = raw_exchange(
      s.port(),
      "POST /v1/reconstruct HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nTransfer-Encoding: chunked\r\n\r\n",
      std::chrono::seconds(3));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
  EXPECT_EQ(status_of(raw), 411) << raw;
  EXPECT_EQ(body_of(raw)["error"]["code"], "length_required");
  expect_still_answering(s);
}

TEST(Hostile, ChunkedBodyOverTheLimitFromARealClient) {
  Running s(small_limits());
  auto c = s.client();
  const std::string chunk(16 * 1024, ' ');
  std::size_t sent = 0;
  auto r = c.Post(
      "/v1/reconstruct",
      [&](size_t, httplib::DataSink& sink) {
        if (sent >= 16 * chunk.size()) {  // 256 KiB, four times the limit
          sink.done();
          return true;
        }
        sent += chunk.size();
        return sink.write(chunk.data(), chunk.size());
      },
      "application/json");
  if (r) {  // the client may also fail to send the rest once the server has answered and closed
    expect_error(r, 411, "length_required");
  }
  expect_still_answering(s);
  auto m = s.client().Get("/metrics");
  ASSERT_TRUE(m);
  EXPECT_EQ(metric(m->body, "connect2d_http_request_bytes_total"), 0);
}

TEST(Hostile, GzipBombIsRefusedBeforeItIsRead) {
  Running s(small_limits());
  // 64 MiB of JSON whitespace compress to a body well under the limit.
  const std::string bomb = gzip("{\"points\": [" + std::string(64u << 20, ' ') + "]}");
  ASSERT_LT(bomb.size(), 64u * 1024);
  auto c = s.client();
  auto r = c.Post("/v1/reconstruct", {{"Content-Encoding", "gzip"}}, bomb, "application/json");
  expect_error(r, 415, "unsupported_encoding");
  for (const char* enc : {"deflate", "br", "GZIP", "identity, gzip"}) {
    expect_error(c.Post("/v1/reconstruct", {{"Content-Encoding", enc}}, bomb, "application/json"), 415,
                 "unsupported_encoding");
  }
  // Head only, declaring a compressed body that never comes: answered at once.
  const std::string raw = raw_exchange(s.port(),
                                       "POST /v1/reconstruct HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                                       "Content-Encoding: gzip\r\nContent-Length: 60000\r\n\r\n",
                                       std::chrono::seconds(3));
  EXPECT_EQ(status_of(raw), 415) << raw;
  expect_still_answering(s);
  auto m = c.Get("/metrics");
  ASSERT_TRUE(m);
  EXPECT_EQ(metric(m->body, "connect2d_http_request_bytes_total"), 0);
  EXPECT_GE(metric(m->body, "connect2d_http_rejections_total{reason=\"unsupported_encoding\"}"), 6);
}

TEST(Hostile, DeclaredOversizeBodyIsRefusedFromTheHead) {
  Running s(small_limits());
  const std::string raw = raw_exchange(s.port(),
                                       "POST /v1/reconstruct HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                                       "Content-Length: 100000000000\r\n\r\n",
                                       std::chrono::seconds(3));
  EXPECT_EQ(status_of(raw), 413) << raw;
  EXPECT_EQ(body_of(raw)["error"]["code"], "body_too_large");
  for (const char* bad : {"12abc", "-1", "99999999999999999999999"}) {
    const std::string r = raw_exchange(s.port(), std::string("POST /v1/reconstruct HTTP/1.1\r\nHost: x\r\n"
                                                             "Content-Length: ") + bad + "\r\n\r\n",
                                       std::chrono::seconds(3));
    EXPECT_EQ(status_of(r), 400) << bad << ": " << r;
  }
  const std::string two = raw_exchange(s.port(),
                                       "POST /v1/reconstruct HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\n"
                                       "Content-Length: 6\r\n\r\n[[]]]]",
                                       std::chrono::seconds(3));
  EXPECT_EQ(status_of(two), 400) << two;
  expect_still_answering(s);
}

TEST(Hostile, ExpectContinueIsRefusedBeforeTheBodyIsSent) {
  Running s(small_limits());
  const std::string raw = raw_exchange(s.port(),
                                       "POST /v1/reconstruct HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                                       "Content-Length: 1000000\r\nExpect: 100-continue\r\n\r\n",
                                       std::chrono::seconds(3));
  EXPECT_EQ(status_of(raw), 413) << raw;
  EXPECT_EQ(raw.find("100 Continue"), std::string::npos);

  // An acceptable request gets its 100 Continue and then the answer.
  const std::string body = points_body(circle(10));
  const int fd = connect_raw(s.port());
  ASSERT_GE(fd, 0);
  send_all(fd, "POST /v1/reconstruct HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nConnection: close\r\n"
               "Content-Length: " + std::to_string(body.size()) + "\r\nExpect: 100-continue\r\n\r\n");
  char buf[256];
  pollfd p{fd, POLLIN, 0};
  ASSERT_GT(::poll(&p, 1, 3000), 0);
  const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
  ASSERT_GT(n, 0);
  EXPECT_EQ(std::string(buf, static_cast<std::size_t>(n)).rfind("HTTP/1.1 100", 0), 0u);
  send_all(fd, body);
  const std::string rest = read_until_close(fd);
  ::close(fd);
  EXPECT_NE(rest.find("HTTP/1.1 200"), std::string::npos) << rest;
}

TEST(Hostile, BodyOnAGetIsNotTakenForTheNextRequest) {
  Running s;
  const std::string smuggled = "GET /metrics HTTP/1.1\r\nHost: x\r\n\r\n";
  const std::string raw = raw_exchange(s.port(),
                                       "GET /healthz HTTP/1.1\r\nHost: x\r\nContent-Length: " +
                                           std::to_string(smuggled.size()) + "\r\n\r\n" + smuggled);
  EXPECT_EQ(status_of(raw), 200) << raw;
  EXPECT_EQ(count_of(raw, "HTTP/1.1 "), 1u) << raw;
  EXPECT_EQ(raw.find("connect2d_http_requests_total"), std::string::npos);
}

TEST(Hostile, RefusedBodyIsNotTakenForTheNextRequest) {
  Running s(small_limits());
  const std::string smuggled = "GET /metrics HTTP/1.1\r\nHost: x\r\n\r\n";
  const std::string raw = raw_exchange(s.port(),
                                       "POST /v1/reconstruct HTTP/1.1\r\nHost: x\r\nContent-Type: text/plain\r\n"
                                       "Content-Length: " + std::to_string(smuggled.size()) + "\r\n\r\n" + smuggled);
  EXPECT_EQ(status_of(raw), 415) << raw;
  EXPECT_EQ(count_of(raw, "HTTP/1.1 "), 1u) << raw;
}

TEST(Hostile, PipelinedRequestsAreAnsweredInOrder) {
  Running s;
  const std::string raw = raw_exchange(s.port(),
                                       "GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n"
                                       "GET /readyz HTTP/1.1\r\nHost: x\r\n\r\n"
                                       "GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(count_of(raw, "HTTP/1.1 200"), 3u) << raw;
  EXPECT_LT(raw.find("\"ok\""), raw.find("\"ready\""));
}

TEST(Hostile, HugeHeadsAndGarbageDoNotHurt) {
  Running s;
  const std::string huge = raw_exchange(s.port(), "GET /healthz HTTP/1.1\r\nHost: x\r\nX-Big: " +
                                                      std::string(200 * 1024, 'a') + "\r\n\r\n");
  EXPECT_NE(status_of(huge), 200);
  const std::string garbage = raw_exchange(s.port(), std::string("\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03", 11) + "\r\n\r\n");
  EXPECT_NE(status_of(garbage), 200);
  if (!garbage.empty()) {
    EXPECT_EQ(status_of(garbage), 400) << garbage;
    EXPECT_EQ(body_of(garbage)["error"]["code"], "bad_request");
  }
  const std::string long_uri = raw_exchange(s.port(), "GET /" + std::string(10000, 'x') + " HTTP/1.1\r\nHost: x\r\n\r\n");
  EXPECT_EQ(status_of(long_uri), 414) << long_uri.substr(0, 200);
  // A client that connects and says nothing is closed after the read timeout; others go on.
  const int idle = connect_raw(s.port());
  expect_still_answering(s);
  ::close(idle);
}

TEST(Hostile, NoRequestReachesTheFileSystem) {
  Running s;
  auto c = s.client();
  for (const char* path : {"/../../etc/passwd", "/etc/passwd", "/%2e%2e/%2e%2e/etc/passwd", "/server/src/main.cpp"}) {
    auto r = c.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 404) << path;
    EXPECT_EQ(error_code(r->body), "not_found");
  }
}

}  // namespace
}  // namespace connect2d::server::test
