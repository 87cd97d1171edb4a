// Stray points: samples far from every curve, such as scanning, clicking or a detector scatters a
// few percent of. Every point must be on a curve, so a stray point pulls a closed curve out to it
// and back, and a few of them can turn a whole boundary into a ladder of chords. With noise
// handling on (Options::noise), reconstruct() finds them first and lists them in Result::outliers
// instead of putting them on a curve.
//
// Three tests, so that sampling density may vary along and between curves and random positions
// along a curve (with their chance gaps and clusters) are not taken for strays:
// 1. Isolation: a candidate's second-nearest neighbour is more than `ratio` times as far as it is
//    for the points around it (the second smallest of the same distance over its Delaunay
//    neighbours, the lower quartile of six). Points on a curve have their two nearest neighbours on it, at the spacing; a
//    stray point has neighbours on a curve, at that curve's spacing. Points in a chance gap of
//    random samples pass this test too.
// 2. Detour: the path through the candidate from its two nearest neighbours that are not
//    candidates, a and b, is longer than |ab| by more than `detour` times the spacing there (the
//    larger of |ab| and the second-nearest-neighbour distances of a and b). A point in a gap of
//    the samples lies between its neighbours along the curve. Cheap, and enough to leave the
//    curves of samples without strays as they are at no further cost.
// 3. Distance from the curves: the suspects that are more than `reach` times the local spacing
//    (the median curve edge around the nearest curve point) from every point of the curves found
//    without them. This costs a reconstruction, and runs only when there are suspects.
// reconstruct() runs them in rounds, up to three, on the points left: a stray point next to
// another one stands out only once that one is out. On seeded curves (blobs, flowers, stars,
// spiral bands; 50 to 5,000 random positions, with noise) with 0 to 3% of stray points thrown
// anywhere in the bounding box, they find most of those farther than 5 spacings from the curve
// and take very few points of the curves for strays; none on the public benchmark sets
// (tests/quality/outliers_test.cpp prints the figures).
#pragma once

#include <vector>

#include "connect2d/triangulation.hpp"
#include "connect2d/types.hpp"

namespace connect2d {

struct OutlierOptions {
  double ratio = 10;  // isolation against the points around, for candidates
  double detour = 0;  // in local spacings, for suspects
  double reach = 8;   // distance from the curves in local spacings, for outliers
  double floor = 0;   // and never nearer than this to the curves, in input units (a noise scale times 4)
};

// The suspects among the triangulated points of `t` (tests 1 and 2; ascending input indices).
// O(n), in two sweeps over the triangles; `scratch` holds one number per point (kept by the caller, so that it is freed with the
// rest of its work).
std::vector<Index> suspects(const Triangulation& t, const std::vector<Point>& points, const OutlierOptions& options,
                            std::vector<double>& scratch);

// Whether any of `suspected` stands out of `curves` (curves through every point, suspects
// included): the curve leaves the line between its neighbours there by more than 3 local spacings
// (the median edge length within 8 places), or runs to it along edges longer than 3 spacings that
// turn by more than 45 degrees from the curve on either side (a rung of a ladder of chords). A point
// in a chance gap of the samples does neither. O(n).
bool stands_out(const std::vector<Point>& points, const std::vector<Curve>& curves, const std::vector<Index>& suspected);

// Whether any of `suspected` may pass test 3, judged from `curves`, the curves through every
// point (suspects included), without the reconstruction test 3 costs: a suspect may be far when
// its nearest Delaunay neighbour that is not a suspect is farther than 3/8 of `reach` times the
// median curve edge within 8 places of that neighbour (and than `floor`), or has no such
// neighbour. A stray point far from the curves is far from every point of them; in a chance cluster
// of random samples, or points scattered over an area, none is. O(n).
bool may_be_far(const Triangulation& t, const std::vector<Point>& points, const std::vector<Curve>& curves,
                const std::vector<Index>& suspected, const OutlierOptions& options = {});

// For each of `queries`, whether it is far from the curves of `points` (test 3): farther from its
// nearest point (found by a greedy walk over `t`, the triangulation of `points`, from `starts`,
// one per query) than `reach` times the local spacing there (the median length of the curve edges
// within 8 places; twice the distance to the nearest neighbour for a point on no curve) and than
// `floor`. O(n + total walk), the walks short when each starts near its query.
std::vector<bool> far_from_curves(const Triangulation& t, const std::vector<Point>& points,
                                  const std::vector<Curve>& curves, const std::vector<Point>& queries,
                                  const std::vector<Index>& starts, const OutlierOptions& options = {});

}  // namespace connect2d
