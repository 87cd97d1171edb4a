#include "connect2d/io/svg.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_shapes.hpp"

namespace connect2d::io {
namespace {

using testing::ring;
using testing::unit_square;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

// Elements open and close in order (a structural check, not a full XML parser).
bool tags_balanced(const std::string& svg) {
  std::vector<std::string> open;
  for (std::size_t at = svg.find('<'); at != std::string::npos; at = svg.find('<', at + 1)) {
    const std::size_t end = svg.find('>', at);
    if (end == std::string::npos) return false;
    const std::string tag = svg.substr(at + 1, end - at - 1);
    if (tag.empty()) return false;
    if (tag[0] == '/') {
      if (open.empty() || open.back() != tag.substr(1)) return false;
      open.pop_back();
    } else if (tag.back() != '/') {
      open.push_back(tag.substr(0, tag.find_first_of(" \n")));
    }
  }
  return open.empty();
}

TEST(Svg, BasicStructure) {
  const std::vector<Point> points = unit_square();
  const std::string svg = to_svg(points, reconstruct(points));
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("viewBox=\""), std::string::npos);
  EXPECT_NE(svg.find("xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  EXPECT_EQ(count(svg, "class=\"curve\""), 1u);
  EXPECT_NE(svg.find("id=\"points\""), std::string::npos);
  EXPECT_NE(svg.find("id=\"caption\""), std::string::npos);
  EXPECT_NE(svg.find("4 points"), std::string::npos);
  EXPECT_TRUE(tags_balanced(svg));
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
}

TEST(Svg, CaptionTimeOnlyWhenAskedFor) {
  const std::vector<Point> points = unit_square();
  Result r = reconstruct(points);
  r.stats.times.total_ms = 12.5;
  EXPECT_NE(to_svg(points, r).find(" ms</text>"), std::string::npos);
  SvgOptions untimed;
  untimed.show_time = false;
  const std::string a = to_svg(points, r, untimed);
  EXPECT_EQ(a.find(" ms</text>"), std::string::npos);
  r.stats.times.total_ms = 99.0;
  EXPECT_EQ(to_svg(points, r, untimed), a);
}

TEST(Svg, OnePathPerCurve) {
  std::vector<Point> points = ring(10, 40);
  for (const Point& p : ring(5, 24, 0.1)) points.push_back(p);
  Options options;
  options.mode = Mode::components;
  const Result r = reconstruct(points, options);
  ASSERT_EQ(r.curves.size(), 2u);
  const std::string svg = to_svg(points, r);
  EXPECT_EQ(count(svg, "class=\"curve\""), 2u);
  EXPECT_TRUE(tags_balanced(svg));
}

TEST(Svg, StageLayersWhenPresent) {
  const std::vector<Point> points = ring(3, 30);
  Options options;
  options.stages = true;
  const Result r = reconstruct(points, options);
  const std::string svg = to_svg(points, r);
  for (const char* id : {"boundary_complex", "enclosing_boundary", "inflated_boundary", "sculptured_boundary"}) {
    EXPECT_EQ(count(svg, std::string("<g id=\"") + id + "\""), 1u) << id;
  }
  EXPECT_LT(svg.find("id=\"boundary_complex\""), svg.find("id=\"curves\""))
      << "stages are drawn beneath the curve";
  EXPECT_NE(svg.find("id=\"legend\""), std::string::npos);
  EXPECT_TRUE(tags_balanced(svg));

  SvgOptions no_stages;
  no_stages.draw_stages = false;
  EXPECT_EQ(to_svg(points, r, no_stages).find("boundary_complex"), std::string::npos);
  EXPECT_EQ(to_svg(points, reconstruct(points)).find("boundary_complex"), std::string::npos);
}

TEST(Svg, UncoveredAndDuplicatesMarked) {
  const std::vector<Point> points = {{0, 0}, {4, 0}, {0, 4}, {1, 1}, {4, 0}};
  Result r;
  r.curves.push_back({{0, 1, 2}, true});
  r.uncovered = {3};
  r.duplicates = {{4, 1}};
  r.stats.points = 5;
  const std::string svg = to_svg(points, r);
  const std::size_t layer = svg.find("<g id=\"uncovered\"");
  ASSERT_NE(layer, std::string::npos);
  EXPECT_EQ(count(svg.substr(layer, svg.find("</g>", layer) - layer), "<circle"), 1u);
  EXPECT_NE(svg.find("id=\"duplicates\""), std::string::npos);
  EXPECT_TRUE(tags_balanced(svg));
}

TEST(Svg, OutliersRingedInTheirOwnLayerAndCounted) {
  const std::vector<Point> points = {{0, 0}, {4, 0}, {0, 4}, {30, 40}, {-20, 5}};
  Result r;
  r.curves.push_back({{0, 1, 2}, true});
  r.outliers = {3, 4};
  r.stats.points = 5;
  const std::string svg = to_svg(points, r);
  const std::size_t layer = svg.find("<g id=\"outliers\"");
  ASSERT_NE(layer, std::string::npos);
  EXPECT_EQ(count(svg.substr(layer, svg.find("</g>", layer) - layer), "<circle"), 2u);
  EXPECT_NE(svg.find("2 outliers"), std::string::npos);
  EXPECT_EQ(svg.find("id=\"uncovered\""), std::string::npos);
  EXPECT_TRUE(tags_balanced(svg));
}

TEST(Svg, YAxisPointsUp) {
  // The point with the larger y must be drawn higher, that is with a smaller SVG y.
  const std::vector<Point> points = {{0, 0}, {1, 0}, {0, 100}};
  Result r;
  r.curves.push_back({{0, 1, 2}, true});
  const std::string svg = to_svg(points, r);
  const std::size_t at = svg.find("class=\"curve\"");
  const std::size_t d = svg.find("d=\"M", at) + 4;
  const std::string path = svg.substr(d, svg.find('"', d) - d);
  double x0, y0, x1, y1, x2, y2;
  ASSERT_EQ(std::sscanf(path.c_str(), "%lf %lf %lf %lf %lf %lf", &x0, &y0, &x1, &y1, &x2, &y2), 6) << path;
  EXPECT_EQ(y0, y1);
  EXPECT_LT(y2, y0);
  EXPECT_LT(x0, x1);
}

// The path data of the element with id `id` in <defs>.
std::string path_data(const std::string& svg, const std::string& id) {
  const std::size_t at = svg.find("<path id=\"" + id + "\"");
  if (at == std::string::npos) return "(no " + id + ")";
  const std::size_t d = svg.find(" d=\"", at) + 4;
  return svg.substr(d, svg.find('"', d) - d);
}

// The text of the layer <g id="`id`" ...> ... </g>; empty when there is none.
std::string layer(const std::string& svg, const std::string& id) {
  const std::size_t at = svg.find("<g id=\"" + id + "\"");
  if (at == std::string::npos) return "";
  return svg.substr(at, svg.find("</g>", at) - at);
}

// A closed triangle, a stroke of three points and an isolated point, as Mode::curves gives them.
Result triangle_stroke_and_point() {
  Result r;
  r.curves.push_back({{0, 1, 2}, true});
  r.curves.push_back({{3, 4, 5}, false});
  r.curves.push_back({{6}, false});
  r.stats.points = 7;
  r.stats.boundary_length = 12 + 4 * std::sqrt(2.0) + 2 * std::sqrt(5.0);
  return r;
}

const std::vector<Point> kTriangleStrokeAndPoint = {{0, 0}, {4, 0}, {0, 4}, {6, 0}, {7, 2}, {8, 0}, {3, 6}};

TEST(Svg, OpenCurvesAreStrokesWithoutFillOrClosingSegment) {
  const std::string svg = to_svg(kTriangleStrokeAndPoint, triangle_stroke_and_point());
  EXPECT_TRUE(tags_balanced(svg));
  EXPECT_EQ(count(svg, "class=\"curve\""), 1u);
  EXPECT_EQ(count(svg, "class=\"curve open\""), 2u);

  EXPECT_EQ(path_data(svg, "curve-0").back(), 'Z');
  const std::string stroke = path_data(svg, "curve-1");
  EXPECT_EQ(stroke.find('Z'), std::string::npos) << stroke;
  EXPECT_EQ(stroke.rfind('M'), 0u) << "one subpath from one end to the other: " << stroke;
  double x[3], y[3];
  ASSERT_EQ(std::sscanf(stroke.c_str(), "M%lf %lf %lf %lf %lf %lf", &x[0], &y[0], &x[1], &y[1], &x[2], &y[2]), 6)
      << stroke;
  EXPECT_LT(x[0], x[1]);
  EXPECT_LT(x[1], x[2]);
  EXPECT_LT(y[1], y[0]) << "the middle point is the highest";
  EXPECT_EQ(path_data(svg, "curve-2").substr(path_data(svg, "curve-2").size() - 2), "h0")
      << "a one-point curve is a dot";

  // The only closed curve is the fill; the strokes are not in it.
  const std::string fill = layer(svg, "fill");
  ASSERT_FALSE(fill.empty());
  EXPECT_NE(fill.find("#curve-0"), std::string::npos);
  EXPECT_EQ(fill.find("#curve-1"), std::string::npos);
  EXPECT_EQ(fill.find("#curve-2"), std::string::npos);
  const std::string curves = layer(svg, "curves");
  for (const char* ref : {"#curve-0", "#curve-1", "#curve-2"}) EXPECT_NE(curves.find(ref), std::string::npos) << ref;
  EXPECT_NE(svg.find("3 curves (2 open)"), std::string::npos);
}

TEST(Svg, EndsOfOpenCurvesAreMarked) {
  const std::string svg = to_svg(kTriangleStrokeAndPoint, triangle_stroke_and_point());
  const std::string ends = layer(svg, "curve_ends");
  ASSERT_FALSE(ends.empty());
  EXPECT_EQ(count(ends, "h0"), 3u) << "two ends of the stroke and the isolated point";
  // The marks sit on the first and the last vertex of the stroke and on the point, not on the
  // stroke's middle vertex or the triangle.
  const std::string stroke = path_data(svg, "curve-1");
  const std::string first = stroke.substr(1, stroke.find(' ', stroke.find(' ') + 1) - 1);
  const std::string last = stroke.substr(stroke.rfind(' ', stroke.rfind(' ') - 1) + 1);
  const std::string lone = path_data(svg, "curve-2");
  EXPECT_NE(ends.find("M" + first + "h0"), std::string::npos) << ends;
  EXPECT_NE(ends.find("M" + last + "h0"), std::string::npos) << ends;
  EXPECT_NE(ends.find(lone), std::string::npos) << ends;
  EXPECT_NE(svg.find("end of an open curve"), std::string::npos) << "named in the legend";
  EXPECT_LT(svg.find("id=\"curve_ends\""), svg.find("id=\"points\"")) << "the input points stay on top";

  Result closed_only;
  closed_only.curves.push_back({{0, 1, 2}, true});
  EXPECT_TRUE(layer(to_svg(kTriangleStrokeAndPoint, closed_only), "curve_ends").empty());
}

TEST(Svg, SeveralClosedCurvesFillWithoutTheOpenOnes) {
  const std::vector<Point> points = {{0, 0}, {4, 0}, {0, 4}, {10, 0}, {14, 0}, {10, 4}, {20, 0}, {22, 1}};
  Result r;
  r.curves.push_back({{0, 1, 2}, true});
  r.curves.push_back({{6, 7}, false});
  r.curves.push_back({{3, 4, 5}, true});
  const std::string svg = to_svg(points, r);
  const std::string fill = layer(svg, "fill");
  EXPECT_EQ(count(fill, "M"), 2u) << fill;
  EXPECT_EQ(count(fill, "Z"), 2u) << fill;
  EXPECT_EQ(fill.find(path_data(svg, "curve-1")), std::string::npos) << "the stroke is not filled";
}

TEST(Svg, TitleIsEscaped) {
  const std::vector<Point> points = unit_square();
  SvgOptions options;
  options.title = "a<b>&\"c\".txt";
  const std::string svg = to_svg(points, reconstruct(points), options);
  EXPECT_NE(svg.find("a&lt;b&gt;&amp;&quot;c&quot;.txt"), std::string::npos);
  EXPECT_TRUE(tags_balanced(svg));
}

TEST(Svg, HugeAndTinyCoordinates) {
  // Canvas coordinates keep the output small and finite whatever the magnitude of the data.
  for (double scale : {1e-300, 1e300}) {
    std::vector<Point> points = unit_square();
    for (Point& p : points) p = {p.x * scale + 3 * scale, p.y * scale};
    Result r;
    r.curves.push_back({{0, 1, 2, 3}, true});
    r.stats.boundary_length = 4 * scale;
    const std::string svg = to_svg(points, r);
    EXPECT_LT(svg.size(), 8000u) << scale;
    EXPECT_EQ(svg.find("nan"), std::string::npos);
    EXPECT_EQ(svg.find("inf"), std::string::npos);
  }
}

}  // namespace
}  // namespace connect2d::io
