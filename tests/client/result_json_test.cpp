// io::result_from_json and sampling::reconstruction_from_json: the inverses of the JSON writers,
// on real reconstructions of many generated shapes and on arbitrary results, and their refusals.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "connect2d/io/json.hpp"
#include "connect2d/sampling/json.hpp"
#include "connect2d/testing/shapes.hpp"
#include "pictures.hpp"
#include "results.hpp"

namespace {

using namespace connect2d;
using connect2d::test_results::expect_same;
using connect2d::testing::Rng;
namespace shapes = connect2d::testing;

// Both directions: the parsed result equals the original, and writing it again gives the same document.
void expect_round_trip(const Result& r, bool with_stages, bool with_times) {
  const nlohmann::json doc = io::to_json(r, with_stages, with_times);
  // Through text, as it travels: doubles must survive the printing and reading.
  const nlohmann::json reread = nlohmann::json::parse(doc.dump());
  const Result back = io::result_from_json(reread, r.stats.points);
  EXPECT_EQ(io::to_json(back, with_stages, with_times), doc);
  Result expected = r;
  if (!with_stages) expected.stages.reset();
  if (!with_times) expected.stats.times = {};
  expect_same(expected, back, true);
}

// Point sets of several kinds: smooth and sharp curves, noise, clusters, coinciding points.
std::vector<Point> generated_points(std::uint64_t seed) {
  Rng rng(seed);
  switch (seed % 5) {
    case 0:
      return shapes::dense_curve(200 + seed * 7, seed).points;
    case 1:
      return shapes::shuffle(shapes::sample_uniform(shapes::random_star(seed, 5 + static_cast<int>(seed % 6)), 120),
                              seed)
          .points;
    case 2:
      return shapes::uniform_random(50 + seed, seed);
    case 3: {
      // Two clusters apart: two components in Mode::components.
      std::vector<Point> a = shapes::sample_jittered(shapes::circle(1), 60, 0.5, seed).points;
      std::vector<Point> b = shapes::sample_jittered(shapes::blob(seed), 80, 0.5, seed + 1).points;
      shapes::translate(b, {5, 0});
      a.insert(a.end(), b.begin(), b.end());
      return a;
    }
    default: {
      // Coinciding points: listed in "duplicates".
      std::vector<Point> p = shapes::sample_uniform(shapes::ellipse(3, 1), 90).points;
      for (int k = 0; k < 6; ++k) p.push_back(p[rng.below(p.size())]);
      return p;
    }
  }
}

TEST(ResultJson, ReconstructionsOfGeneratedShapesRoundTrip) {
  std::size_t with_duplicates = 0;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Options o;
    o.mode = seed % 2 == 0 ? Mode::single : Mode::components;
    o.stages = seed % 3 != 0;
    const Result r = reconstruct(generated_points(seed), o);
    if (!r.duplicates.empty()) ++with_duplicates;
    expect_round_trip(r, true, true);
    expect_round_trip(r, o.stages, false);
  }
  EXPECT_GT(with_duplicates, 0u);
}

// Results with every field exercised, including those real inputs rarely give: uncovered points,
// open curves, a fallback reason, awkward doubles.
Result arbitrary_result(Rng& rng) {
  Result r;
  const auto n = static_cast<std::size_t>(3 + rng.below(400));
  const auto index = [&] { return static_cast<Index>(rng.below(n)); };
  r.curves.resize(rng.below(4));
  for (Curve& c : r.curves) {
    c.closed = rng.below(4) != 0;
    c.indices.resize(rng.below(30));
    for (Index& i : c.indices) i = index();
  }
  r.uncovered.resize(rng.below(5));
  for (Index& i : r.uncovered) i = index();
  r.duplicates.resize(rng.below(5));
  for (auto& d : r.duplicates) d = {index(), index()};
  Stats& s = r.stats;
  s.points = n;
  s.distinct_points = n - r.duplicates.size();
  s.triangles = rng.below(1000);
  s.hull_points = rng.below(100);
  s.delaunay_flips = rng.below(100);
  s.boundary_complex_edges = rng.below(1000);
  s.boundary_complex_components = rng.below(10);
  s.pruned_edges = rng.below(50);
  s.enclosing_triangles = rng.below(1000);
  s.inflated_triangles = rng.below(100);
  s.sculptured_triangles = rng.below(1000);
  s.closing_edges = rng.below(30);
  s.repairs = rng.below(200);
  s.inserted = rng.below(20);
  s.smoothed_edges = rng.below(20);
  const double awkward[] = {0.1, 1.0 / 3, 1e-300, 5e-324, 1e300, 123456789.125, 0};
  s.boundary_length = rng.below(2) ? rng.uniform(0, 1e6) : awkward[rng.below(7)];
  s.engine = rng.below(2) ? DelaunayEngine::subdiv2d : DelaunayEngine::cgal;
  if (rng.below(3) == 0) s.fallback_reason = "subdiv2d merged points \"a\" \\ b";
  s.times.delaunay_ms = rng.uniform(0, 10);
  s.times.boundary_complex_ms = rng.uniform(0, 10);
  s.times.enclosing_boundary_ms = awkward[rng.below(7)];
  s.times.inflate_ms = rng.uniform(0, 1);
  s.times.sculpture_ms = rng.uniform(0, 1);
  s.times.refine_ms = rng.uniform(0, 1);
  s.times.total_ms = rng.uniform(0, 100);
  if (rng.below(2)) {
    Stages st;
    for (auto* edges : {&st.boundary_complex, &st.enclosing_boundary, &st.inflated_boundary, &st.sculptured_boundary}) {
      edges->resize(rng.below(40));
      for (Edge& e : *edges) e = {index(), index()};
    }
    r.stages = std::move(st);
  }
  return r;
}

TEST(ResultJson, ArbitraryResultsRoundTrip) {
  Rng rng(42);
  for (int k = 0; k < 300; ++k) {
    SCOPED_TRACE("case " + std::to_string(k));
    const Result r = arbitrary_result(rng);
    expect_round_trip(r, true, k % 2 == 0);
  }
}

TEST(ResultJson, MissingMembersAreEmpty) {
  const Result r = io::result_from_json(nlohmann::json::parse(R"({"curves": [{"closed": false, "indices": [2, 0]}]})"));
  ASSERT_EQ(r.curves.size(), 1u);
  EXPECT_FALSE(r.curves[0].closed);
  EXPECT_EQ(r.curves[0].indices, (std::vector<Index>{2, 0}));
  EXPECT_TRUE(r.uncovered.empty());
  EXPECT_TRUE(r.duplicates.empty());
  EXPECT_FALSE(r.stages.has_value());
  EXPECT_EQ(r.stats.points, 0u);
}

// The field named by a refusal.
std::string refused_field(const std::string& text, std::optional<std::size_t> point_count = std::nullopt) {
  try {
    io::result_from_json(nlohmann::json::parse(text), point_count, "answer");
  } catch (const io::ParseError& e) {
    EXPECT_EQ(e.source(), "answer");
    EXPECT_NE(std::string(e.what()).find(e.field()), std::string::npos) << e.what();
    return e.field();
  }
  ADD_FAILURE() << "accepted " << text;
  return "";
}

TEST(ResultJson, RefusesMalformedDocuments) {
  EXPECT_EQ(refused_field("[1, 2]"), "the document");
  EXPECT_EQ(refused_field("{}"), "curves");
  EXPECT_EQ(refused_field(R"({"curves": {}})"), "curves");
  EXPECT_EQ(refused_field(R"({"curves": [{"indices": []}]})"), "curves[0].closed");
  EXPECT_EQ(refused_field(R"({"curves": [{"closed": 1, "indices": []}]})"), "curves[0].closed");
  EXPECT_EQ(refused_field(R"({"curves": [{"closed": true, "indices": [0, -1]}]})"), "curves[0].indices[1]");
  EXPECT_EQ(refused_field(R"({"curves": [{"closed": true, "indices": [0.5]}]})"), "curves[0].indices[0]");
  EXPECT_EQ(refused_field(R"({"curves": [{"closed": true, "indices": [4294967296]}]})"), "curves[0].indices[0]");
  EXPECT_EQ(refused_field(R"({"curves": [], "duplicates": [[1]]})"), "duplicates[0]");
  EXPECT_EQ(refused_field(R"({"curves": [], "stats": {"engine": "auto2"}})"), "stats.engine");
  EXPECT_EQ(refused_field(R"({"curves": [], "stats": {"points": "3"}})"), "stats.points");
  EXPECT_EQ(refused_field(R"({"curves": [], "stats": {"times_ms": {"total": "fast"}}})"), "stats.times_ms.total");
  EXPECT_EQ(refused_field(R"({"curves": [], "stages": {"boundary_complex": []}})"), "stages.enclosing_boundary");
  EXPECT_EQ(refused_field(R"({"curves": [], "stages": {"boundary_complex": [], "enclosing_boundary": [],
                              "inflated_boundary": []}})"),
            "stages.sculptured_boundary");
}

// Indices index the caller's points; one out of range would be read out of bounds by the writers.
TEST(ResultJson, IndicesAreCheckedAgainstThePointCount) {
  const std::string doc = R"({"curves": [{"closed": true, "indices": [0, 1, 5]}], "stats": {"points": 6}})";
  EXPECT_NO_THROW(io::result_from_json(nlohmann::json::parse(doc)));
  EXPECT_EQ(refused_field(doc, 5), "curves[0].indices[2]");
  EXPECT_EQ(refused_field(R"({"curves": [], "uncovered": [3], "stats": {"points": 3}})"), "uncovered[0]");
  EXPECT_EQ(refused_field(R"({"curves": [], "duplicates": [[0, 9]]})", 4), "duplicates[0][1]");
  EXPECT_EQ(refused_field(R"({"curves": [], "stages": {"boundary_complex": [[0, 7]], "enclosing_boundary": [],
                              "inflated_boundary": [], "sculptured_boundary": []}})",
                          7),
            "stages.boundary_complex[0][1]");
}

// --- Images --------------------------------------------------------------------------------

using namespace connect2d::test_pictures;

std::string picture() {
  cv::Mat image(160, 200, CV_8UC3, cv::Scalar(20, 20, 20));
  fill(image, disc({70, 80}, 45), cv::Scalar(230, 230, 230));
  fill(image, disc({70, 80}, 15), cv::Scalar(20, 20, 20));
  fill(image, star({155, 70}, 35, 15, 5), cv::Scalar(200, 240, 220));
  return encode(image);
}

TEST(ImageJson, ReconstructionsRoundTrip) {
  const std::string png = picture();
  for (const sampling::Method method : {sampling::Method::silhouette, sampling::Method::edges}) {
    for (const bool with_times : {true, false}) {
      SCOPED_TRACE(std::string(sampling::to_string(method)) + (with_times ? " with times" : ""));
      sampling::SamplingOptions o;
      o.method = method;
      const sampling::ImageReconstruction r = sampling::reconstruct_image(png, o);
      const nlohmann::json doc = sampling::to_json(r, false, with_times);
      const sampling::ImageReconstruction back = sampling::reconstruction_from_json(nlohmann::json::parse(doc.dump()));
      EXPECT_EQ(sampling::to_json(back, false, with_times), doc);
      EXPECT_EQ(back.result.curves.size(), method == sampling::Method::silhouette ? 3u : back.result.curves.size());
      EXPECT_EQ(doc["mode"], method == sampling::Method::edges ? "curves" : "components") << "the default mode";
      expect_same(r, back, with_times);
    }
  }
}

TEST(ImageJson, DecodedFramesHaveNoFormat) {
  cv::Mat frame(80, 80, CV_8UC1, cv::Scalar(0));
  fill(frame, disc({40, 40}, 25), cv::Scalar(255));
  sampling::ImageView view{frame.data, frame.cols, frame.rows, 1, 8, frame.step[0]};
  const sampling::ImageReconstruction r = sampling::reconstruct_image(view);
  const nlohmann::json doc = sampling::to_json(r);
  EXPECT_FALSE(doc["image"].contains("format"));
  const sampling::ImageReconstruction back = sampling::reconstruction_from_json(doc);
  EXPECT_EQ(back.sampled.image.format, sampling::ImageFormat::unknown);
  EXPECT_EQ(sampling::to_json(back), doc);
}

std::string refused_image_field(nlohmann::json doc) {
  try {
    sampling::reconstruction_from_json(doc, "answer");
  } catch (const io::ParseError& e) {
    return e.field();
  }
  ADD_FAILURE() << "accepted " << doc.dump();
  return "";
}

TEST(ImageJson, RefusesMalformedDocuments) {
  const nlohmann::json good =
      sampling::to_json(sampling::reconstruct_image(picture()), false, false);
  ASSERT_NO_THROW(sampling::reconstruction_from_json(good));
  nlohmann::json d = good;
  d.erase("image");
  EXPECT_EQ(refused_image_field(d), "image");
  d = good;
  d["image"]["width"] = -3;
  EXPECT_EQ(refused_image_field(d), "image.width");
  d = good;
  d["image"]["format"] = "gif";
  EXPECT_EQ(refused_image_field(d), "image.format");
  d = good;
  d["points"][4] = {1.0};
  EXPECT_EQ(refused_image_field(d), "points[4]");
  d = good;
  d["points"][2][1] = "y";
  EXPECT_EQ(refused_image_field(d), "points[2][1]");
  d = good;
  d["sampling"]["method"] = "magic";
  EXPECT_EQ(refused_image_field(d), "sampling.method");
  d = good;
  d["sampling"]["source"] = "blue";
  EXPECT_EQ(refused_image_field(d), "sampling.source");
  d = good;
  d.erase("spacing");
  EXPECT_EQ(refused_image_field(d), "spacing");
  d = good;
  d["mode"] = "sideways";
  EXPECT_EQ(refused_image_field(d), "mode");
  d = good;
  d["mode"] = 2;
  EXPECT_EQ(refused_image_field(d), "mode");
  // A curve index beyond the points, even when stats.points says otherwise.
  d = good;
  d["stats"]["points"] = 1000000;
  d["curves"][0]["indices"][0] = d["points"].size();
  EXPECT_EQ(refused_image_field(d), "curves[0].indices[0]");
}

}  // namespace
