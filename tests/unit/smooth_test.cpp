// The smooth reading of sparsely sampled curves (smooth.hpp): spiral bands sampled so sparsely that
// the shortest boundary zigzags between the arms are read along them, and two narrow parts that
// meet keep their corners; dense samples, curves off the triangulation and every engine and seed
// keep what they had.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

#include "connect2d/delaunay.hpp"
#include "connect2d/invariants.hpp"
#include "connect2d/reconstruct.hpp"
#include "connect2d/smooth.hpp"
#include "connect2d/testing/quality.hpp"
#include "connect2d/testing/shapes.hpp"

using namespace connect2d;
namespace t = connect2d::testing;

namespace {

t::Sample spiral_band_sample(double turns, double width, std::size_t n) {
  return t::shuffle(t::sample_uniform(t::spiral_band(turns, 1.0, width), n), 7);
}

// The edges of a closed curve as read_ply_edges gives them: a < b, sorted.
std::vector<Edge> edges_of(const Curve& c) {
  std::vector<Edge> out;
  for (std::size_t i = 0; i < c.indices.size(); ++i) {
    const Index u = c.indices[i], w = c.indices[(i + 1) % c.indices.size()];
    out.push_back({std::min(u, w), std::max(u, w)});
  }
  std::sort(out.begin(), out.end(),
            [](const Edge& l, const Edge& r) { return std::tie(l.a, l.b) < std::tie(r.a, r.b); });
  return out;
}

}  // namespace

// Evenly spaced samples of spiral bands one to three turns long, from 13 to 100 points per turn:
// with 45 or more per turn a person reads the band, and so does the reconstruction, where the
// length criterion alone (without the smooth reading) zigzags across the arms on 7 of them.
TEST(Smooth, SparseSpiralBandsAreReadAlongTheirArms) {
  std::size_t readable = 0, exact = 0, smoothed_and_exact = 0;
  std::printf("\n| turns | width | points | exact | smoothed edges | area IoU |\n|---:|---:|---:|:---:|---:|---:|\n");
  for (double turns : {1.5, 2.0, 3.0}) {
    for (double width : {0.3, 0.5, 0.7}) {
      for (std::size_t n : {40, 60, 80, 100, 140, 200}) {
        const t::Sample s = spiral_band_sample(turns, width, n);
        const Result r = reconstruct(s.points);
        ASSERT_TRUE(check_invariants(s.points, r).ok()) << turns << " " << width << " " << n;
        ASSERT_TRUE(r.uncovered.empty());
        const bool is_exact = t::compare_to_ground_truth(s, r).exact();
        std::printf("| %.1f | %.1f | %zu | %s | %zu | %.3f |\n", turns, width, n, is_exact ? "yes" : "no",
                    r.stats.smoothed_edges, t::area_iou(s, r));
        if (static_cast<double>(n) < 45 * turns) continue;
        ++readable;
        exact += is_exact;
        smoothed_and_exact += is_exact && r.stats.smoothed_edges > 0;
        EXPECT_TRUE(is_exact) << "turns " << turns << " width " << width << " points " << n;
      }
    }
  }
  std::printf("readable: %zu, exact %zu, %zu of them by the smooth reading\n", readable, exact, smoothed_and_exact);
  EXPECT_GE(smoothed_and_exact, 7u);
}

// Where two narrow parts of the public set complex_e1.2 (epsilon 1.2) meet, the true reading has
// five sharp corners and is 2.7 above a smoother one in the energy, which runs a long edge past a
// point of the other part: an edge that is not a Gabriel edge. The true reading comes back with
// either engine, and from the zigzag the paper's pipeline returns with each of several seeds.
TEST(Smooth, NarrowPartsThatMeetKeepTheirCorners) {
  const std::filesystem::path dir = std::filesystem::path(CONNECT2D_SHARED_DATA) / "eps-sampled";
  if (!std::filesystem::is_regular_file(dir / "complex_e1.2.xy")) {
    GTEST_SKIP() << "benchmark data not found at " << dir << "; skipping";
  }
  const std::vector<Point> points = t::read_xy((dir / "complex_e1.2.xy").string());
  const std::vector<Edge> truth = t::read_ply_edges((dir / "complex_e1.2.ply").string());
  ASSERT_EQ(truth.size(), points.size());
  for (DelaunayEngine engine : {DelaunayEngine::subdiv2d, DelaunayEngine::cgal}) {
    if (!engine_available(engine)) continue;
    Options o;
    o.delaunay = engine;
    const Result r = reconstruct(points, o);
    ASSERT_EQ(r.curves.size(), 1u) << to_string(engine);
    EXPECT_GT(r.stats.smoothed_edges, 0u) << to_string(engine);
    EXPECT_TRUE(edges_of(r.curves[0]) == truth) << to_string(engine);
  }

  Options plain;
  plain.repair = false;
  const Result zigzag = reconstruct(points, plain);
  ASSERT_EQ(zigzag.curves.size(), 1u);
  ASSERT_FALSE(edges_of(zigzag.curves[0]) == truth);
  const DelaunayResult dg = delaunay(points);
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    Result r = zigzag;
    const SmoothStats stats = smooth(dg.triangulation, points, r.curves[0], seed);
    EXPECT_GT(stats.changed, 0u) << "seed " << seed;
    EXPECT_TRUE(edges_of(r.curves[0]) == truth) << "seed " << seed;
    EXPECT_TRUE(check_invariants(points, r).ok()) << "seed " << seed;
  }
}

// Dense samples: the boundary turns little, so it is not searched, and stays exact.
TEST(Smooth, DenseSamplesAreNotSearched) {
  const t::Sample s = spiral_band_sample(3.0, 0.5, 1000);
  const Result r = reconstruct(s.points);
  EXPECT_TRUE(t::compare_to_ground_truth(s, r).exact());
  EXPECT_EQ(r.stats.smoothed_edges, 0u);

  const t::Sample small = spiral_band_sample(1.5, 0.5, 200);
  const DelaunayResult dg = delaunay(small.points);
  Curve curve = reconstruct(small.points).curves[0];
  const Curve before = curve;
  const SmoothStats stats = smooth(dg.triangulation, small.points, curve);
  EXPECT_FALSE(stats.tried);
  EXPECT_LT(stats.turning_before, static_cast<double>(small.points.size()));
  EXPECT_EQ(curve.indices, before.indices);
}

// The annealing is seeded; each of several seeds finds the band from the zigzag the paper's
// pipeline returns, and reconstruct() gives the same curve with either engine and any
// Options::seed (the subdiv2d engine's insertion order).
TEST(Smooth, EverySeedAndEngineReadsTheSameBand) {
  const t::Sample s = spiral_band_sample(3.0, 0.5, 140);
  Options plain;
  plain.repair = false;
  const Result zigzag = reconstruct(s.points, plain);
  ASSERT_EQ(zigzag.curves.size(), 1u);
  ASSERT_TRUE(zigzag.uncovered.empty());
  ASSERT_FALSE(t::compare_to_ground_truth(s, zigzag).exact());
  const DelaunayResult dg = delaunay(s.points);
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    Result r = zigzag;
    const SmoothStats stats = smooth(dg.triangulation, s.points, r.curves[0], seed);
    EXPECT_TRUE(stats.tried);
    EXPECT_GT(stats.changed, 0u) << "seed " << seed;
    EXPECT_GE(stats.turning_before, 2.5 * stats.turning_after) << "seed " << seed;
    EXPECT_TRUE(t::compare_to_ground_truth(s, r).exact()) << "seed " << seed;
    EXPECT_TRUE(check_invariants(s.points, r).ok()) << "seed " << seed;
  }

  const Result first = reconstruct(s.points);
  EXPECT_TRUE(t::compare_to_ground_truth(s, first).exact());
  for (DelaunayEngine engine : {DelaunayEngine::subdiv2d, DelaunayEngine::cgal}) {
    if (!engine_available(engine)) continue;
    Options o;
    o.delaunay = engine;
    o.seed = 12345;
    const Result r = reconstruct(s.points, o);
    ASSERT_EQ(r.curves.size(), 1u);
    EXPECT_EQ(r.curves[0].indices, first.curves[0].indices) << to_string(engine);
    EXPECT_EQ(r.stats.smoothed_edges, first.stats.smoothed_edges) << to_string(engine);
  }
}

// A closed curve with an edge that is not a Delaunay edge could meet a new edge of the search:
// such a curve is left as it is, however much it turns.
TEST(Smooth, ACurveOffTheTriangulationIsLeftAlone) {
  const t::Sample s = spiral_band_sample(3.0, 0.5, 140);
  const DelaunayResult dg = delaunay(s.points);
  Curve curve = reconstruct(s.points).curves[0];
  // Swapping two far apart points of the curve gives edges across the band.
  std::swap(curve.indices[10], curve.indices[80]);
  const Curve before = curve;
  const SmoothStats stats = smooth(dg.triangulation, s.points, curve);
  EXPECT_FALSE(stats.tried);
  EXPECT_EQ(stats.changed, 0u);
  EXPECT_EQ(curve.indices, before.indices);
}

// Sparse random samples of many shapes and uniform random points: whatever the search does, the
// result is one simple closed curve through every point.
TEST(Smooth, SparseRandomSamplesStaySimpleAndCovered) {
  std::size_t searched = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    const std::size_t n = 12 + (seed * 37) % 280;
    std::vector<Point> points;
    switch (seed % 4) {
      case 0: points = t::uniform_random(n, seed); break;
      case 1: points = t::sample_random(t::blob(seed), n, seed).points; break;
      case 2: points = t::sample_random(t::random_star(seed, 7), n, seed).points; break;
      default: points = t::sample_random(t::spiral_band(2.5, 1.0, 0.6), n, seed).points; break;
    }
    const Result r = reconstruct(points);
    const InvariantReport report = check_invariants(points, r);
    EXPECT_TRUE(report.ok()) << "seed " << seed << ": " << report.summary();
    EXPECT_EQ(r.curves.size(), 1u) << "seed " << seed;
    EXPECT_TRUE(r.uncovered.empty()) << "seed " << seed;
    searched += r.stats.smoothed_edges > 0;
  }
  std::printf("\nsmooth reading taken on %zu of 60 sparse random samples\n", searched);
}
