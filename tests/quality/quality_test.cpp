// Reconstruction quality on the public epsilon-sampled benchmark sets (../shared/data/eps-sampled).
// Each set has a ground-truth closed curve; a reconstruction is exact when its edge set equals it.
// Skips when the data folder is absent, so that a fresh clone passes on its own.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>

#include "connect2d/delaunay.hpp"
#include "connect2d/invariants.hpp"
#include "connect2d/reconstruct.hpp"
#include "connect2d/testing/quality.hpp"

namespace fs = std::filesystem;
using namespace connect2d;

namespace {

using EdgeSet = std::set<std::pair<Index, Index>>;

std::pair<Index, Index> key(Index a, Index b) { return {std::min(a, b), std::max(a, b)}; }

// The `edge` element of an ASCII PLY file, as undirected index pairs.
EdgeSet read_ply_edges(const fs::path& path) {
  EdgeSet out;
  for (const Edge& e : connect2d::testing::read_ply_edges(path.string())) out.insert({e.a, e.b});
  return out;
}

EdgeSet curve_edges(const Result& r) {
  EdgeSet out;
  for (const Curve& c : r.curves) {
    for (std::size_t i = 0; i < c.indices.size(); ++i) {
      out.insert(key(c.indices[i], c.indices[(i + 1) % c.indices.size()]));
    }
  }
  return out;
}

struct Score {
  std::string name;
  std::size_t points = 0;
  bool exact = false;
  bool faithful = false;
  double recall = 0, precision = 0, iou = 0;
  std::size_t uncovered = 0;
};

// The ground truth as one cycle in curve order (the sets are single closed curves).
std::vector<Index> truth_cycle(const EdgeSet& truth, std::size_t n) {
  std::vector<std::vector<Index>> adjacent(n);
  for (const auto& [a, b] : truth) {
    adjacent[a].push_back(b);
    adjacent[b].push_back(a);
  }
  std::vector<Index> cycle;
  if (truth.empty()) return cycle;
  Index previous = truth.begin()->first, v = previous;
  do {
    cycle.push_back(v);
    const Index next = adjacent[v][0] != previous || cycle.size() == 1 ? adjacent[v][0] : adjacent[v][1];
    previous = v;
    v = next;
  } while (v != cycle.front() && cycle.size() <= n);
  return cycle;
}

Score score(const std::string& name, const std::vector<Point>& pts, const EdgeSet& truth, const Result& r) {
  const EdgeSet got = curve_edges(r);
  std::size_t common = 0;
  for (const auto& e : got) common += truth.count(e);
  Score s;
  s.name = name;
  s.points = pts.size();
  s.exact = got == truth;
  s.recall = truth.empty() ? 0 : double(common) / double(truth.size());
  s.precision = got.empty() ? 0 : double(common) / double(got.size());
  s.uncovered = r.uncovered.size();
  connect2d::testing::Sample sample{pts, truth_cycle(truth, pts.size())};
  s.faithful = connect2d::testing::faithful(sample, r);
  s.iou = connect2d::testing::area_iou(sample, r);
  return s;
}

void run_sets(DelaunayEngine engine, std::size_t minimum_exact, std::size_t minimum_clean_exact) {
  const fs::path dir = fs::path(CONNECT2D_SHARED_DATA) / "eps-sampled";
  if (!fs::is_directory(dir)) GTEST_SKIP() << "benchmark data not found at " << dir << "; skipping";
  std::vector<fs::path> inputs;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".xy") inputs.push_back(e.path());
  }
  std::sort(inputs.begin(), inputs.end());
  ASSERT_FALSE(inputs.empty());
  std::vector<Score> scores;
  Options options;
  options.delaunay = engine;
  for (const fs::path& xy : inputs) {
    fs::path ply = xy;
    ply.replace_extension(".ply");
    const std::vector<Point> pts = connect2d::testing::read_xy(xy.string());
    const EdgeSet truth = read_ply_edges(ply);
    const Result r = reconstruct(pts, options);
    const InvariantReport report = check_invariants(pts, r);
    EXPECT_TRUE(report.ok()) << xy.filename() << ":\n" << report.summary();
    scores.push_back(score(xy.stem().string(), pts, truth, r));
  }
  std::size_t exact = 0, faithful = 0, clean = 0, clean_exact = 0, close = 0;
  std::printf("\n| set | points | exact | faithful | area IoU | recall | precision | uncovered |\n"
              "|---|---:|:---:|:---:|---:|---:|---:|---:|\n");
  for (const Score& s : scores) {
    exact += s.exact;
    faithful += s.faithful;
    const bool noisy = s.name.find("_n") != std::string::npos;
    clean += !noisy;
    clean_exact += !noisy && s.exact;
    close += s.iou >= 0.98;
    // Noise hides the true order locally, not the shape: no comb, no ladder, no ribbon.
    if (noisy) {
      EXPECT_GE(s.iou, 0.98) << s.name;
    }
    std::printf("| %s | %zu | %s | %s | %.4f | %.3f | %.3f | %zu |\n", s.name.c_str(), s.points, s.exact ? "yes" : "no",
                s.faithful ? "yes" : "no", s.iou, s.recall, s.precision, s.uncovered);
  }
  std::printf("\n%s: %zu of %zu sets exact (%zu of %zu noise-free), %zu faithful, %zu with area IoU >= 0.98\n",
              to_string(engine), exact, scores.size(), clean_exact, clean, faithful, close);
  EXPECT_GE(exact, minimum_exact);
  EXPECT_GE(clean_exact, minimum_clean_exact);
}

}  // namespace

// The floors pin the quality reached so far; a change that loses an exact reconstruction fails here.
TEST(EpsSampledQuality, Cgal) {
  if (!engine_available(DelaunayEngine::cgal)) GTEST_SKIP() << "built without CGAL";
  run_sets(DelaunayEngine::cgal, 29, 20);
}
TEST(EpsSampledQuality, Subdiv2d) { run_sets(DelaunayEngine::subdiv2d, 29, 20); }

// Mode::curves must leave closed curves as they are: every noise-free set that is exact with one
// closed curve stays exact, as closed curves, with no open curve.
TEST(EpsSampledQuality, CurvesModeKeepsEveryExactClosedCurve) {
  const fs::path dir = fs::path(CONNECT2D_SHARED_DATA) / "eps-sampled";
  if (!fs::is_directory(dir)) GTEST_SKIP() << "benchmark data not found at " << dir << "; skipping";
  std::size_t exact_single = 0, exact_curves = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const fs::path& xy = entry.path();
    if (xy.extension() != ".xy" || xy.stem().string().find("_n") != std::string::npos) continue;
    fs::path ply = xy;
    ply.replace_extension(".ply");
    const std::vector<Point> pts = connect2d::testing::read_xy(xy.string());
    const EdgeSet truth = read_ply_edges(ply);
    const Result single = reconstruct(pts);
    // Mode::curves reads strokes from nearest neighbours; the smooth reading of samples sparser
    // than that is Mode::single's alone (see smooth.hpp).
    if (curve_edges(single) != truth || single.stats.smoothed_edges > 0) continue;
    ++exact_single;
    Options curves;
    curves.mode = Mode::curves;
    const Result r = reconstruct(pts, curves);
    EXPECT_TRUE(check_invariants(pts, r).ok()) << xy.filename();
    EXPECT_EQ(r.stats.open_curves, 0u) << xy.filename();
    const bool same = curve_edges(r) == truth;
    EXPECT_TRUE(same) << xy.filename();
    exact_curves += same;
  }
  std::printf("\ncurves mode: %zu of the %zu noise-free sets exact in single mode without the smooth reading stay exact\n", exact_curves,
              exact_single);
}
