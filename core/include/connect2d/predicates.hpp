// Robust geometric predicates on double coordinates.
//
// orient2d is exact: a fast floating-point evaluation with a forward error bound, and when the
// result is too close to zero to trust, an exact evaluation with floating-point expansions
// (Shewchuk, "Adaptive Precision Floating-Point Arithmetic and Fast Robust Geometric Predicates").
// Collinearity checks, the triangulation validity checks and the invariant checker depend on it.
#pragma once

#include "connect2d/types.hpp"

namespace connect2d {

// Sign of the signed area of (a, b, c): +1 counter-clockwise, -1 clockwise, 0 collinear. Exact.
int orient2d(const Point& a, const Point& b, const Point& c);

// Whether the closed segments pq and rs share a point. Exact.
bool segments_intersect(const Point& p, const Point& q, const Point& r, const Point& s);

double distance(const Point& a, const Point& b);

}  // namespace connect2d
