// The compact triangle-neighbour structure every stage after the Delaunay step works on.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "connect2d/types.hpp"

namespace connect2d {

// Triangles are counter-clockwise triples of input indices. Half-edge h = 3 * t + k runs from
// triangles[t][k] to triangles[t][(k + 1) % 3]; twin[h] is the opposite half-edge in the
// neighbouring triangle, or -1 on the convex hull.
struct Triangulation {
  using HalfEdge = std::int32_t;
  static constexpr HalfEdge none = -1;

  std::vector<std::array<Index, 3>> triangles;
  std::vector<HalfEdge> twin;
  // Per input index: an outgoing half-edge, or none for points not in the triangulation (merged
  // duplicates). For a vertex on the hull it is the first one counter-clockwise, the one whose
  // clockwise neighbour is the exterior, so that a walk with next_around() sees every triangle.
  std::vector<HalfEdge> vertex_edge;

  std::size_t triangle_count() const { return triangles.size(); }
  std::size_t vertex_count() const { return vertex_edge.size(); }

  // The corner of h in its triangle. Unsigned: half-edges other than none are non-negative, and the
  // signed remainder costs a sign correction on every half-edge step of every stage.
  static std::uint32_t corner_of(HalfEdge h) { return static_cast<std::uint32_t>(h) % 3; }
  static std::uint32_t triangle_of(HalfEdge h) { return static_cast<std::uint32_t>(h) / 3; }
  static HalfEdge next(HalfEdge h) { return corner_of(h) == 2 ? h - 2 : h + 1; }
  static HalfEdge prev(HalfEdge h) { return corner_of(h) == 0 ? h + 2 : h - 1; }
  Index origin(HalfEdge h) const { return triangles[triangle_of(h)][corner_of(h)]; }
  Index target(HalfEdge h) const { return origin(next(h)); }
  // The next outgoing half-edge counter-clockwise around origin(h), or none at the hull.
  HalfEdge next_around(HalfEdge h) const { return twin_of(prev(h)); }
  HalfEdge twin_of(HalfEdge h) const { return twin[static_cast<std::size_t>(h)]; }
  // A vertex is on the hull when its first outgoing half-edge has no twin.
  bool on_hull(Index v) const {
    HalfEdge h = vertex_edge[v];
    return h != none && twin_of(h) == none;
  }

  // Calls f(w) for every neighbour w of v, counter-clockwise.
  template <class F>
  void for_each_neighbour(Index v, F&& f) const {
    const HalfEdge first = vertex_edge[v];
    if (first == none) return;
    HalfEdge h = first, last = first;
    do {
      f(target(h));
      last = h;
      h = next_around(h);
    } while (h != none && h != first);
    // Around a hull vertex the last neighbour counter-clockwise is only reached by an edge into v.
    if (h == none) f(origin(prev(last)));
  }
  // The half-edge from a to b, or none when there is none (no such edge, or a hull edge that only
  // runs from b to a). O(degree of a).
  HalfEdge half_edge(Index a, Index b) const;

  // Rebuilds vertex_edge from triangles and twin for `vertex_count` input points.
  void index_vertices(std::size_t vertex_count);
};

}  // namespace connect2d
