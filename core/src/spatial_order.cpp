#include "spatial_order.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "bounding_box.hpp"
#include "parallel.hpp"

namespace connect2d::detail {

std::vector<Index> hilbert_order(const std::vector<Point>& points) {
  const std::size_t n = points.size();
  if (n == 0) return {};
  const Box box = bounding_box(points);
  const double lo_x = box.minx, lo_y = box.miny, hi_x = box.maxx, hi_y = box.maxy;
  // One scale for both axes, so that the cells are square; the extent as long double cannot
  // overflow, and the grid index stays below 2^32.
  const long double extent = std::max(static_cast<long double>(hi_x) - lo_x, static_cast<long double>(hi_y) - lo_y);
  const long double scale = extent > 0 ? 4294967295.0L / extent : 0;
  auto cell = [&](double v, double lo) {
    const long double c = (static_cast<long double>(v) - lo) * scale;
    return static_cast<std::uint32_t>(std::min<long double>(c, 4294967295.0L));
  };
  struct Key {
    std::uint64_t distance;
    Index index;
  };
  std::vector<Key> keys(n);
  parallel_slices(n, worker_count(n), [&](std::size_t from, std::size_t to) {
    for (std::size_t i = from; i < to; ++i) {
      keys[i] = {hilbert_distance(cell(points[i].x, lo_x), cell(points[i].y, lo_y), 32), static_cast<Index>(i)};
    }
  });
  // By distance, in index order on a tie: an LSD radix sort, stable, of keys made in index order,
  // in 11-bit passes (2,048 places to write to stay in the cache; 16-bit passes took longer than a
  // comparison sort), each pass on all cores: every slice writes its part of each bucket after the
  // parts of the slices before it. Digits all keys share are skipped.
  constexpr int digit_bits = 11;
  constexpr std::size_t buckets = std::size_t{1} << digit_bits;
  const std::size_t parts = worker_count(n);
  std::vector<Key> buffer(n);
  std::vector<std::size_t> count(parts * buckets);
  for (int shift = 0; shift < 64; shift += digit_bits) {
    auto digit = [shift](const Key& k) { return static_cast<std::size_t>(k.distance >> shift) & (buckets - 1); };
    std::fill(count.begin(), count.end(), 0);
    parallel_slices(parts, parts, [&](std::size_t from, std::size_t to) {
      for (std::size_t p = from; p < to; ++p) {
        for (std::size_t i = n * p / parts; i < n * (p + 1) / parts; ++i) ++count[p * buckets + digit(keys[i])];
      }
    });
    std::size_t with_first = 0;  // keys with the first key's digit
    for (std::size_t p = 0; p < parts; ++p) with_first += count[p * buckets + digit(keys[0])];
    if (with_first == n) continue;
    std::size_t sum = 0;
    for (std::size_t b = 0; b < buckets; ++b) {
      for (std::size_t p = 0; p < parts; ++p) {
        const std::size_t here = count[p * buckets + b];
        count[p * buckets + b] = sum;
        sum += here;
      }
    }
    parallel_slices(parts, parts, [&](std::size_t from, std::size_t to) {
      for (std::size_t p = from; p < to; ++p) {
        std::size_t* place = &count[p * buckets];
        for (std::size_t i = n * p / parts; i < n * (p + 1) / parts; ++i) buffer[place[digit(keys[i])]++] = keys[i];
      }
    });
    keys.swap(buffer);
  }
  std::vector<Index> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = keys[k].index;
  return order;
}

}  // namespace connect2d::detail
