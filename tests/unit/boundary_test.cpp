// Umbrella counting and length deltas of the enclosing boundary (the paper's Fig. 7 vocabulary).
#include "connect2d/boundary.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "connect2d/delaunay.hpp"

using namespace connect2d;

namespace {

// A unit square with its centre: four triangles (c_i, c_i+1, m) around m = 4.
struct SquareFan {
  std::vector<Point> pts{{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}};
  DelaunayResult dg = delaunay(pts, {DelaunayEngine::subdiv2d});
  const Triangulation& t = dg.triangulation;

  std::uint32_t triangle(Index a, Index b) const {  // the triangle with corners a, b and the centre
    for (std::uint32_t i = 0; i < t.triangle_count(); ++i) {
      const auto& v = t.triangles[i];
      if (std::count(v.begin(), v.end(), a) && std::count(v.begin(), v.end(), b)) return i;
    }
    ADD_FAILURE() << "no triangle " << a << " " << b;
    return 0;
  }
  std::vector<std::uint8_t> inside(std::initializer_list<std::pair<Index, Index>> corners) const {
    std::vector<std::uint8_t> f(t.triangle_count(), 0);
    for (const auto& c : corners) f[triangle(c.first, c.second)] = 1;
    return f;
  }
};

}  // namespace

TEST(Boundary, OppositeTrianglesMakeTheCentreNonConforming) {
  SquareFan s;
  ASSERT_EQ(s.t.triangle_count(), 4u);
  Boundary b(s.t, s.pts, s.inside({{0, 1}, {2, 3}}), nullptr);
  EXPECT_EQ(b.classify(4), VertexClass::non_conforming);
  EXPECT_EQ(b.umbrellas(4), 2u);
  for (Index c = 0; c < 4; ++c) EXPECT_EQ(b.classify(c), VertexClass::manifold) << c;

  // Adding (1, 2, m) removes two boundary edges of length sqrt(0.5) and adds the side (1, 2).
  const std::uint32_t t12 = s.triangle(1, 2);
  EXPECT_NEAR(b.delta_length(t12), 1.0 - 2 * std::sqrt(0.5), 1e-12);
  b.add(t12);
  EXPECT_EQ(b.classify(4), VertexClass::manifold);
  b.add(s.triangle(3, 0));
  EXPECT_EQ(b.classify(4), VertexClass::interior);
  EXPECT_EQ(b.loops().size(), 1u);
  EXPECT_EQ(b.loops()[0].indices, (std::vector<Index>{0, 1, 2, 3}));

  b.remove(s.triangle(0, 1));
  EXPECT_EQ(b.classify(4), VertexClass::manifold);
  EXPECT_EQ(b.loops()[0].indices, (std::vector<Index>{0, 4, 1, 2, 3}));
}

TEST(Boundary, ComplexEdgesWithNothingInsideAreTraversedTwice) {
  SquareFan s;
  // BC0 made of the edge (0, 4) alone, with no triangle inside: a wire.
  BoundaryComplex bc;
  bc.contains.assign(s.t.twin.size(), 0);
  for (std::size_t h = 0; h < s.t.twin.size(); ++h) {
    const auto he = static_cast<Triangulation::HalfEdge>(h);
    const Index a = s.t.origin(he), c = s.t.target(he);
    if ((a == 0 && c == 4) || (a == 4 && c == 0)) bc.contains[h] = 1;
  }
  Boundary b(s.t, s.pts, s.inside({{1, 2}}), &bc);
  EXPECT_EQ(b.umbrellas(4), 2u);  // one fan and one wire
  EXPECT_EQ(b.classify(4), VertexClass::non_conforming);
  EXPECT_EQ(b.classify(0), VertexClass::manifold);
  b.add(s.triangle(0, 1));  // covers the wire on one side: it becomes an ordinary boundary edge
  EXPECT_EQ(b.umbrellas(4), 1u);
  EXPECT_EQ(b.classify(0), VertexClass::manifold);
  b.forget_complex();
  EXPECT_EQ(b.umbrellas(4), 1u);
}
