#include "connect2d/predicates.hpp"

#include <gtest/gtest.h>

#include <gmpxx.h>

#include <cmath>
#include <random>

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

// Points within a few ulps of the circle through three others, in boxes of every size and at
// offsets from the origin: the filter cannot decide these, and the differences of coordinates are
// exact doubles for some (the common case of nearby points) and not for others. The exact sign
// comes from rational arithmetic.
TEST(Incircle, ExactNextToTheCircleAgainstRationalArithmetic) {
  auto exact_sign = [](const Point& a, const Point& b, const Point& c, const Point& d) {
    const mpq_class adx = mpq_class(a.x) - d.x, ady = mpq_class(a.y) - d.y;
    const mpq_class bdx = mpq_class(b.x) - d.x, bdy = mpq_class(b.y) - d.y;
    const mpq_class cdx = mpq_class(c.x) - d.x, cdy = mpq_class(c.y) - d.y;
    const mpq_class det = (adx * adx + ady * ady) * (bdx * cdy - bdy * cdx) +
                          (bdx * bdx + bdy * bdy) * (cdx * ady - cdy * adx) +
                          (cdx * cdx + cdy * cdy) * (adx * bdy - ady * bdx);
    return sgn(det);
  };
  std::mt19937_64 random(20261222);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double offsets[] = {0.0, 1000.0, -37.5, 1e6, 0x1p20};
  int counts[3] = {0, 0, 0};
  for (int round = 0; round < 20000; ++round) {
    const double offset = offsets[random() % 5];
    const double size = std::ldexp(1.0, static_cast<int>(random() % 24) - 12);
    const Point a{offset + size * unit(random), offset + size * unit(random)};
    const Point b{offset + size * unit(random), offset + size * unit(random)};
    const Point c{offset + size * unit(random), offset + size * unit(random)};
    // The circumcentre in floating point, then d on that circle, rounded, and moved a few ulps.
    const double bx = b.x - a.x, by = b.y - a.y, cx = c.x - a.x, cy = c.y - a.y;
    const double twice_area = 2 * (bx * cy - by * cx);
    if (std::fabs(twice_area) < 1e-3 * size * size) continue;  // nearly collinear: no useful circle
    const double ux = (cy * (bx * bx + by * by) - by * (cx * cx + cy * cy)) / twice_area;
    const double uy = (bx * (cx * cx + cy * cy) - cx * (bx * bx + by * by)) / twice_area;
    const double angle = 3.141592653589793 * unit(random);
    Point d{a.x + ux + std::hypot(ux, uy) * std::cos(angle), a.y + uy + std::hypot(ux, uy) * std::sin(angle)};
    for (int steps = static_cast<int>(random() % 5) - 2; steps != 0; steps += steps > 0 ? -1 : 1)
      d.x = std::nextafter(d.x, steps > 0 ? INFINITY : -INFINITY);
    const int expected = exact_sign(a, b, c, d);
    ASSERT_EQ(incircle(a, b, c, d), expected) << "round " << round;
    ASSERT_EQ(incircle(b, c, a, d), expected) << "round " << round;
    ASSERT_EQ(incircle(b, a, c, d), -expected) << "round " << round;
    ++counts[expected + 1];
  }
  EXPECT_GT(counts[0], 100);
  EXPECT_GT(counts[2], 100);
}
