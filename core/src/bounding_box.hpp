// Axis-aligned bounding box of points, or of a subset of them.
#pragma once

#include <algorithm>
#include <vector>

#include "connect2d/types.hpp"

namespace connect2d::detail {

struct Box {
  double minx, maxx, miny, maxy;
  double width() const { return maxx - minx; }
  double height() const { return maxy - miny; }
};

// `ids` must not be empty.
inline Box bounding_box(const std::vector<Point>& points, const std::vector<Index>& ids) {
  Box b{points[ids[0]].x, points[ids[0]].x, points[ids[0]].y, points[ids[0]].y};
  for (Index i : ids) {
    b.minx = std::min(b.minx, points[i].x);
    b.maxx = std::max(b.maxx, points[i].x);
    b.miny = std::min(b.miny, points[i].y);
    b.maxy = std::max(b.maxy, points[i].y);
  }
  return b;
}

// Of all points; `points` must not be empty.
inline Box bounding_box(const std::vector<Point>& points) {
  Box b{points[0].x, points[0].x, points[0].y, points[0].y};
  for (const Point& p : points) {
    b.minx = std::min(b.minx, p.x);
    b.maxx = std::max(b.maxx, p.x);
    b.miny = std::min(b.miny, p.y);
    b.maxy = std::max(b.maxy, p.y);
  }
  return b;
}

}  // namespace connect2d::detail
