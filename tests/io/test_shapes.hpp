// Small point sets with known reconstructions, shared by the serialization tests.
#pragma once

#include <cmath>
#include <vector>

#include "connect2d/types.hpp"

namespace connect2d::io::testing {

inline std::vector<Point> unit_square() {
  return {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
}

// Twice the signed area of the polygon through `ring` (positive: counter-clockwise).
inline double signed_area2(const std::vector<Point>& ring) {
  double a = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Point& p = ring[i];
    const Point& q = ring[(i + 1) % ring.size()];
    a += p.x * q.y - q.x * p.y;
  }
  return a;
}

// Two well separated rings of `n` points each: a unit circle around the origin, and a circle of
// radius 10 around it. In Mode::components the outer ring's region contains the inner cluster.
inline std::vector<Point> ring(double radius, int n, double phase = 0) {
  std::vector<Point> out;
  for (int i = 0; i < n; ++i) {
    const double t = phase + 2 * M_PI * i / n;
    out.push_back({radius * std::cos(t), radius * std::sin(t)});
  }
  return out;
}

}  // namespace connect2d::io::testing
