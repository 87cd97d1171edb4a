#include "memory.hpp"

#include <fstream>
#include <string>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace connect2d::server {

MemoryBudget::Reservation::~Reservation() {
  if (budget_) budget_->release(bytes_);
}

std::optional<MemoryBudget::Reservation> MemoryBudget::reserve(std::uint64_t bytes, Refusal& why) {
  if (total_ == 0) return Reservation(nullptr, bytes);
  if (bytes > total_) {
    why = Refusal::too_large;
    return std::nullopt;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (reserved_ + bytes > total_) {
    why = Refusal::busy;
    return std::nullopt;
  }
  reserved_ += bytes;
  return Reservation(this, bytes);
}

std::uint64_t MemoryBudget::reserved() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return reserved_;
}

void MemoryBudget::release(std::uint64_t bytes) {
  std::lock_guard<std::mutex> lock(mutex_);
  reserved_ -= bytes;
}

std::uint64_t cgroup_memory_limit() {
  // Beyond this a "limit" is the kernel's way of saying none (v1 writes 2^63 rounded to pages).
  constexpr std::uint64_t unlimited = std::uint64_t{1} << 60;
  for (const char* path : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    std::ifstream in(path);
    std::string text;
    if (!(in >> text)) continue;
    if (text == "max") return 0;
    try {
      const std::uint64_t v = std::stoull(text);
      return v >= unlimited ? 0 : v;
    } catch (const std::exception&) {
      continue;
    }
  }
  return 0;
}

std::uint64_t points_request_bytes(std::size_t points) { return std::uint64_t{256} * points; }

std::uint64_t image_request_bytes(const sampling::ImageInfo& info, std::size_t max_points) {
  const std::uint64_t pixels = static_cast<std::uint64_t>(info.width) * static_cast<std::uint64_t>(info.height);
  const std::uint64_t channel_bytes = info.bit_depth > 8 ? 2 : 1;
  const std::uint64_t channels = info.channels > 0 ? static_cast<std::uint64_t>(info.channels) : 4;
  return pixels * (channels * channel_bytes + 8) + points_request_bytes(max_points);
}

void return_free_memory() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

}  // namespace connect2d::server
