// The repair of the sculptured boundary (refine.hpp) and the closing of BC0 at its bridges, and
// the canonical Delaunay triangulation that makes the engines agree.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <set>
#include <string>

#include "connect2d/delaunay.hpp"
#include "connect2d/invariants.hpp"
#include "connect2d/predicates.hpp"
#include "connect2d/reconstruct.hpp"
#include "connect2d/refine.hpp"
#include "connect2d/testing/quality.hpp"
#include "connect2d/testing/shapes.hpp"

using namespace connect2d;
namespace t = connect2d::testing;

namespace {

// The flower r = 200 + 40 sin 5t at n independent random positions, written with 3 decimals.
t::Sample rounded_flower(std::uint64_t seed, std::size_t n = 1000) {
  t::Sample s = t::scale(t::sample_random(t::flower(5, 0.2), n, seed), 200);
  t::round_to_grid(s.points, 1e-3);
  return t::shuffle(std::move(s), seed);
}

std::set<std::array<Index, 3>> triangle_set(const Triangulation& tri) {
  std::set<std::array<Index, 3>> out;
  for (auto t3 : tri.triangles) {
    std::rotate(t3.begin(), std::min_element(t3.begin(), t3.end()), t3.end());
    out.insert(t3);
  }
  return out;
}

}  // namespace

// Random positions along the curve, rounded: the greedy stages alone often return a valid polygon
// with slits or chords; with the repair every one follows the curve.
TEST(Repair, RoundedRandomFlowersFollowTheCurve) {
  std::size_t wrong_without = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const t::Sample s = rounded_flower(seed);
    const Result r = reconstruct(s.points);
    ASSERT_TRUE(check_invariants(s.points, r).ok()) << "seed " << seed;
    EXPECT_TRUE(r.uncovered.empty()) << "seed " << seed;
    EXPECT_GE(t::area_iou(s, r), 0.99) << "seed " << seed;
    EXPECT_LE(t::length_ratio(s, r), 1.02) << "seed " << seed;
    Options plain;
    plain.repair = false;
    const Result p = reconstruct(s.points, plain);
    ASSERT_TRUE(check_invariants(s.points, p).ok()) << "seed " << seed << ": " << check_invariants(s.points, p).summary();
    wrong_without += t::length_ratio(s, p) > 1.02 || !p.uncovered.empty();
    EXPECT_LE(r.stats.boundary_length, p.stats.boundary_length * (1 + 1e-12)) << "seed " << seed;
  }
  // The cases are hard ones: without the repair a good part of them goes wrong.
  std::printf("without the repair %zu of 30 flowers come back wrong (longer than 1.02 x the curve, or points left)\n",
              wrong_without);
  EXPECT_GE(wrong_without, 5u);
}

// Uniform random points: no point is left off the curve.
TEST(Repair, UniformRandomPointsAreAllCovered) {
  for (std::size_t n : {1000u, 20000u}) {
    const std::vector<Point> pts = t::uniform_random(n, n + 3);
    const Result r = reconstruct(pts);
    ASSERT_TRUE(check_invariants(pts, r).ok()) << n;
    ASSERT_EQ(r.curves.size(), 1u);
    EXPECT_EQ(r.curves[0].indices.size(), n);
    EXPECT_TRUE(r.uncovered.empty()) << n << ": " << r.uncovered.size() << " uncovered";
    EXPECT_GT(r.stats.inserted, 0u) << "sculpturing leaves points interior here; the repair puts them on";
    Options plain;
    plain.repair = false;
    EXPECT_FALSE(reconstruct(pts, plain).uncovered.empty()) << n;
  }
}

// The repair never lengthens the boundary and leaves exact reconstructions alone.
TEST(Repair, EvenSamplesComeBackUnchanged) {
  for (std::size_t n : {50u, 400u, 3000u}) {
    const t::Sample s = t::shuffle(t::sample_uniform(t::flower(5, 0.2), n), n);
    const Result r = reconstruct(s.points);
    EXPECT_TRUE(t::compare_to_ground_truth(s, r).exact()) << n;
    EXPECT_EQ(r.stats.repairs, 0u) << n;
    EXPECT_EQ(r.stats.closing_edges, 0u) << n;
    EXPECT_EQ(r.stats.inserted, 0u) << n;
    EXPECT_EQ(r.stats.joined_holes, 0u) << n;
  }
}

// A chain of beads open at a wide gap (close triples along a circle): BC0 gives the points at the
// gap two edges each before the gap's own edge, and is closed at its bridges.
TEST(Repair, ChainOpenAtAGapIsClosed) {
  std::vector<Point> pts;
  const double pi = 3.14159265358979323846;
  for (int k = 0; k < 40; ++k) {
    const double t0 = 2 * pi * k / 41.5;  // the last gap is wider than the others
    for (double d : {0.0, 0.004, 0.009}) pts.push_back({100 * std::cos(t0 + d), 100 * std::sin(t0 + d)});
  }
  const Result r = reconstruct(pts);
  ASSERT_TRUE(check_invariants(pts, r).ok());
  EXPECT_GT(r.stats.closing_edges, 0u);
  // One loop around the circle: about its circumference, not a ribbon out and back.
  EXPECT_LT(r.stats.boundary_length, 2 * pi * 100 * 1.01);
  EXPECT_GT(r.stats.boundary_length, 2 * pi * 100 * 0.95);
}

// A band bent into a C (outer radius 2, inner 1) whose opening, where the curve comes back to
// itself, is narrower than the spacing: the samples of the two caps meet, BC0 joins the outer
// and inner arcs there, and Algorithm 2 then encloses the whole disc. Sculpturing alone can only
// reach the inner arc by slits across the band (a ladder about 2.7 times the curve's length);
// read with the inner region as a hole and one channel, the result is the C. Samples at
// `spacing` in the true order, each moved by Gaussian noise of `noise` (seeded).
t::Sample c_band(double spacing, double opening, double noise, std::uint64_t seed) {
  const double pi = 3.14159265358979323846;
  const double a0 = opening / 2 / 1.5;
  t::Sample s;
  auto arc = [&](double r, double from, double to) {
    const auto n = static_cast<int>(std::abs(to - from) * r / spacing);
    for (int k = 0; k < n; ++k) {
      const double a = from + (to - from) * k / n;
      s.points.push_back({r * std::cos(a), r * std::sin(a)});
    }
  };
  auto cap = [&](double a, double r0, double r1) {
    const auto n = static_cast<int>(std::abs(r1 - r0) / spacing);
    for (int k = 0; k < n; ++k) {
      const double r = r0 + (r1 - r0) * k / n;
      s.points.push_back({r * std::cos(a), r * std::sin(a)});
    }
  };
  arc(2, a0, 2 * pi - a0);
  cap(-a0, 2, 1);
  arc(1, 2 * pi - a0, a0);
  cap(a0, 1, 2);
  t::Rng rng(seed);
  for (Point& p : s.points) {
    const double u = 1.0 - rng.uniform(), v = rng.uniform();
    const double r = noise * std::sqrt(-2.0 * std::log(u));
    p = {p.x + r * std::cos(2 * pi * v), p.y + r * std::sin(2 * pi * v)};
  }
  for (std::size_t i = 0; i < s.points.size(); ++i) s.order.push_back(static_cast<Index>(i));
  return t::shuffle(std::move(s), seed + 1);
}

TEST(Repair, ACurveThatComesBackToItselfIsNotCutIntoALadder) {
  struct Case {
    double spacing, opening, noise;
  };
  for (const Case& c : {Case{0.1, 0.02, 0}, Case{0.1, 0.05, 0}, Case{0.1, 0.02, 0.02}, Case{0.05, 0.01, 0.01}}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const t::Sample s = c_band(c.spacing, c.opening, c.noise, seed);
      const Result r = reconstruct(s.points);
      const auto report = check_invariants(s.points, r);
      ASSERT_TRUE(report.ok()) << report.summary();
      ASSERT_EQ(r.curves.size(), 1u);
      EXPECT_TRUE(r.uncovered.empty());
      const std::string where = "spacing " + std::to_string(c.spacing) + ", opening " + std::to_string(c.opening) +
                                ", noise " + std::to_string(c.noise) + ", seed " + std::to_string(seed);
      // A ladder scores about 0.5 and 2 to 2.7; what is left is the sub-spacing tangle at the opening.
      EXPECT_GE(t::area_iou(s, r), 0.97) << where;
      EXPECT_LE(t::length_ratio(s, r), 1.1) << where;
    }
  }
}

// Two loops of a triangulation that share no point, the outer ring counter-clockwise and the inner
// one clockwise (the boundary of an annulus): one cycle through all points, by one channel.
TEST(JoinLoops, AnAnnulusBecomesOneLoopThroughOneChannel) {
  std::vector<Point> pts;
  const double pi = 3.14159265358979323846;
  for (int k = 0; k < 40; ++k) pts.push_back({2 * std::cos(2 * pi * k / 40), 2 * std::sin(2 * pi * k / 40)});
  for (int k = 0; k < 20; ++k) pts.push_back({std::cos(2 * pi * k / 20 + 0.05), std::sin(2 * pi * k / 20 + 0.05)});
  const auto dg = delaunay(pts);
  Curve outer, inner;
  for (Index k = 0; k < 40; ++k) outer.indices.push_back(k);
  for (Index k = 0; k < 20; ++k) inner.indices.push_back(59 - k);
  const std::optional<Curve> joined = join_loops(dg.triangulation, pts, {outer, inner});
  ASSERT_TRUE(joined.has_value());
  Result r;
  r.curves = {*joined};
  const auto report = check_invariants(pts, r);
  ASSERT_TRUE(report.ok()) << report.summary();
  // All ring edges but one of each, and two edges across the band.
  std::set<std::pair<Index, Index>> rings;
  for (Index k = 0; k < 40; ++k) rings.insert(std::minmax<Index>(k, (k + 1) % 40));
  for (Index k = 0; k < 20; ++k) rings.insert(std::minmax<Index>(40 + k, 40 + (k + 1) % 20));
  std::size_t kept = 0;
  const auto& ix = joined->indices;
  for (std::size_t i = 0; i < ix.size(); ++i) kept += rings.count(std::minmax(ix[i], ix[(i + 1) % ix.size()]));
  EXPECT_EQ(ix.size(), 60u);
  EXPECT_EQ(kept, 58u);
  // The channel is the cheapest: about one band width (1) each way.
  double length = 0;
  for (std::size_t i = 0; i < ix.size(); ++i) length += distance(pts[ix[i]], pts[ix[(i + 1) % ix.size()]]);
  const double rings_length = 40 * 2 * 2 * std::sin(pi / 40) + 20 * 2 * std::sin(pi / 20);
  EXPECT_LT(length - rings_length, 2 * 1.02);
  // Loops that no pair of Delaunay edges can join (here: a loop alone) come back as they are.
  EXPECT_EQ(join_loops(dg.triangulation, pts, {outer})->indices, outer.indices);
  EXPECT_FALSE(join_loops(dg.triangulation, pts, {}).has_value());
}

// Cocircular points (a grid) and rounded coordinates: both engines give the same triangulation,
// and so the same curve.
TEST(CanonicalDelaunay, EnginesAgreeOnTiesAndRoundedInput) {
  if (!engine_available(DelaunayEngine::cgal)) GTEST_SKIP() << "built without CGAL";
  std::vector<std::vector<Point>> inputs;
  inputs.push_back(t::grid(12, 9));
  for (std::uint64_t seed : {3u, 8u, 21u}) inputs.push_back(rounded_flower(seed, 2000).points);
  std::vector<Point> pixels = t::scale(t::sample_random(t::blob(4), 3000, 4), 300).points;
  t::round_to_grid(pixels, 1);
  inputs.push_back(pixels);
  std::size_t compared = 0;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    DelaunayOptions a, b;
    a.engine = DelaunayEngine::subdiv2d;
    b.engine = DelaunayEngine::cgal;
    const DelaunayResult da = delaunay(inputs[i], a);
    const DelaunayResult db = delaunay(inputs[i], b);
    Options oa, ob;
    oa.delaunay = DelaunayEngine::subdiv2d;
    ob.delaunay = DelaunayEngine::cgal;
    const Result ra = reconstruct(inputs[i], oa);
    if (!da.exact_geometry) {
      // Subdiv2D's float grid turned a triangle over: its result holds only on the grid, and says so.
      EXPECT_FALSE(ra.stats.fallback_reason.empty()) << i;
      continue;
    }
    ++compared;
    EXPECT_EQ(triangle_set(da.triangulation), triangle_set(db.triangulation)) << "input " << i;
    EXPECT_EQ(ra.curves[0].indices, reconstruct(inputs[i], ob).curves[0].indices) << i;
    Options automatic;
    EXPECT_EQ(ra.curves[0].indices, reconstruct(inputs[i], automatic).curves[0].indices) << i;
  }
  EXPECT_GE(compared, 3u);
  // The grid has cocircular quadruples everywhere: the tie rule is what decides them.
  EXPECT_GT(delaunay(inputs[0]).flips + delaunay(inputs[0], [] {
              DelaunayOptions o;
              o.engine = DelaunayEngine::cgal;
              return o;
            }()).flips,
            0u);
}
