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
  // Draw Result::stages (BC0, enclosing, inflated and sculptured boundary) beneath the curves when
  // present.
  bool draw_stages = true;
  // Shown at the start of the caption, e.g. the input file name.
  std::string title;
  // End the caption with the total time; off, equal inputs give byte-identical pictures.
  bool show_time = true;
  // Map y downwards, as image coordinates do (x right, y down), instead of upwards.
  bool y_down = false;
  // A picture beneath the drawing, such as the image the points were sampled from: an href (a URL
  // or a data: URI) stretched over the data rectangle [background_x, background_x +
  // background_width] x [background_y, background_y + background_height], in the same mapping as
  // the points. The drawing grows to contain it. Ignored when the href is empty or the size is not
  // positive. For a picture of W x H pixels whose pixel centres are at integer coordinates, that is
  // x = y = -0.5, width W, height H (with y_down).
  std::string background_href;
  double background_x = 0;
  double background_y = 0;
  double background_width = 0;
  double background_height = 0;
};

// The points as dots, each closed curve as one closed path (id "curve-K", K its index in the
// result) over a light fill (even-odd, so holes stay empty), each open curve as an unfilled path
// from one end to the other (class "curve open", no closing segment) with its end points marked in
// the layer "curve_ends" (a one-point curve as a dot), uncovered points ringed in red, duplicates
// crossed, the stages as layered groups with ids "boundary_complex", "enclosing_boundary",
// "inflated_boundary" and "sculptured_boundary", a legend and a caption with the point count, engine and total time. The
// data's bounding box is mapped, y up, onto a canvas whose larger side is 1000 units, so that
// stroke widths follow the data extent and coordinates can be written with fixed precision
// whatever their magnitude. Linear in the size of the result.
std::string to_svg(const std::vector<Point>& points, const Result& result, const SvgOptions& options = {});

}  // namespace connect2d::io
