#include "connect2d/testing/daemon.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <gtest/gtest.h>

namespace connect2d::testing {
namespace {

// One GET over a plain socket; returns the status line, or "" when nothing answers.
std::string status_line(int port, const std::string& path) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string reply;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0) {
    const std::string request = "GET " + path + " HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n";
    if (::send(fd, request.data(), request.size(), 0) == static_cast<ssize_t>(request.size())) {
      char buf[4096];
      ssize_t n = 0;
      while ((n = ::recv(fd, buf, sizeof buf, 0)) > 0) reply.append(buf, static_cast<std::size_t>(n));
    }
  }
  ::close(fd);
  return reply.substr(0, reply.find("\r\n"));
}

TEST(Daemon, StartsOnAFreePortAndDrainsOnTerminate) {
  Daemon d(CONNECT2D_SERVER_BINARY);
  EXPECT_GT(d.port(), 0);
  EXPECT_EQ(d.url(), "http://127.0.0.1:" + std::to_string(d.port()));
  EXPECT_TRUE(d.running());
  EXPECT_EQ(status_line(d.port(), "/healthz"), "HTTP/1.1 200 OK");
  EXPECT_EQ(d.terminate(), 0);
  EXPECT_FALSE(d.running());
  EXPECT_NE(d.log().find("stopped"), std::string::npos) << d.log();
}

TEST(Daemon, RestartsOnTheSamePortAfterKill) {
  Daemon d(CONNECT2D_SERVER_BINARY, {"--log-format", "json"});
  const int port = d.port();
  d.kill();
  EXPECT_FALSE(d.running());
  EXPECT_EQ(status_line(port, "/healthz"), "");
  d.restart();
  EXPECT_EQ(d.port(), port);
  EXPECT_EQ(status_line(port, "/healthz"), "HTTP/1.1 200 OK");
}

TEST(Daemon, EnvironmentReachesTheDaemon) {
  Daemon d(CONNECT2D_SERVER_BINARY, {}, {"CONNECT2D_TOKEN=secret"});
  EXPECT_EQ(status_line(d.port(), "/openapi.json"), "HTTP/1.1 401 Unauthorized");
}

TEST(Daemon, FailureToStartThrowsWithTheLog) {
  try {
    Daemon d(CONNECT2D_SERVER_BINARY, {"--threads", "many"});
    FAIL() << "a bad flag must not start";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--threads"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace connect2d::testing
