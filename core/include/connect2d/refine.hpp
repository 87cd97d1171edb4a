// Stage 6: repair of the sculptured boundary toward B_min.
//
// The greedy stages can stop in a local minimum: on unevenly spaced or rounded samples the
// sculptured boundary B_out may cut slits into the shape, run chords across a concavity, or leave
// points interior. Every polygon whose edges are Delaunay edges and which visits each point once
// is simple (edges of a triangulation never cross), so the repair works on the cyclic order of
// the points alone: it inserts the points sculpturing left behind where the boundary gets
// shortest, then applies edge exchanges (2-opt and segment moves, the swaps of [OM11] restricted to
// Delaunay edges) while each one shortens the boundary. The result is never longer than B_out and
// always simple.
#pragma once

#include <cstddef>
#include <mutex>
#include <optional>
#include <vector>

#include "connect2d/boundary_complex.hpp"
#include "connect2d/triangulation.hpp"
#include "connect2d/types.hpp"

namespace connect2d {

struct RefineStats {
  std::size_t repairs = 0;   // edge exchanges applied, each one shortening the boundary
  std::size_t inserted = 0;  // points put on the boundary that sculpturing had left interior
};

// The Delaunay neighbours of every point of a triangulation, each list ascending: those of v are
// neighbour[first[v]] to neighbour[first[v + 1] - 1]. Built once, by the first repair that needs
// them, also when repairs on two threads share them (the other waits for them).
struct DelaunayNeighbours {
  std::vector<std::size_t> first;
  std::vector<Index> neighbour;
  std::once_flag built;
};

// Repairs one closed boundary `curve` (a cycle of Delaunay edges of `t`) in place: points from
// `uncovered` (ascending) are inserted where they lengthen it least, and those inserted are removed
// from `uncovered`; then exchanges run, from the `suspects` and the inserted points outwards, until
// none shortens it further. The curve comes back counter-clockwise, starting at its lowest index.
// Deterministic; O(n log n), with a bound on the total work of the exchanges that keeps it so on
// any input, and nothing to do when there are no suspects and no uncovered points.
//
// A repair that starts at a large part of the points builds the neighbour lists of all of them;
// with `shared` (empty, or built for `t`), they are built into it or taken from it, so that the
// repairs of several boundaries on one triangulation, on one thread or several, build them once.
RefineStats refine(const Triangulation& t, const std::vector<Point>& points, Curve& curve,
                   std::vector<Index>& uncovered, const std::vector<Index>& suspects,
                   DelaunayNeighbours* shared = nullptr);

// Joins closed loops that share no point, each a cycle of Delaunay edges of `t` (an outer boundary
// and its holes), into one: each step removes one edge from each of two loops and adds the two
// Delaunay edges that join them where that lengthens the whole least (a channel from the outside
// into the hole). Every cycle of Delaunay edges through each point once is a simple polygon, so the
// result is one. Counter-clockwise, from its lowest index; nullopt when no such pair of edges
// joins all the loops. O(n log n).
std::optional<Curve> join_loops(const Triangulation& t, const std::vector<Point>& points,
                                const std::vector<Curve>& loops);

// Where the sculptured boundary may be stuck: points whose two boundary edges are not their two
// BC0 edges (points with other than two BC0 edges included). Where BC0 is already the curve, as on
// every tidy sample, there are none.
std::vector<Index> suspects(const Triangulation& t, const BoundaryComplex& bc, const Curve& curve);

}  // namespace connect2d
