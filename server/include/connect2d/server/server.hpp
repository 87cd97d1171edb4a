// connect2d-server as a library: the HTTP front of connect2d::reconstruct, run in-process by the
// daemon's main() and by the tests.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "connect2d/server/config.hpp"

namespace connect2d::server {

struct RouteInfo {
  std::string method;  // GET or POST (HEAD and OPTIONS are answered for every route as well)
  std::string path;
  bool authenticated;  // needs the bearer token when one is configured
};

class Server {
 public:
  explicit Server(Config config);
  ~Server();  // stop()
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Binds config.host:config.port (port 0: any free port) and serves on background threads.
  // Returns the port. Throws std::runtime_error when the address cannot be bound.
  int start();
  int port() const;

  // Graceful shutdown: /readyz answers 503, the listening socket closes, idle connections close,
  // new requests on open connections get 503, and requests in flight finish. True when everything
  // finished within `timeout`; false leaves the remaining requests running (the daemon exits).
  bool drain(std::chrono::milliseconds timeout);
  // drain() without a time limit.
  void stop();

  bool ready() const;
  long in_flight() const;
  // A line another part of the process wrote to standard error (a decoding library's warning),
  // written to the log as an event in the log's format.
  void log_message(const std::string& source, const std::string& text);
  // Every route registered with the HTTP layer (what /openapi.json must describe).
  std::vector<RouteInfo> routes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace connect2d::server
