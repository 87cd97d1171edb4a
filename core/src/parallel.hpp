// Work split over the cores for the few steps of the pipeline that are large, independent and
// worth it (sorting a million keys, scanning a million edges). Results never depend on the number
// of threads: every split is followed by a deterministic merge, and the orders used are total.
#pragma once

#include <algorithm>
#include <cstddef>
#include <exception>
#include <iterator>
#include <system_error>
#include <thread>
#include <vector>

namespace connect2d::detail {

// Below this many items one thread does it all: starting threads costs more than it saves.
constexpr std::size_t kParallelFrom = 1 << 16;

// Below this many points, two whole readings of the pipeline's later stages (a few milliseconds
// each from here) run one after the other; from here a thread of their own costs far less than
// they take.
constexpr std::size_t kReadingsInParallelFrom = 1 << 12;

// Threads for one call: the cores, at most 4 (the merges are sequential).
inline std::size_t worker_count(std::size_t items, std::size_t from = kParallelFrom) {
  if (items < from) return 1;
  const unsigned cores = std::thread::hardware_concurrency();
  return std::clamp<std::size_t>(cores, 1, 4);
}

// f(begin, end) over `parts` contiguous slices of [0, n), the first in this thread.
template <typename F>
void parallel_slices(std::size_t n, std::size_t parts, F&& f) {
  if (parts <= 1) {
    f(std::size_t{0}, n);
    return;
  }
  std::vector<std::thread> threads;
  threads.reserve(parts - 1);
  std::vector<std::size_t> here;  // slices no thread could be had for (a process or container limit)
  for (std::size_t k = 1; k < parts; ++k) {
    try {
      threads.emplace_back([&f, n, parts, k] { f(n * k / parts, n * (k + 1) / parts); });
    } catch (const std::system_error&) {
      here.push_back(k);
    }
  }
  f(std::size_t{0}, n / parts);
  for (std::size_t k : here) f(n * k / parts, n * (k + 1) / parts);
  for (std::thread& t : threads) t.join();
}

// f() and g(), g on another thread when there are at least `from` items and another core;
// returns when both have, rethrowing what the first of them to throw threw (f's when both do).
template <typename F, typename G>
void run_both(std::size_t items, F&& f, G&& g, std::size_t from = kParallelFrom) {
  if (worker_count(items, from) <= 1) {
    f();
    g();
    return;
  }
  std::exception_ptr g_failed;
  std::thread other;
  try {
    other = std::thread([&] {
      try {
        g();
      } catch (...) {
        g_failed = std::current_exception();
      }
    });
  } catch (const std::system_error&) {  // no thread to be had (a process or container limit)
    f();
    g();
    return;
  }
  try {
    f();
  } catch (...) {
    other.join();
    throw;
  }
  other.join();
  if (g_failed) std::rethrow_exception(g_failed);
}

// std::sort with `less` a strict total order (so the result is the one sorted order), on several
// threads for large ranges: slices sorted in parallel, then merged pairwise.
template <typename RandomIt, typename Less>
void parallel_sort(RandomIt first, RandomIt last, Less less) {
  const auto n = static_cast<std::size_t>(last - first);
  const std::size_t parts = worker_count(n);
  if (parts <= 1) {
    std::sort(first, last, less);
    return;
  }
  std::vector<std::size_t> bounds(parts + 1);
  for (std::size_t k = 0; k <= parts; ++k) bounds[k] = n * k / parts;
  parallel_slices(parts, parts, [&](std::size_t from, std::size_t to) {
    for (std::size_t k = from; k < to; ++k) {
      std::sort(first + static_cast<std::ptrdiff_t>(bounds[k]), first + static_cast<std::ptrdiff_t>(bounds[k + 1]), less);
    }
  });
  for (std::size_t width = 1; width < parts; width *= 2) {
    for (std::size_t k = 0; k + width < parts; k += 2 * width) {
      const std::size_t end = std::min(k + 2 * width, parts);
      std::inplace_merge(first + static_cast<std::ptrdiff_t>(bounds[k]),
                         first + static_cast<std::ptrdiff_t>(bounds[k + width]),
                         first + static_cast<std::ptrdiff_t>(bounds[end]), less);
    }
  }
}

}  // namespace connect2d::detail
