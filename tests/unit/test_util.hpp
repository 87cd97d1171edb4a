// Small helpers shared by the unit tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include "connect2d/reconstruct.hpp"

namespace connect2d::test {

using EdgeSet = std::set<std::pair<Index, Index>>;

inline std::pair<Index, Index> key(Index a, Index b) { return {std::min(a, b), std::max(a, b)}; }

inline EdgeSet edge_set(const std::vector<Edge>& edges) {
  EdgeSet s;
  for (const Edge& e : edges) s.insert(key(e.a, e.b));
  return s;
}

inline EdgeSet curve_edges(const Curve& c) {
  EdgeSet s;
  for (std::size_t i = 0; i < c.indices.size(); ++i) s.insert(key(c.indices[i], c.indices[(i + 1) % c.indices.size()]));
  return s;
}

// Edges of the closed polygon visiting `order`.
inline EdgeSet cycle_edges(const std::vector<Index>& order) {
  Curve c;
  c.indices = order;
  return curve_edges(c);
}

// n points on a circle, counter-clockwise from angle `phase`.
inline std::vector<Point> circle(std::size_t n, double radius = 1.0, double phase = 0.0, Point centre = {0, 0}) {
  std::vector<Point> pts;
  const double pi = std::acos(-1.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = phase + 2 * pi * double(i) / double(n);
    pts.push_back({centre.x + radius * std::cos(a), centre.y + radius * std::sin(a)});
  }
  return pts;
}

inline std::vector<Index> iota(std::size_t n, Index start = 0) {
  std::vector<Index> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = start + Index(i);
  return v;
}

// Rotates a closed curve so that it starts at its lowest index (the core's convention).
inline std::vector<Index> canonical(std::vector<Index> cycle) {
  std::rotate(cycle.begin(), std::min_element(cycle.begin(), cycle.end()), cycle.end());
  return cycle;
}

}  // namespace connect2d::test
