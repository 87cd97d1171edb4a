// Stage 7: the smooth reading of sparsely sampled curves.
//
// The length criterion behind BC0 and B_min reads a curve right when its samples are dense against
// its local feature size. Below that (the eps-sampled sets at epsilon 0.9 and 1.2), the shortest
// boundaries zigzag between neighbouring arms of a spiral or between the sides of a narrow part,
// where a person follows each arm: the curve that turns least. On such samples the sculptured and
// repaired boundary turns through several times the squared angle of the smooth one, while dense
// samples, noisy or not, give boundaries that a smoother reading barely changes.
//
// The smooth reading minimises, over cycles of Delaunay edges through every point once (each one a
// simple polygon), the sum of squared turning angles at the vertices plus 3 times the length in
// units of the mean edge length; it starts from the repaired boundary and anneals over sets of
// cycles through every point (cycles split and merge on the way, at a cost per extra cycle), which
// crosses the barriers a search over single cycles cannot. It replaces the boundary only when the
// boundary turns at least 2.5 times as much as the smooth one: a clear change of reading, not a
// retouch.
//
// Where two narrow parts meet, the true reading can have sharp corners and sit barely above a
// smoother one that runs a long edge past a point of the other part, inside the circle over that
// edge as diameter (not a Gabriel edge). So a second, short annealing from the smooth reading counts
// 5 more for each edge that is not a Gabriel edge; its reading is taken instead when it is at most 4
// above the smooth one in the energy without that count, and still turns 2.5 times less than the
// boundary.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "connect2d/triangulation.hpp"
#include "connect2d/types.hpp"

namespace connect2d {

struct SmoothStats {
  bool tried = false;          // the boundary looked sparse enough to search for a smooth reading
  std::size_t changed = 0;     // edges of the boundary that the smooth reading replaced (0: kept)
  double turning_before = 0;   // sum of squared turning angles of the boundary given
  double turning_after = 0;    // of the boundary returned
};

// Boundaries of more points than this are not searched. Samples that need the smooth reading are
// few points against the curve's features (the public ones have 64 to 141); heavily noisy samples
// turn as much, are searched and keep their reading, at about 1 ms per point on two cores.
constexpr std::size_t smooth_point_limit = 300;

// The sum of squared turning angles (radians) of a closed polygon.
double squared_turning(const std::vector<Point>& points, const std::vector<Index>& cycle);

// Replaces the closed boundary `curve` by the smooth reading of its points when that turns at
// least 2.5 times less (see above). Searched only when every edge of `curve` is a Delaunay edge of
// `t`, `curve` has at most smooth_point_limit points and turns by at least 1 squared radian per
// point on average; otherwise left as it is. When replaced, the curve comes back the same way round,
// from its lowest index. Deterministic: the annealing runs are seeded from `seed`, fixed by default
// so that Options::seed does not change results. Two runs of 8,000 steps per point, in parallel,
// and when the boundary is replaced, two of 1,000 near the smooth reading.
SmoothStats smooth(const Triangulation& t, const std::vector<Point>& points, Curve& curve,
                   std::uint64_t seed = 0x536d6f6f7468ULL);

}  // namespace connect2d
