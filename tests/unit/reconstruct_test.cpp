#include "connect2d/reconstruct.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "connect2d/invariants.hpp"
#include "connect2d/testing/shapes.hpp"
#include "test_util.hpp"

using namespace connect2d;

namespace {

// Star polygon with `tips` sharp corners, each side sampled with `per_side` points.
std::vector<Point> sampled_star(int tips, int per_side, double inner) {
  std::vector<Point> corners;
  const double pi = std::acos(-1.0);
  for (int i = 0; i < 2 * tips; ++i) {
    const double r = i % 2 == 0 ? 1.0 : inner;
    const double a = pi * i / tips;
    corners.push_back({r * std::cos(a), r * std::sin(a)});
  }
  std::vector<Point> pts;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Point& p = corners[i];
    const Point& q = corners[(i + 1) % corners.size()];
    for (int k = 0; k < per_side; ++k) {
      const double s = double(k) / per_side;
      pts.push_back({p.x + s * (q.x - p.x), p.y + s * (q.y - p.y)});
    }
  }
  return pts;
}

std::vector<Index> permutation(std::size_t n, std::uint64_t seed) {
  std::vector<Index> p = test::iota(n);
  for (std::size_t i = n - 1; i > 0; --i) {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    std::swap(p[i], p[(seed >> 33) % (i + 1)]);
  }
  return p;
}

// Reconstructs `pts` with a cancel hook that says stop from its `stop_at`-th call on, expects the
// call to throw cancelled, and returns how often the hook was asked.
int calls_until_stopped(const std::vector<Point>& pts, int stop_at) {
  int calls = 0;
  Options stopping;
  stopping.cancel = [&calls, stop_at] { return ++calls >= stop_at; };
  try {
    reconstruct(pts, stopping);
    ADD_FAILURE() << "not stopped at call " << stop_at;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::cancelled);
  }
  return calls;
}

}  // namespace

TEST(Reconstruct, RegularPolygonInOrder) {
  const auto pts = test::circle(12, 3.0, 0.2);
  const Result r = reconstruct(pts);
  ASSERT_EQ(r.curves.size(), 1u);
  EXPECT_TRUE(r.curves[0].closed);
  EXPECT_EQ(r.curves[0].indices, test::iota(12));
  EXPECT_TRUE(r.uncovered.empty());
  EXPECT_NEAR(r.stats.boundary_length, 12 * 2 * 3.0 * std::sin(std::acos(-1.0) / 12), 1e-9);
}

TEST(Reconstruct, ShuffledInputGivesTheSameCurve) {
  const auto base = test::circle(200, 1.0, 0.3);
  const auto perm = permutation(base.size(), 42);
  std::vector<Point> pts(base.size());
  for (std::size_t i = 0; i < base.size(); ++i) pts[perm[i]] = base[i];
  const Result r = reconstruct(pts);
  ASSERT_EQ(r.curves.size(), 1u);
  std::vector<Index> expected;
  for (Index i = 0; i < base.size(); ++i) expected.push_back(perm[i]);
  EXPECT_EQ(r.curves[0].indices, test::canonical(expected));
}

TEST(Reconstruct, SharpCornersOfAStar) {
  const auto pts = sampled_star(5, 6, 0.4);
  for (auto engine : {DelaunayEngine::subdiv2d, DelaunayEngine::automatic}) {
    Options o;
    o.delaunay = engine;
    const Result r = reconstruct(pts, o);
    ASSERT_EQ(r.curves.size(), 1u);
    EXPECT_EQ(r.curves[0].indices, test::iota(pts.size()));
  }
}

TEST(Reconstruct, DeterministicAcrossRuns) {
  const auto pts = sampled_star(7, 5, 0.5);
  const Result a = reconstruct(pts);
  const Result b = reconstruct(pts);
  ASSERT_EQ(a.curves.size(), b.curves.size());
  EXPECT_EQ(a.curves[0].indices, b.curves[0].indices);
  EXPECT_EQ(a.uncovered, b.uncovered);
  EXPECT_EQ(a.stats.boundary_length, b.stats.boundary_length);
}

TEST(Reconstruct, ComponentsModeGivesOneCurvePerCluster) {
  auto pts = test::circle(30, 1.0);
  for (const Point& p : test::circle(20, 0.5, 0.1, {5.0, 0.0})) pts.push_back(p);
  Options o;
  o.mode = Mode::components;
  const Result r = reconstruct(pts, o);
  ASSERT_EQ(r.curves.size(), 2u);
  EXPECT_EQ(r.curves[0].indices, test::iota(30));
  EXPECT_EQ(r.curves[1].indices, test::iota(20, 30));
  EXPECT_TRUE(check_invariants(pts, r).ok());

  const Result single = reconstruct(pts);
  EXPECT_EQ(single.curves.size(), 1u);
  EXPECT_TRUE(check_invariants(pts, single).ok());
}

TEST(Reconstruct, StagesOnlyWhenRequested) {
  const auto pts = test::circle(16);
  EXPECT_FALSE(reconstruct(pts).stages.has_value());
  Options o;
  o.stages = true;
  const Result r = reconstruct(pts, o);
  ASSERT_TRUE(r.stages.has_value());
  EXPECT_EQ(test::edge_set(r.stages->boundary_complex), test::cycle_edges(test::iota(16)));
  EXPECT_EQ(test::edge_set(r.stages->enclosing_boundary), test::cycle_edges(test::iota(16)));
  EXPECT_EQ(test::edge_set(r.stages->inflated_boundary), test::cycle_edges(test::iota(16)));
}

TEST(Reconstruct, StatsAreFilledIn) {
  const auto pts = test::circle(64);
  const Result r = reconstruct(pts);
  EXPECT_EQ(r.stats.points, 64u);
  EXPECT_EQ(r.stats.distinct_points, 64u);
  EXPECT_EQ(r.stats.triangles, 62u);
  EXPECT_EQ(r.stats.hull_points, 64u);
  EXPECT_EQ(r.stats.boundary_complex_edges, 64u);
  EXPECT_GE(r.stats.times.total_ms, 0.0);
}

TEST(Reconstruct, UnprunedFollowsAlgorithmOne) {
  const auto pts = test::circle(32);
  Options o;
  o.prune = false;
  const Result r = reconstruct(pts, o);
  EXPECT_EQ(r.stats.pruned_edges, 0u);
  ASSERT_EQ(r.curves.size(), 1u);
  EXPECT_EQ(r.curves[0].indices, test::iota(32));
}

TEST(Invariants, DetectBrokenResults) {
  const auto pts = test::circle(8);
  Result r = reconstruct(pts);
  ASSERT_TRUE(check_invariants(pts, r).ok());
  Result crossing = r;
  std::swap(crossing.curves[0].indices[2], crossing.curves[0].indices[3]);
  EXPECT_FALSE(check_invariants(pts, crossing).ok());
  Result missing = r;
  missing.curves[0].indices.pop_back();
  EXPECT_FALSE(check_invariants(pts, missing).ok());
  Result clockwise = r;
  std::reverse(clockwise.curves[0].indices.begin(), clockwise.curves[0].indices.end());
  EXPECT_FALSE(check_invariants(pts, clockwise).ok());
  Result twice = r;
  twice.uncovered.push_back(r.curves[0].indices[0]);
  EXPECT_FALSE(check_invariants(pts, twice).ok());
}

TEST(Reconstruct, CancelStopsBetweenStagesAndNeverChangesTheResult) {
  const auto pts = test::circle(200);
  // Asked at the start and between every two stages: a hook that never stops changes nothing.
  int asked = 0;
  Options counting;
  counting.cancel = [&asked] {
    ++asked;
    return false;
  };
  const Result plain = reconstruct(pts);
  const Result counted = reconstruct(pts, counting);
  EXPECT_EQ(counted.curves[0].indices, plain.curves[0].indices);
  EXPECT_EQ(counted.stats.boundary_length, plain.stats.boundary_length);
  EXPECT_GE(asked, 6);
  // Stopping at any of those points throws cancelled.
  for (int stop_at = 1; stop_at <= asked; ++stop_at) EXPECT_EQ(calls_until_stopped(pts, stop_at), stop_at);
}

// On large inputs the stray-point search runs on another core while the curves through every
// point are found, and the two closings of a BC0 with bridges are read side by side: stopping
// still stops the call, both threads finish before it returns, and the hook (not thread-safe
// here) is asked by one thread at a time.
TEST(Reconstruct, CancelStopsALargeInputWhileItsPartsRunSideBySide) {
  const std::vector<Point> pts = connect2d::testing::uniform_random(70000, 8);
  for (int stop_at : {3, 6, 7, 9}) EXPECT_GE(calls_until_stopped(pts, stop_at), stop_at);
  int asked = 0;
  Options counting;
  counting.cancel = [&asked] {
    ++asked;
    return false;
  };
  const Result r = reconstruct(pts, counting);
  EXPECT_GT(asked, 9);
  EXPECT_GT(r.stats.closing_edges, 0u);  // BC0 had bridges: both closings were read
  ASSERT_EQ(r.curves.size(), 1u);
  EXPECT_EQ(r.curves[0].indices.size(), pts.size());
}

// Large inputs are worked on in spatial order, so the choices that follow the points' order (the
// repair's search, exact ties such as equal lengths on rounded coordinates) follow their
// positions: the curve is the same whatever order the points come in.
TEST(Reconstruct, LargeInputsGiveTheSameCurveInAnyOrder) {
  std::vector<Point> pts = connect2d::testing::uniform_random(70000, 12);
  connect2d::testing::round_to_grid(pts, 1e-3);  // equal lengths, and some points twice
  std::vector<Point> shuffled = pts;
  std::uint64_t state = 5;
  for (std::size_t i = shuffled.size() - 1; i > 0; --i) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    std::swap(shuffled[i], shuffled[static_cast<std::size_t>(state >> 33) % (i + 1)]);
  }
  // The curve as positions, from its lexicographically smallest one.
  auto positions = [](const std::vector<Point>& points, const Result& r) {
    std::vector<std::pair<double, double>> out;
    for (Index i : r.curves.at(0).indices) out.emplace_back(points[i].x, points[i].y);
    std::rotate(out.begin(), std::min_element(out.begin(), out.end()), out.end());
    return out;
  };
  const Result a = reconstruct(pts);
  const Result b = reconstruct(shuffled);
  ASSERT_EQ(a.curves.size(), 1u);
  ASSERT_EQ(b.curves.size(), 1u);
  EXPECT_GT(a.duplicates.size(), 0u);
  EXPECT_EQ(a.duplicates.size(), b.duplicates.size());
  EXPECT_EQ(positions(pts, a), positions(shuffled, b));
  EXPECT_NEAR(a.stats.boundary_length, b.stats.boundary_length, 1e-9 * a.stats.boundary_length);
  // Indices are the input's: lists ascending, the curve from its lowest index.
  EXPECT_TRUE(std::is_sorted(a.duplicates.begin(), a.duplicates.end()));
  EXPECT_EQ(a.curves[0].indices.front(), *std::min_element(a.curves[0].indices.begin(), a.curves[0].indices.end()));
  const InvariantReport check = check_invariants(pts, a);
  EXPECT_TRUE(check.ok()) << check.summary();
}

// A large input takes the steps that run on several cores (the duplicate search, the canonical
// flips, the stray-point tests, the repair's neighbour lists); uniform random points make the
// repair work at most of them. Also run under ThreadSanitizer (label parallel).
TEST(Reconstruct, LargeRandomInputIsOneSimpleCurveThroughEveryPoint) {
  const std::vector<Point> pts = connect2d::testing::uniform_random(100000, 21);
  const Result r = reconstruct(pts);
  ASSERT_EQ(r.curves.size(), 1u);
  EXPECT_TRUE(r.uncovered.empty());
  EXPECT_TRUE(r.outliers.empty());
  EXPECT_EQ(r.curves[0].indices.size(), pts.size());
  const InvariantReport check = check_invariants(pts, r);
  EXPECT_TRUE(check.ok()) << check.summary();
  EXPECT_GT(r.stats.repairs, 0u);
}
