// The baseline of the scaling benchmark: CGAL's Delaunay triangulation of the points as a user of
// CGAL would write it, without any of connect2d's work around it.
#pragma once

#include <cstddef>
#include <vector>

#include "connect2d/types.hpp"

namespace connect2d::bench {

// Whether this build has CGAL (CONNECT2D_WITH_CGAL).
bool bare_cgal_available();

// Builds a CGAL::Delaunay_triangulation_2 (exact predicates, inexact constructions) of `points` by
// one range insert of Point_2 values (which sorts them spatially) and returns the number of finite
// faces. The caller times it; the copy into Point_2 values is part of it, as it would be for a user.
std::size_t bare_cgal_triangulation(const std::vector<Point>& points);

}  // namespace connect2d::bench
