// Stage 5: sculpturing (the paper's Section 5.3, Algorithm 4).
#pragma once

#include <cstddef>

#include "connect2d/boundary.hpp"

namespace connect2d {

// Removes inside triangles with exactly one boundary edge whose opposite vertex is interior,
// smallest change of boundary length first, until no candidate is left. B_e stays manifold.
// Returns the number of triangles removed.
std::size_t sculpture(Boundary& boundary);

}  // namespace connect2d
