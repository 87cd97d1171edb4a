#include "connect2d/invariants.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "connect2d/predicates.hpp"

namespace connect2d {
namespace {

struct Segment {
  Index a, b;       // endpoints (input indices)
  std::size_t curve;
};

// +1 counter-clockwise, -1 clockwise (0 for fewer than 3 vertices or a spike), exactly: the turn
// at the lowest-leftmost vertex, which is convex on a simple curve. A signed area in doubles is
// not enough: with coordinates many orders of magnitude apart (DBL_MAX next to 17 becomes 1 next
// to 2^-1020 after rescaling) its terms cancel to 0 and a correct curve read as clockwise.
int orientation(const std::vector<Point>& pts, const Curve& c) {
  const std::size_t n = c.indices.size();
  if (n < 3) return 0;
  std::size_t low = 0;
  for (std::size_t i = 1; i < n; ++i) {
    const Point& p = pts[c.indices[i]];
    const Point& q = pts[c.indices[low]];
    if (p.x < q.x || (p.x == q.x && p.y < q.y)) low = i;
  }
  return orient2d(pts[c.indices[(low + n - 1) % n]], pts[c.indices[low]], pts[c.indices[(low + 1) % n]]);
}

// Even-odd test of p against a closed curve. Whether p lies left of the crossing is decided by
// orient2d rather than by computing the crossing, for the same reason as orientation().
bool contains(const std::vector<Point>& pts, const Curve& c, const Point& p) {
  bool in = false;
  const std::size_t n = c.indices.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Point& a = pts[c.indices[i]];
    const Point& b = pts[c.indices[j]];
    if ((a.y > p.y) == (b.y > p.y)) continue;
    const int side = orient2d(a, b, p);
    if (b.y > a.y ? side > 0 : side < 0) in = !in;
  }
  return in;
}

bool share_endpoint(const Segment& s, const Segment& t) {
  return s.a == t.a || s.a == t.b || s.b == t.a || s.b == t.b;
}

// Two edges that share one endpoint may not overlap along a line.
bool overlap_at_shared(const std::vector<Point>& pts, const Segment& s, const Segment& t) {
  const Index shared = (s.a == t.a || s.a == t.b) ? s.a : s.b;
  const Index so = s.a == shared ? s.b : s.a;
  const Index to = t.a == shared ? t.b : t.a;
  const Point &o = pts[shared], &p = pts[so], &q = pts[to];
  if (orient2d(o, p, q) != 0) return false;
  return (p.x - o.x) * (q.x - o.x) + (p.y - o.y) * (q.y - o.y) > 0;  // same direction from o
}

}  // namespace

std::string InvariantReport::summary() const {
  std::string s;
  for (std::size_t i = 0; i < violations.size() && i < 10; ++i) s += violations[i] + "\n";
  if (violations.size() > 10) s += "... and " + std::to_string(violations.size() - 10) + " more\n";
  return s;
}

InvariantReport check_invariants(const std::vector<Point>& input, const Result& result) {
  const int exponent = rescale_exponent(input);
  if (exponent != 0) return check_invariants(scaled(input, exponent), result);
  const std::vector<Point>& points = input;
  InvariantReport report;
  auto fail = [&](std::string message) { report.violations.push_back(std::move(message)); };
  const std::size_t n = points.size();
  // 0 unseen, 1 on a curve, 2 uncovered, 3 duplicate, 4 outlier
  std::vector<std::uint8_t> role(n, 0);
  auto claim = [&](Index i, std::uint8_t r, const char* what) {
    if (i >= n) {
      fail(std::string(what) + " index " + std::to_string(i) + " out of range");
      return;
    }
    if (role[i] != 0) {
      fail("point " + std::to_string(i) + " appears more than once (as " + what + ")");
      return;
    }
    role[i] = r;
  };
  std::vector<Segment> segments;
  for (std::size_t c = 0; c < result.curves.size(); ++c) {
    const Curve& curve = result.curves[c];
    const std::size_t k = curve.indices.size();
    if (curve.closed && k < 3) fail("closed curve " + std::to_string(c) + " has fewer than 3 vertices");
    if (!curve.closed && k == 0) fail("open curve " + std::to_string(c) + " has no vertex");
    for (Index i : curve.indices) claim(i, 1, "curve vertex");
    for (std::size_t i = 0; i < edge_count(curve); ++i) segments.push_back({curve.indices[i], curve.indices[(i + 1) % k], c});
  }
  for (Index i : result.uncovered) claim(i, 2, "uncovered");
  for (Index i : result.outliers) claim(i, 4, "outlier");
  for (const auto& d : result.duplicates) {
    claim(d.first, 3, "duplicate");
    if (d.second >= n || role[d.second] == 3) fail("duplicate " + std::to_string(d.first) + " kept as a dropped point");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (role[i] == 0) fail("point " + std::to_string(i) + " is on no curve and not reported");
  }
  if (!report.ok()) return report;

  // Crossings: bucket segments on a uniform grid sized to the average edge, test pairs per cell.
  if (!segments.empty()) {
    double minx = points[segments[0].a].x, maxx = minx, miny = points[segments[0].a].y, maxy = miny, total = 0;
    for (const Segment& s : segments) {
      for (Index v : {s.a, s.b}) {
        minx = std::min(minx, points[v].x);
        maxx = std::max(maxx, points[v].x);
        miny = std::min(miny, points[v].y);
        maxy = std::max(maxy, points[v].y);
      }
      total += distance(points[s.a], points[s.b]);
    }
    const double extent = std::max(maxx - minx, maxy - miny);
    double cell = std::max(2.0 * total / static_cast<double>(segments.size()), extent / 4096.0);
    // Edges between subnormal coordinates can have lengths that underflow to 0: one cell then.
    if (!(cell > 0) || !std::isfinite(cell)) cell = std::numeric_limits<double>::max();
    const auto cells_x = static_cast<std::int64_t>((maxx - minx) / cell) + 1;
    const auto cells_y = static_cast<std::int64_t>((maxy - miny) / cell) + 1;
    std::unordered_map<std::int64_t, std::vector<std::uint32_t>> grid;
    std::vector<std::uint32_t> long_segments;  // spanning too many cells: tested against every segment
    for (std::uint32_t i = 0; i < segments.size(); ++i) {
      const Point &p = points[segments[i].a], &q = points[segments[i].b];
      const auto x0 = static_cast<std::int64_t>((std::min(p.x, q.x) - minx) / cell);
      const auto x1 = std::min(cells_x - 1, static_cast<std::int64_t>((std::max(p.x, q.x) - minx) / cell));
      const auto y0 = static_cast<std::int64_t>((std::min(p.y, q.y) - miny) / cell);
      const auto y1 = std::min(cells_y - 1, static_cast<std::int64_t>((std::max(p.y, q.y) - miny) / cell));
      if ((x1 - x0 + 1) * (y1 - y0 + 1) > 1024) {
        long_segments.push_back(i);
        continue;
      }
      for (auto x = x0; x <= x1; ++x) {
        for (auto y = y0; y <= y1; ++y) grid[x * cells_y + y].push_back(i);
      }
    }
    std::vector<std::pair<std::uint32_t, std::uint32_t>> hits;
    auto test = [&](std::uint32_t i, std::uint32_t j) {
      const Segment &s = segments[i], &u = segments[j];
      const Point &p = points[s.a], &q = points[s.b], &r = points[u.a], &w = points[u.b];
      const bool bad = share_endpoint(s, u) ? overlap_at_shared(points, s, u) : segments_intersect(p, q, r, w);
      if (bad) hits.emplace_back(std::min(i, j), std::max(i, j));
    };
    for (const auto& entry : grid) {
      const auto& bucket = entry.second;
      for (std::size_t i = 0; i < bucket.size(); ++i) {
        for (std::size_t j = i + 1; j < bucket.size(); ++j) test(bucket[i], bucket[j]);
      }
    }
    for (std::uint32_t i : long_segments) {
      for (std::uint32_t j = 0; j < segments.size(); ++j) {
        if (j != i) test(i, j);
      }
    }
    std::sort(hits.begin(), hits.end());
    hits.erase(std::unique(hits.begin(), hits.end()), hits.end());
    for (const auto& h : hits) {
      const Segment &s = segments[h.first], &u = segments[h.second];
      fail("edges (" + std::to_string(s.a) + ", " + std::to_string(s.b) + ") and (" + std::to_string(u.a) + ", " +
           std::to_string(u.b) + ") intersect");
    }
  }

  // Orientation: interior on the left, so a closed curve nested in an even number of others runs
  // counter-clockwise and one nested in an odd number (a hole) clockwise. Open curves bound nothing.
  const std::size_t curves = result.curves.size();
  if (curves <= 256) {
    for (std::size_t c = 0; c < curves; ++c) {
      const Curve& curve = result.curves[c];
      if (!curve.closed) continue;
      const Point& probe = points[curve.indices[0]];
      std::size_t depth = 0;
      for (std::size_t o = 0; o < curves; ++o) {
        if (o != c && result.curves[o].closed && contains(points, result.curves[o], probe)) ++depth;
      }
      const bool ccw = orientation(points, curve) > 0;
      if (ccw != (depth % 2 == 0)) {
        fail("curve " + std::to_string(c) + (depth % 2 == 0 ? " should run counter-clockwise" : " should run clockwise"));
      }
    }
  }
  return report;
}

}  // namespace connect2d
