#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include "connect2d/reconstruct.hpp"
#include "connect2d/invariants.hpp"
using namespace connect2d;
int main(int argc, char** argv) {
  int n = argc > 1 ? atoi(argv[1]) : 100;
  std::vector<Point> pts;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < n; ++i) {
    double t = 2 * M_PI * i / n;
    double r = 1 + 0.3 * std::sin(5 * t);
    pts.push_back({r * std::cos(t), r * std::sin(t)});
  }
  std::shuffle(pts.begin(), pts.end(), rng);
  for (auto eng : {DelaunayEngine::subdiv2d, DelaunayEngine::cgal}) {
    Options o; o.delaunay = eng;
    try {
      Result r = reconstruct(pts, o);
      auto rep = check_invariants(pts, r);
      printf("%s: curves=%zu uncovered=%zu len=%.4f tri=%zu hull=%zu bc0=%zu infl=%zu sculpt=%zu ok=%d  del=%.2f bc=%.2f enc=%.2f inf=%.2f scu=%.2f ms\n%s",
        to_string(r.stats.engine), r.curves.size(), r.uncovered.size(), r.stats.boundary_length, r.stats.triangles, r.stats.hull_points,
        r.stats.boundary_complex_edges, r.stats.inflated_triangles, r.stats.sculptured_triangles, rep.ok(),
        r.stats.times.delaunay_ms, r.stats.times.boundary_complex_ms, r.stats.times.enclosing_boundary_ms, r.stats.times.inflate_ms, r.stats.times.sculpture_ms, rep.summary().c_str());
    } catch (const Error& e) { printf("%s error: %s\n", to_string(eng), e.what()); }
  }
}
