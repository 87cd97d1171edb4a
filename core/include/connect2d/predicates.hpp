// Robust geometric predicates on double coordinates.
//
// orient2d is exact: a fast floating-point evaluation with a forward error bound, and when the
// result is too close to zero to trust, an exact evaluation with floating-point expansions
// (Shewchuk, "Adaptive Precision Floating-Point Arithmetic and Fast Robust Geometric Predicates").
// Collinearity checks, the triangulation validity checks and the invariant checker depend on it.
#pragma once

#include <cmath>
#include <vector>

#include "connect2d/types.hpp"

namespace connect2d {

// Sign of the signed area of (a, b, c): +1 counter-clockwise, -1 clockwise, 0 collinear. Exact.
int orient2d(const Point& a, const Point& b, const Point& c);

// +1 when d lies inside the circle through a, b, c (counter-clockwise), -1 outside, 0 on it. Exact:
// a floating-point filter, then expansion arithmetic when the filter cannot decide.
int incircle(const Point& a, const Point& b, const Point& c, const Point& d);

// Whether the closed segments pq and rs share a point. Exact.
bool segments_intersect(const Point& p, const Point& q, const Point& r, const Point& s);

inline double distance(const Point& a, const Point& b) {
  const double dx = a.x - b.x;
  const double dy = a.y - b.y;
  return std::sqrt(dx * dx + dy * dy);
}

// The power of two that brings the largest finite coordinate magnitude near 1 when it lies outside
// [2^-400, 2^400], else 0. Products of coordinates beyond that range overflow or underflow, which
// would break exact orientation and lengths; scaling by a power of two is exact and preserves every
// predicate, so the stages run on ldexp(points, -exponent) instead.
int rescale_exponent(const std::vector<Point>& points);
std::vector<Point> scaled(const std::vector<Point>& points, int exponent);

}  // namespace connect2d
