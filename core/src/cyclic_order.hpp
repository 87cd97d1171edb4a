// Closed curves as cyclic orders of points: reversing a path of one, and the form in which every
// stage returns them.
#pragma once

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include "connect2d/predicates.hpp"
#include "connect2d/types.hpp"

namespace connect2d::detail {

// Reverses the `count` entries of the cyclic order `order` from index `first` on (wrapping around
// its end), keeping pos[v] the index of v in it.
inline void reverse_cyclic(std::vector<Index>& order, std::vector<Index>& pos, std::size_t first, std::size_t count) {
  const std::size_t m = order.size();
  if (count < 2) return;
  // l walks forward from the first entry and r back from the last, each wrapping around: in runs
  // up to the next wrap of either, so that the inner loop has no wrap tests (the repair spends a
  // fair part of its time here).
  Index* const o = order.data();
  std::size_t l = first, r = (first + count - 1) % m;
  for (std::size_t steps = count / 2; steps > 0;) {
    const std::size_t run = std::min({steps, m - l, r + 1});
    for (std::size_t k = 0; k < run; ++k) {
      const Index a = o[l + k], b = o[r - k];
      o[l + k] = b;
      o[r - k] = a;
      pos[b] = static_cast<Index>(l + k);
      pos[a] = static_cast<Index>(r - k);
    }
    steps -= run;
    l = l + run == m ? 0 : l + run;
    r = r + 1 == run ? m - 1 : r - run;
  }
}

// Whether the simple polygon `order` runs counter-clockwise. Its lexicographically smallest vertex
// is a strictly convex corner, so one exact orientation test there decides.
inline bool counter_clockwise(const std::vector<Index>& order, const std::vector<Point>& points) {
  const std::size_t m = order.size();
  std::size_t extreme = 0;
  for (std::size_t i = 1; i < m; ++i) {
    const Point& p = points[order[i]];
    const Point& e = points[order[extreme]];
    if (p.x < e.x || (p.x == e.x && p.y < e.y)) extreme = i;
  }
  return orient2d(points[order[(extreme + m - 1) % m]], points[order[extreme]], points[order[(extreme + 1) % m]]) > 0;
}

// The simple polygon `order` counter-clockwise from its lowest index.
inline Curve oriented(const std::vector<Index>& order, const std::vector<Point>& points) {
  const std::size_t m = order.size();
  const std::size_t low = static_cast<std::size_t>(std::min_element(order.begin(), order.end()) - order.begin());
  const bool ccw = counter_clockwise(order, points);
  Curve curve;
  curve.indices.reserve(m);
  for (std::size_t i = 0; i < m; ++i) curve.indices.push_back(order[ccw ? (low + i) % m : (low + m - i) % m]);
  return curve;
}

}  // namespace connect2d::detail
