#include "connect2d/refine.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <queue>
#include <tuple>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "connect2d/predicates.hpp"
#include "disjoint_sets.hpp"
#include "cyclic_order.hpp"
#include "parallel.hpp"

namespace connect2d {
namespace {

constexpr Index no_vertex = std::numeric_limits<Index>::max();

// Every neighbour list of `t`, from one pass over the half-edges in memory order (a hull edge has
// one half-edge, which gives both of its directions), then sorted on all cores. Walking around each
// vertex instead jumps through the triangle arrays, which on a million points costs a cache miss
// per step.
void build_neighbours(const Triangulation& t, DelaunayNeighbours& out) {
  using HalfEdge = Triangulation::HalfEdge;
  const std::size_t n = t.vertex_count();
  const auto half_edges = static_cast<HalfEdge>(t.twin.size());
  std::vector<std::size_t>& first = out.first;
  first.assign(n + 1, 0);
  for (HalfEdge h = 0; h < half_edges; ++h) {
    ++first[t.origin(h) + 1];
    if (t.twin_of(h) == Triangulation::none) ++first[t.target(h) + 1];
  }
  for (std::size_t v = 0; v < n; ++v) first[v + 1] += first[v];
  out.neighbour.resize(first[n]);
  {
    std::vector<std::size_t> fill(first.begin(), first.end() - 1);
    for (HalfEdge h = 0; h < half_edges; ++h) {
      const Index a = t.origin(h), b = t.target(h);
      out.neighbour[fill[a]++] = b;
      if (t.twin_of(h) == Triangulation::none) out.neighbour[fill[b]++] = a;
    }
  }
  Index* const all = out.neighbour.data();
  detail::parallel_slices(n, detail::worker_count(n), [&](std::size_t from, std::size_t to) {
    for (std::size_t v = from; v < to; ++v) std::sort(all + first[v], all + first[v + 1]);
  });
}

// The Delaunay graph as sorted neighbour lists, so that an edge test is a binary search even at a
// vertex of very high degree. Lists are built on first use: the repair looks at few places of a
// boundary that is nearly right, and a list, once built, never moves.
class Neighbours {
 public:
  explicit Neighbours(const Triangulation& t) : t_(t), list_(t.vertex_count(), nullptr), size_(t.vertex_count(), 0) {}

  const Index* begin(Index v) const { return list(v); }
  const Index* end(Index v) const {
    const Index* first = list(v);
    return first + size_[v];
  }
  bool adjacent(Index a, Index b) const { return std::binary_search(begin(a), end(a), b); }

  // Takes every list from `all` (see build_neighbours), which must outlive this.
  void use(const DelaunayNeighbours& all) {
    for (std::size_t v = 0; v < list_.size(); ++v) {
      list_[v] = all.neighbour.data() + all.first[v];
      size_[v] = static_cast<std::uint32_t>(all.first[v + 1] - all.first[v]);
    }
  }

 private:
  static constexpr std::size_t chunk = 1 << 16;

  const Index* list(Index v) const {
    const Index* first = list_[v];
    return first != nullptr ? first : build(v);
  }

  const Index* build(Index v) const {
    scratch_.clear();
    t_.for_each_neighbour(v, [&](Index w) { scratch_.push_back(w); });
    std::sort(scratch_.begin(), scratch_.end());
    // A list goes whole into one chunk (its own when it is longer than a chunk).
    if (chunks_.empty() || used_ + scratch_.size() > chunk) {
      chunks_.emplace_back(new Index[std::max(chunk, scratch_.size())]);
      used_ = 0;
    }
    Index* out = chunks_.back().get() + used_;
    std::copy(scratch_.begin(), scratch_.end(), out);
    list_[v] = out;
    size_[v] = static_cast<std::uint32_t>(scratch_.size());
    used_ += scratch_.size();
    if (scratch_.size() > chunk) {  // an oversized list fills its chunk; the next list starts a new one
      used_ = chunk;
    }
    return out;
  }

  const Triangulation& t_;
  mutable std::vector<const Index*> list_;  // null until built
  mutable std::vector<std::uint32_t> size_;
  mutable std::vector<std::unique_ptr<Index[]>> chunks_;
  mutable std::size_t used_ = 0;
  mutable std::vector<Index> scratch_;
};

// The cyclic order as an array with positions; a path is reversed on its shorter side.
class Tour {
 public:
  Tour(std::vector<Index> order, std::size_t vertices) : order_(std::move(order)), pos_(vertices, no_vertex) {
    for (std::size_t i = 0; i < order_.size(); ++i) pos_[order_[i]] = static_cast<Index>(i);
  }
  std::size_t size() const { return order_.size(); }
  bool contains(Index v) const { return pos_[v] != no_vertex; }
  Index succ(Index v) const { return order_[pos_[v] + 1 == order_.size() ? 0 : pos_[v] + 1]; }
  Index pred(Index v) const { return order_[pos_[v] == 0 ? order_.size() - 1 : pos_[v] - 1]; }
  Index step(Index v, bool forward) const { return forward ? succ(v) : pred(v); }
  const std::vector<Index>& order() const { return order_; }
  std::size_t work() const { return work_; }

  // Removes edges {x1, x2} and {y1, y2} and adds {x1, y1} and {x2, y2}. Both removed edges must run
  // the same way along the tour (x2 follows x1 exactly when y2 follows y1), which keeps one cycle.
  void exchange(Index x1, Index x2, Index y1, Index y2) {
    if (succ(x1) == x2) {
      reverse_path(x2, y1);
    } else {
      reverse_path(x1, y2);
    }
  }

 private:
  // Reverses the path from u forward to v, or, when that is the longer side, the rest of the cycle,
  // which gives the same cycle traversed the other way.
  void reverse_path(Index u, Index v) {
    const std::size_t m = order_.size();
    std::size_t i = pos_[u];
    std::size_t len = (pos_[v] + m - i) % m + 1;
    if (2 * len > m) {
      i = pos_[v] + 1 == m ? 0 : pos_[v] + 1;
      len = m - len;
    }
    work_ += len;
    detail::reverse_cyclic(order_, pos_, i, len);
  }

  std::vector<Index> order_;
  std::vector<Index> pos_;
  std::size_t work_ = 0;
};

// The cycle's edges that are not Delaunay edges, in a uniform grid, so that the test of a new
// short edge against them looks only at the few nearby. On tidy input there are none; on a noisy
// band of samples there can be thousands, and a scan of all of them for every candidate edge made
// the repair quadratic.
class ExtraEdges {
 public:
  explicit ExtraEdges(const std::vector<Point>& points) : points_(points) {
    if (points.empty()) return;
    double x0 = points[0].x, x1 = x0, y0 = points[0].y, y1 = y0;
    for (const Point& q : points) {
      x0 = std::min(x0, q.x);
      x1 = std::max(x1, q.x);
      y0 = std::min(y0, q.y);
      y1 = std::max(y1, q.y);
    }
    origin_ = {x0, y0};
    // About one cell per 16 points of a uniform spread; curves occupy far fewer cells.
    const double side = std::max(x1 - x0, y1 - y0);
    const double cells = std::max(1.0, std::sqrt(static_cast<double>(points.size()) / 16.0));
    cell_ = side > 0 && std::isfinite(side) ? side / cells : 1.0;
  }

  bool empty() const { return edges_.empty(); }
  const std::vector<Edge>& edges() const { return edges_; }

  void add(Edge e) {
    const auto id = static_cast<std::uint32_t>(edges_.size());
    edges_.push_back(e);
    seen_.push_back(0);
    const auto [c0, c1] = cells_of(points_[e.a], points_[e.b]);
    if (span(c0, c1) > max_cells_per_edge) {
      wide_.push_back(id);
      return;
    }
    for (std::int64_t cx = c0.first; cx <= c1.first; ++cx)
      for (std::int64_t cy = c0.second; cy <= c1.second; ++cy) grid_[key(cx, cy)].push_back(id);
  }

  // Replaces the set by `kept`.
  void assign(const std::vector<Edge>& kept) {
    edges_.clear();
    seen_.clear();
    grid_.clear();
    wide_.clear();
    for (const Edge& e : kept) add(e);
  }

  // Calls fn(edge) for every edge whose bounding box may meet that of segment p-q (each once);
  // stops and returns false as soon as fn does.
  template <typename Fn>
  bool each_near(const Point& p, const Point& q, Fn&& fn) const {
    if (++stamp_ == 0) {  // wrapped: forget every mark
      std::fill(seen_.begin(), seen_.end(), 0);
      stamp_ = 1;
    }
    auto visit = [&](std::uint32_t id) {
      if (seen_[id] == stamp_) return true;
      seen_[id] = stamp_;
      return fn(edges_[id]);
    };
    for (const std::uint32_t id : wide_)
      if (!visit(id)) return false;
    const auto [c0, c1] = cells_of(p, q);
    if (span(c0, c1) > max_cells_per_edge) {  // a long query: every edge
      for (std::uint32_t id = 0; id < edges_.size(); ++id)
        if (!visit(id)) return false;
      return true;
    }
    for (std::int64_t cx = c0.first; cx <= c1.first; ++cx) {
      for (std::int64_t cy = c0.second; cy <= c1.second; ++cy) {
        const auto it = grid_.find(key(cx, cy));
        if (it == grid_.end()) continue;
        for (const std::uint32_t id : it->second)
          if (!visit(id)) return false;
      }
    }
    return true;
  }

 private:
  using Cell = std::pair<std::int64_t, std::int64_t>;
  static constexpr std::int64_t max_cells_per_edge = 64;

  Cell cell_of(const Point& q) const {
    const auto index = [&](double v, double o) {
      const double c = std::floor((v - o) / cell_);
      return static_cast<std::int64_t>(std::clamp(c, -1e15, 1e15));
    };
    return {index(q.x, origin_.x), index(q.y, origin_.y)};
  }
  std::pair<Cell, Cell> cells_of(const Point& p, const Point& q) const {
    const Cell a = cell_of(p), b = cell_of(q);
    return {{std::min(a.first, b.first), std::min(a.second, b.second)},
            {std::max(a.first, b.first), std::max(a.second, b.second)}};
  }
  static std::int64_t span(const Cell& c0, const Cell& c1) {
    const std::int64_t w = c1.first - c0.first + 1, h = c1.second - c0.second + 1;
    return w > max_cells_per_edge || h > max_cells_per_edge ? max_cells_per_edge + 1 : w * h;
  }
  static std::uint64_t key(std::int64_t cx, std::int64_t cy) {
    return static_cast<std::uint64_t>(cx) * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(cy);
  }

  const std::vector<Point>& points_;
  Point origin_{0, 0};
  double cell_ = 1.0;
  std::vector<Edge> edges_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid_;
  std::vector<std::uint32_t> wide_;  // edges over too many cells, tested by every query
  mutable std::vector<std::uint32_t> seen_;
  mutable std::uint32_t stamp_ = 0;
};

class Repair {
 public:
  Repair(const Triangulation& t, const std::vector<Point>& points)
      : t_(t),
        points_(points),
        graph_(t),
        vertices_(t.vertex_count()),
        extra_(points),
        nearest_(t.vertex_count(), -1.0) {}

  // When the repair starts at a large part of the points (random points rather than a boundary
  // that is nearly right), the Delaunay neighbour lists are built in one go, into `shared` when
  // given (and taken from it when an earlier repair on the same triangulation built them).
  void expect_work_at(std::size_t points, DelaunayNeighbours* shared) {
    if (points <= vertices_ / 8) return;
    DelaunayNeighbours& all = shared != nullptr ? *shared : own_;
    std::call_once(all.built, [&] { build_neighbours(t_, all); });
    graph_.use(all);
  }

  double d(Index a, Index b) const { return distance(points_[a], points_[b]); }

  // Puts the `uncovered` points on the cycle given by next/prev (no_vertex for points off it), each
  // by the first of insert_between, insert_in_place_of and insert_visible that can. A point whose
  // neighbours are all off the cycle may become insertable once one of them is on it, so the
  // points are retried until a whole round inserts none. The points inserted leave `uncovered`;
  // they and their new neighbours are added to `touched`. Returns how many were inserted.
  std::size_t insert(std::vector<Index>& next, std::vector<Index>& prev, std::vector<Index>& uncovered,
                     std::vector<Index>& touched) const {
    std::deque<Index> work(uncovered.begin(), uncovered.end());
    std::size_t inserted = 0, stalled = 0;
    while (!work.empty() && stalled <= work.size()) {
      const Index p = work.front();
      work.pop_front();
      if (insert_between(p, next, prev) || insert_in_place_of(p, next, prev) || insert_visible(p, next, prev)) {
        stalled = 0;
        ++inserted;
        continue;
      }
      work.push_back(p);
      ++stalled;
    }
    std::vector<Index> left;
    for (Index v : uncovered) {
      if (next[v] == no_vertex) {
        left.push_back(v);
      } else {
        touched.insert(touched.end(), {prev[v], v, next[v]});
      }
    }
    uncovered.swap(left);
    return inserted;
  }

  // Inserts p between two consecutive boundary points that are both its Delaunay neighbours, where
  // the boundary grows least. False when there are none.
  bool insert_between(Index p, std::vector<Index>& next, std::vector<Index>& prev) const {
    Index best_x = no_vertex;
    double best = std::numeric_limits<double>::infinity();
    for (const Index* it = graph_.begin(p); it != graph_.end(p); ++it) {
      const Index x = *it;
      if (next[x] == no_vertex || !graph_.adjacent(p, next[x])) continue;
      if (blocked(x, p) || blocked(p, next[x])) continue;
      const double cost = d(x, p) + d(p, next[x]) - d(x, next[x]);
      if (cost < best) {
        best = cost;
        best_x = x;
      }
    }
    if (best_x == no_vertex) return false;
    link(best_x, p, next, prev);
    return true;
  }

  // Sculpturing stops at a point none of whose Delaunay triangles has its far edge on the
  // boundary, so no single insertion reaches it. One exchange often does: p takes the place of a
  // boundary neighbour y (x, y, z becomes x, p, z), and y goes between two consecutive boundary
  // points elsewhere that are both its neighbours. The cheapest such pair of moves is applied.
  bool insert_in_place_of(Index p, std::vector<Index>& next, std::vector<Index>& prev) const {
    double best = std::numeric_limits<double>::infinity();
    Index best_y = no_vertex, best_a = no_vertex;
    for (const Index* it = graph_.begin(p); it != graph_.end(p); ++it) {
      const Index x = *it;
      if (next[x] == no_vertex) continue;
      for (const bool forward : {true, false}) {
        const Index y = forward ? next[x] : prev[x];
        const Index z = forward ? next[y] : prev[y];
        if (z == x || !graph_.adjacent(p, z) || blocked(x, p) || blocked(p, z)) continue;
        const double swap = d(x, p) + d(p, z) - d(x, y) - d(y, z);
        // y goes between a and its successor on the cycle after the swap.
        for (const Index* jt = graph_.begin(y); jt != graph_.end(y); ++jt) {
          const Index a = *jt;
          if (next[a] == no_vertex || a == y) continue;
          // The successor of a once p has replaced y.
          const Index b = a == prev[y] ? p : next[a];
          if (!graph_.adjacent(y, b) || blocked(a, y) || blocked(y, b)) continue;
          const double cost = swap + d(a, y) + d(y, b) - d(a, b);
          if (cost < best) {
            best = cost;
            best_y = y;
            best_a = a;
          }
        }
      }
    }
    if (best_y == no_vertex) return false;
    // Replace y by p, then link y after best_a.
    const Index y = best_y;
    const Index before = prev[y], after = next[y];
    next[before] = p;
    prev[p] = before;
    next[p] = after;
    prev[after] = p;
    next[y] = prev[y] = no_vertex;
    link(best_a, y, next, prev);
    return true;
  }

  // The last resort: p between a boundary neighbour x and the next point y on either side, with a
  // straight edge from p to y that is not a Delaunay edge but crosses nothing.
  bool insert_visible(Index p, std::vector<Index>& next, std::vector<Index>& prev) const {
    auto on_cycle = [&](Index u, Index w) { return next[u] == w || prev[u] == w; };
    double best = std::numeric_limits<double>::infinity();
    Index best_x = no_vertex, best_y = no_vertex;
    for (const Index* it = graph_.begin(p); it != graph_.end(p); ++it) {
      const Index x = *it;
      if (next[x] == no_vertex || blocked(x, p)) continue;
      for (const Index y : {next[x], prev[x]}) {
        const double cost = d(x, p) + d(p, y) - d(x, y);
        if (cost >= best || graph_.adjacent(p, y) || !clear(p, y, on_cycle)) continue;
        best = cost;
        best_x = x;
        best_y = y;
      }
    }
    if (best_x == no_vertex) return false;
    link(next[best_x] == best_y ? best_x : best_y, p, next, prev);
    extra_.add({std::min(p, best_y), std::max(p, best_y)});
    walk(p, best_y, [&](Index u, Index w) {
      block(u, w);
      return true;
    });
    return true;
  }

  static void link(Index x, Index p, std::vector<Index>& next, std::vector<Index>& prev) {
    const Index y = next[x];
    next[x] = p;
    prev[p] = x;
    next[p] = y;
    prev[y] = p;
  }

  // Edge exchanges that shorten the cycle, each vertex examined until none of its exchanges helps
  // (first improvement, with a queue of vertices whose edges changed).
  std::size_t improve(Tour& tour, std::vector<Index> start) const {
    const std::size_t m = tour.size();
    if (m < 8) return 0;
    if (!extra_.empty()) block_crossed(tour);
    // A bound on the elements moved by path reversals keeps the repair O(n log n) on any input;
    // boundaries that are nearly right use a tiny fraction of it.
    const double log_m = std::log2(static_cast<double>(m));
    const auto budget = static_cast<std::size_t>(4.0 * static_cast<double>(m) * log_m) + 100000;
    std::sort(start.begin(), start.end());
    start.erase(std::unique(start.begin(), start.end()), start.end());
    std::deque<Index> queue(start.begin(), start.end());
    std::vector<std::uint8_t> queued(vertices_, 0);
    for (Index v : queue) queued[v] = 1;
    auto wake = [&](Index v) {
      if (!queued[v]) {
        queued[v] = 1;
        queue.push_back(v);
      }
    };
    std::size_t applied = 0;
    std::vector<Index> touched;
    while (!queue.empty() && tour.work() < budget) {
      const Index a = queue.front();
      queue.pop_front();
      queued[a] = 0;
      touched.clear();
      if (!improve_at(tour, a, touched)) continue;
      ++applied;
      for (Index v : touched) wake(v);
      wake(a);
      // A move changes which of its vertices' Delaunay neighbours can be moved next to them: a
      // spike elsewhere may have just become removable.
      for (Index v : touched) {
        for (const Index* it = graph_.begin(v); it != graph_.end(v); ++it) {
          if (!queued[*it] && tour.contains(*it) && spiky(tour, *it)) wake(*it);
        }
      }
    }
    return applied;
  }

 private:
  static bool better(double gain, double scale) { return gain > 1e-12 * scale; }

  // Whether w makes a detour out of all proportion to its nearest Delaunay neighbour: the tip of
  // a slit into the shape or of a spike out of it, not a point of a tidy boundary (detours there
  // are about as long as the spacing) nor of a random tour through scattered points.
  bool spiky(const Tour& tour, Index w) const {
    constexpr double ratio = 16;  // a power of two: ratio * nearest is the least of ratio * d(w, x)
    const Index u = tour.pred(w), v = tour.succ(w);
    const double detour = d(u, w) + d(w, v) - d(u, v);
    return ratio * nearest(w) < detour;
  }

  // The distance from v to its nearest Delaunay neighbour (infinite when it has none), computed on
  // first use. No exchange at v can join it by an edge shorter than this, which rules most of them
  // out before their candidates are looked at.
  double nearest(Index v) const {
    double& cached = nearest_[v];
    if (cached < 0) {
      cached = std::numeric_limits<double>::infinity();
      for (const Index* it = graph_.begin(v); it != graph_.end(v); ++it) cached = std::min(cached, d(v, *it));
    }
    return cached;
  }

  // The Delaunay neighbours of `a` on the cycle with their distances, in the order of the
  // neighbour list: the candidates of every exchange at a, computed once for all of them (the
  // cycle does not change until one is applied).
  struct Candidate {
    Index c;
    double ac;
  };
  const std::vector<Candidate>& candidates_at(const Tour& tour, Index a) const {
    if (candidates_of_ != a) {
      candidates_.clear();
      for (const Index* it = graph_.begin(a); it != graph_.end(a); ++it) {
        if (tour.contains(*it)) candidates_.push_back({*it, d(a, *it)});
      }
      candidates_of_ = a;
    }
    return candidates_;
  }

  // The cycle around a point: point(i) is i steps after it (before it for i < 0), length(i) the
  // edge from point(i) to point(i + 1). Every move at the point reads them (the cycle has at least 8
  // points, so the seven are distinct).
  struct Around {
    std::array<Index, 7> at;
    std::array<double, 6> edge;
    Index point(int i) const { return at[static_cast<std::size_t>(3 + i)]; }
    double length(int i) const { return edge[static_cast<std::size_t>(3 + i)]; }
  };

  bool improve_at(Tour& tour, Index a, std::vector<Index>& touched) const {
    candidates_of_ = no_vertex;
    Around around{};
    around.at[3] = a;
    for (std::size_t i = 4; i < 7; ++i) around.at[i] = tour.succ(around.at[i - 1]);
    for (std::size_t i = 3; i > 0; --i) around.at[i - 1] = tour.pred(around.at[i]);
    for (std::size_t i = 0; i < 6; ++i) around.edge[i] = d(around.at[i], around.at[i + 1]);
    for (bool forward : {true, false}) {
      if (two_opt(tour, around, forward, touched)) return true;
    }
    for (int k = 1; k <= 3; ++k) {
      for (bool forward : {true, false}) {
        if (move_segment(tour, around, k, forward, touched)) return true;
      }
    }
    return false;
  }

  // Removes {a, b} and {c, e} (b and e the neighbours of a and c on the same side) for {a, c} and {b, e}.
  bool two_opt(Tour& tour, const Around& around, bool forward, std::vector<Index>& touched) const {
    const Index a = around.point(0);
    const Index b = around.point(forward ? 1 : -1);
    const Index back = around.point(forward ? -1 : 1);
    const double ab = around.length(forward ? 0 : -1);  // d(a, b): the distance is symmetric
    if (nearest(a) >= ab) return false;  // every candidate has ac >= ab
    for (const auto& [c, ac] : candidates_at(tour, a)) {
      if (ac >= ab || c == b || c == back) continue;
      const Index e = tour.step(c, forward);
      if (e == a || e == b || !graph_.adjacent(b, e)) continue;
      const double ce = d(c, e);
      const double gain = ab + ce - ac - d(b, e);
      if (!better(gain, ab + ce)) continue;
      if (blocked(a, c) || blocked(b, e)) continue;
      tour.exchange(a, b, c, e);
      touched = {a, b, c, e};
      return true;
    }
    return false;
  }

  // Moves the k points from a onwards (in direction `forward`) between two consecutive points c, c2
  // elsewhere, with a joined to c, when the cycle gets shorter.
  bool move_segment(Tour& tour, const Around& around, int k, bool forward, std::vector<Index>& touched) const {
    const int dir = forward ? 1 : -1;
    const Index a = around.point(0);
    const Index seg[3] = {a, k > 1 ? around.point(dir) : no_vertex, k > 2 ? around.point(2 * dir) : no_vertex};
    const Index z = around.point((k - 1) * dir);
    const Index p = around.point(-dir), q = around.point(k * dir);
    // d(p, a) + d(z, q), read off the cycle's edges (the distance is symmetric).
    const double removed = around.length(forward ? -1 : 0) + around.length(forward ? k - 1 : -k);
    const double shortcut = d(p, q);
    const double saved = removed - shortcut;
    if (!(saved > 0) || nearest(a) >= saved) return false;  // every candidate has ac >= saved
    auto in_segment = [&](Index v) {
      for (int i = 0; i < k; ++i) {
        if (seg[i] == v) return true;
      }
      return v == p || v == q;
    };
    bool pq_checked = false;
    for (const auto& [c, ac] : candidates_at(tour, a)) {
      if (ac >= saved || in_segment(c)) continue;
      for (bool side : {true, false}) {
        const Index c2 = tour.step(c, side);
        if (in_segment(c2) || !graph_.adjacent(z, c2)) continue;
        const double cc2 = d(c, c2);
        const double gain = saved + cc2 - ac - d(z, c2);
        if (!better(gain, removed + cc2)) continue;
        if (!pq_checked) {
          if (!graph_.adjacent(p, q)) return false;
          pq_checked = true;
        }
        if (blocked(p, q) || blocked(a, c) || blocked(z, c2)) continue;
        // In the tour's own direction: P, S1..SK, Q and C, C2' consecutive.
        const Index P = forward ? p : q, Q = forward ? q : p;
        const Index S1 = forward ? a : z, SK = forward ? z : a;
        const bool c_first = tour.succ(c) == c2;
        const Index C = c_first ? c : c2, C2 = c_first ? c2 : c;
        const Index joined_to_C = c_first ? a : z;
        tour.exchange(P, S1, C, C2);  // P-C and S1-C2
        tour.exchange(P, C, Q, SK);   // P-Q and C-SK: the segment now lies reversed between C and C2
        if (joined_to_C == S1) tour.exchange(C, SK, S1, C2);
        touched = {a, z, p, q, c, c2};
        return true;
      }
    }
    return false;
  }

  // Walks from p to y (not a Delaunay edge) through the triangles the segment crosses, calling
  // visit(u, w) for each Delaunay edge it crosses properly; false when the segment passes through
  // a point, when visit says stop, or after a few hundred triangles (which keeps each walk O(1)).
  template <typename Visit>
  bool walk(Index p, Index y, Visit&& visit) const {
    using HalfEdge = Triangulation::HalfEdge;
    const Point& a = points_[p];
    const Point& b = points_[y];
    // The triangle at p whose wedge holds the direction to y.
    HalfEdge cross = Triangulation::none;
    const HalfEdge first = t_.vertex_edge[p];
    HalfEdge h = first;
    do {
      const Index u = t_.target(h), w = t_.origin(Triangulation::prev(h));
      const int ou = orient2d(a, points_[u], b), ow = orient2d(a, points_[w], b);
      if (ou == 0 && (points_[u].x - a.x) * (b.x - a.x) + (points_[u].y - a.y) * (b.y - a.y) > 0) return false;
      if (ou > 0 && ow < 0) {
        cross = Triangulation::next(h);  // u -> w, opposite p
        break;
      }
      h = t_.next_around(h);
    } while (h != Triangulation::none && h != first);
    if (cross == Triangulation::none) return false;
    for (int steps = 0; steps < 128; ++steps) {
      const Index u = t_.origin(cross), w = t_.target(cross);
      if (!visit(u, w)) return false;
      const HalfEdge in = t_.twin_of(cross);  // w -> u in the next triangle
      if (in == Triangulation::none) return false;
      const Index z = t_.target(Triangulation::next(in));
      if (z == y) return true;
      const int sz = orient2d(a, b, points_[z]);
      if (sz == 0) return false;
      const int su = orient2d(a, b, points_[u]);
      cross = sz == su ? Triangulation::prev(in) : Triangulation::next(in);
    }
    return false;
  }

  // Whether the segment from p to y crosses no edge of the cycle and passes through no point.
  template <typename OnCycle>
  bool clear(Index p, Index y, OnCycle&& on_cycle) const {
    const bool crosses_none = extra_.each_near(points_[p], points_[y], [&](const Edge& e) {
      if (!on_cycle(e.a, e.b) || e.a == p || e.b == p || e.a == y || e.b == y) return true;
      return !segments_intersect(points_[p], points_[y], points_[e.a], points_[e.b]);
    });
    return crosses_none && walk(p, y, [&](Index u, Index w) { return !on_cycle(u, w); });
  }

  // Marks the Delaunay edges crossed by the cycle's non-Delaunay edges, dropping those that
  // exchanges have removed from the cycle.
  void block_crossed(const Tour& tour) const {
    unblock_all();
    std::vector<Edge> kept;
    for (const Edge& e : extra_.edges()) {
      if (tour.succ(e.a) != e.b && tour.pred(e.a) != e.b) continue;
      kept.push_back(e);
      walk(e.a, e.b, [&](Index u, Index w) {
        block(u, w);
        return true;
      });
    }
    extra_.assign(kept);
  }

  // Marks a Delaunay edge as crossed by an edge of the cycle that is not a Delaunay edge, so that
  // no exchange takes it while that edge is there.
  void block(Index a, Index b) const { blocked_.insert(key(a, b)); }
  bool blocked(Index a, Index b) const { return !blocked_.empty() && blocked_.count(key(a, b)) != 0; }
  void unblock_all() const { blocked_.clear(); }
  static std::uint64_t key(Index a, Index b) {
    return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
  }

  const Triangulation& t_;
  const std::vector<Point>& points_;
  DelaunayNeighbours own_;  // every list, when built here rather than shared
  mutable Neighbours graph_;
  std::size_t vertices_;
  // Edges of the cycle that are not Delaunay edges (from insertions that needed one); every later
  // insertion is checked against them.
  mutable ExtraEdges extra_;
  mutable std::vector<double> nearest_;  // see nearest(); negative until computed
  mutable std::vector<Candidate> candidates_;
  mutable Index candidates_of_ = no_vertex;
  mutable std::unordered_set<std::uint64_t> blocked_;
};

using detail::oriented;

// A join of two loops: edge a->b of one and c->d of the other give way to a->d and c->b
// (`reversed`: to a->c and d->b, the second loop then running the other way).
struct Join {
  double cost;
  Index a, b, c, d;
  bool reversed;
  bool operator>(const Join& o) const {
    return cost != o.cost ? cost > o.cost : std::tie(a, c, reversed) > std::tie(o.a, o.c, o.reversed);
  }
};

}  // namespace

std::optional<Curve> join_loops(const Triangulation& t, const std::vector<Point>& points,
                                const std::vector<Curve>& loops) {
  if (loops.empty()) return std::nullopt;
  if (loops.size() == 1) return loops[0];
  const std::size_t n = t.vertex_count();
  std::vector<Index> next(n, no_vertex), prev(n, no_vertex);
  detail::DisjointSets sets(n);
  for (const Curve& c : loops) {
    const std::size_t m = c.indices.size();
    if (m < 3) return std::nullopt;
    for (std::size_t i = 0; i < m; ++i) {
      const Index u = c.indices[i], w = c.indices[(i + 1) % m];
      next[u] = w;
      prev[w] = u;
      sets.unite(u, w);
    }
  }
  const Neighbours graph(t);
  auto d = [&](Index u, Index w) { return distance(points[u], points[w]); };
  std::priority_queue<Join, std::vector<Join>, std::greater<Join>> heap;
  // The joins that take the edge from a to its successor, found from a's Delaunay neighbours.
  auto offer = [&](Index a) {
    const Index b = next[a];
    if (b == no_vertex) return;
    const Index loop = sets.find(a);
    const double ab = d(a, b);
    for (const Index* it = graph.begin(a); it != graph.end(a); ++it) {
      const Index x = *it;
      if (next[x] == no_vertex || sets.find(x) == loop) continue;
      // x as d: c is its predecessor, and c-b must be a Delaunay edge.
      const Index c = prev[x];
      if (graph.adjacent(c, b)) heap.push({d(a, x) + d(c, b) - ab - d(c, x), a, b, c, x, false});
      // x as c: d is its successor, and d-b must be a Delaunay edge.
      const Index y = next[x];
      if (graph.adjacent(y, b)) heap.push({d(a, x) + d(y, b) - ab - d(x, y), a, b, x, y, true});
    }
  };
  for (Index v = 0; v < n; ++v) offer(v);
  std::size_t count = loops.size();
  while (count > 1 && !heap.empty()) {
    const Join j = heap.top();
    heap.pop();
    if (next[j.a] != j.b || next[j.c] != j.d || sets.find(j.a) == sets.find(j.c)) continue;
    // Edges a->b and c->e, one in each loop, become a->e and c->b.
    Index a = j.a, b = j.b, c = j.c, e = j.d;
    if (j.reversed) {
      // One loop turns round (the smaller one, so that all the turning is O(n log n)).
      auto turn = [&](Index start) {
        Index v = start;
        do {
          const Index after = next[v];
          std::swap(next[v], prev[v]);
          v = after;
        } while (v != start);
      };
      if (sets.size(j.c) <= sets.size(j.a)) {
        turn(j.c);
        c = j.d;
        e = j.c;
      } else {
        turn(j.a);
        a = j.b;
        b = j.a;
      }
    }
    next[a] = e;
    prev[e] = a;
    next[c] = b;
    prev[b] = c;
    sets.unite(a, c);
    --count;
    // The new edges a->e and c->b, offered from both sides.
    for (const Index v : {a, b, c, e}) {
      offer(v);
      if (graph.end(v) - graph.begin(v) > 64) continue;  // keeps a fan's apex O(1) per join
      for (const Index* it = graph.begin(v); it != graph.end(v); ++it) offer(*it);
    }
  }
  if (count > 1) return std::nullopt;
  Curve joined;
  const Index first = loops[0].indices[0];
  Index v = first;
  do {
    joined.indices.push_back(v);
    v = next[v];
  } while (v != first);
  return oriented(joined.indices, points);
}

RefineStats refine(const Triangulation& t, const std::vector<Point>& points, Curve& curve,
                   std::vector<Index>& uncovered, const std::vector<Index>& suspects,
                   DelaunayNeighbours* shared) {
  RefineStats stats;
  if (curve.indices.size() < 3 || (suspects.empty() && uncovered.empty())) return stats;
  Repair repair(t, points);
  const std::size_t n = t.vertex_count();
  repair.expect_work_at(suspects.size() + uncovered.size(), shared);
  std::vector<Index> order = curve.indices;
  std::vector<Index> start = suspects;
  // Insertions and exchanges alternate: an exchange can give a stuck point the consecutive
  // neighbours it needs, and an insertion opens new exchanges.
  for (int round = 0;; ++round) {
    if (!uncovered.empty() && round < 4) {
      std::vector<Index> next(n, no_vertex), prev(n, no_vertex);
      const std::size_t m = order.size();
      for (std::size_t i = 0; i < m; ++i) {
        next[order[i]] = order[(i + 1) % m];
        prev[order[(i + 1) % m]] = order[i];
      }
      const std::size_t inserted = repair.insert(next, prev, uncovered, start);
      if (round > 0 && inserted == 0) break;
      stats.inserted += inserted;
      const Index first = order[0];
      order.clear();
      Index v = first;
      do {
        order.push_back(v);
        v = next[v];
      } while (v != first);
    } else if (round > 0) {
      break;
    }
    Tour tour(std::move(order), n);
    stats.repairs += repair.improve(tour, std::move(start));
    start.clear();
    order = tour.order();
  }
  if (stats.repairs > 0 || stats.inserted > 0) curve = oriented(order, points);
  return stats;
}

std::vector<Index> suspects(const Triangulation& t, const BoundaryComplex& bc, const Curve& curve) {
  using HalfEdge = Triangulation::HalfEdge;
  const std::size_t n = t.vertex_count();
  std::vector<std::uint32_t> degree(n, 0);
  std::vector<std::array<Index, 2>> ends(n, {no_vertex, no_vertex});
  const auto half_edges = static_cast<HalfEdge>(t.twin.size());
  for (HalfEdge h = 0; h < half_edges; ++h) {
    const HalfEdge o = t.twin_of(h);
    if (!bc.has(h) || (o != Triangulation::none && o < h)) continue;
    const Index a = t.origin(h), b = t.target(h);
    if (degree[a] < 2) ends[a][degree[a]] = b;
    if (degree[b] < 2) ends[b][degree[b]] = a;
    ++degree[a];
    ++degree[b];
  }
  std::vector<Index> out;
  const std::size_t m = curve.indices.size();
  for (std::size_t i = 0; i < m; ++i) {
    const Index v = curve.indices[i];
    const Index before = curve.indices[(i + m - 1) % m], after = curve.indices[(i + 1) % m];
    const bool same = degree[v] == 2 && ((ends[v][0] == before && ends[v][1] == after) ||
                                         (ends[v][0] == after && ends[v][1] == before));
    if (!same) out.push_back(v);
  }
  return out;
}

}  // namespace connect2d
