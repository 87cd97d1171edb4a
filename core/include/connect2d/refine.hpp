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
#include <vector>

#include "connect2d/triangulation.hpp"
#include "connect2d/types.hpp"

namespace connect2d {

struct RefineStats {
  std::size_t repairs = 0;   // edge exchanges applied, each one shortening the boundary
  std::size_t inserted = 0;  // points put on the boundary that sculpturing had left interior
};

// Repairs one closed boundary `curve` (a cycle of Delaunay edges of `t`) in place: points from
// `uncovered` (ascending) are inserted where they lengthen it least, and those inserted are removed
// from `uncovered`; then exchanges run until none shortens it further. The curve comes back
// counter-clockwise, starting at its lowest index. Deterministic; O(n log n) expected, with a
// bound on the total work of the exchanges that keeps it so on any input.
RefineStats refine(const Triangulation& t, const std::vector<Point>& points, Curve& curve,
                   std::vector<Index>& uncovered);

}  // namespace connect2d
