#include "connect2d/io/json.hpp"

#include <set>
#include <string>

#include <gtest/gtest.h>

#include "test_shapes.hpp"

namespace connect2d::io {
namespace {

using testing::signed_area2;
using testing::unit_square;

std::set<std::string> keys_of(const nlohmann::json& object) {
  std::set<std::string> out;
  for (const auto& item : object.items()) out.insert(item.key());
  return out;
}

TEST(ResultJson, TopLevelKeys) {
  const nlohmann::json j = to_json(reconstruct(unit_square()), false);
  EXPECT_EQ(keys_of(j), (std::set<std::string>{"curves", "uncovered", "outliers", "duplicates", "stats"}));
}

TEST(ResultJson, SquareRoundTrip) {
  const std::vector<Point> points = unit_square();
  const nlohmann::json j = nlohmann::json::parse(to_json(reconstruct(points), false).dump());
  ASSERT_EQ(j["curves"].size(), 1u);
  const nlohmann::json& curve = j["curves"][0];
  EXPECT_EQ(curve["closed"], true);
  const std::vector<Index> indices = curve["indices"].get<std::vector<Index>>();
  ASSERT_EQ(indices.size(), 4u);
  EXPECT_EQ(std::set<Index>(indices.begin(), indices.end()), (std::set<Index>{0, 1, 2, 3}));
  std::vector<Point> ring;
  for (Index i : indices) ring.push_back(points[i]);
  EXPECT_GT(signed_area2(ring), 0) << "outer boundary must run counter-clockwise";
  EXPECT_TRUE(j["uncovered"].empty());
  EXPECT_TRUE(j["duplicates"].empty());
}

// With the points: every curve's role and the curve directly around it. An outer square with a
// square hole that holds an island, a second object beside them, and an open stroke.
TEST(ResultJson, RolesAndParentsWithThePoints) {
  const std::vector<Point> points = {{0, 0},  {10, 0}, {10, 10}, {0, 10},  // 0: outer
                                     {2, 2},  {2, 8},  {8, 8},   {8, 2},   // 1: hole (clockwise)
                                     {4, 4},  {6, 4},  {6, 6},   {4, 6},   // 2: island in the hole
                                     {20, 0}, {24, 0}, {22, 3},            // 3: another object
                                     {30, 0}, {31, 1}};                     // 4: a stroke
  Result r;
  r.curves = {{{0, 1, 2, 3}, true}, {{4, 5, 6, 7}, true}, {{8, 9, 10, 11}, true}, {{12, 13, 14}, true},
              {{15, 16}, false}};
  r.stats.points = points.size();
  const nlohmann::json j = nlohmann::json::parse(to_json(points, r, false, false).dump());
  const char* roles[] = {"outer", "hole", "outer", "outer", "open"};
  const nlohmann::json parents[] = {nullptr, 0, 1, nullptr, nullptr};
  ASSERT_EQ(j["curves"].size(), 5u);
  for (std::size_t c = 0; c < 5; ++c) {
    EXPECT_EQ(j["curves"][c]["role"], roles[c]) << c;
    EXPECT_EQ(j["curves"][c]["parent"], parents[c]) << c;
    EXPECT_EQ(j["curves"][c]["indices"], r.curves[c].indices) << c;
  }
  // Everything else as without the points; read back, the same document again.
  nlohmann::json plain = j;
  for (nlohmann::json& c : plain["curves"]) {
    c.erase("role");
    c.erase("parent");
  }
  EXPECT_EQ(plain, to_json(r, false, false));
  EXPECT_EQ(to_json(points, result_from_json(j, points.size()), false, false), j);
}

TEST(ResultJson, Stats) {
  const Result r = reconstruct(unit_square());
  const nlohmann::json s = to_json(r, false)["stats"];
  EXPECT_EQ(keys_of(s),
            (std::set<std::string>{"points", "distinct_points", "triangles", "hull_points", "delaunay_flips",
                                   "boundary_complex_edges", "boundary_complex_components", "pruned_edges",
                                   "closing_edges", "enclosing_triangles", "inflated_triangles",
                                   "sculptured_triangles", "repairs", "inserted", "smoothed_edges", "joined_holes", "outliers", "open_curves",
                                   "replaced_curves", "boundary_length", "engine", "times_ms"}));
  EXPECT_EQ(s["points"], 4);
  EXPECT_EQ(s["triangles"], 2);
  EXPECT_DOUBLE_EQ(s["boundary_length"].get<double>(), 4.0);
  EXPECT_EQ(s["engine"], to_string(r.stats.engine));
  EXPECT_EQ(keys_of(s["times_ms"]),
            (std::set<std::string>{"delaunay", "boundary_complex", "enclosing_boundary", "inflate",
                                   "sculpture", "repair", "curves", "total"}));
}

TEST(ResultJson, WithoutTimesEqualInputsGiveEqualBytes) {
  const std::vector<Point> points = unit_square();
  const nlohmann::json a = to_json(reconstruct(points), false, false);
  EXPECT_FALSE(a["stats"].contains("times_ms"));
  EXPECT_EQ(a["stats"]["points"], 4);
  EXPECT_EQ(a.dump(), to_json(reconstruct(points), false, false).dump());
  EXPECT_TRUE(to_json(reconstruct(points), false, true)["stats"].contains("times_ms"));
}

TEST(ResultJson, FallbackReasonOnlyWhenPresent) {
  Result r;
  EXPECT_FALSE(to_json(r, false)["stats"].contains("fallback_reason"));
  r.stats.fallback_reason = "subdiv2d failed its checks";
  EXPECT_EQ(to_json(r, false)["stats"]["fallback_reason"], "subdiv2d failed its checks");
}

TEST(ResultJson, Duplicates) {
  const nlohmann::json j = to_json(reconstruct({{0, 0}, {1, 0}, {0, 0}, {1, 1}, {0, 1}, {1, 0}}), false);
  EXPECT_EQ(j["duplicates"], nlohmann::json::parse("[[2, 0], [5, 1]]"));
}

TEST(ResultJson, StagesOnlyWhenKeptAndRequested) {
  Options with;
  with.stages = true;
  const Result r = reconstruct(unit_square(), with);
  EXPECT_FALSE(to_json(r, false).contains("stages"));
  EXPECT_FALSE(to_json(reconstruct(unit_square()), true).contains("stages"));
  const nlohmann::json stages = to_json(r, true)["stages"];
  EXPECT_EQ(keys_of(stages),
            (std::set<std::string>{"boundary_complex", "enclosing_boundary", "inflated_boundary",
                                   "sculptured_boundary"}));
  ASSERT_EQ(stages["boundary_complex"].size(), r.stages->boundary_complex.size());
  for (const nlohmann::json& e : stages["boundary_complex"]) {
    ASSERT_TRUE(e.is_array());
    EXPECT_EQ(e.size(), 2u);
  }
  EXPECT_EQ(stages["boundary_complex"][0][0], r.stages->boundary_complex[0].a);
}

// Mode::curves: strokes of several points, of two, and an isolated point, next to a closed curve.
TEST(ResultJson, OpenCurvesRoundTrip) {
  Result r;
  r.curves.push_back({{0, 1, 2}, true});
  r.curves.push_back({{3, 4, 5, 6}, false});
  r.curves.push_back({{8, 7}, false});
  r.curves.push_back({{9}, false});
  r.stats.points = 10;
  const nlohmann::json j = nlohmann::json::parse(to_json(r, false, false).dump());
  EXPECT_EQ(j["curves"], nlohmann::json::parse(R"([{"closed": true, "indices": [0, 1, 2]},
      {"closed": false, "indices": [3, 4, 5, 6]}, {"closed": false, "indices": [8, 7]},
      {"closed": false, "indices": [9]}])"));
  const Result back = result_from_json(j, 10);
  ASSERT_EQ(back.curves.size(), 4u);
  for (std::size_t c = 0; c < r.curves.size(); ++c) {
    EXPECT_EQ(back.curves[c].closed, r.curves[c].closed) << c;
    EXPECT_EQ(back.curves[c].indices, r.curves[c].indices) << c;
  }
  EXPECT_EQ(to_json(back, false, false), j);
}

// Stray points left off the curves: listed, counted in the stats, read back.
TEST(ResultJson, OutliersRoundTrip) {
  Result r;
  r.curves.push_back({{0, 2, 3}, true});
  r.outliers = {1, 4};
  r.stats.outliers = 2;
  r.stats.points = 5;
  const nlohmann::json j = nlohmann::json::parse(to_json(r, false, false).dump());
  EXPECT_EQ(j["outliers"], nlohmann::json::parse("[1, 4]"));
  EXPECT_EQ(j["stats"]["outliers"], 2);
  const Result back = result_from_json(j, 5);
  EXPECT_EQ(back.outliers, r.outliers);
  EXPECT_EQ(back.stats.outliers, 2u);
  EXPECT_EQ(to_json(back, false, false), j);
  nlohmann::json bad = j;
  bad["outliers"][1] = 5;
  EXPECT_THROW(result_from_json(bad, 5), ParseError);
}

// Options::denoise: one fitted position per point, written after the curves and read back.
TEST(ResultJson, FittedPositionsRoundTrip) {
  Result r;
  r.curves.push_back({{0, 1, 2}, true});
  r.stats.points = 3;
  EXPECT_FALSE(to_json(r, false, false).contains("fitted"));
  r.fitted = {{0.25, -1}, {1e-7, 3.5}, {2, 1e300}};
  const nlohmann::json j = nlohmann::json::parse(to_json(r, false, false).dump());
  EXPECT_EQ(j["fitted"], nlohmann::json::parse("[[0.25, -1], [1e-7, 3.5], [2, 1e300]]"));
  const Result back = result_from_json(j, 3);
  EXPECT_EQ(back.fitted, r.fitted);
  EXPECT_EQ(to_json(back, false, false), j);
  nlohmann::json bad = j;
  bad["fitted"][1] = {1};
  EXPECT_THROW(result_from_json(bad, 3), ParseError);
}

TEST(ErrorJson, CoreErrorWithIndex) {
  const Error e(ErrorCode::non_finite, "point 5 has a non-finite coordinate", 5);
  EXPECT_EQ(error_to_json(e), nlohmann::json::parse(R"({"error": {"code": "non_finite",
      "message": "point 5 has a non-finite coordinate", "details": {"index": 5}}})"));
}

TEST(ErrorJson, CoreErrorWithoutIndex) {
  const nlohmann::json j = error_to_json(Error(ErrorCode::collinear, "all points lie on one line"));
  EXPECT_EQ(j["error"]["code"], "collinear");
  EXPECT_FALSE(j["error"].contains("details"));
}

TEST(ErrorJson, ParseError) {
  const nlohmann::json j = error_to_json(ParseError("p.txt", 12, 5, "", "expected two numbers, got \"1 a\""));
  EXPECT_EQ(j["error"]["code"], "parse_error");
  EXPECT_EQ(j["error"]["message"], "p.txt:12: expected two numbers, got \"1 a\"");
  EXPECT_EQ(j["error"]["details"], nlohmann::json::parse(R"({"source": "p.txt", "line": 12, "column": 5})"));
}

}  // namespace
}  // namespace connect2d::io
