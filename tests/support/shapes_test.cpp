#include "connect2d/testing/shapes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "connect2d/delaunay.hpp"

namespace connect2d::testing {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool same_points(const std::vector<Point>& a, const std::vector<Point>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
}

bool is_permutation_of_indices(const Sample& s) {
  std::vector<Index> sorted = s.order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    if (sorted[i] != i) return false;
  }
  return sorted.size() == s.points.size();
}

std::vector<double> edge_lengths(const Sample& s) {
  const std::vector<Point> ring = ordered_points(s);
  std::vector<double> len;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Point& a = ring[i];
    const Point& b = ring[(i + 1) % ring.size()];
    len.push_back(std::hypot(b.x - a.x, b.y - a.y));
  }
  return len;
}

std::vector<Shape> all_shapes(std::uint64_t seed) {
  return {circle(1.0),
          ellipse(2.0, 0.5),
          superellipse(1.0, 0.7, 4.0),
          blob(seed),
          blob(seed, 8, 0.6),
          rectangle(3.0, 1.0),
          l_shape(2.0, 3.0, 0.5),
          u_shape(3.0, 2.0, 0.6),
          regular_star(5, 1.0, 0.4),
          random_star(seed, 7),
          random_polygon(seed, 12)};
}

TEST(Rng, MatchesReferenceSplitmix64) {
  Rng rng(0);
  EXPECT_EQ(rng.next(), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(rng.next(), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(rng.next(), 0x06c45d188009454fULL);
}

TEST(Rng, UniformAndBelowStayInRange) {
  Rng rng(7);
  for (int i = 0; i < 10000; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    ASSERT_LT(rng.below(7), 7u);
  }
}

TEST(Generators, SameSeedSameOutput) {
  for (std::uint64_t seed : {1ULL, 42ULL, 0xdeadbeefULL}) {
    EXPECT_TRUE(same_points(uniform_random(500, seed), uniform_random(500, seed)));
    const Sample a = dense_curve(2000, seed);
    const Sample b = dense_curve(2000, seed);
    EXPECT_TRUE(same_points(a.points, b.points));
    EXPECT_EQ(a.order, b.order);
    EXPECT_TRUE(same_points(sample_uniform(random_star(seed, 6), 300).points,
                            sample_uniform(random_star(seed, 6), 300).points));
    EXPECT_TRUE(same_points(sample_jittered(random_polygon(seed, 9), 300, 0.5, seed).points,
                            sample_jittered(random_polygon(seed, 9), 300, 0.5, seed).points));
    EXPECT_EQ(shuffle(sample_uniform(blob(seed), 100), seed).order,
              shuffle(sample_uniform(blob(seed), 100), seed).order);
  }
  EXPECT_FALSE(same_points(uniform_random(100, 1), uniform_random(100, 2)));
  EXPECT_FALSE(same_points(dense_curve(100, 1).points, dense_curve(100, 2).points));
}

TEST(Generators, OrderIsAPermutation) {
  for (const Shape& shape : all_shapes(3)) {
    SCOPED_TRACE(shape.name());
    for (const Sample& s : {sample_uniform(shape, 257), sample_nonuniform(shape, 300, 3.0, 2),
                            sample_jittered(shape, 311, 0.9, 5)}) {
      EXPECT_TRUE(is_permutation_of_indices(s));
      const Sample shuffled = shuffle(s, 11);
      EXPECT_TRUE(is_permutation_of_indices(shuffled));
      EXPECT_TRUE(same_points(ordered_points(s), ordered_points(shuffled)));
      EXPECT_EQ(ground_truth_edges(shuffled).size(), s.points.size());
    }
  }
  const Sample d = dense_curve(10000, 9);
  EXPECT_TRUE(is_permutation_of_indices(d));
  EXPECT_NE(d.order[0] + 1, d.order[1]);  // shuffled
}

TEST(Generators, PolygonsAreSimpleAndCounterClockwise) {
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    for (const Shape& shape : {random_star(seed, 3 + static_cast<int>(seed % 9)),
                               random_polygon(seed, 3 + static_cast<int>(seed % 40), 0.05),
                               regular_star(2 + static_cast<int>(seed % 10), 1.0, 0.2)}) {
      SCOPED_TRACE(shape.name() + " seed " + std::to_string(seed));
      EXPECT_TRUE(is_simple_polygon(shape.corners()));
      EXPECT_GT(signed_area(shape.corners()), 0);
    }
  }
  for (const Shape& shape : {rectangle(2, 1), l_shape(2, 3, 0.5), u_shape(3, 2, 0.6)}) {
    EXPECT_TRUE(is_simple_polygon(shape.corners())) << shape.name();
    EXPECT_GT(signed_area(shape.corners()), 0) << shape.name();
  }
}

TEST(Generators, SamplesTraceSimpleCounterClockwiseCurves) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    for (const Shape& shape : all_shapes(seed)) {
      SCOPED_TRACE(shape.name() + " seed " + std::to_string(seed));
      for (const Sample& s : {sample_uniform(shape, 400), sample_nonuniform(shape, 400, 4.0),
                              sample_jittered(shape, 400, 0.95, seed)}) {
        const std::vector<Point> ring = ordered_points(s);
        EXPECT_TRUE(is_simple_polygon(ring));
        EXPECT_GT(signed_area(ring), 0);
      }
    }
  }
}

TEST(Checks, DetectNonSimplePolygons) {
  EXPECT_FALSE(is_simple_polygon({{0, 0}, {1, 1}, {1, 0}, {0, 1}}));          // bow tie
  EXPECT_FALSE(is_simple_polygon({{0, 0}, {2, 0}, {1, 0}}));                  // folded onto itself
  EXPECT_FALSE(is_simple_polygon({{0, 0}, {2, 0}, {2, 2}, {1, 0}, {0, 2}}));  // vertex on a side
  EXPECT_FALSE(is_simple_polygon({{0, 0}, {1, 0}, {1, 0}, {0, 1}}));          // repeated vertex
  EXPECT_TRUE(is_simple_polygon({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {0, 1}}));   // collinear vertex
}

TEST(Sampling, UniformIsEquallySpaced) {
  const Sample s = sample_uniform(circle(2.0), 1000);
  const std::vector<double> len = edge_lengths(s);
  const auto [lo, hi] = std::minmax_element(len.begin(), len.end());
  EXPECT_LT(*hi / *lo, 1.0 + 1e-6);
  EXPECT_NEAR(*lo, 2 * 2.0 * std::sin(kPi / 1000), 1e-6);
  for (const Point& p : s.points) EXPECT_NEAR(std::hypot(p.x, p.y), 2.0, 1e-12);

  const Sample b = sample_uniform(blob(4), 2000);
  const std::vector<double> blen = edge_lengths(b);
  const auto [blo, bhi] = std::minmax_element(blen.begin(), blen.end());
  EXPECT_LT(*bhi / *blo, 1.01);
}

TEST(Sampling, PolygonUniformKeepsCornersAndCollinearSides) {
  const Shape rect = rectangle(3.0, 1.0);
  const Sample s = sample_uniform(rect, 80);
  ASSERT_EQ(s.points.size(), 80u);
  for (const Point& c : rect.corners()) {
    EXPECT_NE(std::find(s.points.begin(), s.points.end(), c), s.points.end());
  }
  std::size_t bottom = 0;
  for (const Point& p : s.points) bottom += p.y == 0.0;
  EXPECT_EQ(bottom, 31u);  // 30 spacings on the long side, both corners
  const std::vector<double> len = edge_lengths(s);
  const auto [lo, hi] = std::minmax_element(len.begin(), len.end());
  EXPECT_LT(*hi / *lo, 1.0 + 1e-9);
}

TEST(Sampling, NonUniformSpacingRatio) {
  for (double ratio : {2.0, 5.0}) {
    const Sample s = sample_nonuniform(circle(1.0), 4000, ratio);
    const std::vector<double> len = edge_lengths(s);
    const auto [lo, hi] = std::minmax_element(len.begin(), len.end());
    EXPECT_NEAR(*hi / *lo, ratio, 0.01 * ratio);
  }
}

TEST(Sampling, JitteredKeepsOrderAndVaries) {
  const Sample s = sample_jittered(circle(1.0), 1000, 0.8, 3);
  std::vector<double> angle;
  for (const Point& p : s.points) angle.push_back(std::atan2(p.y, p.x));
  std::size_t descents = 0;
  for (std::size_t i = 0; i + 1 < angle.size(); ++i) descents += angle[i + 1] < angle[i];
  EXPECT_LE(descents, 1u);  // only at the wrap from pi to -pi
  const std::vector<double> len = edge_lengths(s);
  const auto [lo, hi] = std::minmax_element(len.begin(), len.end());
  EXPECT_GT(*hi / *lo, 3.0);
}

TEST(Transforms, KeepGroundTruth) {
  const Sample s = shuffle(sample_uniform(blob(5), 300), 8);
  const std::vector<Edge> truth = ground_truth_edges(s);
  for (const Sample& t : {scale(s, 1e-3), scale(s, -7.0), translate(s, {1e6, -3e5}), rotate(s, 0.7)}) {
    EXPECT_EQ(ground_truth_edges(t), truth);
    const std::vector<Point> ring = ordered_points(t);
    EXPECT_TRUE(is_simple_polygon(ring));
    EXPECT_GT(signed_area(ring), 0);
  }
  const Sample r = rotate(Sample{{{1, 0}}, {0}}, kPi / 2);
  EXPECT_NEAR(r.points[0].x, 0.0, 1e-15);
  EXPECT_NEAR(r.points[0].y, 1.0, 1e-15);
  const Sample m = translate(scale(Sample{{{1, 2}}, {0}}, 2.0), {1, 1});
  EXPECT_EQ(m.points[0], (Point{3, 5}));
}

TEST(EdgeSets, CompareCountsMatchesAndExtras) {
  const std::vector<Edge> truth = cycle_edges({0, 1, 2, 3});
  EXPECT_TRUE(compare_edges(truth, cycle_edges({3, 2, 1, 0})).exact());
  const EdgeComparison c = compare_edges(truth, cycle_edges({0, 2, 1, 3}));
  EXPECT_EQ(c.truth, 4u);
  EXPECT_EQ(c.matched, 2u);
  EXPECT_EQ(c.extra, 2u);
  EXPECT_DOUBLE_EQ(c.recall(), 0.5);
  Result r;
  r.curves.push_back(Curve{{2, 1, 0, 3}, true});
  EXPECT_TRUE(compare_to_ground_truth(Sample{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {0, 1, 2, 3}}, r).exact());
}

TEST(Workloads, UniformRandomAndGrid) {
  const std::vector<Point> u = uniform_random(10000, 1);
  ASSERT_EQ(u.size(), 10000u);
  double mean_x = 0;
  for (const Point& p : u) {
    ASSERT_GE(p.x, 0.0);
    ASSERT_LT(p.x, 1.0);
    ASSERT_GE(p.y, 0.0);
    ASSERT_LT(p.y, 1.0);
    mean_x += p.x / 10000;
  }
  EXPECT_NEAR(mean_x, 0.5, 0.02);
  const std::vector<Point> g = grid(4, 3);
  ASSERT_EQ(g.size(), 12u);
  EXPECT_EQ(g[5], (Point{1, 1}));
  EXPECT_EQ(g.back(), (Point{3, 2}));
}

// On a circle the medial axis is the centre, so LFS = radius everywhere and both the sampler's
// claims can be checked against exact values.
TEST(EpsSampling, CircleMeetsClaimsAgainstExactLfs) {
  const double radius = 3.0;
  const Shape c = circle(radius);
  const std::vector<double> lfs = local_feature_size(sample_uniform(c, 20000).points);
  for (double v : lfs) ASSERT_NEAR(v, radius, 1e-6 * radius);

  const EpsSample e = eps_sample(c);
  EXPECT_LT(e.max_eps, 0.4);
  EXPECT_LT(e.max_u, 1.5);
  EXPECT_NEAR(e.min_lfs, radius, 1e-6 * radius);
  EXPECT_GE(e.sample.points.size(), 8u);  // a 0.4-sampled circle needs 2 pi / (2 * 2 asin(0.2)) > 7.8 gaps

  // Exact eps: the worst curve point is the arc midpoint of the longest gap.
  double exact_eps = 0;
  const std::size_t probes = 200000;
  for (std::size_t i = 0; i < probes; ++i) {
    const double a = 2 * kPi * static_cast<double>(i) / probes;
    const Point x{radius * std::cos(a), radius * std::sin(a)};
    double best = INFINITY;
    for (const Point& p : e.sample.points) best = std::min(best, std::hypot(p.x - x.x, p.y - x.y));
    exact_eps = std::max(exact_eps, best / radius);
  }
  EXPECT_NEAR(exact_eps, e.max_eps, 2e-3);
  EXPECT_LT(exact_eps, 0.5);
  const std::vector<double> len = edge_lengths(e.sample);
  double u = 1;
  for (std::size_t i = 0; i < len.size(); ++i) {
    const double a = len[i];
    const double b = len[(i + 1) % len.size()];
    u = std::max(u, std::max(a, b) / std::min(a, b));
  }
  EXPECT_NEAR(u, e.max_u, 1e-9);
  EXPECT_LT(u, 1.609);
}

// An ellipse's smallest LFS is the radius of curvature at the ends of the major axis, b^2 / a.
TEST(EpsSampling, EllipseLfsAndClaims) {
  // The estimate takes circumcentres of a dense sample; subdiv2d's float grid does not resolve its
  // flattest triangles, whose circumcentres then land near the curve.
  if (!engine_available(DelaunayEngine::cgal)) GTEST_SKIP() << "needs the CGAL engine for exact dense triangles";
  const double a = 2.0;
  const double b = 0.5;
  const EpsSample e = eps_sample(ellipse(a, b));
  EXPECT_NEAR(e.min_lfs, b * b / a, 0.01 * b * b / a);
  EXPECT_LT(e.max_eps, 0.4);
  EXPECT_LT(e.max_u, 1.5);
  EXPECT_TRUE(is_simple_polygon(ordered_points(e.sample)));
}

TEST(EpsSampling, BlobsAndSuperellipse) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const EpsSample e = eps_sample(blob(seed, 6, 0.5));
    EXPECT_LT(e.max_eps, 0.4) << seed;
    EXPECT_LT(e.max_u, 1.5) << seed;
    EXPECT_GT(e.min_lfs, 0.0) << seed;
    EXPECT_TRUE(is_simple_polygon(ordered_points(e.sample))) << seed;
  }
  const EpsSample s = eps_sample(superellipse(1.0, 0.6, 4.0), {0.3, 1.4, 32768, 200});
  EXPECT_LT(s.max_eps, 0.3);
  EXPECT_LT(s.max_u, 1.4);
  EXPECT_GE(s.sample.points.size(), 200u);
  EXPECT_THROW(eps_sample(rectangle(1, 1)), std::invalid_argument);
}

TEST(EpsSampling, Deterministic) {
  const EpsSample a = eps_sample(blob(9));
  const EpsSample b = eps_sample(blob(9));
  EXPECT_TRUE(same_points(a.sample.points, b.sample.points));
  EXPECT_EQ(a.max_eps, b.max_eps);
}

}  // namespace
}  // namespace connect2d::testing
