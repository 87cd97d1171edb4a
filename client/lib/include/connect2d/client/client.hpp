// connect2d::client: the same reconstructions as connect2d::reconstruct and
// connect2d::sampling::reconstruct_image, computed by one or more connect2d-server daemons.
//
//   connect2d::client::ClientOptions o;
//   o.servers = {"http://10.0.0.5:8080", "http://10.0.0.6:8080"};
//   connect2d::client::Client c(o);
//   connect2d::Result r = c.reconstruct(points);   // what connect2d::reconstruct(points) returns
//
// Answers are parsed back into the core's value types (io::result_from_json,
// sampling::reconstruction_from_json), so the writers in connect2d::io give the same JSON, GeoJSON
// and SVG as in a local run. A request that gets no answer (no connection, a timeout) or a 502, 503
// or 504 is retried, on the next server when there are several, after an exponential backoff that
// also honours the server's Retry-After; the number of attempts is bounded. Any other refusal is a
// ServerError at once: sending the same request again would be refused again.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "connect2d/client/errors.hpp"
#include "connect2d/client/server_url.hpp"
#include "connect2d/reconstruct.hpp"
#include "connect2d/sampling/sampling.hpp"

namespace connect2d::client {

// Reported before each retry, for logs and progress displays.
struct RetryEvent {
  std::size_t attempt = 0;         // the attempt about to be made, 1 for the first retry
  std::string failed_server;       // the URL that just failed
  std::string next_server;         // the URL about to be tried
  std::string reason;              // "cannot connect", "HTTP 503: queue_full: ..."
  std::chrono::milliseconds pause{0};  // how long the client waits first
};

struct ClientOptions {
  // http://HOST[:PORT][/PREFIX] of each server. Requests start at the next server in turn (spreading
  // the load) and fail over to the following ones. At least one.
  std::vector<std::string> servers;
  // Sent as "Authorization: Bearer TOKEN" when not empty.
  std::string token;
  std::chrono::milliseconds connection_timeout{10'000};
  std::chrono::milliseconds read_timeout{30'000};   // for each read of the answer
  std::chrono::milliseconds write_timeout{30'000};  // for each write of the request
  // Attempts per call, over all servers; 0 means 2 x servers + 2.
  std::size_t max_attempts = 0;
  // The pause before the k-th retry is initial_backoff x 2^(k-1), at most max_backoff; when the
  // server about to be tried asked for more with Retry-After (seconds), that, up to max_retry_after.
  std::chrono::milliseconds initial_backoff{50};
  std::chrono::milliseconds max_backoff{2'000};
  std::chrono::milliseconds max_retry_after{10'000};
  // Called before each retry, from the calling thread. May be empty.
  std::function<void(const RetryEvent&)> on_retry;
  // The HTTP library writes without MSG_NOSIGNAL, so writing to a connection the server has closed
  // raises SIGPIPE, which ends the process by default. With this set the client ignores SIGPIPE,
  // if nothing else handles it, so that the write fails (and is retried) instead.
  bool ignore_sigpipe = true;
};

// The answer of GET /healthz or /readyz.
struct Probe {
  bool ok = false;      // 200
  int status = 0;       // 0 when no server answered
  std::string server;   // the URL that answered last
  std::string message;  // "ok"; or why not: "cannot connect", "HTTP 503: draining: ..."
};

// Thread-safe: calls may come from several threads at once. Each thread keeps its own keep-alive
// connection to each server, made on first use.
class Client {
 public:
  // Throws std::invalid_argument for no servers or a malformed URL.
  explicit Client(ClientOptions options);
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  // POST /v1/reconstruct: what connect2d::reconstruct(points, options) returns. The server takes
  // options.mode, .delaunay and .stages; other options must keep their defaults (it has no way to
  // receive them), else std::invalid_argument. Without `with_times` the server leaves
  // stats.times_ms out, and the times in the Result are 0.
  Result reconstruct(const std::vector<Point>& points, const Options& options = {}, bool with_times = true) const;

  // POST /v1/reconstruct/image: what sampling::reconstruct_image(encoded, sampling, geometry)
  // returns, with the geometry options of images (sampling::image_options) in `mode`; without a
  // mode, the default for the method (components, curves for edges). Every sampling option is
  // sent except max_pixels: the server applies its own --max-image-pixels. With `with_stages` the
  // result holds the intermediate graphs (Result::stages), as with Options::stages.
  sampling::ImageReconstruction reconstruct_image(std::string_view encoded,
                                                  const sampling::SamplingOptions& sampling = {},
                                                  std::optional<Mode> mode = std::nullopt,
                                                  bool with_times = true, bool with_stages = false) const;

  // GET /healthz and GET /readyz (503 while the server drains). Each server is asked once, in the
  // order given, until one answers 200; never throws for a failed or refused request.
  Probe health() const;
  Probe readiness() const;

  const std::vector<ServerUrl>& servers() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace connect2d::client
