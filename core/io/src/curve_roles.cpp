#include "connect2d/io/curve_roles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "connect2d/predicates.hpp"

namespace connect2d::io {

namespace {

// A closed curve of fewer than three points encloses no area, so it is around nothing.
bool bounds_region(const Curve& curve) { return curve.closed && curve.indices.size() >= 3; }

}  // namespace

const char* to_string(CurveRole role) {
  switch (role) {
    case CurveRole::outer:
      return "outer";
    case CurveRole::hole:
      return "hole";
    case CurveRole::open:
      return "open";
  }
  return "unknown";
}

std::vector<std::optional<std::uint32_t>> enclosing_curves(const std::vector<Point>& points,
                                                          const std::vector<Curve>& curves) {
  std::vector<std::optional<std::uint32_t>> parent(curves.size());
  struct CurveEdge {
    std::uint32_t curve;
    Index a;
    Index b;
  };
  // One closed curve or none: nothing can be around anything.
  if (std::count_if(curves.begin(), curves.end(), [](const Curve& c) { return bounds_region(c); }) < 2) return parent;
  std::vector<CurveEdge> edges;
  double ymin = std::numeric_limits<double>::infinity();
  double ymax = -std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const std::vector<Index>& ix = curves[c].indices;
    if (!bounds_region(curves[c])) continue;
    for (std::size_t i = 0; i < ix.size(); ++i) {
      edges.push_back({static_cast<std::uint32_t>(c), ix[i], ix[(i + 1) % ix.size()]});
      ymin = std::min(ymin, points[ix[i]].y);
      ymax = std::max(ymax, points[ix[i]].y);
    }
  }
  // Horizontal strips holding the edges whose y-range meets them. The strip of a y value is
  // monotone in y even in floating point, so every edge that spans a vertex's y is in its strip.
  const std::size_t strips = std::clamp<std::size_t>(edges.size() / 4, 1, std::size_t{1} << 20);
  const double range = ymax - ymin;
  auto strip_of = [&](double y) {
    if (!(range > 0)) return std::size_t{0};
    const double s = std::floor((y - ymin) / range * static_cast<double>(strips));
    return static_cast<std::size_t>(std::clamp(s, 0.0, static_cast<double>(strips - 1)));
  };
  std::vector<std::size_t> start(strips + 1, 0);
  for (const CurveEdge& e : edges) {
    const auto [lo, hi] = std::minmax(points[e.a].y, points[e.b].y);
    for (std::size_t s = strip_of(lo), last = strip_of(hi); s <= last; ++s) ++start[s + 1];
  }
  for (std::size_t s = 0; s < strips; ++s) start[s + 1] += start[s];
  std::vector<std::uint32_t> in_strip(start[strips]);
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const auto [lo, hi] = std::minmax(points[edges[i].a].y, points[edges[i].b].y);
    for (std::size_t s = strip_of(lo), last = strip_of(hi); s <= last; ++s) {
      in_strip[fill[s]++] = static_cast<std::uint32_t>(i);
    }
  }

  // A vertex of a curve lies on no other curve, so a ray from it crosses the edges of another curve
  // an odd number of times exactly when that curve is around it. The curves around one curve are
  // nested in each other, so the one directly around it is the one with the most curves around it.
  std::vector<std::vector<std::uint32_t>> around(curves.size());
  std::vector<std::uint32_t> crossed;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    if (!bounds_region(curves[c])) continue;
    const Point& r = points[curves[c].indices.front()];
    const std::size_t s = strip_of(r.y);
    crossed.clear();
    for (std::size_t k = start[s]; k < start[s + 1]; ++k) {
      const CurveEdge& e = edges[in_strip[k]];
      if (e.curve == c) continue;
      const Point& p = points[e.a];
      const Point& q = points[e.b];
      if ((p.y > r.y) == (q.y > r.y)) continue;  // half-open: counts a vertex at r.y once
      const Point& lo = p.y < q.y ? p : q;
      const Point& hi = p.y < q.y ? q : p;
      if (orient2d(lo, hi, r) > 0) crossed.push_back(e.curve);  // r left of the upward edge
    }
    std::sort(crossed.begin(), crossed.end());
    for (std::size_t i = 0; i < crossed.size();) {
      std::size_t j = i;
      while (j < crossed.size() && crossed[j] == crossed[i]) ++j;
      if ((j - i) % 2 == 1) around[c].push_back(crossed[i]);
      i = j;
    }
  }
  for (std::size_t c = 0; c < curves.size(); ++c) {
    for (std::uint32_t a : around[c]) {
      if (around[a].size() + 1 == around[c].size()) parent[c] = a;
    }
  }
  return parent;
}

std::vector<CurveRole> curve_roles(const std::vector<Point>& points, const std::vector<Curve>& curves) {
  const std::vector<std::optional<std::uint32_t>> parent = enclosing_curves(points, curves);
  std::vector<CurveRole> roles(curves.size(), CurveRole::outer);
  for (std::size_t c = 0; c < curves.size(); ++c) {
    if (!curves[c].closed) {
      roles[c] = CurveRole::open;
      continue;
    }
    bool odd = false;
    for (std::optional<std::uint32_t> p = parent[c]; p; p = parent[*p]) odd = !odd;
    if (odd) roles[c] = CurveRole::hole;
  }
  return roles;
}

}  // namespace connect2d::io
