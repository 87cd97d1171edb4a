// Field-by-field comparison of results, for tests that expect a remote or parsed result to be the
// local one. gtest prints the first field that differs.
#pragma once

#include <gtest/gtest.h>

#include "connect2d/reconstruct.hpp"
#include "connect2d/sampling/sampling.hpp"

namespace connect2d::test_results {

inline void expect_same_edges(const std::vector<Edge>& a, const std::vector<Edge>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(a[i] == b[i]) << what << "[" << i << "]";
}

// `with_times`: compare the stage times too (a parsed document keeps them; a remote run does not).
inline void expect_same(const Result& a, const Result& b, bool with_times) {
  ASSERT_EQ(a.curves.size(), b.curves.size());
  for (std::size_t c = 0; c < a.curves.size(); ++c) {
    EXPECT_EQ(a.curves[c].closed, b.curves[c].closed) << "curve " << c;
    EXPECT_EQ(a.curves[c].indices, b.curves[c].indices) << "curve " << c;
  }
  EXPECT_EQ(a.uncovered, b.uncovered);
  EXPECT_EQ(a.duplicates, b.duplicates);
  const Stats& s = a.stats;
  const Stats& t = b.stats;
  EXPECT_EQ(s.points, t.points);
  EXPECT_EQ(s.distinct_points, t.distinct_points);
  EXPECT_EQ(s.triangles, t.triangles);
  EXPECT_EQ(s.hull_points, t.hull_points);
  EXPECT_EQ(s.delaunay_flips, t.delaunay_flips);
  EXPECT_EQ(s.boundary_complex_edges, t.boundary_complex_edges);
  EXPECT_EQ(s.boundary_complex_components, t.boundary_complex_components);
  EXPECT_EQ(s.pruned_edges, t.pruned_edges);
  EXPECT_EQ(s.enclosing_triangles, t.enclosing_triangles);
  EXPECT_EQ(s.inflated_triangles, t.inflated_triangles);
  EXPECT_EQ(s.sculptured_triangles, t.sculptured_triangles);
  EXPECT_EQ(s.closing_edges, t.closing_edges);
  EXPECT_EQ(s.repairs, t.repairs);
  EXPECT_EQ(s.inserted, t.inserted);
  EXPECT_EQ(s.smoothed_edges, t.smoothed_edges);
  EXPECT_EQ(s.boundary_length, t.boundary_length);  // exactly: doubles survive JSON unchanged
  EXPECT_EQ(s.engine, t.engine);
  EXPECT_EQ(s.fallback_reason, t.fallback_reason);
  if (with_times) {
    EXPECT_EQ(s.times.delaunay_ms, t.times.delaunay_ms);
    EXPECT_EQ(s.times.boundary_complex_ms, t.times.boundary_complex_ms);
    EXPECT_EQ(s.times.enclosing_boundary_ms, t.times.enclosing_boundary_ms);
    EXPECT_EQ(s.times.inflate_ms, t.times.inflate_ms);
    EXPECT_EQ(s.times.sculpture_ms, t.times.sculpture_ms);
    EXPECT_EQ(s.times.refine_ms, t.times.refine_ms);
    EXPECT_EQ(s.times.total_ms, t.times.total_ms);
  }
  ASSERT_EQ(a.stages.has_value(), b.stages.has_value());
  if (a.stages) {
    expect_same_edges(a.stages->boundary_complex, b.stages->boundary_complex, "boundary_complex");
    expect_same_edges(a.stages->enclosing_boundary, b.stages->enclosing_boundary, "enclosing_boundary");
    expect_same_edges(a.stages->inflated_boundary, b.stages->inflated_boundary, "inflated_boundary");
    expect_same_edges(a.stages->sculptured_boundary, b.stages->sculptured_boundary, "sculptured_boundary");
  }
}

inline void expect_same(const sampling::ImageReconstruction& a, const sampling::ImageReconstruction& b,
                        bool with_times) {
  const sampling::SampledImage& s = a.sampled;
  const sampling::SampledImage& t = b.sampled;
  EXPECT_EQ(s.image.width, t.image.width);
  EXPECT_EQ(s.image.height, t.image.height);
  EXPECT_EQ(s.image.channels, t.image.channels);
  EXPECT_EQ(s.image.bit_depth, t.image.bit_depth);
  EXPECT_EQ(s.image.format, t.image.format);
  EXPECT_EQ(s.method, t.method);
  EXPECT_EQ(a.mode, b.mode);
  ASSERT_EQ(s.points.size(), t.points.size());
  for (std::size_t i = 0; i < s.points.size(); ++i) EXPECT_TRUE(s.points[i] == t.points[i]) << "point " << i;
  EXPECT_EQ(s.spacing, t.spacing);
  EXPECT_EQ(s.threshold, t.threshold);
  EXPECT_EQ(s.from_alpha, t.from_alpha);
  if (s.method == sampling::Method::edges) {
    EXPECT_EQ(s.canny_low, t.canny_low);
    EXPECT_EQ(s.canny_high, t.canny_high);
  } else {
    EXPECT_EQ(s.boundaries, t.boundaries);
  }
  if (with_times) {
    EXPECT_EQ(s.times.decode_ms, t.times.decode_ms);
    EXPECT_EQ(s.times.mask_ms, t.times.mask_ms);
    EXPECT_EQ(s.times.sample_ms, t.times.sample_ms);
  }
  expect_same(a.result, b.result, with_times);
}

}  // namespace connect2d::test_results
