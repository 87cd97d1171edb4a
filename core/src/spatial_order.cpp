#include "spatial_order.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "bounding_box.hpp"
#include "parallel.hpp"
#include "radix_sort.hpp"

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
  // By distance, in index order on a tie (a stable sort of keys made in index order), on all
  // cores; 11-bit digits, where 16-bit ones took longer than a comparison sort.
  std::vector<Key> buffer;
  radix_sort(keys, buffer, 64, 11, worker_count(n), [](const Key& k) { return k.distance; });
  std::vector<Index> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = keys[k].index;
  return order;
}

}  // namespace connect2d::detail
