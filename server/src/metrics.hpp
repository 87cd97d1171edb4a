// Counters for /metrics, in the Prometheus text exposition format (version 0.0.4).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace connect2d::server {

class Metrics {
 public:
  // `routes`: the label values for requests; an extra "other" collects unknown paths.
  explicit Metrics(std::vector<std::string> routes);

  // Index of `route` in the list given to the constructor; the "other" index when unknown.
  std::size_t route_index(const std::string& route) const;
  const std::string& route_name(std::size_t index) const { return routes_[index]; }

  void record_request(std::size_t route, int status, double seconds, std::uint64_t bytes_in,
                      std::uint64_t bytes_out);
  void record_rejection(const std::string& reason);
  void add_points(std::uint64_t n) { points_.fetch_add(n, std::memory_order_relaxed); }
  void request_started() { in_flight_.fetch_add(1, std::memory_order_relaxed); }
  void request_finished() { in_flight_.fetch_sub(1, std::memory_order_relaxed); }
  long in_flight() const { return in_flight_.load(std::memory_order_relaxed); }

  // `queued`, `busy_workers`, `workers` and `open_connections` are sampled by the caller.
  std::string render(std::size_t queued, std::size_t busy_workers, std::size_t workers,
                     std::size_t open_connections, bool ready) const;

 private:
  static constexpr std::array<double, 14> bucket_bounds = {0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05,
                                                           0.1,    0.25,  0.5,    1,     2.5,   5,     10};
  struct Histogram {
    std::array<std::uint64_t, bucket_bounds.size() + 1> buckets{};  // last: +Inf
    double sum = 0;
    std::uint64_t count = 0;
  };

  std::vector<std::string> routes_;
  mutable std::mutex mutex_;
  std::map<std::pair<std::size_t, int>, std::uint64_t> requests_;  // (route, status)
  std::vector<Histogram> latency_;                                 // by route
  std::map<std::string, std::uint64_t> rejections_;
  std::uint64_t bytes_in_ = 0;
  std::uint64_t bytes_out_ = 0;
  std::atomic<std::uint64_t> points_{0};
  std::atomic<long> in_flight_{0};
};

}  // namespace connect2d::server
