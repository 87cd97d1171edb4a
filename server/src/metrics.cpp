#include "metrics.hpp"

#include <algorithm>
#include <cstdio>

namespace connect2d::server {
namespace {

std::string format_double(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

Metrics::Metrics(std::vector<std::string> routes) : routes_(std::move(routes)) {
  routes_.emplace_back("other");
  latency_.resize(routes_.size());
}

std::size_t Metrics::route_index(const std::string& route) const {
  const auto it = std::find(routes_.begin(), routes_.end() - 1, route);
  return static_cast<std::size_t>(it - routes_.begin());
}

void Metrics::record_request(std::size_t route, int status, double seconds, std::uint64_t bytes_in,
                             std::uint64_t bytes_out) {
  if (route >= routes_.size()) route = routes_.size() - 1;
  const std::size_t bucket = static_cast<std::size_t>(
      std::lower_bound(bucket_bounds.begin(), bucket_bounds.end(), seconds) - bucket_bounds.begin());
  std::lock_guard<std::mutex> lock(mutex_);
  ++requests_[{route, status}];
  Histogram& h = latency_[route];
  ++h.buckets[bucket];
  h.sum += seconds;
  ++h.count;
  bytes_in_ += bytes_in;
  bytes_out_ += bytes_out;
}

void Metrics::record_rejection(const std::string& reason) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++rejections_[reason];
}

std::string Metrics::render(std::size_t queued, std::size_t busy_workers, std::size_t workers,
                            std::size_t open_connections, bool ready) const {
  std::string out;
  out.reserve(4096);
  std::lock_guard<std::mutex> lock(mutex_);

  out += "# HELP connect2d_http_requests_total HTTP requests answered, by route and status.\n";
  out += "# TYPE connect2d_http_requests_total counter\n";
  for (const auto& [key, n] : requests_) {
    out += "connect2d_http_requests_total{route=\"" + routes_[key.first] + "\",status=\"" +
           std::to_string(key.second) + "\"} " + std::to_string(n) + "\n";
  }

  out += "# HELP connect2d_http_request_duration_seconds Time from the start of a request to its answer.\n";
  out += "# TYPE connect2d_http_request_duration_seconds histogram\n";
  for (std::size_t r = 0; r < routes_.size(); ++r) {
    const Histogram& h = latency_[r];
    if (h.count == 0) continue;
    const std::string label = "route=\"" + routes_[r] + "\"";
    std::uint64_t cumulative = 0;
    for (std::size_t b = 0; b < bucket_bounds.size(); ++b) {
      cumulative += h.buckets[b];
      out += "connect2d_http_request_duration_seconds_bucket{" + label + ",le=\"" + format_double(bucket_bounds[b]) +
             "\"} " + std::to_string(cumulative) + "\n";
    }
    cumulative += h.buckets.back();
    out += "connect2d_http_request_duration_seconds_bucket{" + label + ",le=\"+Inf\"} " +
           std::to_string(cumulative) + "\n";
    out += "connect2d_http_request_duration_seconds_sum{" + label + "} " + format_double(h.sum) + "\n";
    out += "connect2d_http_request_duration_seconds_count{" + label + "} " + std::to_string(h.count) + "\n";
  }

  out += "# HELP connect2d_http_rejections_total Requests answered with an error, by reason (the error code).\n";
  out += "# TYPE connect2d_http_rejections_total counter\n";
  for (const auto& [reason, n] : rejections_)
    out += "connect2d_http_rejections_total{reason=\"" + reason + "\"} " + std::to_string(n) + "\n";

  out += "# HELP connect2d_points_processed_total Points given to the reconstruction.\n";
  out += "# TYPE connect2d_points_processed_total counter\n";
  out += "connect2d_points_processed_total " + std::to_string(points_.load()) + "\n";

  out += "# HELP connect2d_http_requests_in_flight Requests being read, computed or answered.\n";
  out += "# TYPE connect2d_http_requests_in_flight gauge\n";
  out += "connect2d_http_requests_in_flight " + std::to_string(in_flight_.load()) + "\n";

  out += "# HELP connect2d_http_request_bytes_total Request body bytes received.\n";
  out += "# TYPE connect2d_http_request_bytes_total counter\n";
  out += "connect2d_http_request_bytes_total " + std::to_string(bytes_in_) + "\n";
  out += "# HELP connect2d_http_response_bytes_total Response body bytes sent.\n";
  out += "# TYPE connect2d_http_response_bytes_total counter\n";
  out += "connect2d_http_response_bytes_total " + std::to_string(bytes_out_) + "\n";

  out += "# HELP connect2d_queue_length Connections with a request waiting for a worker.\n";
  out += "# TYPE connect2d_queue_length gauge\n";
  out += "connect2d_queue_length " + std::to_string(queued) + "\n";
  out += "# HELP connect2d_workers_busy Workers serving a connection.\n";
  out += "# TYPE connect2d_workers_busy gauge\n";
  out += "connect2d_workers_busy " + std::to_string(busy_workers) + "\n";
  out += "# HELP connect2d_workers Worker threads.\n";
  out += "# TYPE connect2d_workers gauge\n";
  out += "connect2d_workers " + std::to_string(workers) + "\n";
  out += "# HELP connect2d_open_connections Client connections open.\n";
  out += "# TYPE connect2d_open_connections gauge\n";
  out += "connect2d_open_connections " + std::to_string(open_connections) + "\n";
  out += "# HELP connect2d_ready 1 while accepting work, 0 while draining.\n";
  out += "# TYPE connect2d_ready gauge\n";
  out += std::string("connect2d_ready ") + (ready ? "1" : "0") + "\n";
  return out;
}

}  // namespace connect2d::server
