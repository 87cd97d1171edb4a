// Invariant checker for reconstruction results, used by the tests and available to callers.
#pragma once

#include <string>
#include <vector>

#include "connect2d/reconstruct.hpp"

namespace connect2d {

struct InvariantReport {
  std::vector<std::string> violations;
  bool ok() const { return violations.empty(); }
  std::string summary() const;
};

// Checks that every closed curve has at least 3 vertices and every open one (Mode::curves) at least
// 1, every vertex lies on exactly one curve (degree 2 on closed curves, 1 at the ends of open ones),
// no two curve edges cross or touch except consecutive ones at their shared vertex (exact
// predicates, O(n log n) sweep), closed curves have their interior on the left (outer loops
// counter-clockwise), and every input point is on a curve, uncovered, an outlier, or a duplicate.
InvariantReport check_invariants(const std::vector<Point>& points, const Result& result);

}  // namespace connect2d
