#include "connect2d/boundary_complex.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>
#include <numeric>

#include "connect2d/predicates.hpp"
#include "disjoint_sets.hpp"
#include "huge_pages.hpp"
#include "parallel.hpp"
#include "radix_sort.hpp"

namespace connect2d {
namespace {

using detail::DisjointSets;

// An undirected edge by its vertex indices, for ties that must not depend on an engine's numbering.
std::pair<Index, Index> edge_key(const Triangulation& t, Triangulation::HalfEdge h) {
  const Index a = t.origin(h), b = t.target(h);
  return {std::min(a, b), std::max(a, b)};
}

struct WeightedEdge {
  double length;
  Triangulation::HalfEdge h;
  Index a = 0, b = 0;
};

// The bits of a non-negative float, whose order as unsigned integers is the order of the values.
std::uint32_t float_bits(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

// Sorts edges by ascending length in double precision, ties by their vertex indices (a strict total
// order, so the result is the one sorted order). First by the lengths rounded to float (rounding is
// monotone): a radix sort for long lists, whose passes cost more than they save below a few
// thousand edges. Then each run of equal float lengths is put in exact order. On one core: the
// stray-point tests have the other one while BC0 is built (two threads here made BC0 at 100,000
// curve points 1.7 times as slow).
void sort_by_length(std::vector<EdgeByLength>& edges, const std::vector<Point>& points) {
  if (edges.size() < 8192) {
    std::sort(edges.begin(), edges.end(),
              [](const EdgeByLength& l, const EdgeByLength& r) { return l.length < r.length; });
  } else {
    std::vector<EdgeByLength> buffer;
    detail::reserve_on_huge_pages(buffer, edges.size());
    detail::radix_sort(edges, buffer, 32, 16, 1, [](const EdgeByLength& e) { return float_bits(e.length); });
  }
  std::vector<WeightedEdge> run;
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j].length == edges[i].length) ++j;
    if (j - i > 1) {
      run.clear();
      for (std::size_t k = i; k < j; ++k) {
        run.push_back({distance(points[edges[k].a], points[edges[k].b]), edges[k].h, edges[k].a, edges[k].b});
      }
      std::sort(run.begin(), run.end(), [](const WeightedEdge& l, const WeightedEdge& r) {
        return l.length != r.length ? l.length < r.length : std::minmax(l.a, l.b) < std::minmax(r.a, r.b);
      });
      for (std::size_t k = i; k < j; ++k) edges[k] = {edges[i].length, run[k - i].h, run[k - i].a, run[k - i].b};
    }
    i = j;
  }
}

// The edges h of the triangulation (each once, by its half-edge with the lower number) for which
// keep(h) holds, sorted by length as above: marked and counted first, so that the list is allocated
// at its exact size (the heap's pages are reused, so room reserved is memory used).
template <typename Keep>
std::vector<EdgeByLength> edges_by_length_where(const Triangulation& t, const std::vector<Point>& points,
                                                Keep keep) {
  using HalfEdge = Triangulation::HalfEdge;
  const auto half_edges = static_cast<HalfEdge>(t.twin.size());
  std::vector<std::uint8_t> kept(t.twin.size());
  std::size_t count = 0;
  for (HalfEdge h = 0; h < half_edges; ++h) {
    const HalfEdge o = t.twin_of(h);
    const bool k = (o == Triangulation::none || h < o) && keep(h);
    kept[static_cast<std::size_t>(h)] = k;
    count += k;
  }
  std::vector<EdgeByLength> edges;
  detail::reserve_on_huge_pages(edges, count);
  for (HalfEdge h = 0; h < half_edges; ++h) {
    if (!kept[static_cast<std::size_t>(h)]) continue;
    const Index a = t.origin(h), b = t.target(h);
    edges.push_back({static_cast<float>(distance(points[a], points[b])), h, a, b});
  }
  std::vector<std::uint8_t>().swap(kept);
  sort_by_length(edges, points);
  return edges;
}

}  // namespace

std::vector<EdgeByLength> edges_by_length(const Triangulation& t, const std::vector<Point>& points) {
  return edges_by_length_where(t, points, [](Triangulation::HalfEdge) { return true; });
}

BoundaryComplex boundary_complex(const Triangulation& t, const std::vector<Point>& points, Mode mode) {
  return boundary_complex(t, edges_by_length(t, points), mode);
}

BoundaryComplex boundary_complex(const Triangulation& t, const std::vector<EdgeByLength>& by_length,
                                 Mode mode) {
  using HalfEdge = Triangulation::HalfEdge;
  BoundaryComplex bc;
  bc.contains.assign(t.twin.size(), 0);
  const std::size_t n = t.vertex_count();
  DisjointSets sets(n);
  std::vector<std::uint32_t> degree(n, 0);
  std::size_t vertices = 0;
  for (auto h : t.vertex_edge) vertices += h != Triangulation::none;
  std::size_t leaves = vertices;  // vertices with fewer than two edges
  std::size_t components = vertices;
  const bool connect = mode == Mode::single;
  for (const EdgeByLength& e : by_length) {
    if (leaves == 0 && (!connect || components == 1)) break;
    const Index a = e.a, b = e.b;
    const bool leaf = degree[a] < 2 || degree[b] < 2;
    const bool joins = sets.find(a) != sets.find(b);
    if (!(leaf || (connect && joins))) continue;
    if (sets.unite(a, b)) --components;
    for (Index v : {a, b}) {
      if (++degree[v] == 2) --leaves;
    }
    bc.contains[static_cast<std::size_t>(e.h)] = 1;
    const HalfEdge o = t.twin_of(e.h);
    if (o != Triangulation::none) bc.contains[static_cast<std::size_t>(o)] = 1;
    ++bc.edge_count;
  }
  bc.component.resize(n);
  for (Index v = 0; v < n; ++v) bc.component[v] = sets.find(v);
  bc.component_count = components;
  return bc;
}

std::size_t prune_boundary_complex(const Triangulation& t, const std::vector<Point>& points, Mode mode,
                                   BoundaryComplex& bc) {
  return prune_boundary_complex(t, points, edges_by_length(t, points), mode, bc);
}

std::size_t prune_boundary_complex(const Triangulation& t, const std::vector<Point>& points,
                                   const std::vector<EdgeByLength>& by_length, Mode mode,
                                   BoundaryComplex& bc) {
  using HalfEdge = Triangulation::HalfEdge;
  const std::size_t n = t.vertex_count();
  std::vector<std::uint32_t> degree(n, 0);
  const auto half_edges = static_cast<HalfEdge>(t.twin.size());
  for (HalfEdge h = 0; h < half_edges; ++h) {
    const HalfEdge o = t.twin_of(h);
    if (bc.has(h) && (o == Triangulation::none || o > h)) {
      ++degree[t.origin(h)];
      ++degree[t.target(h)];
    }
  }
  // Edges can go, or be exchanged, only at vertices of three edges or more; BC0 of dense samples
  // often has none (one cycle), and then only the components are found again below.
  const bool branches = std::any_of(degree.begin(), degree.end(), [](std::uint32_t d) { return d >= 3; });
  auto set = [&](HalfEdge h, std::uint8_t value) {
    bc.contains[static_cast<std::size_t>(h)] = value;
    const HalfEdge o = t.twin_of(h);
    if (o != Triangulation::none) bc.contains[static_cast<std::size_t>(o)] = value;
  };
  // Every edge taken out (by either step below) is marked on its listed half-edge, to be put back
  // where the complex needs it for connectedness.
  std::vector<std::uint8_t> dropped(branches ? t.twin.size() : 0, 0);
  std::size_t removals = 0;
  for (auto e = by_length.rbegin(); branches && e != by_length.rend(); ++e) {  // longest first
    if (!bc.has(e->h) || degree[e->a] < 3 || degree[e->b] < 3) continue;
    --degree[e->a];
    --degree[e->b];
    set(e->h, 0);
    dropped[static_cast<std::size_t>(e->h)] = 1;
    ++removals;
  }
  // Exchanges: take a Delaunay edge (a, b) that is not in the complex when that lets one edge at a
  // and one at b go (their far ends keep two edges) and the complex gets shorter. This closes the
  // gaps BC0 leaves where its greedy order gave two neighbours a short detour instead of their edge.
  auto len = [&](HalfEdge h) { return distance(points[t.origin(h)], points[t.target(h)]); };
  // The longest complex edge at origin(h)'s vertex that could go if the vertex gained an edge to
  // `other`: its far end must keep two edges (three when it is also the far end at the other side).
  auto removable_at = [&](Index v, Index other, Index shared_far) {
    HalfEdge best = Triangulation::none;
    double best_len = -1;
    Index best_far = 0;
    auto consider = [&](HalfEdge g, Index far) {
      const std::uint32_t needed = far == shared_far ? 4 : 3;
      if (!bc.has(g) || far == other || degree[far] < needed) return;
      const double l = len(g);
      if (l > best_len || (l == best_len && far < best_far)) {  // ties by index, not fan order
        best = g;
        best_len = l;
        best_far = far;
      }
    };
    const HalfEdge first = t.vertex_edge[v];
    HalfEdge g = first, last = first;
    do {
      consider(g, t.target(g));
      last = g;
      g = t.next_around(g);
    } while (g != Triangulation::none && g != first);
    // Around a hull vertex the last edge counter-clockwise exists only as the half-edge entering it.
    if (g == Triangulation::none) consider(Triangulation::prev(last), t.origin(Triangulation::prev(last)));
    return std::make_pair(best, best_len);
  };
  struct Exchange {
    double gain;
    HalfEdge add, drop_a, drop_b;
  };
  auto evaluate = [&](HalfEdge h) -> Exchange {
    Exchange x{0, h, Triangulation::none, Triangulation::none};
    if (bc.has(h)) return x;
    const Index a = t.origin(h), b = t.target(h);
    if (degree[a] < 2 || degree[b] < 2) return x;
    const auto ra = removable_at(a, b, std::numeric_limits<Index>::max());
    if (ra.first == Triangulation::none) return x;
    const Index far_a = t.origin(ra.first) == a ? t.target(ra.first) : t.origin(ra.first);
    const auto rb = removable_at(b, a, far_a);
    if (rb.first == Triangulation::none) return x;
    x.gain = ra.second + rb.second - len(h);
    x.drop_a = ra.first;
    x.drop_b = rb.first;
    return x;
  };
  // Only edges between two vertices that each have a removable edge can be exchanged.
  std::vector<std::uint8_t> can_drop(n, 0);
  // While the candidates are looked for nothing changes, so each vertex's two longest removable
  // edges (far end with three edges or more; longest first, ties by the far end's index, as
  // removable_at picks) are found once, and the gain of an exchange is read from them; a vertex
  // walks its fan only when both are ruled out and it has a third.
  constexpr Index no_far = std::numeric_limits<Index>::max();
  std::vector<std::array<Index, 2>> longest(branches ? n : 0, {no_far, no_far});
  std::vector<std::uint8_t> removable(branches ? n : 0, 0);  // how many, counted up to 3
  auto offer = [&](Index v, Index far) {
    if (degree[far] < 3) return;
    if (removable[v] < 3) ++removable[v];
    const double l = distance(points[v], points[far]);
    auto before = [&](Index other) {
      if (other == no_far) return true;
      const double m = distance(points[v], points[other]);
      return l > m || (l == m && far < other);
    };
    std::array<Index, 2>& top = longest[v];
    if (before(top[0])) {
      top[1] = top[0];
      top[0] = far;
    } else if (before(top[1])) {
      top[1] = far;
    }
  };
  for (HalfEdge h = 0; branches && h < half_edges; ++h) {
    if (!bc.has(h)) continue;
    const Index a = t.origin(h), b = t.target(h);
    if (degree[b] >= 3) can_drop[a] = 1;
    offer(a, b);
    if (t.twin_of(h) == Triangulation::none) offer(b, a);  // a hull edge: its only half-edge
  }
  // The far end of removable_at(v, other, shared_far), or no_far when there is none.
  auto removable_far = [&](Index v, Index other, Index shared_far) {
    for (const Index far : longest[v]) {
      if (far == no_far) return no_far;
      if (far == other || (far == shared_far && degree[far] < 4)) continue;
      return far;
    }
    if (removable[v] < 3) return no_far;
    const HalfEdge g = removable_at(v, other, shared_far).first;
    if (g == Triangulation::none) return no_far;
    return t.origin(g) == v ? t.target(g) : t.origin(g);
  };
  // evaluate(h).gain, from those edges.
  auto gain_of = [&](HalfEdge h) {
    const Index a = t.origin(h), b = t.target(h);
    if (bc.has(h) || degree[a] < 2 || degree[b] < 2) return 0.0;
    const Index far_a = removable_far(a, b, std::numeric_limits<Index>::max());
    if (far_a == no_far) return 0.0;
    const Index far_b = removable_far(b, a, far_a);
    if (far_b == no_far) return 0.0;
    return distance(points[a], points[far_a]) + distance(points[b], points[far_b]) - len(h);
  };
  std::vector<WeightedEdge> candidates;
  for (HalfEdge h = 0; branches && h < half_edges; ++h) {
    const HalfEdge o = t.twin_of(h);
    if ((o != Triangulation::none && o < h) || !can_drop[t.origin(h)] || !can_drop[t.target(h)]) continue;
    const double gain = gain_of(h);
    if (gain > 1e-12 * len(h)) candidates.push_back({gain, h});
  }
  std::vector<std::array<Index, 2>>().swap(longest);
  std::sort(candidates.begin(), candidates.end(), [&t](const WeightedEdge& l, const WeightedEdge& r) {
    return l.length != r.length ? l.length > r.length : edge_key(t, l.h) < edge_key(t, r.h);
  });
  std::size_t exchanges = 0;
  for (const WeightedEdge& c : candidates) {
    const Exchange x = evaluate(c.h);  // earlier exchanges may have changed it
    if (!(x.gain > 1e-12 * len(c.h))) continue;
    set(x.add, 1);
    ++degree[t.origin(x.add)];
    ++degree[t.target(x.add)];
    for (HalfEdge d : {x.drop_a, x.drop_b}) {
      set(d, 0);
      --degree[t.origin(d)];
      --degree[t.target(d)];
      const HalfEdge o = t.twin_of(d);
      dropped[static_cast<std::size_t>(o != Triangulation::none && o < d ? o : d)] = 1;
      ++removals;
    }
    ++exchanges;
  }

  std::size_t restored = 0;
  DisjointSets sets(n);
  for (HalfEdge h = 0; h < half_edges; ++h) {
    if (bc.has(h)) sets.unite(t.origin(h), t.target(h));
  }
  if (mode == Mode::single && removals > 0) {
    // Shortest first; edges of equal length with the higher vertex indices first.
    std::vector<EdgeByLength> removed;
    for (const EdgeByLength& e : by_length) {
      if (dropped[static_cast<std::size_t>(e.h)]) removed.push_back(e);
    }
    for (std::size_t i = 0; i < removed.size();) {
      const double l = distance(points[removed[i].a], points[removed[i].b]);
      std::size_t j = i + 1;
      while (j < removed.size() && distance(points[removed[j].a], points[removed[j].b]) == l) ++j;
      std::reverse(removed.begin() + static_cast<std::ptrdiff_t>(i),
                   removed.begin() + static_cast<std::ptrdiff_t>(j));
      i = j;
    }
    for (const EdgeByLength& e : removed) {
      if (sets.unite(e.a, e.b)) {
        set(e.h, 1);
        ++restored;
      }
    }
  }
  std::size_t components = 0;
  for (Index v = 0; v < n; ++v) {
    bc.component[v] = sets.find(v);
    components += t.vertex_edge[v] != Triangulation::none && bc.component[v] == v;
  }
  bc.component_count = components;
  bc.edge_count = bc.edge_count + exchanges - (removals - restored);
  return removals - restored - exchanges;
}

std::size_t close_boundary_complex(const Triangulation& t, const std::vector<Point>& points,
                                   BoundaryComplex& bc, BoundaryComplex* ends_first) {
  using HalfEdge = Triangulation::HalfEdge;
  const std::size_t n = t.vertex_count();
  const auto half_edges = static_cast<HalfEdge>(t.twin.size());
  // The complex as outgoing half-edge lists per vertex (hull edges have no twin, so both
  // directions are listed by their one half-edge).
  std::vector<std::size_t> first(n + 1, 0);
  auto each_edge = [&](auto&& f) {
    for (HalfEdge h = 0; h < half_edges; ++h) {
      const HalfEdge o = t.twin_of(h);
      if (bc.has(h) && (o == Triangulation::none || h < o)) f(h);
    }
  };
  each_edge([&](HalfEdge h) {
    ++first[t.origin(h) + 1];
    ++first[t.target(h) + 1];
  });
  // Every point with exactly two edges: a union of cycles, which has no bridge.
  bool cycles = true;
  for (Index v = 0; v < n && cycles; ++v)
    cycles = first[v + 1] == 2 || t.vertex_edge[v] == Triangulation::none;
  if (cycles) return 0;
  for (std::size_t v = 0; v < n; ++v) first[v + 1] += first[v];
  struct Arc {
    Index to;
    HalfEdge edge;  // the representative half-edge of the undirected edge
  };
  std::vector<Arc> arcs(first[n]);
  {
    std::vector<std::size_t> fill(first.begin(), first.end() - 1);
    each_edge([&](HalfEdge h) {
      arcs[fill[t.origin(h)]++] = {t.target(h), h};
      arcs[fill[t.target(h)]++] = {t.origin(h), h};
    });
  }
  // Bridges by an iterative depth-first search with low links.
  constexpr std::uint32_t unseen = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> order(n, unseen), low(n, 0);
  std::vector<std::uint8_t> bridge(static_cast<std::size_t>(half_edges), 0);
  std::size_t bridges = 0;
  struct Frame {
    Index v;
    HalfEdge via;
    std::size_t next;
  };
  std::vector<Frame> stack;
  std::uint32_t counter = 0;
  for (Index root = 0; root < n; ++root) {
    if (order[root] != unseen || first[root] == first[root + 1]) continue;
    order[root] = low[root] = counter++;
    stack.push_back({root, Triangulation::none, first[root]});
    while (!stack.empty()) {
      Frame& f = stack.back();
      if (f.next < first[f.v + 1]) {
        const Arc a = arcs[f.next++];
        if (a.edge == f.via) continue;
        if (order[a.to] == unseen) {
          order[a.to] = low[a.to] = counter++;
          stack.push_back({a.to, a.edge, first[a.to]});
        } else {
          low[f.v] = std::min(low[f.v], order[a.to]);
        }
        continue;
      }
      const Frame done = f;
      stack.pop_back();
      if (stack.empty()) break;
      const Index parent = stack.back().v;
      low[parent] = std::min(low[parent], low[done.v]);
      if (low[done.v] > order[parent]) {
        bridge[static_cast<std::size_t>(done.via)] = 1;
        ++bridges;
      }
    }
  }
  if (bridges == 0) return 0;

  // Blocks: vertices joined by complex edges that are not bridges. The bridges make them a forest.
  std::vector<Index> block(n, std::numeric_limits<Index>::max());
  Index blocks = 0;
  std::vector<Index> todo;
  for (Index root = 0; root < n; ++root) {
    if (block[root] != std::numeric_limits<Index>::max() || first[root] == first[root + 1]) continue;
    block[root] = blocks;
    todo.push_back(root);
    while (!todo.empty()) {
      const Index v = todo.back();
      todo.pop_back();
      for (std::size_t i = first[v]; i < first[v + 1]; ++i) {
        const Arc& a = arcs[i];
        if (bridge[static_cast<std::size_t>(a.edge)] || block[a.to] != std::numeric_limits<Index>::max())
          continue;
        block[a.to] = blocks;
        todo.push_back(a.to);
      }
    }
    ++blocks;
  }
  // Root every tree of the forest; parent and depth per block.
  std::vector<std::size_t> tree_first(static_cast<std::size_t>(blocks) + 1, 0);
  for (HalfEdge h = 0; h < half_edges; ++h) {
    if (!bridge[static_cast<std::size_t>(h)]) continue;
    ++tree_first[block[t.origin(h)] + 1];
    ++tree_first[block[t.target(h)] + 1];
  }
  for (Index b = 0; b < blocks; ++b) tree_first[b + 1] += tree_first[b];
  std::vector<Index> tree(tree_first.back());
  {
    std::vector<std::size_t> fill(tree_first.begin(), tree_first.end() - 1);
    for (HalfEdge h = 0; h < half_edges; ++h) {
      if (!bridge[static_cast<std::size_t>(h)]) continue;
      const Index a = block[t.origin(h)], b = block[t.target(h)];
      tree[fill[a]++] = b;
      tree[fill[b]++] = a;
    }
  }
  std::vector<Index> parent(blocks, std::numeric_limits<Index>::max());
  std::vector<std::uint32_t> depth(blocks, unseen);
  for (Index r = 0; r < blocks; ++r) {
    if (depth[r] != unseen) continue;
    depth[r] = 0;
    parent[r] = r;
    todo.assign(1, r);
    while (!todo.empty()) {
      const Index b = todo.back();
      todo.pop_back();
      for (std::size_t i = tree_first[b]; i < tree_first[b + 1]; ++i) {
        const Index c = tree[i];
        if (depth[c] != unseen) continue;
        depth[c] = depth[b] + 1;
        parent[c] = b;
        todo.push_back(c);
      }
    }
  }
  // Kruskal over the forest: the shortest Delaunay edges between two blocks of one component are
  // taken while they put bridges on a cycle. The blocks on the tree path between the two ends merge
  // into the block nearest the root, so every bridge is covered once. Ends first, a first pass
  // takes only edges between two leaves of the forest (the ends of chains).
  const std::vector<EdgeByLength> candidates = edges_by_length_where(t, points, [&](HalfEdge h) {
    if (bc.has(h)) return false;
    const Index a = t.origin(h), b = t.target(h);
    return block[a] != block[b] && block[a] != std::numeric_limits<Index>::max() &&
           block[b] != std::numeric_limits<Index>::max() && bc.component[a] == bc.component[b];
  });
  auto cover = [&](BoundaryComplex& out, bool leaves_first) {
    std::vector<std::uint32_t> tree_degree(blocks);
    for (Index b = 0; b < blocks; ++b)
      tree_degree[b] = static_cast<std::uint32_t>(tree_first[b + 1] - tree_first[b]);
    DisjointSets merged(blocks);
    std::vector<Index> top(blocks);
    std::iota(top.begin(), top.end(), Index{0});
    std::size_t added = 0;
    std::size_t open = bridges;
    for (const bool leaves_only : {true, false}) {
      if (leaves_only && !leaves_first) continue;
      for (const EdgeByLength& e : candidates) {
        if (open == 0) break;
        Index a = top[merged.find(block[e.a])], b = top[merged.find(block[e.b])];
        if (a == b || (leaves_only && (tree_degree[a] > 1 || tree_degree[b] > 1))) continue;
        std::uint32_t degree = tree_degree[a] + tree_degree[b], path = 0;
        while (a != b) {
          if (depth[a] < depth[b]) std::swap(a, b);
          const Index up = top[merged.find(parent[a])];
          if (up != b) degree += tree_degree[up];
          merged.unite(a, up);
          top[merged.find(up)] = up;
          ++path;
          a = up;
        }
        tree_degree[a] = degree - 2 * path;
        open -= path;
        out.contains[static_cast<std::size_t>(e.h)] = 1;
        const HalfEdge o = t.twin_of(e.h);
        if (o != Triangulation::none) out.contains[static_cast<std::size_t>(o)] = 1;
        ++out.edge_count;
        ++added;
      }
    }
    return added;
  };
  if (ends_first == nullptr) return cover(bc, false);
  // The two closings share only what they read: side by side for large inputs (by then the
  // stray-point tests on the other core are done).
  *ends_first = bc;
  std::size_t added = 0;
  detail::run_both(
      n, [&] { added = cover(bc, false); }, [&] { cover(*ends_first, true); });
  return added;
}

std::size_t join_leaf_blocks(const Triangulation& t, const std::vector<Point>& points, BoundaryComplex& bc) {
  using HalfEdge = Triangulation::HalfEdge;
  const std::size_t n = t.vertex_count();
  const auto half_edges = static_cast<HalfEdge>(t.twin.size());
  std::vector<std::size_t> first(n + 1, 0);
  auto each_edge = [&](auto&& f) {
    for (HalfEdge h = 0; h < half_edges; ++h) {
      const HalfEdge o = t.twin_of(h);
      if (bc.has(h) && (o == Triangulation::none || h < o)) f(h);
    }
  };
  each_edge([&](HalfEdge h) {
    ++first[t.origin(h) + 1];
    ++first[t.target(h) + 1];
  });
  bool cycles = true;  // every point with two edges: no point joins two blocks
  for (Index v = 0; v < n && cycles; ++v)
    cycles = first[v + 1] == 2 || t.vertex_edge[v] == Triangulation::none;
  if (cycles) return 0;
  for (std::size_t v = 0; v < n; ++v) first[v + 1] += first[v];
  struct Arc {
    Index to;
    HalfEdge edge;
  };
  std::vector<Arc> arcs(first[n]);
  {
    std::vector<std::size_t> fill(first.begin(), first.end() - 1);
    each_edge([&](HalfEdge h) {
      arcs[fill[t.origin(h)]++] = {t.target(h), h};
      arcs[fill[t.target(h)]++] = {t.origin(h), h};
    });
  }
  // Biconnected blocks by an iterative depth-first search with low links and a stack of edges.
  constexpr std::uint32_t unseen = std::numeric_limits<std::uint32_t>::max();
  constexpr Index none = std::numeric_limits<Index>::max();
  std::vector<std::uint32_t> order(n, unseen), low(n, 0);
  std::vector<Index> block_of_edge(static_cast<std::size_t>(half_edges), none);
  std::vector<HalfEdge> edge_stack;
  struct Frame {
    Index v;
    HalfEdge via;
    std::size_t next;
  };
  std::vector<Frame> stack;
  std::uint32_t counter = 0;
  Index blocks = 0;
  for (Index root = 0; root < n; ++root) {
    if (order[root] != unseen || first[root] == first[root + 1]) continue;
    order[root] = low[root] = counter++;
    stack.push_back({root, Triangulation::none, first[root]});
    while (!stack.empty()) {
      Frame& f = stack.back();
      if (f.next < first[f.v + 1]) {
        const Arc a = arcs[f.next++];
        if (a.edge == f.via) continue;
        if (order[a.to] == unseen) {
          edge_stack.push_back(a.edge);
          order[a.to] = low[a.to] = counter++;
          stack.push_back({a.to, a.edge, first[a.to]});
        } else if (order[a.to] < order[f.v]) {
          edge_stack.push_back(a.edge);
          low[f.v] = std::min(low[f.v], order[a.to]);
        }
        continue;
      }
      const Frame done = f;
      stack.pop_back();
      if (stack.empty()) break;
      const Index parent = stack.back().v;
      low[parent] = std::min(low[parent], low[done.v]);
      if (low[done.v] >= order[parent]) {  // the edges above done.via form one block
        HalfEdge e;
        do {
          e = edge_stack.back();
          edge_stack.pop_back();
          block_of_edge[static_cast<std::size_t>(e)] = blocks;
        } while (e != done.via);
        ++blocks;
      }
    }
  }
  if (blocks < 2) return 0;
  // A point in two or more blocks joins them; a block with exactly one such point is a leaf of the
  // tree they form (an end of a chain of blocks). The other points of a leaf are its own.
  std::vector<Index> only_block(n, none);
  std::vector<std::uint8_t> joins(n, 0);
  for (Index v = 0; v < n; ++v) {
    for (std::size_t i = first[v]; i < first[v + 1]; ++i) {
      const Index b = block_of_edge[static_cast<std::size_t>(arcs[i].edge)];
      if (only_block[v] == none) {
        only_block[v] = b;
      } else if (only_block[v] != b) {
        joins[v] = 1;
      }
    }
  }
  std::vector<std::uint32_t> joining(blocks, 0);
  std::vector<Index> counted_for(blocks, none);  // the last point counted in each block
  for (Index v = 0; v < n; ++v) {
    if (!joins[v]) continue;
    for (std::size_t i = first[v]; i < first[v + 1]; ++i) {
      const Index b = block_of_edge[static_cast<std::size_t>(arcs[i].edge)];
      if (counted_for[b] != v) {
        counted_for[b] = v;
        ++joining[b];
      }
    }
  }
  // Chains open at a few gaps have few ends; a tree of blocks with many leaves is a mesh of small
  // cycles (uniform random points give one leaf for every 50 points or so), left as it is.
  std::size_t leaves = 0;
  for (Index b = 0; b < blocks; ++b) leaves += joining[b] == 1;
  if (leaves > max_leaf_blocks) return 0;
  auto leaf_of = [&](Index v) {
    return v < n && !joins[v] && only_block[v] != none && joining[only_block[v]] == 1 ? only_block[v] : none;
  };
  const std::vector<EdgeByLength> candidates = edges_by_length_where(t, points, [&](HalfEdge h) {
    if (bc.has(h)) return false;
    const Index a = t.origin(h), b = t.target(h);
    const Index la = leaf_of(a), lb = leaf_of(b);
    return la != none && lb != none && la != lb && bc.component[a] == bc.component[b];
  });
  // Shortest first, each leaf joined once: the ends of a chain that is open at a gap meet.
  std::vector<std::uint8_t> used(blocks, 0);
  std::size_t added = 0;
  for (const EdgeByLength& e : candidates) {
    const Index la = leaf_of(e.a), lb = leaf_of(e.b);
    if (used[la] || used[lb]) continue;
    used[la] = used[lb] = 1;
    bc.contains[static_cast<std::size_t>(e.h)] = 1;
    const HalfEdge o = t.twin_of(e.h);
    if (o != Triangulation::none) bc.contains[static_cast<std::size_t>(o)] = 1;
    ++bc.edge_count;
    ++added;
  }
  return added;
}

std::vector<Edge> edges_of(const Triangulation& t, const BoundaryComplex& bc) {
  std::vector<Edge> out;
  out.reserve(bc.edge_count);
  const auto half_edges = static_cast<Triangulation::HalfEdge>(t.twin.size());
  for (Triangulation::HalfEdge h = 0; h < half_edges; ++h) {
    const auto o = t.twin_of(h);
    if (bc.has(h) && (o == Triangulation::none || h < o)) {
      const Index a = t.origin(h), b = t.target(h);
      out.push_back({std::min(a, b), std::max(a, b)});
    }
  }
  std::sort(out.begin(), out.end(),
            [](const Edge& l, const Edge& r) { return l.a != r.a ? l.a < r.a : l.b < r.b; });
  return out;
}

}  // namespace connect2d
