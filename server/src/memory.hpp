// Memory admission: each request reserves an estimate of its peak memory from a daemon-wide budget
// before the heavy work starts, so that concurrent requests that fit one by one cannot together
// exceed the container's limit. A request that does not fit now is answered 503 (retry later); one
// that could never fit, 413.
#pragma once

#include <cstdint>
#include <mutex>
#include <optional>

#include "connect2d/sampling/sampling.hpp"

namespace connect2d::server {

class MemoryBudget {
 public:
  // `total` bytes may be reserved at once; 0 means no limit.
  explicit MemoryBudget(std::uint64_t total) : total_(total) {}
  MemoryBudget(const MemoryBudget&) = delete;
  MemoryBudget& operator=(const MemoryBudget&) = delete;

  // Bytes held until it is destroyed.
  class Reservation {
   public:
    Reservation(Reservation&& other) noexcept : budget_(other.budget_), bytes_(other.bytes_) { other.budget_ = nullptr; }
    Reservation& operator=(Reservation&&) = delete;
    Reservation(const Reservation&) = delete;
    Reservation& operator=(const Reservation&) = delete;
    ~Reservation();
    std::uint64_t bytes() const { return bytes_; }

   private:
    friend class MemoryBudget;
    Reservation(MemoryBudget* budget, std::uint64_t bytes) : budget_(budget), bytes_(bytes) {}
    MemoryBudget* budget_;
    std::uint64_t bytes_;
  };

  enum class Refusal { busy, too_large };
  // A reservation of `bytes`, or why not: too_large when it exceeds the whole budget, busy when
  // what other requests hold leaves too little now.
  std::optional<Reservation> reserve(std::uint64_t bytes, Refusal& why);

  std::uint64_t total() const { return total_; }
  std::uint64_t reserved() const;

 private:
  void release(std::uint64_t bytes);

  const std::uint64_t total_;
  mutable std::mutex mutex_;
  std::uint64_t reserved_ = 0;
};

// The memory limit of this process's cgroup (v2 memory.max, or v1 memory.limit_in_bytes); 0 when
// there is none.
std::uint64_t cgroup_memory_limit();

// Peak memory estimates, measured on this code (docs/reliability.md): a point request needs about
// 256 bytes per point beyond its body; a picture its decoded pixels plus 8 bytes per pixel of
// working images, plus the sampled points' reconstruction.
std::uint64_t points_request_bytes(std::size_t points);
std::uint64_t image_request_bytes(const sampling::ImageInfo& info, std::size_t max_points);

// Gives freed memory back to the system (after a large request), where the allocator can.
void return_free_memory();

}  // namespace connect2d::server
