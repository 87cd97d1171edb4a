// Biased randomised insertion order for incremental Delaunay construction.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "bounding_box.hpp"
#include "connect2d/delaunay.hpp"
#include "spatial_order.hpp"
#include "splitmix.hpp"

namespace connect2d::detail {
std::vector<Index> brio_order(const std::vector<Point>& points, std::vector<Index> ids, std::uint64_t seed) {
  if (ids.empty()) return ids;
  SplitMix64 rng{seed};
  for (std::size_t i = ids.size() - 1; i > 0; --i) std::swap(ids[i], ids[rng.below(i + 1)]);

  const Box box = bounding_box(points, ids);
  const double extent = std::max({box.width(), box.height(), 1e-300});
  const double cells = 65535.0 / extent;
  std::vector<std::uint32_t> key(points.size());
  for (Index i : ids) {
    const auto cx = static_cast<std::uint32_t>(std::clamp((points[i].x - box.minx) * cells, 0.0, 65535.0));
    const auto cy = static_cast<std::uint32_t>(std::clamp((points[i].y - box.miny) * cells, 0.0, 65535.0));
    key[i] = static_cast<std::uint32_t>(hilbert_distance(cx, cy, 16));
  }
  // Rounds: the last half, then the quarter before it, ..., each sorted along the curve.
  auto by_key = [&](Index a, Index b) { return key[a] != key[b] ? key[a] < key[b] : a < b; };
  std::size_t end = ids.size();
  while (end > 0) {
    const std::size_t begin = end < 64 ? 0 : end / 2;
    std::sort(ids.begin() + static_cast<std::ptrdiff_t>(begin), ids.begin() + static_cast<std::ptrdiff_t>(end),
              by_key);
    end = begin;
  }
  return ids;
}

}  // namespace connect2d::detail
