// Stray points (Options::noise): found, listed in Result::outliers and left off the curves; every
// point kept with noise handling off, in Mode::curves, and within four noise scales of a curve.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "connect2d/delaunay.hpp"
#include "connect2d/invariants.hpp"
#include "connect2d/outliers.hpp"
#include "connect2d/reconstruct.hpp"

namespace connect2d {
namespace {

// n points evenly around a circle, then the stray points.
std::vector<Point> circle_with(std::size_t n, double radius, Point centre, const std::vector<Point>& strays) {
  std::vector<Point> points;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2 * M_PI * static_cast<double>(i) / static_cast<double>(n);
    points.push_back({centre.x + radius * std::cos(a), centre.y + radius * std::sin(a)});
  }
  points.insert(points.end(), strays.begin(), strays.end());
  return points;
}

// Inside and outside a circle of radius 100 about the origin, 36 to 112 from it.
const std::vector<Point> kStrays = {{0, 0}, {30, -20}, {-50, 40}, {180, 0}, {0, -190}, {150, 150}};

std::vector<Index> range(Index from, Index to) {
  std::vector<Index> out;
  for (Index i = from; i < to; ++i) out.push_back(i);
  return out;
}

TEST(Outliers, StrayPointsAreListedAndTheCurveIsTheOneWithoutThem) {
  const std::vector<Point> points = circle_with(400, 100, {0, 0}, kStrays);
  const Result r = reconstruct(points);
  EXPECT_TRUE(check_invariants(points, r).ok()) << check_invariants(points, r).summary();
  EXPECT_EQ(r.outliers, range(400, 406));
  EXPECT_EQ(r.stats.outliers, 6u);
  EXPECT_EQ(r.stats.points, 406u);
  EXPECT_EQ(r.stats.distinct_points, 406u);
  const Result clean = reconstruct(circle_with(400, 100, {0, 0}, {}));
  ASSERT_EQ(r.curves.size(), 1u);
  EXPECT_EQ(r.curves[0].indices, clean.curves[0].indices);
  EXPECT_DOUBLE_EQ(r.stats.boundary_length, clean.stats.boundary_length);
  EXPECT_TRUE(r.uncovered.empty());
}

// With noise handling off, and in Mode::curves, every point stays on a curve.
TEST(Outliers, OffAndCurvesModeKeepEveryPointOnACurve) {
  const std::vector<Point> points = circle_with(400, 100, {0, 0}, kStrays);
  Options off;
  off.noise = NoiseHandling::off;
  Options curves;
  curves.mode = Mode::curves;
  for (const Options& o : {off, curves}) {
    const Result r = reconstruct(points, o);
    EXPECT_TRUE(r.outliers.empty());
    EXPECT_EQ(r.stats.outliers, 0u);
    EXPECT_TRUE(check_invariants(points, r).ok());
    std::size_t on_curves = 0;
    for (const Curve& c : r.curves) on_curves += c.indices.size();
    EXPECT_EQ(on_curves + r.uncovered.size(), 406u);
  }
  EXPECT_EQ(reconstruct(points, off).curves.size(), 1u);
}

// With a noise scale, no point within four times it of a curve is an outlier: at 30, the strays
// 36 to 112 from the circle are within 120 and all kept, exactly as with noise handling off; at
// 22 (88), the three farther than that go.
TEST(Outliers, ANoiseScaleKeepsThePointsWithinFourTimesItOfTheCurve) {
  const std::vector<Point> points = circle_with(400, 100, {0, 0}, kStrays);
  Options off;
  off.noise = NoiseHandling::off;
  Options scaled;
  scaled.noise_scale = 30;
  const Result kept = reconstruct(points, scaled);
  EXPECT_TRUE(kept.outliers.empty());
  EXPECT_EQ(kept.curves[0].indices, reconstruct(points, off).curves[0].indices);
  scaled.noise_scale = 22;
  EXPECT_EQ(reconstruct(points, scaled).outliers, (std::vector<Index>{400, 404, 405}));
}

// Two circles, one of them around the other, strays between and around them: the outer
// boundary and the hole, and the strays listed.
TEST(Outliers, ComponentsModeGivesEveryCurveWithoutTheStrays) {
  std::vector<Point> points = circle_with(600, 100, {0, 0}, {});
  const std::vector<Point> inner = circle_with(300, 50, {0, 0}, {});
  points.insert(points.end(), inner.begin(), inner.end());
  const std::vector<Point> strays = {{0, 0}, {75, 3}, {-3, -75}, {190, 20}, {-160, -140}};
  points.insert(points.end(), strays.begin(), strays.end());
  Options o;
  o.mode = Mode::components;
  const Result r = reconstruct(points, o);
  EXPECT_TRUE(check_invariants(points, r).ok()) << check_invariants(points, r).summary();
  EXPECT_EQ(r.outliers, range(900, 905));
  ASSERT_EQ(r.curves.size(), 2u);
  std::vector<std::size_t> sizes = {r.curves[0].indices.size(), r.curves[1].indices.size()};
  std::sort(sizes.begin(), sizes.end());
  EXPECT_EQ(sizes, (std::vector<std::size_t>{300, 600}));
}

// Duplicates and stage edges of a reconstruction without its outliers are in the input's indices.
TEST(Outliers, DuplicatesAndStagesKeepTheInputIndices) {
  std::vector<Point> points = circle_with(400, 100, {0, 0}, kStrays);
  points.push_back(points[7]);  // 406 repeats 7
  Options o;
  o.stages = true;
  const Result r = reconstruct(points, o);
  EXPECT_TRUE(check_invariants(points, r).ok()) << check_invariants(points, r).summary();
  EXPECT_EQ(r.outliers, range(400, 406));
  ASSERT_EQ(r.duplicates.size(), 1u);
  EXPECT_EQ(r.duplicates[0], (std::pair<Index, Index>{406, 7}));
  ASSERT_TRUE(r.stages.has_value());
  for (const std::vector<Edge>* edges :
       {&r.stages->boundary_complex, &r.stages->enclosing_boundary, &r.stages->inflated_boundary,
        &r.stages->sculptured_boundary}) {
    ASSERT_FALSE(edges->empty());
    for (const Edge& e : *edges) {
      EXPECT_LT(e.a, 400u);
      EXPECT_LT(e.b, 400u);
    }
  }
}

// Coordinates far from 1 are rescaled before the pipeline; the noise scale must follow them.
TEST(Outliers, TheNoiseScaleIsInInputUnitsAtAnyMagnitude) {
  for (const double unit : {1e-200, 1e-3, 1e6, 1e250}) {
    std::vector<Point> points = circle_with(400, 100, {0, 0}, kStrays);
    for (Point& p : points) p = {p.x * unit, p.y * unit};
    Options o;
    o.noise_scale = 22 * unit;
    EXPECT_EQ(reconstruct(points, o).outliers, (std::vector<Index>{400, 404, 405})) << unit;
  }
}

// The cheap gate before test 3: a stray point far from the circle may be far; random points
// scattered over a square have suspects (chance clusters) that stand out of the tour through them,
// yet none is far from the others, and the answer is the tour through every point.
TEST(Outliers, OnlyAStrayPointFarFromEveryOtherMayBeFar) {
  const std::vector<Point> circle = circle_with(400, 100, {0, 0}, kStrays);
  Options off;
  off.noise = NoiseHandling::off;
  const DelaunayResult dg = delaunay(circle);
  std::vector<double> scratch;
  const std::vector<Index> circle_suspects = suspects(dg.triangulation, circle, {}, scratch);
  ASSERT_FALSE(circle_suspects.empty());
  const Result through_all = reconstruct(circle, off);
  EXPECT_TRUE(may_be_far(dg.triangulation, circle, through_all.curves, circle_suspects));
  // The same circle without the strays, any of its points taken for suspects: none is far.
  const std::vector<Point> clean = circle_with(400, 100, {0, 0}, {});
  EXPECT_FALSE(may_be_far(delaunay(clean).triangulation, clean, reconstruct(clean, off).curves, {0, 100, 200, 300}));

  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<Point> scattered(20000);
  for (Point& p : scattered) p = {unit(rng), unit(rng)};
  const DelaunayResult sdg = delaunay(scattered);
  const std::vector<Index> chance = suspects(sdg.triangulation, scattered, {}, scratch);
  ASSERT_FALSE(chance.empty());
  const Result tour = reconstruct(scattered, off);
  EXPECT_FALSE(may_be_far(sdg.triangulation, scattered, tour.curves, chance));
  const Result automatic = reconstruct(scattered);
  EXPECT_TRUE(automatic.outliers.empty());
  EXPECT_EQ(automatic.curves.size(), 1u);
  EXPECT_EQ(automatic.curves[0].indices, tour.curves[0].indices);
}

}  // namespace
}  // namespace connect2d
