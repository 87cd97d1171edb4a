// Stage 1: the Delaunay graph DG(P), behind one interface with two engines.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "connect2d/triangulation.hpp"
#include "connect2d/types.hpp"

namespace connect2d {

struct DelaunayOptions {
  DelaunayEngine engine = DelaunayEngine::automatic;
  // With `automatic`, subdiv2d results that merged distinct points or hold only at grid precision
  // are replaced by CGAL's, and inputs with more points than this go straight to CGAL. Measured on
  // dense samples of closed curves (the main workload), subdiv2d's float grid no longer resolves the
  // flattest triangles from about 10,000 points on, so running it first would only add its time
  // (and it is 2-3x slower than CGAL at every size); beyond a few hundred thousand points its point
  // location fails outright.
  std::size_t cgal_above = 5000;
  // Seeds the biased randomised insertion order used for cv::Subdiv2D.
  std::uint64_t seed = 0x436f6e6e65637432ULL;
  // Also check CGAL's triangulation with check_triangulation() (every triangle counter-clockwise,
  // one convex hull, 2n - 2 - h triangles) before using it, as Subdiv2D's always is. CGAL's
  // predicates are exact, so by default only the counts are checked (points present, twins
  // consistent, number of triangles): the full check costs about 5% of the triangulation.
  bool verify = false;
  // The points come in an order that keeps neighbours near each other (as along a Hilbert curve;
  // reconstruct() puts large inputs in one): CGAL then inserts them as they come, each located
  // from the one before, instead of sorting them first. Any order gives the same triangulation.
  bool presorted = false;
};

struct DelaunayResult {
  Triangulation triangulation;
  // (dropped, kept) for points that coincide at the engine's precision; kept is the lowest index.
  std::vector<std::pair<Index, Index>> duplicates;
  DelaunayEngine engine = DelaunayEngine::subdiv2d;  // the engine whose triangulation this is
  std::string fallback_reason;  // why `automatic` left subdiv2d, or where a subdiv2d result is inexact
  // False when the triangulation is valid only at the engine's precision: subdiv2d on its grid,
  // with some triangles flatter than a grid cell inverted in the original coordinates.
  bool exact_geometry = true;
  std::size_t hull_vertices = 0;
  // Edges flipped to reach the canonical Delaunay triangulation of the input coordinates (ties
  // between cocircular points broken as CGAL breaks them), so that every engine gives the same
  // one: Subdiv2D breaks ties otherwise, and its float grid can get nearly cocircular ones wrong.
  // Always 0 with CGAL.
  std::size_t flips = 0;
};

// Triangulates `points`. Throws Error for non-finite coordinates, fewer than 3 distinct points, all
// points collinear, or when no available engine produces a triangulation that passes its checks.
DelaunayResult delaunay(const std::vector<Point>& points, const DelaunayOptions& options = {});

bool engine_available(DelaunayEngine engine);

// Checks that `t` is a complete triangulation of the non-duplicate points: every triangle
// counter-clockwise (exact), twins consistent, every point present, the boundary a single convex
// loop, and 2n - 2 - h triangles for n points of which h lie on the hull. Returns an empty string
// when valid, otherwise what is wrong.
std::string check_triangulation(const Triangulation& t, const std::vector<Point>& points,
                                std::size_t distinct_points);

namespace detail {
// Engines, each in its own translation unit. They see only distinct points, listed in `order`
// (indices into `points`), and fill `out.triangles` with input indices; they throw on failure.
// `grid` receives the coordinates the engine actually used (indexed like `points`), so that the
// result can be checked exactly as the engine saw it.
void triangulate_subdiv2d(const std::vector<Point>& points, const std::vector<Index>& order,
                          std::uint64_t seed, Triangulation& out,
                          std::vector<std::pair<Index, Index>>& merged, std::vector<Point>& grid);
void triangulate_cgal(const std::vector<Point>& points, const std::vector<Index>& order, bool presorted,
                      Triangulation& out);
// Biased randomised insertion order: seeded shuffle, then rounds of doubling size, each round
// sorted along a Hilbert curve (Amenta, Choi and Rote, "Incremental constructions con BRIO").
std::vector<Index> brio_order(const std::vector<Point>& points, std::vector<Index> ids, std::uint64_t seed);
}  // namespace detail

}  // namespace connect2d
