#include "connect2d/boundary_complex.hpp"

#include <algorithm>
#include <numeric>

#include "connect2d/predicates.hpp"

namespace connect2d {
namespace {

class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n), size_(n, 1) {
    std::iota(parent_.begin(), parent_.end(), Index{0});
  }
  Index find(Index v) {
    while (parent_[v] != v) {
      parent_[v] = parent_[parent_[v]];
      v = parent_[v];
    }
    return v;
  }
  bool unite(Index a, Index b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
    return true;
  }

 private:
  std::vector<Index> parent_;
  std::vector<Index> size_;
};

struct WeightedEdge {
  double length;
  Triangulation::HalfEdge h;
};

}  // namespace

BoundaryComplex boundary_complex(const Triangulation& t, const std::vector<Point>& points, Mode mode) {
  using HalfEdge = Triangulation::HalfEdge;
  const auto half_edges = static_cast<HalfEdge>(t.twin.size());
  std::vector<WeightedEdge> edges;
  edges.reserve(t.twin.size() / 2 + t.triangles.size());
  for (HalfEdge h = 0; h < half_edges; ++h) {
    const HalfEdge o = t.twin_of(h);
    if (o == Triangulation::none || h < o) edges.push_back({distance(points[t.origin(h)], points[t.target(h)]), h});
  }
  // Ties are broken by the vertex indices, not by the engine's numbering, so that engines that
  // produce the same triangulation also produce the same BC0.
  auto key = [&](HalfEdge h) {
    const Index a = t.origin(h), b = t.target(h);
    return std::make_pair(std::min(a, b), std::max(a, b));
  };
  std::sort(edges.begin(), edges.end(), [&](const WeightedEdge& l, const WeightedEdge& r) {
    if (l.length != r.length) return l.length < r.length;
    return key(l.h) < key(r.h);
  });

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
  for (const WeightedEdge& e : edges) {
    if (leaves == 0 && (!connect || components == 1)) break;
    const Index a = t.origin(e.h), b = t.target(e.h);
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
  using HalfEdge = Triangulation::HalfEdge;
  const std::size_t n = t.vertex_count();
  std::vector<std::uint32_t> degree(n, 0);
  std::vector<WeightedEdge> taken;
  taken.reserve(bc.edge_count);
  const auto half_edges = static_cast<HalfEdge>(t.twin.size());
  for (HalfEdge h = 0; h < half_edges; ++h) {
    const HalfEdge o = t.twin_of(h);
    if (!bc.has(h) || (o != Triangulation::none && o < h)) continue;
    ++degree[t.origin(h)];
    ++degree[t.target(h)];
    taken.push_back({distance(points[t.origin(h)], points[t.target(h)]), h});
  }
  auto key = [&](HalfEdge h) {
    const Index a = t.origin(h), b = t.target(h);
    return std::make_pair(std::min(a, b), std::max(a, b));
  };
  std::sort(taken.begin(), taken.end(), [&](const WeightedEdge& l, const WeightedEdge& r) {
    if (l.length != r.length) return l.length > r.length;
    return key(l.h) > key(r.h);
  });
  auto set = [&](HalfEdge h, std::uint8_t value) {
    bc.contains[static_cast<std::size_t>(h)] = value;
    const HalfEdge o = t.twin_of(h);
    if (o != Triangulation::none) bc.contains[static_cast<std::size_t>(o)] = value;
  };
  std::vector<WeightedEdge> removed;
  for (const WeightedEdge& e : taken) {
    const Index a = t.origin(e.h), b = t.target(e.h);
    if (degree[a] < 3 || degree[b] < 3) continue;
    --degree[a];
    --degree[b];
    set(e.h, 0);
    removed.push_back(e);
  }
  std::size_t restored = 0;
  DisjointSets sets(n);
  for (HalfEdge h = 0; h < half_edges; ++h) {
    if (bc.has(h)) sets.unite(t.origin(h), t.target(h));
  }
  if (mode == Mode::single) {
    for (auto it = removed.rbegin(); it != removed.rend(); ++it) {  // shortest first
      if (sets.unite(t.origin(it->h), t.target(it->h))) {
        set(it->h, 1);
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
  bc.edge_count -= removed.size() - restored;
  return removed.size() - restored;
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
  std::sort(out.begin(), out.end(), [](const Edge& l, const Edge& r) {
    return l.a != r.a ? l.a < r.a : l.b < r.b;
  });
  return out;
}

}  // namespace connect2d
