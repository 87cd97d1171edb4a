// Stage 2: the boundary complex BC0 (the paper's Section 4, Algorithm 1).
#pragma once

#include <cstdint>
#include <vector>

#include "connect2d/triangulation.hpp"
#include "connect2d/types.hpp"

namespace connect2d {

struct BoundaryComplex {
  std::vector<std::uint8_t> contains;  // per half-edge of the triangulation (both twins set)
  std::vector<Index> component;        // per input index: its connected component (a representative)
  std::size_t edge_count = 0;
  std::size_t component_count = 0;

  bool has(Triangulation::HalfEdge h) const { return contains[static_cast<std::size_t>(h)] != 0; }
};

// An edge of the triangulation: its half-edge with the lower number (its only one on the hull),
// that half-edge's origin and target, and its length rounded to float.
struct EdgeByLength {
  float length;
  Triangulation::HalfEdge h;
  Index a, b;
};

// Every edge of the triangulation once, by ascending length in double precision, ties by the
// lower vertex index, then the higher: the order BC0 takes them in, which the steps after it take
// subsets of. O(n log n), on all cores for large inputs.
std::vector<EdgeByLength> edges_by_length(const Triangulation& t, const std::vector<Point>& points);

// Greedy BC0: Delaunay edges by ascending length (ties by vertex indices); an edge is taken when it
// joins two components or touches a vertex with fewer than two edges; stops once every vertex has
// two edges and, in Mode::single, the graph is connected. Mode::components drops the
// connectedness condition (local closure). O(n log n).
BoundaryComplex boundary_complex(const Triangulation& t, const std::vector<Point>& points, Mode mode);
// The same from the edges in that order (edges_by_length), which the steps below can share.
BoundaryComplex boundary_complex(const Triangulation& t, const std::vector<EdgeByLength>& by_length,
                                 Mode mode);

// Moves BC0 toward BC_min (the paper's Definition 1): the greedy order can take an edge early that
// later becomes redundant, typically a chord across a narrow concavity taken to join two pieces
// that the curve itself joins later. Such chords make B_e skip the concavity and leave its points
// for sculpturing to guess. Edges whose endpoints both keep at least two other edges are removed,
// longest first; in Mode::single any removed edge needed for connectedness is put back, shortest
// first. Every step shortens the complex or restores a constraint, so the result still satisfies
// Definition 1. Returns the number of edges removed. O(n log n).
std::size_t prune_boundary_complex(const Triangulation& t, const std::vector<Point>& points, Mode mode,
                                   BoundaryComplex& bc);
std::size_t prune_boundary_complex(const Triangulation& t, const std::vector<Point>& points,
                                   const std::vector<EdgeByLength>& by_length, Mode mode,
                                   BoundaryComplex& bc);

// Puts every edge of the complex on a cycle. A closed curve has no bridge (an edge whose removal
// disconnects the graph), but the greedy order can leave bridges, in two typical ways. Where close
// samples form small cycles, the points at a wide gap already have two edges each when the gap's
// edge comes up, and the complex stays a chain of beads open at the gap, which lets the exterior
// reach the inside of the shape; the gap's edge joins the two ends of the chain, leaves of the tree
// that the bridges make of the complex's blocks. Elsewhere a small spur hangs off the curve by a
// bridge and a short edge next to it closes it. Delaunay edges are added to `bc`, shortest first,
// each only while it puts a bridge not yet covered on a cycle, within one component. With
// `ends_first`, it also receives the complex closed the other way, where edges between two leaves
// of that tree go first (left unchanged when there is no bridge). Returns the number of edges
// added to `bc` (0 exactly when the complex has no bridge). O(n log n).
std::size_t close_boundary_complex(const Triangulation& t, const std::vector<Point>& points,
                                   BoundaryComplex& bc, BoundaryComplex* ends_first = nullptr);

// Joins the ends of chains of blocks. Without bridges the complex can still be open at a gap: a
// chain of small cycles that touch at single points (dense noisy samples make them), whose two end
// cycles sit on either side of the gap; the exterior then floods the inside of the shape and the
// result is a ribbon out and back. The blocks (biconnected components) form a tree through the
// points that join them; for its leaves, Delaunay edges between two leaves of one component are
// added shortest first, each leaf joined at most once. A tree of more than max_leaf_blocks leaves
// is not a chain open at a few gaps but a mesh of small cycles, as uniform random points give, and
// is left alone. Returns the number added (0 when the complex has no two such leaves, or too
// many). O(n log n).
constexpr std::size_t max_leaf_blocks = 16;
std::size_t join_leaf_blocks(const Triangulation& t, const std::vector<Point>& points, BoundaryComplex& bc);

std::vector<Edge> edges_of(const Triangulation& t, const BoundaryComplex& bc);

}  // namespace connect2d
