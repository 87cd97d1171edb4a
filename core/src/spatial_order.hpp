// The order of points along a Hilbert curve over their bounding box, in which the pipeline works
// on large inputs (see reconstruct()).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "connect2d/types.hpp"

namespace connect2d::detail {

namespace hilbert {

// The curve's state at a cell: whether the coordinates below it are complemented and whether they
// are swapped (the two commute), as the bits above have turned the quadrant's curve. For a state
// and four bits of x and of y: the curve's eight bits there and the state after them, found once
// by following the curve one bit at a time.
struct Step {
  std::uint8_t digits;
  std::uint8_t state;
};
struct Table {
  Step step[4][256];
};
constexpr Table make_table() {
  Table t{};
  for (unsigned state = 0; state < 4; ++state) {
    for (unsigned xy = 0; xy < 256; ++xy) {
      bool flip = state & 1, swap = state & 2;
      unsigned digits = 0;
      for (int bit = 3; bit >= 0; --bit) {
        unsigned rx = (xy >> (4 + bit)) & 1, ry = (xy >> bit) & 1;
        if (flip) {
          rx ^= 1;
          ry ^= 1;
        }
        if (swap) {
          const unsigned r = rx;
          rx = ry;
          ry = r;
        }
        digits = (digits << 2) | ((3 * rx) ^ ry);
        if (ry == 0) {
          if (rx == 1) flip = !flip;
          swap = !swap;
        }
      }
      t.step[state][xy] = {static_cast<std::uint8_t>(digits), static_cast<std::uint8_t>((flip ? 1 : 0) | (swap ? 2 : 0))};
    }
  }
  return t;
}
inline constexpr Table table = make_table();

}  // namespace hilbert

// The distance along the Hilbert curve through the 2^bits by 2^bits grid to the cell (x, y);
// bits a multiple of 4, at most 32.
inline std::uint64_t hilbert_distance(std::uint32_t x, std::uint32_t y, unsigned bits) {
  std::uint64_t d = 0;
  unsigned state = 0;
  for (int shift = static_cast<int>(bits) - 4; shift >= 0; shift -= 4) {
    const unsigned xy = (((x >> shift) & 15u) << 4) | ((y >> shift) & 15u);
    const hilbert::Step s = hilbert::table.step[state][xy];
    d = (d << 8) | s.digits;
    state = s.state;
  }
  return d;
}

// Indices of `points` (all finite) in the order their positions take along a Hilbert curve over a
// 2^32 by 2^32 grid on their bounding box; points in one cell in index order. A function of the
// positions alone for points at least 2^-32 of the box apart. O(n log n), on all cores for
// large inputs.
std::vector<Index> hilbert_order(const std::vector<Point>& points);

}  // namespace connect2d::detail
