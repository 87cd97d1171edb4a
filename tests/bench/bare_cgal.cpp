#include "bare_cgal.hpp"

#ifdef CONNECT2D_BENCH_HAVE_CGAL
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#endif

namespace connect2d::bench {

#ifdef CONNECT2D_BENCH_HAVE_CGAL
bool bare_cgal_available() { return true; }

std::size_t bare_cgal_triangulation(const std::vector<Point>& points) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<Kernel::Point_2> input;
  input.reserve(points.size());
  for (const Point& p : points) input.emplace_back(p.x, p.y);
  CGAL::Delaunay_triangulation_2<Kernel> dt;
  dt.insert(input.begin(), input.end());
  return dt.number_of_faces();
}
#else
bool bare_cgal_available() { return false; }

std::size_t bare_cgal_triangulation(const std::vector<Point>&) { return 0; }
#endif

}  // namespace connect2d::bench
