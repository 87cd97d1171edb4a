// A self-contained SVG picture of a reconstruction, for looking at results and debugging stages.
#pragma once

#include <string>
#include <vector>

#include "connect2d/reconstruct.hpp"

namespace connect2d::io {

struct SvgOptions {
  // Rendered width in pixels; the height follows the aspect ratio of the points.
  double width_px = 800;
  // Empty space around the points, as a fraction of their larger extent.
  double margin = 0.04;
  bool draw_points = true;
  // Draw Result::stages (BC0, enclosing and inflated boundary) beneath the curves when present.
  bool draw_stages = true;
  // Shown at the start of the caption, e.g. the input file name.
  std::string title;
};

// The points as dots, each curve as one closed path (id "curve-K", K its index in the result)
// over a light fill (even-odd, so holes stay empty), uncovered points ringed in red, duplicates
// crossed, the stages as layered groups with ids "boundary_complex", "enclosing_boundary" and
// "inflated_boundary", a legend and a caption with the point count, engine and total time. The
// data's bounding box is mapped, y up, onto a canvas whose larger side is 1000 units, so that
// stroke widths follow the data extent and coordinates can be written with fixed precision
// whatever their magnitude. Linear in the size of the result.
std::string to_svg(const std::vector<Point>& points, const Result& result, const SvgOptions& options = {});

}  // namespace connect2d::io
