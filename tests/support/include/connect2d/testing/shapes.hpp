// Deterministic point-set generators for tests and benchmarks: closed curves with known ground
// truth, samplings of them (uniform, non-uniform, jittered, epsilon-sampled against the local
// feature size of section 6.2 of the paper), and unstructured workloads.
//
// Every random choice goes through Rng (splitmix64), never through std:: distributions, whose
// output differs between standard libraries: the same seed gives the same points everywhere.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "connect2d/reconstruct.hpp"
#include "connect2d/types.hpp"

namespace connect2d::testing {

// splitmix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number generators").
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  // Uniform in [0, 1), 53 random bits.
  double uniform();
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform in [0, n) for n > 0 (rejection sampling, no modulo bias).
  std::uint64_t below(std::uint64_t n);

 private:
  std::uint64_t state_;
};

// Points with the ground-truth cyclic order of the closed curve they sample: order[k] is the index
// into points of the k-th vertex along the curve, counter-clockwise (interior on the left).
struct Sample {
  std::vector<Point> points;
  std::vector<Index> order;
};

// Undirected edges with a < b, sorted, so that edge sets compare with ==.
std::vector<Edge> cycle_edges(const std::vector<Index>& cycle);
std::vector<Edge> ground_truth_edges(const Sample& sample);
// All edges of all curves of a reconstruction (closed curves include the closing edge).
std::vector<Edge> result_edges(const Result& result);

struct EdgeComparison {
  std::size_t truth = 0;    // edges in the ground truth
  std::size_t matched = 0;  // ground-truth edges present in the result
  std::size_t extra = 0;    // result edges not in the ground truth
  bool exact() const { return matched == truth && extra == 0; }
  double recall() const {
    return truth == 0 ? 1.0 : static_cast<double>(matched) / static_cast<double>(truth);
  }
};
// Both inputs sorted and normalised as cycle_edges() returns them.
EdgeComparison compare_edges(const std::vector<Edge>& truth, const std::vector<Edge>& got);
EdgeComparison compare_to_ground_truth(const Sample& sample, const Result& result);

// A closed curve, counter-clockwise, either smooth (a periodic parametric function) or a polygon.
// Positions are addressed by arc length s in [0, length()); s = 0 is the curve's start (a corner
// for polygons).
class Shape {
 public:
  // f maps t in [0, 1) onto the curve, with f(t + 1) == f(t). Arc length is tabulated on
  // `resolution` parameter steps; points returned are always exact evaluations of f.
  static Shape parametric(std::function<Point(double)> f, std::string name, std::size_t resolution = 1 << 15);
  // Vertices of a simple polygon, counter-clockwise, without repeating the first.
  static Shape polygon(std::vector<Point> vertices, std::string name);

  const std::string& name() const { return name_; }
  bool is_polygon() const { return polygon_; }
  // Polygon corners; empty for smooth curves.
  const std::vector<Point>& corners() const { return corners_; }
  double length() const { return cumulative_.back(); }
  // The point at arc length s (taken modulo length()).
  Point at_length(double s) const;

 private:
  Shape() = default;
  std::string name_;
  bool polygon_ = false;
  std::function<Point(double)> f_;
  std::vector<Point> corners_;
  std::vector<double> cumulative_;  // arc length at each tabulated parameter (or corner), closing entry last
};

// --- Smooth curves -------------------------------------------------------------------------

// Axis-aligned ellipse with semi-axes a and b, centred at the origin.
Shape ellipse(double a, double b);
inline Shape circle(double radius) {
  return ellipse(radius, radius);
}
// |x/a|^p + |y/b|^p = 1, p >= 2 (smooth), parametrised by polar angle.
Shape superellipse(double a, double b, double p);
// r(theta) = 1 + sum over harmonics k = 2..max_harmonic of (a_k cos k theta + b_k sin k theta), random
// coefficients weighted by 1/k and scaled so that their absolute values sum to `amplitude` < 1: r
// stays in [1 - amplitude, 1 + amplitude] > 0, so the curve is star-shaped about the origin and simple.
Shape blob(std::uint64_t seed, int max_harmonic = 5, double amplitude = 0.3);

// --- Sharp-cornered shapes (polygons) ------------------------------------------------------

// Axis-aligned rectangle with corner (0, 0); sampled sides are collinear runs of points.
Shape rectangle(double width, double height);
// L: a width x height bounding box with arms of the given thickness along the bottom and left sides.
Shape l_shape(double width, double height, double thickness);
// U: opening upwards, arms and base of the given thickness.
Shape u_shape(double width, double height, double thickness);
// Regular star with `spikes` outer vertices on radius `outer` and inner vertices on radius `inner`.
Shape regular_star(int spikes, double outer, double inner);
// Star with jittered angles, outer radii in [0.8, 1.2] and inner radii in [inner_min, inner_max].
Shape random_star(std::uint64_t seed, int spikes, double inner_min = 0.3, double inner_max = 0.6);
// Star-shaped simple polygon: `vertices` jittered angles with random radii in [r_min, 1].
Shape random_polygon(std::uint64_t seed, int vertices, double r_min = 0.3);
// r(theta) = 1 + amplitude sin(lobes theta): a flower with `lobes` petals (smooth).
Shape flower(int lobes, double amplitude);
// A band of the given width around the spiral r = 0.25 + pitch theta / 2 pi, `turns` turns long,
// closed by straight caps: a narrow shape whose sides come back close to one another (polygon).
Shape spiral_band(double turns, double pitch, double width);

// --- Samplings (order = identity, counter-clockwise along the curve) ------------------------

// n points equally spaced in arc length, the first at s = 0. For a polygon with n >= its corner
// count, every corner is a sample and each side gets points in proportion to its length (equal
// spacing within a side).
Sample sample_uniform(const Shape& shape, std::size_t n);
// n points whose spacing varies smoothly along the curve, the largest spacing `ratio` times the
// smallest (ratio >= 1), in `periods` cycles around the curve.
Sample sample_nonuniform(const Shape& shape, std::size_t n, double ratio, int periods = 1);
// n points at arc lengths (i + jitter * (u_i - 1/2)) * length / n, u_i uniform in [0, 1): for
// jitter in [0, 1) the curve order is kept.
Sample sample_jittered(const Shape& shape, std::size_t n, double jitter, std::uint64_t seed);

// n points at independent uniformly random arc lengths, in curve order: the spacing varies as it
// does when people click, scan or threshold along a curve (gaps from near zero to several times
// the mean).
Sample sample_random(const Shape& shape, std::size_t n, std::uint64_t seed);

// --- Epsilon sampling (Theorem 2: eps < 0.5, local non-uniformity u < 1.609) ---------------

struct EpsOptions {
  double eps = 0.4;            // target for the largest distance to a sample over LFS
  double max_ratio = 1.5;      // target for the largest ratio of adjacent edge lengths
  std::size_t dense = 32768;   // curve points used to estimate the local feature size
  std::size_t min_points = 0;  // at least this many samples (denser sampling only lowers eps)
};

struct EpsSample {
  Sample sample;
  double max_eps = 0;  // achieved: max over dense curve points x of |x, nearest sample| / LFS(x)
  double max_u = 0;    // achieved: max ratio of the lengths of adjacent ground-truth edges
  double min_lfs = 0;  // smallest estimated LFS on the curve
};

// Samples a smooth closed curve so that it is eps-sampled with bounded non-uniformity. Throws
// std::invalid_argument for polygons (their LFS is 0 at corners) and std::runtime_error when the
// targets cannot be met.
EpsSample eps_sample(const Shape& shape, const EpsOptions& options = {});

// Estimated local feature size at each point of a dense sample of a closed curve: the distance to
// the nearest circumcentre of its Delaunay triangles (the Voronoi vertices, which approximate the
// medial axis).
std::vector<double> local_feature_size(const std::vector<Point>& dense_curve);

// --- Transforms (keep `order` valid) -------------------------------------------------------

// Permutes the points with a seeded Fisher-Yates shuffle and renumbers `order` to match.
Sample shuffle(Sample sample, std::uint64_t seed);
// About the origin; factor != 0 (a negative factor is a half turn, which keeps the orientation).
Sample scale(Sample sample, double factor);
Sample translate(Sample sample, Point offset);
Sample rotate(Sample sample, double radians);
void scale(std::vector<Point>& points, double factor);
void translate(std::vector<Point>& points, Point offset);
void rotate(std::vector<Point>& points, double radians);
// Rounds every coordinate to the nearest multiple of `step` (> 0), as writing a fixed number of
// decimals or snapping to pixels does. Points may coincide afterwards.
void round_to_grid(std::vector<Point>& points, double step);

// --- Unstructured workloads ----------------------------------------------------------------

// n points uniform in the unit square [0, 1)^2.
std::vector<Point> uniform_random(std::size_t n, std::uint64_t seed);
// The integer points (x, y), 0 <= x < width, 0 <= y < height, row by row.
std::vector<Point> grid(std::size_t width, std::size_t height);
// The main workload: n jittered samples of blob(seed) scaled to radius ~1000, shuffled.
Sample dense_curve(std::size_t n, std::uint64_t seed);

// --- Checks --------------------------------------------------------------------------------

// Whether the closed polygon through `ring` (in order) is simple: no two non-adjacent sides share a
// point and adjacent sides share only their common vertex. Exact predicates, O(k^2).
bool is_simple_polygon(const std::vector<Point>& ring);
// Signed area of the closed polygon through `ring`, positive when counter-clockwise.
double signed_area(const std::vector<Point>& ring);
// The points of a sample in ground-truth order.
std::vector<Point> ordered_points(const Sample& sample);

}  // namespace connect2d::testing
