#include "connect2d/boundary_complex.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <tuple>

#include "connect2d/delaunay.hpp"
#include "connect2d/predicates.hpp"
#include "connect2d/testing/shapes.hpp"
#include "test_util.hpp"

using namespace connect2d;
using test::EdgeSet;
using test::key;

namespace {
std::vector<Point> two_squares() {
  return {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {5, 0}, {6, 0}, {6, 1}, {5, 1}};
}
}  // namespace

TEST(BoundaryComplex, SquareIsItsFourSides) {
  const std::vector<Point> pts{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const auto dg = delaunay(pts);
  const BoundaryComplex bc = boundary_complex(dg.triangulation, pts, Mode::single);
  EXPECT_EQ(test::edge_set(edges_of(dg.triangulation, bc)), test::cycle_edges({0, 1, 2, 3}));
  EXPECT_EQ(bc.component_count, 1u);
}

TEST(BoundaryComplex, SingleModeJoinsClustersWithTheShortestBridge) {
  const auto pts = two_squares();
  const auto dg = delaunay(pts);
  const BoundaryComplex bc = boundary_complex(dg.triangulation, pts, Mode::single);
  EdgeSet expected = test::cycle_edges({0, 1, 2, 3});
  for (const auto& e : test::cycle_edges({4, 5, 6, 7})) expected.insert(e);
  const EdgeSet got = test::edge_set(edges_of(dg.triangulation, bc));
  EXPECT_EQ(got.size(), 9u);
  for (const auto& e : expected) EXPECT_TRUE(got.count(e));
  // The bridge is one of the two edges of length 4 between the squares.
  EXPECT_TRUE(got.count(key(1, 4)) + got.count(key(2, 7)) == 1);
  EXPECT_EQ(bc.component_count, 1u);
}

TEST(BoundaryComplex, ComponentsModeKeepsClustersApart) {
  const auto pts = two_squares();
  const auto dg = delaunay(pts);
  const BoundaryComplex bc = boundary_complex(dg.triangulation, pts, Mode::components);
  EXPECT_EQ(bc.edge_count, 8u);
  EXPECT_EQ(bc.component_count, 2u);
  EXPECT_NE(bc.component[0], bc.component[4]);
  EXPECT_EQ(bc.component[0], bc.component[3]);
}

TEST(BoundaryComplex, EveryVertexGetsTwoEdges) {
  auto pts = test::circle(40);
  pts.push_back({0.05, 0.02});  // an interior point far from the curve
  const auto dg = delaunay(pts);
  const BoundaryComplex bc = boundary_complex(dg.triangulation, pts, Mode::single);
  std::vector<int> degree(pts.size(), 0);
  for (const Edge& e : edges_of(dg.triangulation, bc)) {
    ++degree[e.a];
    ++degree[e.b];
  }
  for (std::size_t v = 0; v < pts.size(); ++v) EXPECT_GE(degree[v], 2) << v;
}

TEST(PruneBoundaryComplex, RemovesARedundantChord) {
  const auto pts = test::circle(8);
  const auto dg = delaunay(pts, {DelaunayEngine::subdiv2d});
  const Triangulation& t = dg.triangulation;
  BoundaryComplex bc = boundary_complex(t, pts, Mode::single);
  ASSERT_EQ(test::edge_set(edges_of(t, bc)), test::cycle_edges(test::iota(8)));
  // Add an interior Delaunay edge (a chord): both its ends now have three edges.
  std::size_t chord = t.twin.size();
  for (std::size_t h = 0; h < t.twin.size(); ++h) {
    if (t.twin[h] != Triangulation::none && !bc.contains[h]) chord = h;
  }
  ASSERT_LT(chord, t.twin.size());
  bc.contains[chord] = bc.contains[static_cast<std::size_t>(t.twin[chord])] = 1;
  ++bc.edge_count;
  EXPECT_EQ(prune_boundary_complex(t, pts, Mode::single, bc), 1u);
  EXPECT_EQ(test::edge_set(edges_of(t, bc)), test::cycle_edges(test::iota(8)));
}

TEST(PruneBoundaryComplex, KeepsBridgesNeededForConnectedness) {
  const auto pts = two_squares();
  const auto dg = delaunay(pts);
  BoundaryComplex bc = boundary_complex(dg.triangulation, pts, Mode::single);
  const EdgeSet before = test::edge_set(edges_of(dg.triangulation, bc));
  EXPECT_EQ(prune_boundary_complex(dg.triangulation, pts, Mode::single, bc), 0u);
  EXPECT_EQ(test::edge_set(edges_of(dg.triangulation, bc)), before);
  EXPECT_EQ(bc.component_count, 1u);
}

// A chain of triangles that touch at single points, around a circle and open at a gap (what dense
// noisy samples give): no bridge, so nothing for close_boundary_complex to do, yet the exterior
// would flood the inside. join_leaf_blocks adds one edge, across the gap, between the end blocks.
TEST(JoinLeafBlocks, AChainOfBlocksOpenAtAGapIsClosedAcrossIt) {
  const double pi = 3.14159265358979323846;
  constexpr int blocks = 20;
  std::vector<Point> pts;
  for (int i = 0; i <= 2 * blocks; ++i) {
    const double a = 2 * pi * 0.93 * i / (2 * blocks);  // the gap is the last 7% of the turn
    const double r = i % 2 == 0 ? 10.0 : 10.4;
    pts.push_back({r * std::cos(a), r * std::sin(a)});
  }
  const auto dg = delaunay(pts);
  const Triangulation& t = dg.triangulation;
  BoundaryComplex bc;
  bc.contains.assign(t.twin.size(), 0);
  bc.component.assign(pts.size(), 0);
  bc.component_count = 1;
  auto take = [&](Index a, Index b) {
    bool found = false;
    for (Triangulation::HalfEdge h = 0; h < static_cast<Triangulation::HalfEdge>(t.twin.size()); ++h) {
      if ((t.origin(h) == a && t.target(h) == b) || (t.origin(h) == b && t.target(h) == a)) {
        bc.contains[static_cast<std::size_t>(h)] = 1;
        found = true;
      }
    }
    ASSERT_TRUE(found) << a << "-" << b << " is not a Delaunay edge";
    ++bc.edge_count;
  };
  for (Index k = 0; k < blocks; ++k) {
    take(2 * k, 2 * k + 1);
    take(2 * k + 1, 2 * k + 2);
    take(2 * k, 2 * k + 2);
  }
  const std::size_t before = bc.edge_count;
  EXPECT_EQ(close_boundary_complex(t, pts, bc), 0u);  // no bridge
  ASSERT_EQ(join_leaf_blocks(t, pts, bc), 1u);
  EXPECT_EQ(bc.edge_count, before + 1);
  // The new edge joins a point of the first block to one of the last, not the points they share.
  const EdgeSet now = test::edge_set(edges_of(t, bc));
  std::size_t across = 0;
  for (Index a : {0u, 1u}) {
    for (Index b : {static_cast<Index>(2 * blocks - 1), static_cast<Index>(2 * blocks)})
      across += now.count(key(a, b));
  }
  EXPECT_EQ(across, 1u);
  // Closed now: a second call finds no two leaves.
  EXPECT_EQ(join_leaf_blocks(t, pts, bc), 0u);
}

// Uniform random points: after closing, BC0 is a mesh of small cycles whose blocks form a tree of
// dozens of leaves (3,000 points: about 60). Joining pairs of them would read a mesh as a chain;
// the complex is left as it is.
TEST(JoinLeafBlocks, AMeshOfManyLeafBlocksIsLeftAlone) {
  const auto pts = connect2d::testing::uniform_random(3000, 7);
  const auto dg = delaunay(pts, {DelaunayEngine::cgal});
  const Triangulation& t = dg.triangulation;
  BoundaryComplex bc = boundary_complex(t, pts, Mode::single);
  prune_boundary_complex(t, pts, Mode::single, bc);
  close_boundary_complex(t, pts, bc);
  const std::vector<Edge> before = edges_of(t, bc);
  EXPECT_EQ(join_leaf_blocks(t, pts, bc), 0u);
  EXPECT_TRUE(edges_of(t, bc) == before);
}

// The order BC0 takes edges in: every edge once, by length, ties by the lower vertex index, then
// the higher. A 90 by 90 grid has thousands of edges of each of two lengths (the radix sort's
// path) and a few hull edges without a twin.
TEST(EdgesByLength, EveryEdgeOnceByLengthThenVertices) {
  std::vector<Point> pts;
  for (int y = 0; y < 90; ++y) {
    for (int x = 0; x < 90; ++x) pts.push_back({x * 0.5, y * 0.5});
  }
  const auto dg = delaunay(pts, {DelaunayEngine::cgal});
  const Triangulation& t = dg.triangulation;
  const std::vector<EdgeByLength> edges = edges_by_length(t, pts);
  using Key = std::tuple<double, Index, Index>;
  std::vector<Key> expected, got;
  for (Triangulation::HalfEdge h = 0; h < static_cast<Triangulation::HalfEdge>(t.twin.size()); ++h) {
    const Triangulation::HalfEdge o = t.twin_of(h);
    if (o != Triangulation::none && o < h) continue;
    const Index a = t.origin(h), b = t.target(h);
    expected.emplace_back(distance(pts[a], pts[b]), std::min(a, b), std::max(a, b));
  }
  std::sort(expected.begin(), expected.end());
  ASSERT_GT(expected.size(), 8192u);
  for (const EdgeByLength& e : edges) {
    ASSERT_EQ(t.origin(e.h), e.a);
    ASSERT_EQ(t.target(e.h), e.b);
    const Triangulation::HalfEdge o = t.twin_of(e.h);
    ASSERT_TRUE(o == Triangulation::none || e.h < o);
    EXPECT_EQ(e.length, static_cast<float>(distance(pts[e.a], pts[e.b])));
    got.emplace_back(distance(pts[e.a], pts[e.b]), std::min(e.a, e.b), std::max(e.a, e.b));
  }
  EXPECT_EQ(got, expected);
}
