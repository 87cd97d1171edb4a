#include "connect2d/io/geojson.hpp"

#include <gtest/gtest.h>

#include "connect2d/io/curve_roles.hpp"
#include "test_shapes.hpp"

namespace connect2d::io {
namespace {

using testing::ring;
using testing::signed_area2;
using testing::unit_square;

std::vector<Point> ring_points(const nlohmann::json& positions) {
  std::vector<Point> out;
  for (const nlohmann::json& p : positions) out.push_back({p[0].get<double>(), p[1].get<double>()});
  return out;
}

// Two concentric sampled circles: in Mode::components an annulus, the inner circle bounding a hole.
std::vector<Point> annulus() {
  std::vector<Point> points = ring(10, 40);
  for (const Point& p : ring(5, 24, 0.1)) points.push_back(p);
  return points;
}

TEST(GeoJson, SquareIsOneClosedCounterClockwisePolygon) {
  const std::vector<Point> points = unit_square();
  const nlohmann::json g = nlohmann::json::parse(to_geojson(points, reconstruct(points)).dump());
  EXPECT_EQ(g["type"], "FeatureCollection");
  ASSERT_EQ(g["features"].size(), 1u);
  const nlohmann::json& f = g["features"][0];
  EXPECT_EQ(f["type"], "Feature");
  EXPECT_EQ(f["geometry"]["type"], "Polygon");
  EXPECT_EQ(f["properties"]["role"], "outer");
  EXPECT_EQ(f["properties"]["indices"].size(), 4u);
  const nlohmann::json& rings = f["geometry"]["coordinates"];
  ASSERT_EQ(rings.size(), 1u);
  const nlohmann::json& positions = rings[0];
  ASSERT_EQ(positions.size(), 5u);
  EXPECT_EQ(positions.front(), positions.back()) << "a GeoJSON ring repeats its first position";
  std::vector<Point> closed = ring_points(positions);
  closed.pop_back();
  EXPECT_DOUBLE_EQ(signed_area2(closed), 2.0);  // counter-clockwise, area 1
  for (std::size_t i = 0; i < 4; ++i) {
    const Index index = f["properties"]["indices"][i];
    EXPECT_EQ(closed[i], points[index]);
  }
}

TEST(GeoJson, HolesAreClockwiseInnerRingsOfTheirOuterBoundary) {
  const std::vector<Point> points = annulus();
  Options options;
  options.mode = Mode::components;
  const Result r = reconstruct(points, options);
  ASSERT_EQ(r.curves.size(), 2u);
  const nlohmann::json g = to_geojson(points, r);
  ASSERT_EQ(g["features"].size(), 1u) << "a hole is no Feature of its own, or a union would fill it";
  const nlohmann::json& f = g["features"][0];
  EXPECT_EQ(f["properties"]["role"], "outer");
  EXPECT_TRUE(f["properties"]["parent"].is_null());
  const nlohmann::json& rings = f["geometry"]["coordinates"];
  ASSERT_EQ(rings.size(), 2u);
  std::vector<Point> exterior = ring_points(rings[0]);
  std::vector<Point> hole = ring_points(rings[1]);
  EXPECT_EQ(exterior.front(), exterior.back());
  EXPECT_EQ(hole.front(), hole.back());
  exterior.pop_back();
  hole.pop_back();
  EXPECT_EQ(exterior.size(), 40u);
  EXPECT_EQ(hole.size(), 24u);
  EXPECT_GT(signed_area2(exterior), 0);
  EXPECT_LT(signed_area2(hole), 0);
  const nlohmann::json& h = f["properties"]["holes"];
  ASSERT_EQ(h.size(), 1u);
  EXPECT_NE(h[0]["curve"], f["properties"]["curve"]);
  for (std::size_t i = 0; i < hole.size(); ++i) EXPECT_EQ(hole[i], points[h[0]["indices"][i].get<Index>()]);
}

// Squares given as a parsed result may hold, each wound the wrong way: 0 around 1 and 2 (holes),
// 3 an island in 1, 4 beside them all.
struct NestedSquares {
  std::vector<Point> points;
  Result result;
};

NestedSquares nested_squares() {
  NestedSquares n;
  auto square = [&](double x, double y, double side) {
    const auto first = static_cast<Index>(n.points.size());
    for (const Point& p : {Point{x, y}, Point{x, y + side}, Point{x + side, y + side}, Point{x + side, y}}) {
      n.points.push_back(p);
    }
    n.result.curves.push_back({{first, first + 1, first + 2, first + 3}, true});
  };
  square(0, 0, 20);
  square(2, 2, 8);
  square(12, 2, 6);
  square(4, 4, 2);
  square(30, 0, 5);
  return n;
}

TEST(GeoJson, EachOuterBoundaryIsOnePolygonWithTheHolesDirectlyInIt) {
  const NestedSquares n = nested_squares();
  const nlohmann::json g = nlohmann::json::parse(to_geojson(n.points, n.result).dump());
  ASSERT_EQ(g["features"].size(), 3u);
  const std::vector<int> curves = {g["features"][0]["properties"]["curve"], g["features"][1]["properties"]["curve"],
                                   g["features"][2]["properties"]["curve"]};
  EXPECT_EQ(curves, (std::vector<int>{0, 3, 4}));
  const nlohmann::json& outer = g["features"][0];
  EXPECT_EQ(outer["geometry"]["coordinates"].size(), 3u);
  EXPECT_EQ(outer["properties"]["holes"][0]["curve"], 1);
  EXPECT_EQ(outer["properties"]["holes"][1]["curve"], 2);
  EXPECT_EQ(g["features"][1]["properties"]["parent"], 1) << "the island lies in hole 1";
  EXPECT_EQ(g["features"][1]["geometry"]["coordinates"].size(), 1u);
  EXPECT_TRUE(g["features"][2]["properties"]["parent"].is_null());
  for (const nlohmann::json& f : g["features"]) {
    const nlohmann::json& rings = f["geometry"]["coordinates"];
    for (std::size_t k = 0; k < rings.size(); ++k) {
      std::vector<Point> ring = ring_points(rings[k]);
      ring.pop_back();
      if (k == 0) {
        EXPECT_GT(signed_area2(ring), 0) << "exterior counter-clockwise as written";
      } else {
        EXPECT_LT(signed_area2(ring), 0) << "hole clockwise as written";
      }
      const nlohmann::json& indices = k == 0 ? f["properties"]["indices"] : f["properties"]["holes"][k - 1]["indices"];
      for (std::size_t i = 0; i < ring.size(); ++i) EXPECT_EQ(ring[i], n.points[indices[i].get<Index>()]);
    }
  }
}

TEST(GeoJson, UncoveredPointsAsMultiPoint) {
  const std::vector<Point> points = {{0, 0}, {4, 0}, {0, 4}, {1, 1}};
  Result r;
  r.curves.push_back({{0, 1, 2}, true});
  r.uncovered = {3};
  const nlohmann::json g = to_geojson(points, r);
  ASSERT_EQ(g["features"].size(), 2u);
  const nlohmann::json& u = g["features"][1];
  EXPECT_EQ(u["geometry"]["type"], "MultiPoint");
  EXPECT_EQ(u["geometry"]["coordinates"], nlohmann::json::parse("[[1.0, 1.0]]"));
  EXPECT_EQ(u["properties"]["role"], "uncovered");
}

TEST(GeoJson, OutliersAsTheirOwnMultiPoint) {
  const std::vector<Point> points = {{0, 0}, {4, 0}, {0, 4}, {1, 1}, {30, 40}, {-20, 5}};
  Result r;
  r.curves.push_back({{0, 1, 2}, true});
  r.uncovered = {3};
  r.outliers = {4, 5};
  const nlohmann::json g = to_geojson(points, r);
  ASSERT_EQ(g["features"].size(), 3u);
  EXPECT_EQ(g["features"][1]["properties"]["role"], "uncovered");
  const nlohmann::json& o = g["features"][2];
  EXPECT_EQ(o["geometry"]["type"], "MultiPoint");
  EXPECT_EQ(o["geometry"]["coordinates"], nlohmann::json::parse("[[30.0, 40.0], [-20.0, 5.0]]"));
  EXPECT_EQ(o["properties"]["role"], "outliers");
  EXPECT_EQ(o["properties"]["indices"], nlohmann::json::parse("[4, 5]"));
}

// A closed triangle, a stroke of three points beside it, a stroke of two and an isolated point, as
// Mode::curves gives them.
TEST(GeoJson, OpenCurvesAreLineStringsAndPoints) {
  const std::vector<Point> points = {{0, 0}, {4, 0}, {0, 4}, {10, 0}, {12, 1}, {14, 0}, {20, 5}, {21, 5}, {30, 30}};
  Result r;
  r.curves.push_back({{0, 1, 2}, true});
  r.curves.push_back({{3, 4, 5}, false});
  r.curves.push_back({{7, 6}, false});
  r.curves.push_back({{8}, false});
  const nlohmann::json g = nlohmann::json::parse(to_geojson(points, r).dump());
  ASSERT_EQ(g["features"].size(), 4u);

  const nlohmann::json& closed = g["features"][0];
  EXPECT_EQ(closed["geometry"]["type"], "Polygon");
  EXPECT_EQ(closed["properties"],
            nlohmann::json::parse(R"({"indices": [0, 1, 2], "role": "outer", "curve": 0, "holes": [], "parent": null})"))
      << "open curves do not count as nesting";

  const nlohmann::json& stroke = g["features"][1];
  EXPECT_EQ(stroke["type"], "Feature");
  EXPECT_EQ(stroke["geometry"]["type"], "LineString");
  EXPECT_EQ(stroke["geometry"]["coordinates"], nlohmann::json::parse("[[10.0, 0.0], [12.0, 1.0], [14.0, 0.0]]"))
      << "from one end to the other, without repeating the first position";
  EXPECT_EQ(stroke["properties"],
            nlohmann::json::parse(R"({"indices": [3, 4, 5], "role": "open", "curve": 1, "closed": false})"));

  const nlohmann::json& segment = g["features"][2];
  EXPECT_EQ(segment["geometry"]["type"], "LineString");
  EXPECT_EQ(segment["geometry"]["coordinates"], nlohmann::json::parse("[[21.0, 5.0], [20.0, 5.0]]"));
  EXPECT_EQ(segment["properties"]["indices"], nlohmann::json::parse("[7, 6]"));

  const nlohmann::json& lone = g["features"][3];
  EXPECT_EQ(lone["geometry"], nlohmann::json::parse(R"({"type": "Point", "coordinates": [30.0, 30.0]})"))
      << "RFC 7946 wants two positions in a LineString";
  EXPECT_EQ(lone["properties"],
            nlohmann::json::parse(R"({"indices": [8], "role": "open", "curve": 3, "closed": false})"));
}

// Coordinates are written as the shortest decimals that read back as the same doubles, with no
// detour through float (which would turn 0.1 into 0.10000000149011612).
TEST(GeoJson, CoordinatesRoundTripInTheirShortestForm) {
  const std::vector<Point> points = {{0.1, 1.0 / 3}, {128.5, 1e-300}, {-2.5e300, 0.30000000000000004}};
  Result r;
  r.curves.push_back({{0, 1, 2}, true});
  const std::string text = to_geojson(points, r).dump();
  for (const char* written : {"0.1,", "0.3333333333333333]", "128.5,", "1e-300]", "-2.5e+300,", "0.30000000000000004]"}) {
    EXPECT_NE(text.find(written), std::string::npos) << written << " in " << text;
  }
  const nlohmann::json g = nlohmann::json::parse(text);
  std::vector<Point> ring = ring_points(g["features"][0]["geometry"]["coordinates"][0]);
  ring.pop_back();
  for (std::size_t i = 0; i < ring.size(); ++i) {
    EXPECT_EQ(ring[i], points[g["features"][0]["properties"]["indices"][i].get<Index>()]);
  }
}

TEST(GeoJson, OpenCurveWithoutPointsHasNoGeometry) {
  const std::vector<Point> points = unit_square();
  Result r;
  r.curves.push_back({{}, false});
  const nlohmann::json g = to_geojson(points, r);
  ASSERT_EQ(g["features"].size(), 1u);
  EXPECT_TRUE(g["features"][0]["geometry"].is_null());
  EXPECT_EQ(g["features"][0]["properties"]["role"], "open");
}

// An open curve bounds nothing. The stroke between the two squares crosses the ray from the inner
// square's first vertex; counted as an edge, it would make the hole an outer boundary.
TEST(CurveRoles, OpenCurvesDoNotCountAsNesting) {
  const std::vector<Point> points = {{0, 0}, {9, 0}, {9, 9}, {0, 9}, {3, 3},  {3, 6},
                                     {6, 6}, {6, 3}, {7, 1}, {7.5, 4}, {7, 8}, {4.5, 4.5}};
  const std::vector<Curve> curves = {
      {{0, 1, 2, 3}, true}, {{4, 5, 6, 7}, true}, {{8, 9, 10}, false}, {{11}, false}};
  EXPECT_EQ(curve_roles(points, curves),
            (std::vector<CurveRole>{CurveRole::outer, CurveRole::hole, CurveRole::open, CurveRole::open}));
}

TEST(CurveRoles, NestingParity) {
  // Three nested squares and one beside them: depth 0, 1, 2 and 0.
  const std::vector<Point> points = {{0, 0},  {9, 0},  {9, 9},  {0, 9},  {1, 1},   {1, 8},
                                     {8, 8},  {8, 1},  {2, 2},  {7, 2},  {7, 7},   {2, 7},
                                     {20, 0}, {22, 0}, {22, 2}, {20, 2}, {30, 30}, {31, 30}};
  const std::vector<Curve> curves = {{{0, 1, 2, 3}, true},
                                     {{4, 5, 6, 7}, true},
                                     {{8, 9, 10, 11}, true},
                                     {{12, 13, 14, 15}, true},
                                     {{16, 17}, false}};
  EXPECT_EQ(curve_roles(points, curves),
            (std::vector<CurveRole>{CurveRole::outer, CurveRole::hole, CurveRole::outer, CurveRole::outer,
                                    CurveRole::open}));
}

TEST(CurveRoles, EnclosingCurveIsTheOneDirectlyAround) {
  const NestedSquares n = nested_squares();
  std::vector<Curve> curves = n.result.curves;
  curves.push_back({{0, 5}, false});
  const std::vector<std::optional<std::uint32_t>> expected = {std::nullopt, 0u, 0u, 1u, std::nullopt, std::nullopt};
  EXPECT_EQ(enclosing_curves(n.points, curves), expected);
  EXPECT_EQ(curve_roles(n.points, curves),
            (std::vector<CurveRole>{CurveRole::outer, CurveRole::hole, CurveRole::hole, CurveRole::outer,
                                    CurveRole::outer, CurveRole::open}));
}

TEST(CurveRoles, VertexLevelWithOtherVertices) {
  // The inner triangle's first vertex is at the height of the outer polygon's vertices: the
  // half-open crossing rule must count each of them once.
  const std::vector<Point> points = {{0, 0}, {10, 0}, {10, 5}, {10, 10}, {0, 10},
                                     {0, 5}, {5, 5},  {6, 4},  {6, 6}};
  const std::vector<Curve> curves = {{{0, 1, 2, 3, 4, 5}, true}, {{6, 7, 8}, true}};
  EXPECT_EQ(curve_roles(points, curves), (std::vector<CurveRole>{CurveRole::outer, CurveRole::hole}));
}

}  // namespace
}  // namespace connect2d::io
