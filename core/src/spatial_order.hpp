// The order of points along a Hilbert curve over their bounding box, in which the pipeline works
// on large inputs (see reconstruct()).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "connect2d/types.hpp"

namespace connect2d::detail {

// The distance along the Hilbert curve through the 2^bits by 2^bits grid (bits at most 32) to the
// cell (x, y).
inline std::uint64_t hilbert_distance(std::uint64_t x, std::uint64_t y, unsigned bits) {
  const std::uint64_t n = std::uint64_t{1} << bits;
  std::uint64_t d = 0;
  for (std::uint64_t s = n / 2; s > 0; s /= 2) {
    const std::uint64_t rx = (x & s) ? 1 : 0;
    const std::uint64_t ry = (y & s) ? 1 : 0;
    d += s * s * ((3 * rx) ^ ry);
    // The quadrant's curve, turned to start where the curve enters it.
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

// Indices of `points` (all finite) in the order their positions take along a Hilbert curve over a
// 2^32 by 2^32 grid on their bounding box; points in one cell in index order. A function of the
// positions alone for points at least 2^-32 of the box apart. O(n log n), on all cores for
// large inputs.
std::vector<Index> hilbert_order(const std::vector<Point>& points);

}  // namespace connect2d::detail
