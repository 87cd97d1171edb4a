// Biased randomised insertion order for incremental Delaunay construction.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "bounding_box.hpp"
#include "connect2d/delaunay.hpp"
#include "splitmix.hpp"

namespace connect2d::detail {
namespace {

// Position along a Hilbert curve of order 16 for cell (x, y), both in [0, 65536).
std::uint32_t hilbert_index(std::uint32_t x, std::uint32_t y) {
  constexpr std::uint32_t n = 1u << 16;
  std::uint32_t d = 0;
  for (std::uint32_t s = n / 2; s > 0; s /= 2) {
    const std::uint32_t rx = (x & s) ? 1u : 0u;
    const std::uint32_t ry = (y & s) ? 1u : 0u;
    d += s * s * ((3u * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) {
        x = n - 1 - x;
        y = n - 1 - y;
      }
      std::swap(x, y);
    }
  }
  return d;
}

}  // namespace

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
    key[i] = hilbert_index(cx, cy);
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
