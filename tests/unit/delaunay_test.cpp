#include "connect2d/delaunay.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "test_util.hpp"

using namespace connect2d;

namespace {

std::vector<DelaunayEngine> engines() {
  std::vector<DelaunayEngine> e{DelaunayEngine::subdiv2d};
  if (engine_available(DelaunayEngine::cgal)) e.push_back(DelaunayEngine::cgal);
  return e;
}

std::vector<Point> grid(int w, int h, double scale = 1.0, Point offset = {0, 0}) {
  std::vector<Point> pts;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) pts.push_back({offset.x + x * scale, offset.y + y * scale});
  }
  return pts;
}

// splitmix64-based uniform points, identical on every platform.
std::vector<Point> random_points(std::size_t n, std::uint64_t seed) {
  std::vector<Point> pts;
  auto next = [&]() {
    std::uint64_t z = (seed += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  };
  for (std::size_t i = 0; i < n; ++i) pts.push_back({next(), next()});
  return pts;
}

// Every edge of the triangulation, as a set.
test::EdgeSet edges_of(const DelaunayResult& d) {
  test::EdgeSet e;
  for (std::size_t h = 0; h < d.triangulation.twin.size(); ++h) {
    const auto he = static_cast<Triangulation::HalfEdge>(h);
    e.insert(test::key(d.triangulation.origin(he), d.triangulation.target(he)));
  }
  return e;
}

class EngineTest : public ::testing::TestWithParam<DelaunayEngine> {
 protected:
  DelaunayResult run(const std::vector<Point>& pts) { return delaunay(pts, {GetParam()}); }
};

}  // namespace

TEST_P(EngineTest, RandomPointsGiveCompleteTriangulation) {
  const auto pts = random_points(2000, 7);
  const DelaunayResult r = run(pts);
  EXPECT_EQ(r.engine, GetParam());
  EXPECT_EQ(check_triangulation(r.triangulation, pts, pts.size()), "");
  EXPECT_EQ(r.triangulation.triangle_count(), 2 * pts.size() - 2 - r.hull_vertices);
  EXPECT_TRUE(r.duplicates.empty());
}

// Pixel coordinates: every unit square is co-circular and the hull has collinear runs.
TEST_P(EngineTest, IntegerGridKeepsEveryHullPoint) {
  const auto pts = grid(40, 30);
  const DelaunayResult r = run(pts);
  EXPECT_EQ(r.hull_vertices, 2u * (40 + 30) - 4);
  EXPECT_EQ(r.triangulation.triangle_count(), 2u * 39 * 29);
  EXPECT_EQ(check_triangulation(r.triangulation, pts, pts.size()), "");
}

TEST_P(EngineTest, ScalesAndOffsetsDoNotMatter) {
  const auto base = random_points(500, 11);
  for (const auto& [scale, offset] : std::vector<std::pair<double, double>>{{1e-9, 0}, {1e9, 0}, {1.0, 1e6}, {1e-3, 1e6}}) {
    std::vector<Point> pts;
    for (const Point& p : base) pts.push_back({offset + p.x * scale, offset + p.y * scale});
    const DelaunayResult r = run(pts);
    EXPECT_EQ(check_triangulation(r.triangulation, pts, pts.size() - r.duplicates.size()), "")
        << "scale " << scale << " offset " << offset;
    EXPECT_TRUE(r.duplicates.empty()) << "scale " << scale << " offset " << offset;
  }
}

TEST_P(EngineTest, ExactDuplicatesAreMergedIntoTheLowestIndex) {
  std::vector<Point> pts{{0, 0}, {1, 0}, {0, 1}, {1, 0}, {1, 1}, {0, 0}, {1, 0}};
  const DelaunayResult r = run(pts);
  using P = std::pair<Index, Index>;
  EXPECT_EQ(r.duplicates, (std::vector<P>{{3, 1}, {5, 0}, {6, 1}}));
  EXPECT_EQ(r.triangulation.triangle_count(), 2u);
  EXPECT_EQ(r.triangulation.vertex_edge[3], Triangulation::none);
}

INSTANTIATE_TEST_SUITE_P(Engines, EngineTest, ::testing::ValuesIn(engines()),
                         [](const auto& param_info) { return std::string(to_string(param_info.param)); });

TEST(Delaunay, Subdiv2dMergesPointsCloserThanItsGrid) {
  // 1e-12 apart on a unit-sized set: below the 2^-24 grid of the float engine.
  std::vector<Point> pts{{0, 0}, {1, 0}, {0, 1}, {1, 1}, {0.5, 0.5}, {0.5 + 1e-12, 0.5}};
  const DelaunayResult r = delaunay(pts, {DelaunayEngine::subdiv2d});
  ASSERT_EQ(r.duplicates.size(), 1u);
  EXPECT_EQ(r.duplicates[0], (std::pair<Index, Index>{5, 4}));
}

TEST(Delaunay, AutoReportsTheEngineItUsed) {
  const auto pts = random_points(1000, 3);
  DelaunayOptions o;
  o.engine = DelaunayEngine::automatic;
  EXPECT_EQ(delaunay(pts, o).engine, DelaunayEngine::subdiv2d);
  if (engine_available(DelaunayEngine::cgal)) {
    o.cgal_above = 100;
    const DelaunayResult r = delaunay(pts, o);
    EXPECT_EQ(r.engine, DelaunayEngine::cgal);
    EXPECT_NE(r.fallback_reason.find("more than 100 points"), std::string::npos);
  }
}

TEST(Delaunay, EnginesAgreeOnPointsInGeneralPosition) {
  if (!engine_available(DelaunayEngine::cgal)) GTEST_SKIP() << "built without CGAL";
  // Uniform random points have no co-circular quadruples, so the Delaunay triangulation is unique.
  const auto pts = random_points(3000, 5);
  EXPECT_EQ(edges_of(delaunay(pts, {DelaunayEngine::subdiv2d})), edges_of(delaunay(pts, {DelaunayEngine::cgal})));
}

TEST(CheckTriangulation, DetectsAMissingHullTriangle) {
  const auto pts = random_points(200, 9);
  DelaunayResult r = delaunay(pts, {DelaunayEngine::subdiv2d});
  // Drop a triangle that has a hull edge: the boundary is no longer convex, or the count is off.
  Triangulation& t = r.triangulation;
  std::size_t victim = 0;
  for (std::size_t h = 0; h < t.twin.size(); ++h) {
    if (t.twin[h] == Triangulation::none) {
      victim = h / 3;
      break;
    }
  }
  const std::size_t last = t.triangle_count() - 1;
  // Move the last triangle into the victim's slot and fix up the twins pointing at it.
  for (std::size_t k = 0; k < 3; ++k) {
    const auto o = t.twin[3 * victim + k];
    if (o != Triangulation::none) t.twin[static_cast<std::size_t>(o)] = Triangulation::none;
  }
  if (victim != last) {
    t.triangles[victim] = t.triangles[last];
    for (std::size_t k = 0; k < 3; ++k) {
      const auto o = t.twin[3 * last + k];
      t.twin[3 * victim + k] = o;
      if (o != Triangulation::none) t.twin[static_cast<std::size_t>(o)] = static_cast<Triangulation::HalfEdge>(3 * victim + k);
    }
  }
  t.triangles.pop_back();
  t.twin.resize(3 * t.triangles.size());
  t.index_vertices(pts.size());
  EXPECT_NE(check_triangulation(t, pts, pts.size()), "");
}

TEST(Delaunay, AutoKeepsPointsSubdiv2dWouldMerge) {
  if (!engine_available(DelaunayEngine::cgal)) GTEST_SKIP() << "built without CGAL";
  std::vector<Point> pts{{0, 0}, {1, 0}, {0, 1}, {1, 1}, {0.5, 0.5}, {0.5 + 1e-12, 0.5}};
  const DelaunayResult r = delaunay(pts, {DelaunayEngine::automatic});
  EXPECT_EQ(r.engine, DelaunayEngine::cgal);
  EXPECT_TRUE(r.duplicates.empty());
  EXPECT_NE(r.fallback_reason.find("grid precision"), std::string::npos);
}

// A tiny set centred just below zero: the grid must still be sized to the set, not to the unit.
TEST(Delaunay, Subdiv2dGridFollowsTinySetsAnywhere) {
  for (double centre : {-3e-7, 0.0, 2.5e-7, -1.0 + 1e-7}) {
    std::vector<Point> pts;
    for (const Point& p : test::circle(40, 1e-6, 0.1, {centre, centre})) pts.push_back(p);
    const DelaunayResult r = delaunay(pts, {DelaunayEngine::subdiv2d});
    EXPECT_TRUE(r.duplicates.empty()) << centre;
    EXPECT_EQ(check_triangulation(r.triangulation, pts, pts.size()), "") << centre;
  }
}

// Large inputs take the paths that split work over the cores (the duplicate search's sort, the
// first pass of the canonical flips); their answers are those of the definitions: every
// duplicate names the lowest index at its position, and the triangulation of cocircular points
// (a grid) is the one canonical triangulation whatever engine made it.
TEST(Delaunay, LargeInputsFindEveryDuplicateAndTheCanonicalTriangulation) {
  std::vector<Point> pts = random_points(150000, 5);
  // Every 7th point again, some of them twice, shuffled in among the others.
  const std::size_t distinct = pts.size();
  for (std::size_t i = 0; i < distinct; i += 7) {
    pts.push_back(pts[i]);
    if (i % 21 == 0) pts.push_back(pts[i]);
  }
  std::uint64_t state = 9;
  for (std::size_t i = pts.size() - 1; i > 0; --i) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    std::swap(pts[i], pts[static_cast<std::size_t>(state >> 33) % (i + 1)]);
  }
  std::map<std::pair<double, double>, Index> first;
  std::vector<std::pair<Index, Index>> expected;
  for (Index i = 0; i < pts.size(); ++i) {
    const auto [it, fresh] = first.emplace(std::make_pair(pts[i].x, pts[i].y), i);
    if (!fresh) expected.emplace_back(i, it->second);
  }
  std::sort(expected.begin(), expected.end());
  DelaunayOptions opt;
  opt.engine = engine_available(DelaunayEngine::cgal) ? DelaunayEngine::cgal : DelaunayEngine::subdiv2d;
  const DelaunayResult r = delaunay(pts, opt);
  EXPECT_EQ(r.duplicates, expected);
  EXPECT_EQ(check_triangulation(r.triangulation, pts, distinct), "");

  if (!engine_available(DelaunayEngine::cgal)) return;
  const std::vector<Point> g = grid(300, 300);
  DelaunayOptions cgal;
  cgal.engine = DelaunayEngine::cgal;
  DelaunayOptions subdiv2d;
  subdiv2d.engine = DelaunayEngine::subdiv2d;
  const DelaunayResult a = delaunay(g, cgal);
  const DelaunayResult b = delaunay(g, subdiv2d);
  EXPECT_GT(b.flips, 0u);  // Subdiv2D breaks the ties differently
  EXPECT_EQ(edges_of(a), edges_of(b));
}

// `auto` chooses by the number of distinct points: CGAL takes every point as distinct and finds
// the duplicates as it inserts, and the points go to Subdiv2D when few enough of them are distinct.
TEST(Delaunay, AutoChoosesTheEngineByTheDistinctPoints) {
  if (!engine_available(DelaunayEngine::cgal)) GTEST_SKIP() << "no CGAL in this build";
  const std::vector<Point> once = random_points(3000, 11);
  std::vector<Point> twice = once;
  twice.insert(twice.end(), once.rbegin(), once.rend());  // 6,000 points, 3,000 positions
  std::vector<std::pair<Index, Index>> expected;
  for (Index i = 0; i < once.size(); ++i) expected.emplace_back(static_cast<Index>(twice.size() - 1 - i), i);
  std::sort(expected.begin(), expected.end());
  DelaunayOptions o;
  o.engine = DelaunayEngine::automatic;
  o.cgal_above = 4000;
  const DelaunayResult few = delaunay(twice, o);
  EXPECT_EQ(few.engine, DelaunayEngine::subdiv2d);
  EXPECT_EQ(few.duplicates, expected);
  o.cgal_above = 2000;
  const DelaunayResult many = delaunay(twice, o);
  EXPECT_EQ(many.engine, DelaunayEngine::cgal);
  EXPECT_EQ(many.duplicates, expected);
  EXPECT_EQ(check_triangulation(many.triangulation, twice, once.size()), "");
  // The vertices are the first point of each position, as in the triangulation of the points once.
  const test::EdgeSet expected_edges = edges_of(delaunay(once, {DelaunayEngine::cgal}));
  EXPECT_EQ(edges_of(many), expected_edges);
  EXPECT_EQ(edges_of(few), expected_edges);
}

// CGAL breaks cocircular ties as the canonical triangulation does, so its triangulation needs no
// flips (which `verify` checks by running them); Subdiv2D's is flipped to the same one.
TEST(Delaunay, CgalsTiesAreTheCanonicalOnes) {
  if (!engine_available(DelaunayEngine::cgal)) GTEST_SKIP() << "no CGAL in this build";
  std::vector<std::vector<Point>> inputs{grid(40, 30), grid(25, 25, 0.5, {3, -7})};
  // The 36 integer points on the circle of radius 65, and its centre.
  std::vector<Point> circle{{0, 0}};
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{
           {65, 0}, {63, 16}, {60, 25}, {56, 33}, {52, 39}, {39, 52}, {33, 56}, {25, 60}, {16, 63}}) {
    circle.insert(circle.end(), {{x, y}, {-y, x}, {-x, -y}, {y, -x}});
  }
  inputs.push_back(circle);
  std::vector<Point> sparse_grid;  // a grid with points missing: ties of every shape
  for (const Point& p : grid(30, 30)) {
    if ((static_cast<int>(p.x) * 7 + static_cast<int>(p.y) * 13) % 5 != 0) sparse_grid.push_back(p);
  }
  inputs.push_back(sparse_grid);
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    DelaunayOptions checked;
    checked.engine = DelaunayEngine::cgal;
    checked.verify = true;
    const DelaunayResult c = delaunay(inputs[i], checked);
    EXPECT_EQ(c.flips, 0u) << "input " << i;
    const DelaunayResult s = delaunay(inputs[i], {DelaunayEngine::subdiv2d});
    if (s.exact_geometry) {
      EXPECT_EQ(edges_of(s), edges_of(c)) << "input " << i;
    }
  }
}

// verify: CGAL's triangulation checked as Subdiv2D's always is, with the same answer.
TEST(Delaunay, VerifyChecksCgalsTriangulationFully) {
  if (!engine_available(DelaunayEngine::cgal)) GTEST_SKIP() << "no CGAL in this build";
  const std::vector<Point> pts = random_points(20000, 3);
  DelaunayOptions plain;
  plain.engine = DelaunayEngine::cgal;
  DelaunayOptions checked = plain;
  checked.verify = true;
  const DelaunayResult a = delaunay(pts, plain);
  const DelaunayResult b = delaunay(pts, checked);
  EXPECT_EQ(a.triangulation.triangles, b.triangulation.triangles);
  EXPECT_EQ(a.triangulation.twin, b.triangulation.twin);
  EXPECT_EQ(check_triangulation(a.triangulation, pts, pts.size()), "");
}
