#include "connect2d/outliers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>


namespace connect2d {

namespace {

double distance2(const Point& a, const Point& b) {
  const double dx = a.x - b.x;
  const double dy = a.y - b.y;
  return dx * dx + dy * dy;
}

// Squared distance from q to the segment ab.
double segment_distance2(const Point& q, const Point& a, const Point& b) {
  const double ex = b.x - a.x;
  const double ey = b.y - a.y;
  const double len2 = ex * ex + ey * ey;
  const double u = len2 > 0 ? std::clamp(((q.x - a.x) * ex + (q.y - a.y) * ey) / len2, 0.0, 1.0) : 0.0;
  return distance2(q, {a.x + u * ex, a.y + u * ey});
}

// Where each point is on the curves: its curve (kNoCurve when on none) and its place along it.
constexpr std::uint32_t kNoCurve = std::numeric_limits<std::uint32_t>::max();
struct Places {
  std::vector<std::uint32_t> curve;
  std::vector<std::uint32_t> place;
};

Places places_on(std::size_t point_count, const std::vector<Curve>& curves) {
  Places out{std::vector<std::uint32_t>(point_count, kNoCurve), std::vector<std::uint32_t>(point_count, 0)};
  for (std::size_t c = 0; c < curves.size(); ++c) {
    for (std::size_t i = 0; i < curves[c].indices.size(); ++i) {
      out.curve[curves[c].indices[i]] = static_cast<std::uint32_t>(c);
      out.place[curves[c].indices[i]] = static_cast<std::uint32_t>(i);
    }
  }
  return out;
}

// Curve edges around a place looked at for the local spacing: edges i - kWindow .. i + kWindow - 1
// around place i (edge j joins places j and j + 1), fewer near the ends of an open curve.
constexpr std::size_t kWindow = 8;

// The median length of those edges of a curve of m places, given the length of edge j by
// length(j); 0 when it has none. `window` is scratch.
template <typename Length>
double median_edge_near(std::size_t i, std::size_t m, bool closed, Length&& length, std::vector<double>& window) {
  const auto places = static_cast<std::ptrdiff_t>(m);
  const std::ptrdiff_t edges = closed ? places : places - 1;
  window.clear();
  for (std::ptrdiff_t d = -static_cast<std::ptrdiff_t>(kWindow); d < static_cast<std::ptrdiff_t>(kWindow); ++d) {
    if (static_cast<std::ptrdiff_t>(window.size()) == edges) break;
    std::ptrdiff_t j = static_cast<std::ptrdiff_t>(i) + d;
    if (closed) {
      j = ((j % edges) + edges) % edges;
    } else if (j < 0 || j >= edges) {
      continue;
    }
    window.push_back(length(static_cast<std::size_t>(j)));
  }
  if (window.empty()) return 0;
  const auto mid = window.begin() + static_cast<std::ptrdiff_t>(window.size() / 2);
  std::nth_element(window.begin(), mid, window.end());
  return *mid;
}

// The two nearest Delaunay neighbours of c that are not marked (no_vertex and infinity where there
// are fewer), with their squared distances.
struct TwoNearest {
  Index a = std::numeric_limits<Index>::max();
  Index b = std::numeric_limits<Index>::max();
  double da = std::numeric_limits<double>::infinity();
  double db = std::numeric_limits<double>::infinity();
};

TwoNearest two_nearest_unmarked(const Triangulation& t, const std::vector<Point>& points, Index c,
                                const std::vector<char>& marked) {
  TwoNearest out;
  t.for_each_neighbour(c, [&](Index w) {
    if (marked[w]) return;
    const double d = distance2(points[w], points[c]);
    if (d < out.da) {
      out.b = out.a;
      out.db = out.da;
      out.a = w;
      out.da = d;
    } else if (d < out.db) {
      out.b = w;
      out.db = d;
    }
  });
  return out;
}

}  // namespace

std::vector<Index> suspects(const Triangulation& t, const std::vector<Point>& points, const OutlierOptions& options,
                            std::vector<double>& second) {
  const std::size_t n = t.vertex_count();
  constexpr double inf = std::numeric_limits<double>::infinity();
  // The second smallest of value(u, w) over the Delaunay neighbours w of each vertex u, into
  // out[u] (infinity for fewer than two). One sweep over the edges in the order of the triangles,
  // each edge once, for both its ends: the engines leave triangles near in the plane near in the
  // list, so the points and running minima a triangle needs are still in the cache from the
  // triangles before it. Looping over the vertices instead fetches every neighbour from memory
  // (their indices are the input's, often shuffled): 3 to 4 times as long at a million points,
  // even on two cores. The two smallest of a set do not depend on the order they come in.
  std::vector<double> first(n, inf);
  auto second_smallest = [&](std::vector<double>& out, auto&& value) {
    std::fill(first.begin(), first.end(), inf);
    out.assign(n, inf);
    auto offer = [&](Index u, double d) {
      if (d < first[u]) {
        out[u] = first[u];
        first[u] = d;
      } else if (d < out[u]) {
        out[u] = d;
      }
    };
    const auto half_edges = static_cast<Triangulation::HalfEdge>(t.twin.size());
    for (Triangulation::HalfEdge h = 0; h < half_edges; ++h) {
      if (t.twin_of(h) > h) continue;  // the other half-edge of the edge does it (or did)
      const Index u = t.origin(h), w = t.target(h);
      offer(u, value(u, w));
      offer(w, value(w, u));
    }
  };
  // Squared distance to the second-nearest Delaunay neighbour (the nearest neighbour always is
  // one, the second-nearest nearly always; either way an upper bound).
  second_smallest(second, [&](Index u, Index w) { return distance2(points[u], points[w]); });

  // 1. Candidates: against the second smallest of the same distance over the Delaunay neighbours
  // (the lower quartile of six): a stray point's neighbours are partly other stray points, or
  // points of sparse parts; two of them on a curve are enough.
  std::vector<double> usual;
  second_smallest(usual, [&](Index, Index w) { return second[w]; });
  std::vector<double>().swap(first);  // its memory back (assigning {} would keep it)
  const double ratio2 = options.ratio * options.ratio;
  std::vector<Index> candidates;
  for (Index v = 0; v < n; ++v) {
    if (std::isfinite(second[v]) && std::isfinite(usual[v]) && second[v] > ratio2 * usual[v]) candidates.push_back(v);
  }
  if (candidates.empty()) return candidates;

  // 2. The detour through each candidate from its two nearest neighbours that are not candidates.
  std::vector<char> candidate(n, 0);
  for (Index c : candidates) candidate[c] = 1;
  std::vector<Index> out;
  for (Index c : candidates) {
    const TwoNearest near = two_nearest_unmarked(t, points, c, candidate);
    const Index a = near.a;
    const Index b = near.b;
    const double da = near.da;
    const double db = near.db;
    if (!std::isfinite(db)) {  // among other candidates only
      out.push_back(c);
      continue;
    }
    const double ab = std::sqrt(distance2(points[a], points[b]));
    const double detour = std::sqrt(da) + std::sqrt(db) - ab;
    const double spacing = std::max({ab, std::sqrt(second[a]), std::sqrt(second[b])});
    if (detour > options.detour * spacing) out.push_back(c);
  }
  return out;
}

std::vector<bool> far_from_curves(const Triangulation& t, const std::vector<Point>& points,
                                  const std::vector<Curve>& curves, const std::vector<Point>& queries,
                                  const std::vector<Index>& starts, const OutlierOptions& options) {
  // The local spacing at every curve point: the median length of the curve edges within
  // kWindow places of it (fewer near the ends of an open curve).
  std::vector<double> spacing(points.size(), 0);
  constexpr Index none = std::numeric_limits<Index>::max();
  std::vector<Index> before(points.size(), none);  // the curve neighbours of each point
  std::vector<Index> after(points.size(), none);
  std::vector<double> lengths;
  std::vector<double> window;
  for (const Curve& c : curves) {
    const std::size_t m = c.indices.size();
    if (m < 2) continue;
    for (std::size_t i = 0; i < m; ++i) {
      if (c.closed || i > 0) before[c.indices[i]] = c.indices[(i + m - 1) % m];
      if (c.closed || i + 1 < m) after[c.indices[i]] = c.indices[(i + 1) % m];
    }
    const std::size_t edges = c.closed ? m : m - 1;
    lengths.resize(edges);
    for (std::size_t i = 0; i < edges; ++i) {
      lengths[i] = std::sqrt(distance2(points[c.indices[i]], points[c.indices[(i + 1) % m]]));
    }
    for (std::size_t i = 0; i < m; ++i) {
      spacing[c.indices[i]] = median_edge_near(i, m, c.closed, [&](std::size_t j) { return lengths[j]; }, window);
    }
  }
  std::vector<bool> out(queries.size(), false);
  for (std::size_t k = 0; k < queries.size(); ++k) {
    const Point& q = queries[k];
    // Greedy walk: in a Delaunay triangulation a point that is not the nearest to q has a
    // neighbour nearer to q.
    Index v = starts[k];
    double best = distance2(points[v], q);
    for (Index next = v;; v = next) {
      t.for_each_neighbour(v, [&](Index w) {
        const double d = distance2(points[w], q);
        if (d < best) {
          best = d;
          next = w;
        }
      });
      if (next == v) break;
    }
    // The distance to the curve near v: to its edges at v and at its two neighbours (a point in a
    // gap of the samples is as near to the edge across the gap as the curve is curved there).
    double near = best;
    for (const Index u : {v, before[v], after[v]}) {
      if (u == none) continue;
      for (const Index w : {before[u], after[u]}) {
        if (w != none) near = std::min(near, segment_distance2(q, points[u], points[w]));
      }
    }
    best = near;
    double local = spacing[v];
    if (!(local > 0)) {
      double nearest = std::numeric_limits<double>::infinity();
      t.for_each_neighbour(v, [&](Index w) { nearest = std::min(nearest, distance2(points[w], points[v])); });
      local = 2 * std::sqrt(nearest);
    }
    out[k] = std::sqrt(best) > std::max(options.reach * local, options.floor);
  }
  return out;
}

bool may_be_far(const Triangulation& t, const std::vector<Point>& points, const std::vector<Curve>& curves,
                const std::vector<Index>& suspected, const OutlierOptions& options) {
  // Of `reach`: the spacing from the curves through every point can be larger than the one test 3
  // sees where strays pull those curves out (3/8: every result on the seeded outlier suite is the
  // same as without this test; half of it loses two strays of 7,338 there).
  constexpr double kMargin = 0.375;
  const Places where = places_on(points.size(), curves);
  const std::vector<std::uint32_t>& curve_of = where.curve;
  const std::vector<std::uint32_t>& place = where.place;
  std::vector<char> suspect(points.size(), 0);
  for (Index s : suspected) suspect[s] = 1;
  std::vector<double> window;
  for (Index s : suspected) {
    // The nearest point that is not a suspect among the Delaunay neighbours: no nearer than the
    // nearest of all the others, so never an underestimate of the distance to their curves' points.
    const TwoNearest near = two_nearest_unmarked(t, points, s, suspect);
    const Index v = near.a;
    if (v == std::numeric_limits<Index>::max() || curve_of[v] == kNoCurve) return true;
    const Curve& curve = curves[curve_of[v]];
    const std::size_t m = curve.indices.size();
    const double local = median_edge_near(place[v], m, curve.closed, [&](std::size_t j) {
      return std::sqrt(distance2(points[curve.indices[j]], points[curve.indices[(j + 1) % m]]));
    }, window);
    if (!(local > 0) || std::sqrt(near.da) > std::max(kMargin * options.reach * local, options.floor)) return true;
  }
  return false;
}

bool stands_out(const std::vector<Point>& points, const std::vector<Curve>& curves, const std::vector<Index>& suspected) {
  constexpr double kSpacings = 3;
  constexpr double kTurn = 0.7071067811865476;  // cos 45 degrees
  const Places where = places_on(points.size(), curves);
  const std::vector<std::uint32_t>& curve_of = where.curve;
  const std::vector<std::uint32_t>& place = where.place;
  std::vector<double> window;
  for (Index s : suspected) {
    if (curve_of[s] == kNoCurve) return true;  // left off the curves
    const Curve& curve = curves[curve_of[s]];
    const std::size_t m = curve.indices.size();
    if (!curve.closed || m < 2 * kWindow + 5) continue;
    auto at = [&](std::ptrdiff_t d) {
      const auto i = static_cast<std::ptrdiff_t>(place[s]) + d;
      const auto mm = static_cast<std::ptrdiff_t>(m);
      return points[curve.indices[static_cast<std::size_t>(((i % mm) + mm) % mm)]];
    };
    auto length = [](const Point& a, const Point& b) { return std::hypot(a.x - b.x, a.y - b.y); };
    window.clear();
    for (std::ptrdiff_t d = 1; d <= static_cast<std::ptrdiff_t>(kWindow); ++d) {
      window.push_back(length(at(d), at(d + 1)));
      window.push_back(length(at(-d), at(-d - 1)));
    }
    const auto mid = window.begin() + static_cast<std::ptrdiff_t>(window.size() / 2);
    std::nth_element(window.begin(), mid, window.end());
    const double spacing = *mid;
    const Point p = at(-1), q = at(0), n = at(1);
    const double pq = length(p, q), qn = length(q, n);
    if (pq + qn - length(p, n) > kSpacings * spacing) return true;
    if (std::max(pq, qn) <= kSpacings * spacing) continue;
    // The turn from the curve before p into p -> q, and from q -> n into the curve after n.
    auto cosine = [&](const Point& a, const Point& b, const Point& c) {
      const double ux = b.x - a.x, uy = b.y - a.y, vx = c.x - b.x, vy = c.y - b.y;
      const double l = std::hypot(ux, uy) * std::hypot(vx, vy);
      return l > 0 ? (ux * vx + uy * vy) / l : 1.0;
    };
    if (cosine(at(-2), p, q) < kTurn || cosine(q, n, at(2)) < kTurn) return true;
  }
  return false;
}

}  // namespace connect2d
