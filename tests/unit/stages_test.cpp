// Enclosing boundary, inflating and sculpturing on the situations of the paper's figures.
#include <gtest/gtest.h>

#include <cmath>

#include "connect2d/boundary.hpp"
#include "connect2d/delaunay.hpp"
#include "connect2d/enclosing_boundary.hpp"
#include "connect2d/inflate.hpp"
#include "connect2d/invariants.hpp"
#include "connect2d/reconstruct.hpp"
#include "connect2d/sculpture.hpp"
#include "test_util.hpp"

using namespace connect2d;

namespace {
// Two concentric rings: an annulus.
std::vector<Point> annulus(std::size_t outer, std::size_t inner) {
  auto pts = test::circle(outer, 2.0);
  for (const Point& p : test::circle(inner, 1.0, 0.05)) pts.push_back(p);
  return pts;
}
}  // namespace

TEST(EnclosingBoundary, SingleModeEnclosesEverythingInsideTheCurve) {
  const auto pts = annulus(40, 20);
  const auto dg = delaunay(pts);
  const BoundaryComplex bc = boundary_complex(dg.triangulation, pts, Mode::single);
  const auto inside = enclosing_boundary(dg.triangulation, bc, Mode::single);
  Boundary b(dg.triangulation, pts, inside, &bc);
  for (Index v = 40; v < 60; ++v) EXPECT_EQ(b.classify(v), VertexClass::interior) << v;
}

TEST(EnclosingBoundary, ComponentsModeLeavesAHoleInsideAnotherCluster) {
  const auto pts = annulus(40, 20);
  const auto dg = delaunay(pts);
  const BoundaryComplex bc = boundary_complex(dg.triangulation, pts, Mode::components);
  ASSERT_EQ(bc.component_count, 2u);
  const auto inside = enclosing_boundary(dg.triangulation, bc, Mode::components);
  Boundary b(dg.triangulation, pts, inside, &bc);
  for (Index v = 0; v < 60; ++v) EXPECT_EQ(b.classify(v), VertexClass::manifold) << v;
  const auto loops = b.loops();
  ASSERT_EQ(loops.size(), 2u);
  EXPECT_EQ(loops[0].indices, test::iota(40));  // outer, counter-clockwise
  std::vector<Index> hole = test::iota(20, 40);
  std::reverse(hole.begin() + 1, hole.end());   // the hole runs clockwise
  EXPECT_EQ(loops[1].indices, hole);
}

TEST(Reconstruct, AnnulusInComponentsModeGivesOuterAndHole) {
  const auto pts = annulus(40, 20);
  Options o;
  o.mode = Mode::components;
  const Result r = reconstruct(pts, o);
  EXPECT_TRUE(check_invariants(pts, r).ok()) << check_invariants(pts, r).summary();
  EXPECT_EQ(r.curves.size(), 2u);
}

TEST(Reconstruct, AnnulusInSingleModeIsOneCurveThroughAllPoints) {
  const auto pts = annulus(40, 20);
  const Result r = reconstruct(pts);
  const auto report = check_invariants(pts, r);
  EXPECT_TRUE(report.ok()) << report.summary();
  ASSERT_EQ(r.curves.size(), 1u);
  EXPECT_EQ(r.curves[0].indices.size() + r.uncovered.size(), 60u);
}

// Fig. 8: two loops of BC0 meet at one vertex (a bow-tie); inflating must make it manifold.
TEST(Inflate, NonConformingVertexBecomesManifold) {
  const std::vector<Point> pts{{0, 0}, {2, 1}, {2, -1}, {-2, 1}, {-2, -1}};
  const auto dg = delaunay(pts);
  const BoundaryComplex bc = boundary_complex(dg.triangulation, pts, Mode::single);
  Boundary b(dg.triangulation, pts, enclosing_boundary(dg.triangulation, bc, Mode::single), &bc);
  ASSERT_EQ(b.classify(0), VertexClass::non_conforming);
  EXPECT_EQ(b.umbrellas(0), 2u);
  EXPECT_EQ(inflate(b), 1u);
  for (Index v = 0; v < pts.size(); ++v) EXPECT_EQ(b.classify(v), VertexClass::manifold) << v;
  const Result r = reconstruct(pts);
  const auto report = check_invariants(pts, r);
  EXPECT_TRUE(report.ok()) << report.summary();
  ASSERT_EQ(r.curves.size(), 1u);
  EXPECT_EQ(r.curves[0].indices.size(), 5u);
}

// A narrow part: two long parallel rows joined at the ends, closer across than their total length.
TEST(Reconstruct, NarrowPartKeepsBothSides) {
  std::vector<Point> pts;
  for (int i = 0; i <= 20; ++i) pts.push_back({double(i), 0.0});
  for (int i = 20; i >= 0; --i) pts.push_back({double(i) + 0.5, 1.2});
  const Result r = reconstruct(pts);
  ASSERT_EQ(r.curves.size(), 1u);
  EXPECT_EQ(test::canonical(r.curves[0].indices), test::iota(pts.size()));
  EXPECT_TRUE(check_invariants(pts, r).ok());
}

// Sculpturing exposes an interior point: a square of points with one point near its centre.
TEST(Sculpture, ExposesInteriorVertex) {
  auto pts = test::circle(12);
  pts.push_back({0.3, 0.1});
  const auto dg = delaunay(pts);
  BoundaryComplex bc = boundary_complex(dg.triangulation, pts, Mode::single);
  Boundary b(dg.triangulation, pts, enclosing_boundary(dg.triangulation, bc, Mode::single), &bc);
  inflate(b);
  b.forget_complex();
  std::size_t interior = 0;
  for (Index v = 0; v < pts.size(); ++v) interior += b.classify(v) == VertexClass::interior;
  ASSERT_GT(interior, 0u);
  EXPECT_GT(sculpture(b), 0u);
  for (Index v = 0; v < pts.size(); ++v) EXPECT_EQ(b.classify(v), VertexClass::manifold) << v;
  const auto loops = b.loops();
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].indices.size(), pts.size());
}
