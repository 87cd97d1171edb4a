#include "connect2d/predicates.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace connect2d;

TEST(Orient2d, BasicSigns) {
  EXPECT_EQ(orient2d({0, 0}, {1, 0}, {0, 1}), 1);
  EXPECT_EQ(orient2d({0, 0}, {0, 1}, {1, 0}), -1);
  EXPECT_EQ(orient2d({0, 0}, {1, 1}, {2, 2}), 0);
}

// Points a few ulps off the line y = x, where the naive formula returns wrong signs
// (Kettner et al., "Classroom examples of robustness problems in geometric computations").
TEST(Orient2d, ExactNearTheLine) {
  const Point b{12, 12}, c{24, 24};
  const double ulp = std::ldexp(1.0, -53);
  int positives = 0, negatives = 0, zeros = 0;
  for (int i = 0; i < 64; ++i) {
    for (int j = 0; j < 64; ++j) {
      const Point a{0.5 + i * ulp, 0.5 + j * ulp};
      const int o = orient2d(a, b, c);
      // The exact answer: a lies left of b->c iff a.y > a.x.
      const int expected = (a.y > a.x) - (a.y < a.x);
      EXPECT_EQ(o, expected) << i << "," << j;
      positives += o > 0;
      negatives += o < 0;
      zeros += o == 0;
    }
  }
  EXPECT_GT(positives, 0);
  EXPECT_GT(negatives, 0);
  EXPECT_GT(zeros, 0);
}

TEST(Orient2d, LargeOffsetsStayExact) {
  const double o = 1e15;
  EXPECT_EQ(orient2d({o, o}, {o + 1, o}, {o + 2, o}), 0);
  EXPECT_EQ(orient2d({o, o}, {o + 1, o}, {o + 2, o + 1}), 1);
}

TEST(SegmentsIntersect, Cases) {
  EXPECT_TRUE(segments_intersect({0, 0}, {2, 2}, {0, 2}, {2, 0}));   // proper crossing
  EXPECT_FALSE(segments_intersect({0, 0}, {1, 0}, {0, 1}, {1, 1}));  // parallel
  EXPECT_TRUE(segments_intersect({0, 0}, {2, 0}, {1, 0}, {1, 1}));   // T-junction
  EXPECT_TRUE(segments_intersect({0, 0}, {2, 0}, {1, 0}, {3, 0}));   // collinear overlap
  EXPECT_FALSE(segments_intersect({0, 0}, {1, 0}, {2, 0}, {3, 0}));  // collinear, disjoint
}

TEST(Incircle, BasicSigns) {
  const Point a{1, 0}, b{0, 1}, c{-1, 0};
  EXPECT_EQ(incircle(a, b, c, {0, 0}), 1);
  EXPECT_EQ(incircle(a, b, c, {3, 3}), -1);
  EXPECT_EQ(incircle(a, b, c, {0, -1}), 0);
  EXPECT_EQ(incircle(c, b, a, {0, 0}), -1);  // clockwise triangles flip the sign
}

// Cocircular points far from the origin, where the filter cannot decide: the exact stage must
// give 0 on the circle and the right sign one ulp off it.
TEST(Incircle, ExactOnAndNextToTheCircle) {
  const double o = 1e6;
  const Point a{o + 3, o + 4}, b{o - 4, o + 3}, c{o - 3, o - 4};
  const Point on{o + 4, o - 3};
  EXPECT_EQ(incircle(a, b, c, on), 0);
  EXPECT_EQ(incircle(a, b, c, {std::nextafter(on.x, o), on.y}), 1);
  EXPECT_EQ(incircle(a, b, c, {std::nextafter(on.x, 2 * o), on.y}), -1);
  EXPECT_EQ(incircle({0, 0}, {1, 0}, {1, 1}, {0, 1}), 0);
  // The corners of a rectangle are cocircular whatever their binary rounding.
  EXPECT_EQ(incircle({0.1, 0.1}, {0.3, 0.1}, {0.3, 0.3}, {0.1, 0.3}), 0);
  EXPECT_EQ(incircle({0.1, 0.1}, {0.3, 0.1}, {0.3, 0.3}, {0.1, std::nextafter(0.3, 1.0)}), -1);
}
