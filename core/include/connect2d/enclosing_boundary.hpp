// Stage 3: the enclosing boundary B_e of BC0 (the paper's Section 5.2, Algorithm 2).
#pragma once

#include <cstdint>
#include <vector>

#include "connect2d/boundary_complex.hpp"
#include "connect2d/triangulation.hpp"

namespace connect2d {

// Carves triangles from the convex hull inward without crossing a BC0 edge, and returns one flag
// per triangle: inside T(B_e) or not. In Mode::components a region enclosed by one cluster inside
// another is a hole and stays outside (nesting depth is tracked per cluster); in Mode::single every
// enclosed region is inside.
std::vector<std::uint8_t> enclosing_boundary(const Triangulation& t, const BoundaryComplex& bc, Mode mode);

}  // namespace connect2d
