// Stage 4: inflating B_e until it is manifold (the paper's Section 5.2, Algorithm 3).
#pragma once

#include <cstddef>

#include "connect2d/boundary.hpp"

namespace connect2d {

// Adds outside triangles at non-conforming vertices, smallest change of boundary length first,
// until no vertex is non-conforming. Returns the number of triangles added. O(n log n) for bounded
// degree; a vertex's fan is rescanned only when it becomes non-conforming.
std::size_t inflate(Boundary& boundary);

// Fills regions enclosed by B_e that are cut off from the exterior (holes), so that in Mode::single
// the boundary is one loop. Returns the number of triangles added.
std::size_t fill_holes(Boundary& boundary);

}  // namespace connect2d
