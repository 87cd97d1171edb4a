// Stage 1 dispatcher: input checks, exact duplicates, engine choice, validation and fallback.
#include "connect2d/delaunay.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <string>

#include "connect2d/predicates.hpp"
#include "parallel.hpp"

namespace connect2d {
namespace {

struct Prepared {
  std::vector<Index> distinct;  // indices of distinct points, ascending
  std::vector<std::pair<Index, Index>> duplicates;
  // False when every point was taken as distinct without looking (see presumed_distinct).
  bool searched = true;
};

// x, then y: the order along the line for collinear points, and the order CGAL's tie rule uses.
bool lexicographically_less(const Point& p, const Point& q) { return p.x != q.x ? p.x < q.x : p.y < q.y; }

void check_finite(const std::vector<Point>& points) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!std::isfinite(points[i].x) || !std::isfinite(points[i].y)) {
      throw Error(ErrorCode::non_finite,
                  "point " + std::to_string(i) + " has a non-finite coordinate", static_cast<Index>(i));
    }
  }
}

// Every point taken as distinct, for CGAL, which finds exact duplicates itself as it inserts
// (each position gets one vertex): the sort that finds them beforehand is then needed only when
// CGAL's vertices are fewer than the points (see run_engine). Empty when the points do not span
// the plane, or are too few: prepare() then says so.
std::optional<Prepared> presumed_distinct(const std::vector<Point>& points) {
  check_finite(points);
  if (points.size() < 3) return std::nullopt;
  auto less = [&](std::size_t i, std::size_t j) { return lexicographically_less(points[i], points[j]); };
  std::size_t lowest = 0, highest = 0;  // lexicographic extremes
  for (std::size_t i = 1; i < points.size(); ++i) {
    if (less(i, lowest)) lowest = i;
    if (less(highest, i)) highest = i;
  }
  const Point& a = points[lowest];
  const Point& b = points[highest];
  if (!less(lowest, highest) ||
      std::all_of(points.begin(), points.end(), [&](const Point& p) { return orient2d(a, b, p) == 0; })) {
    return std::nullopt;
  }
  Prepared out;
  out.distinct.resize(points.size());
  std::iota(out.distinct.begin(), out.distinct.end(), Index{0});
  out.searched = false;
  return out;
}

Prepared prepare(const std::vector<Point>& points) {
  check_finite(points);
  // Sorted by position (then index) with the coordinates next to the index, not looked up through
  // it: the sort then reads memory in order.
  struct Key {
    double x;
    double y;
    Index i;
  };
  std::vector<Key> keys(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) keys[i] = {points[i].x, points[i].y, static_cast<Index>(i)};
  detail::parallel_sort(keys.begin(), keys.end(), [](const Key& p, const Key& q) {
    if (p.x != q.x) return p.x < q.x;
    if (p.y != q.y) return p.y < q.y;
    return p.i < q.i;
  });
  Prepared out;
  // Each duplicate names the first of its position in index order; the others are listed.
  std::vector<char> duplicate(points.size(), 0);
  Index lowest = 0;
  Index highest = 0;  // lexicographic extremes among the distinct points
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i + 1;
    while (j < keys.size() && keys[j].x == keys[i].x && keys[j].y == keys[i].y) {
      out.duplicates.emplace_back(keys[j].i, keys[i].i);
      duplicate[keys[j].i] = 1;
      ++j;
    }
    if (i == 0) lowest = keys[i].i;
    highest = keys[i].i;
    i = j;
  }
  std::vector<Key>().swap(keys);  // its memory back (assigning {} would keep it)
  out.distinct.reserve(points.size() - out.duplicates.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!duplicate[i]) out.distinct.push_back(static_cast<Index>(i));
  }
  if (out.distinct.size() < 3) {
    throw Error(ErrorCode::too_few_points, "need at least 3 distinct points, got " +
                                               std::to_string(out.distinct.size()));
  }
  const Point& a = points[lowest];
  const Point& b = points[highest];  // lexicographic extremes: distinct from a
  const bool all_collinear = std::all_of(out.distinct.begin(), out.distinct.end(),
                                         [&](Index i) { return orient2d(a, b, points[i]) == 0; });
  if (all_collinear) throw Error(ErrorCode::collinear, "all points lie on one line");
  std::sort(out.duplicates.begin(), out.duplicates.end());
  return out;
}

// Whether d is inside the circle through the counter-clockwise a, b, c when the four are exactly
// cocircular, under the symbolic perturbation CGAL's Delaunay_triangulation_2 applies to such ties
// (Devillers and Teillaud): the lexicographically largest of the four decides, by the orientation
// that takes its place in the circle test, falling back to the next largest while that is
// collinear.
bool inside_perturbed(const Point& a, const Point& b, const Point& c, const Point& d) {
  const Point* order[4] = {&a, &b, &c, &d};
  std::sort(order, order + 4, [](const Point* p, const Point* q) { return lexicographically_less(*p, *q); });
  for (int i = 3; i > 0; --i) {
    const Point* p = order[i];
    if (p == &d) return false;
    const int o = p == &c ? orient2d(a, b, d) : p == &b ? orient2d(a, d, c) : orient2d(d, b, c);
    if (o != 0) return o > 0;
  }
  return false;
}

// Brings a valid triangulation to the one Delaunay triangulation of `points` that every engine
// agrees on, by Lawson flips with exact incircle tests. Where four points are cocircular, either
// diagonal is Delaunay; the one kept is the one CGAL keeps (inside_perturbed), a symbolic
// perturbation under which the flips end at a unique triangulation whatever the engine produced:
// Subdiv2D breaks such ties otherwise, and its float grid can also miss the Delaunay diagonal of
// nearly cocircular points. CGAL's own triangulation is that one already. Returns the number of
// flips.
std::size_t canonical_delaunay(Triangulation& t, const std::vector<Point>& points) {
  using HalfEdge = Triangulation::HalfEdge;
  // Degree-four terms of the incircle test must neither overflow nor underflow.
  double lo_x = INFINITY, lo_y = INFINITY, hi_x = -INFINITY, hi_y = -INFINITY, largest = 0;
  for (Index v = 0; v < t.vertex_count(); ++v) {
    if (t.vertex_edge[v] == Triangulation::none) continue;
    lo_x = std::min(lo_x, points[v].x);
    hi_x = std::max(hi_x, points[v].x);
    lo_y = std::min(lo_y, points[v].y);
    hi_y = std::max(hi_y, points[v].y);
    largest = std::max({largest, std::fabs(points[v].x), std::fabs(points[v].y)});
  }
  if (!(largest <= 0x1p200) || !(std::max(hi_x - lo_x, hi_y - lo_y) >= 0x1p-200)) return 0;
  const auto half_edges = static_cast<HalfEdge>(t.twin.size());
  // Edge (a, b) with c and d opposite: flip when d is inside the circle of (a, b, c), or on it and
  // the lowest index of the four is a or b.
  auto illegal = [&](HalfEdge h) {
    const HalfEdge o = t.twin_of(h);
    if (o == Triangulation::none) return false;
    const Index a = t.origin(h), b = t.target(h);
    const Index c = t.origin(Triangulation::prev(h)), d = t.origin(Triangulation::prev(o));
    const int in = incircle(points[a], points[b], points[c], points[d]);
    if (in != 0) return in > 0;
    return inside_perturbed(points[a], points[b], points[c], points[d]);
  };
  auto set_twin = [&](HalfEdge h, HalfEdge o) {
    t.twin[static_cast<std::size_t>(h)] = o;
    if (o != Triangulation::none) t.twin[static_cast<std::size_t>(o)] = h;
  };
  // Every edge once (the half-edge with the larger twin), from the last: the ones illegal in the
  // triangulation as given are found first, on all cores (the test only reads). Then the flips,
  // each followed by the edges around it as a stack. An edge whose triangles a flip has changed
  // is tested again when its turn comes, so the flips are those of one stack holding every edge.
  // 0: not on the list; 1: legal in the triangulation as given; 2: illegal there.
  std::vector<char> listed(t.twin.size(), 0);
  detail::parallel_slices(t.twin.size(), detail::worker_count(t.twin.size()), [&](std::size_t from, std::size_t to) {
    for (std::size_t k = from; k < to; ++k) {
      const auto h = static_cast<HalfEdge>(k);
      if (t.twin_of(h) > h) listed[k] = illegal(h) ? 2 : 1;
    }
  });
  std::vector<char> touched(t.triangles.size(), 0);  // triangles a flip has changed
  std::vector<HalfEdge> stack;
  std::size_t flips = 0;
  // Every flip lowers the perturbed lifted surface, so the loop ends; the bound only guards
  // against an inconsistent predicate.
  const std::size_t limit = 16 * t.twin.size() + 1024;
  for (HalfEdge first = half_edges; first-- > 0 && flips < limit;) {
    const char state = listed[static_cast<std::size_t>(first)];
    if (state == 0) continue;
    if (state == 1) {
      // Still legal unless a flip changed its triangle or the one across it.
      if (flips == 0) continue;
      const HalfEdge o = t.twin_of(first);
      if (o == Triangulation::none) continue;
      if (!touched[Triangulation::triangle_of(first)] && !touched[Triangulation::triangle_of(o)]) continue;
    }
    stack.push_back(first);
    while (!stack.empty() && flips < limit) {
      const HalfEdge h = stack.back();
      stack.pop_back();
      if (!illegal(h)) continue;
      const HalfEdge o = t.twin_of(h);
      const std::uint32_t t1 = Triangulation::triangle_of(h), t2 = Triangulation::triangle_of(o);
      const Index a = t.origin(h), b = t.target(h);
      const Index c = t.origin(Triangulation::prev(h)), d = t.origin(Triangulation::prev(o));
      // A flip needs a strictly convex quadrilateral. Exact predicates always give one; the check
      // keeps the triangulation valid even where underflow makes the incircle test unreliable.
      if (orient2d(points[d], points[b], points[c]) <= 0 || orient2d(points[c], points[a], points[d]) <= 0) continue;
      // Outer neighbours: b->c and c->a of t1, a->d and d->b of t2.
      const HalfEdge bc = t.twin_of(Triangulation::next(h)), ca = t.twin_of(Triangulation::prev(h));
      const HalfEdge ad = t.twin_of(Triangulation::next(o)), db = t.twin_of(Triangulation::prev(o));
      // t1 becomes (d, b, c), t2 becomes (c, a, d); both stay counter-clockwise.
      t.triangles[t1] = {d, b, c};
      t.triangles[t2] = {c, a, d};
      const auto e1 = static_cast<HalfEdge>(3 * t1), e2 = static_cast<HalfEdge>(3 * t2);
      set_twin(e1, db);      // d -> b
      set_twin(e1 + 1, bc);  // b -> c
      set_twin(e1 + 2, e2 + 2);  // c -> d with d -> c
      set_twin(e2, ca);      // c -> a
      set_twin(e2 + 1, ad);  // a -> d
      ++flips;
      touched[t1] = 1;
      touched[t2] = 1;
      for (HalfEdge g : {e1, e1 + 1, e2, e2 + 1}) stack.push_back(g);
    }
  }
  if (flips > 0) t.index_vertices(t.vertex_count());
  return flips;
}

// The parts of check_triangulation() that need no geometry. Twins consistent and every distinct
// point on a triangle, counting the hull edges (and giving one) on the way:
std::string check_links(const Triangulation& t, std::size_t distinct_points, std::size_t& hull_edges,
                        Triangulation::HalfEdge& some_hull_edge) {
  using HalfEdge = Triangulation::HalfEdge;
  const auto half_edges = static_cast<HalfEdge>(t.twin.size());
  // In slices on all cores, each with its hull edges, its last one and its first inconsistency;
  // the answer is that of one pass in order.
  struct Slice {
    std::size_t hull_edges = 0;
    HalfEdge last_hull_edge = Triangulation::none;
    HalfEdge inconsistent = Triangulation::none;
  };
  const std::size_t parts = detail::worker_count(t.twin.size());
  std::vector<Slice> slices(parts);
  detail::parallel_slices(parts, parts, [&](std::size_t from, std::size_t to) {
    for (std::size_t k = from; k < to; ++k) {
      Slice& s = slices[k];
      const auto end = static_cast<HalfEdge>(t.twin.size() * (k + 1) / parts);
      for (auto h = static_cast<HalfEdge>(t.twin.size() * k / parts); h < end; ++h) {
        const HalfEdge o = t.twin_of(h);
        if (o == Triangulation::none) {
          ++s.hull_edges;
          s.last_hull_edge = h;
        } else if (o < 0 || o >= half_edges || t.twin_of(o) != h || t.origin(o) != t.target(h)) {
          s.inconsistent = h;
          break;
        }
      }
    }
  });
  hull_edges = 0;
  some_hull_edge = Triangulation::none;
  for (const Slice& s : slices) {
    if (s.inconsistent != Triangulation::none) {
      return "inconsistent neighbours at half-edge " + std::to_string(s.inconsistent);
    }
    hull_edges += s.hull_edges;
    if (s.last_hull_edge != Triangulation::none) some_hull_edge = s.last_hull_edge;
  }
  std::size_t present = 0;
  for (HalfEdge h : t.vertex_edge) present += h != Triangulation::none;
  if (present != distinct_points) {
    return std::to_string(distinct_points - std::min(present, distinct_points)) + " points missing";
  }
  if (hull_edges < 3 || some_hull_edge == Triangulation::none) return "no convex hull";
  return {};
}

// and as many triangles as a triangulation of them with that hull has.
std::string check_count(const Triangulation& t, std::size_t distinct_points, std::size_t hull_edges) {
  const std::size_t expected = 2 * distinct_points - 2 - hull_edges;
  if (t.triangles.size() != expected) {
    return std::to_string(t.triangles.size()) + " triangles where 2n - 2 - h = " + std::to_string(expected);
  }
  return {};
}

// Both, for a triangulation whose geometry is exact by construction (CGAL's). O(n).
std::string check_counts(const Triangulation& t, std::size_t distinct_points) {
  if (t.twin.size() != 3 * t.triangles.size()) return "twin table size mismatch";
  std::size_t hull_edges = 0;
  Triangulation::HalfEdge some_hull_edge = Triangulation::none;
  std::string failure = check_links(t, distinct_points, hull_edges, some_hull_edge);
  return failure.empty() ? check_count(t, distinct_points, hull_edges) : failure;
}

// With `strict`, a triangulation valid only at the engine's precision counts as a failure.
// A `prep` not searched for duplicates is made complete here when the engine found some.
bool run_engine(DelaunayEngine engine, const std::vector<Point>& points, Prepared& prep,
                const DelaunayOptions& options, bool strict, DelaunayResult& result, std::string& failure) {
  result = DelaunayResult{};
  result.engine = engine;
  std::vector<std::pair<Index, Index>> merged;
  std::vector<Point> grid;
  try {
    if (engine == DelaunayEngine::subdiv2d) {
      detail::triangulate_subdiv2d(points, prep.distinct, options.seed, result.triangulation, merged, grid);
    } else {
      detail::triangulate_cgal(points, prep.distinct, options.presorted, result.triangulation);
    }
  } catch (const Error& e) {
    if (e.code() == ErrorCode::engine_unavailable) throw;
    failure = e.what();
    return false;
  } catch (const std::exception& e) {
    failure = std::string(to_string(engine)) + " failed: " + e.what();
    return false;
  }
  if (strict && !merged.empty()) {
    failure = std::string(to_string(engine)) + " merged " + std::to_string(merged.size()) +
              " points closer than its grid precision";
    return false;
  }
  result.triangulation.index_vertices(points.size());
  if (!prep.searched) {
    const auto present = static_cast<std::size_t>(
        std::count_if(result.triangulation.vertex_edge.begin(), result.triangulation.vertex_edge.end(),
                      [](Triangulation::HalfEdge h) { return h != Triangulation::none; }));
    if (present < prep.distinct.size()) {
      // Duplicates after all. CGAL kept one of each position's points, whichever it inserted
      // last: the vertex becomes the position's first point, as with the duplicates known.
      prep = prepare(points);
      std::vector<Index> first(points.size());
      std::iota(first.begin(), first.end(), Index{0});
      for (const auto& [dropped, kept] : prep.duplicates) first[dropped] = kept;
      for (auto& triangle : result.triangulation.triangles) {
        for (Index& v : triangle) v = first[v];
      }
      result.triangulation.index_vertices(points.size());
    }
    prep.searched = true;
  }
  const std::size_t distinct = prep.distinct.size() - merged.size();
  // Structural validity is checked exactly in the coordinates the engine used; whether the
  // triangulation also holds in the original coordinates is checked separately.
  failure = engine == DelaunayEngine::cgal && !options.verify
                ? check_counts(result.triangulation, distinct)
                : check_triangulation(result.triangulation, grid.empty() ? points : grid, distinct);
  if (!failure.empty()) {
    failure = std::string(to_string(engine)) + " triangulation rejected: " + failure;
    return false;
  }
  if (!grid.empty()) {
    const std::string inexact = check_triangulation(result.triangulation, points, distinct);
    if (!inexact.empty()) {
      result.exact_geometry = false;
      failure = std::string(to_string(engine)) + " is exact only at its grid precision: " + inexact;
      if (strict) return false;
    }
  }
  // CGAL breaks cocircular ties as the canonical triangulation does: its triangulation is checked
  // for that only with `verify`.
  if (result.exact_geometry && (engine != DelaunayEngine::cgal || options.verify)) {
    result.flips = canonical_delaunay(result.triangulation, points);
  }
  std::size_t hull = 0;
  for (auto h : result.triangulation.twin) hull += h == Triangulation::none;
  result.hull_vertices = hull;
  result.duplicates = prep.duplicates;
  if (!merged.empty()) {
    // An exact duplicate may point at a point that the engine then merged into another: point it
    // at the one kept, so that every pair names a point on the triangulation.
    std::vector<Index> kept(points.size());
    std::iota(kept.begin(), kept.end(), Index{0});
    for (const auto& [dropped, into] : merged) kept[dropped] = into;
    for (auto& d : result.duplicates) d.second = kept[d.second];
  }
  result.duplicates.insert(result.duplicates.end(), merged.begin(), merged.end());
  std::sort(result.duplicates.begin(), result.duplicates.end());
  return true;
}

}  // namespace

bool engine_available(DelaunayEngine engine) {
#ifdef CONNECT2D_HAVE_CGAL
  (void)engine;
  return true;
#else
  return engine != DelaunayEngine::cgal;
#endif
}

DelaunayResult delaunay(const std::vector<Point>& points, const DelaunayOptions& options) {
  if (const int exponent = rescale_exponent(points); exponent != 0) return delaunay(scaled(points, exponent), options);
  if (points.size() > static_cast<std::size_t>(INT32_MAX / 6)) {
    throw Error(ErrorCode::invalid_option, "too many points for one triangulation");
  }
  if (!engine_available(options.engine)) {
    throw Error(ErrorCode::engine_unavailable, "this build has no CGAL engine (CONNECT2D_WITH_CGAL=OFF)");
  }
  const bool cgal = engine_available(DelaunayEngine::cgal);
  const bool cgal_first = options.engine == DelaunayEngine::cgal ||
                          (options.engine == DelaunayEngine::automatic && cgal && points.size() > options.cgal_above);
  std::optional<Prepared> presumed = cgal_first ? presumed_distinct(points) : std::nullopt;
  Prepared prep = presumed ? std::move(*presumed) : prepare(points);
  DelaunayResult result;
  std::string failure;
  if (options.engine != DelaunayEngine::automatic) {
    if (!run_engine(options.engine, points, prep, options, false, result, failure)) {
      throw Error(ErrorCode::triangulation_failed, failure);
    }
    if (!result.exact_geometry) result.fallback_reason = failure;
    return result;
  }
  if (!prep.searched) {
    // CGAL on every point; when the points turn out to be mostly duplicates, with few enough
    // distinct ones for Subdiv2D, they go the way below like any such input.
    const std::string reason = "more than " + std::to_string(options.cgal_above) + " points";
    const bool done = run_engine(DelaunayEngine::cgal, points, prep, options, true, result, failure);
    if (prep.distinct.size() > options.cgal_above) {
      if (!done) throw Error(ErrorCode::triangulation_failed, reason + "; " + failure);
      result.fallback_reason = reason;
      return result;
    }
  }
  if (!cgal || prep.distinct.size() <= options.cgal_above) {
    if (run_engine(DelaunayEngine::subdiv2d, points, prep, options, cgal, result, failure)) {
      if (!result.exact_geometry) result.fallback_reason = failure;
      return result;
    }
    if (!cgal) throw Error(ErrorCode::triangulation_failed, failure);
  } else {
    failure = "more than " + std::to_string(options.cgal_above) + " points";
  }
  const std::string reason = failure;
  if (!run_engine(DelaunayEngine::cgal, points, prep, options, true, result, failure)) {
    throw Error(ErrorCode::triangulation_failed, reason + "; " + failure);
  }
  result.fallback_reason = reason;
  return result;
}

std::string check_triangulation(const Triangulation& t, const std::vector<Point>& points,
                                std::size_t distinct_points) {
  using HalfEdge = Triangulation::HalfEdge;
  if (t.twin.size() != 3 * t.triangles.size()) return "twin table size mismatch";
  for (std::size_t i = 0; i < t.triangles.size(); ++i) {
    const auto& tri = t.triangles[i];
    for (Index v : tri) {
      if (v >= points.size()) return "triangle " + std::to_string(i) + " has an out-of-range vertex";
    }
    if (orient2d(points[tri[0]], points[tri[1]], points[tri[2]]) <= 0) {
      return "triangle " + std::to_string(i) + " is not counter-clockwise";
    }
  }
  std::size_t hull_edges = 0;
  HalfEdge some_hull_edge = Triangulation::none;
  if (std::string failure = check_links(t, distinct_points, hull_edges, some_hull_edge); !failure.empty()) {
    return failure;
  }
  // Walk the boundary: it must be one loop through every boundary edge, turning left or straight.
  std::size_t walked = 0;
  HalfEdge h = some_hull_edge;
  do {
    const HalfEdge next = t.vertex_edge[t.target(h)];
    if (next == Triangulation::none || t.twin_of(next) != Triangulation::none) return "broken hull loop";
    if (orient2d(points[t.origin(h)], points[t.target(h)], points[t.target(next)]) < 0) {
      return "boundary is not convex at point " + std::to_string(t.target(h)) +
             " (convex-hull triangles missing)";
    }
    h = next;
    if (++walked > hull_edges) return "boundary loop does not close";
  } while (h != some_hull_edge);
  if (walked != hull_edges) return "boundary has more than one loop";
  return check_count(t, distinct_points, hull_edges);
}

}  // namespace connect2d
