// Stray points around generated curves, and the public sets, which have none: how many of the
// strays noise handling finds, how many points of the curves it takes for strays, and what that
// does to the area IoU with the true shape. Seeded; the tables are printed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "connect2d/invariants.hpp"
#include "connect2d/reconstruct.hpp"
#include "connect2d/testing/quality.hpp"
#include "connect2d/testing/shapes.hpp"

namespace {

namespace fs = std::filesystem;
namespace t = connect2d::testing;
using namespace connect2d;

const char* const kFamilies[] = {"blob", "flower", "star", "spiral band"};
const double kStrays[] = {0, 0.01, 0.02, 0.03};  // of the curve's points

t::Shape shape_of(std::size_t family, std::uint64_t seed) {
  switch (family) {
    case 0: return t::blob(seed, 5, 0.3);
    case 1: return t::flower(5, 0.2);
    case 2: return t::random_star(seed, 6);
    default: return t::spiral_band(1.5, 0.5, 0.2);
  }
}

struct Tally {
  std::size_t cases = 0;
  std::size_t curve_points = 0;
  std::size_t taken = 0;  // points of the curve listed as outliers
  std::size_t far = 0;    // strays farther than 5 spacings from every sample of the curve
  std::size_t far_found = 0;
  std::size_t near = 0;
  std::size_t near_found = 0;
  std::size_t unchanged = 0;  // cases whose result is the same with noise handling off
  double iou_auto = 0;
  double iou_off = 0;
};

TEST(Outliers, StrayPointsAroundGeneratedCurves) {
  constexpr std::uint64_t kCases = 480;
  std::vector<Tally> tallies(std::size(kFamilies) * std::size(kStrays));
  for (std::uint64_t seed = 0; seed < kCases; ++seed) {
    t::Rng rng(seed * 7919 + 3);
    const std::size_t family = seed % std::size(kFamilies);
    const std::size_t strays = (seed / std::size(kFamilies)) % std::size(kStrays);
    const t::Shape shape = shape_of(family, seed);
    // 50 to 5,000 random positions along the curve, moved by up to 0, 0.2 or 0.4 spacings.
    const auto n = static_cast<std::size_t>(std::lround(50.0 * std::pow(100.0, rng.uniform())));
    t::Sample s = t::sample_random(shape, n, seed);
    const double spacing = shape.length() / static_cast<double>(n);
    const double jitter = static_cast<double>(seed % 3) * 0.2 * spacing;
    for (Point& p : s.points) p = {p.x + rng.uniform(-jitter, jitter), p.y + rng.uniform(-jitter, jitter)};
    double minx = INFINITY, maxx = -INFINITY, miny = INFINITY, maxy = -INFINITY;
    for (const Point& p : s.points) {
      minx = std::min(minx, p.x);
      maxx = std::max(maxx, p.x);
      miny = std::min(miny, p.y);
      maxy = std::max(maxy, p.y);
    }
    // Strays anywhere in the bounding box grown by a tenth on each side.
    const std::size_t clean = s.points.size();
    const auto thrown = static_cast<std::size_t>(std::lround(kStrays[strays] * static_cast<double>(clean)));
    const double gx = 0.1 * (maxx - minx), gy = 0.1 * (maxy - miny);
    for (std::size_t k = 0; k < thrown; ++k) {
      s.points.push_back({rng.uniform(minx - gx, maxx + gx), rng.uniform(miny - gy, maxy + gy)});
    }
    const Result r = reconstruct(s.points);
    Options off;
    off.noise = NoiseHandling::off;
    const Result all = reconstruct(s.points, off);
    ASSERT_TRUE(check_invariants(s.points, r).ok()) << "seed " << seed << ": " << check_invariants(s.points, r).summary();

    Tally& tally = tallies[family * std::size(kStrays) + strays];
    ++tally.cases;
    tally.curve_points += clean;
    std::vector<char> listed(s.points.size(), 0);
    for (Index i : r.outliers) listed[i] = 1;
    for (std::size_t i = 0; i < clean; ++i) tally.taken += listed[i];
    for (std::size_t i = clean; i < s.points.size(); ++i) {
      double nearest = INFINITY;
      for (std::size_t j = 0; j < clean; ++j) {
        nearest = std::min(nearest, std::hypot(s.points[i].x - s.points[j].x, s.points[i].y - s.points[j].y));
      }
      if (nearest > 5 * spacing) {
        ++tally.far;
        tally.far_found += listed[i];
      } else {
        ++tally.near;
        tally.near_found += listed[i];
      }
    }
    tally.unchanged += r.outliers.empty() && r.curves.size() == all.curves.size() &&
                       std::equal(r.curves.begin(), r.curves.end(), all.curves.begin(),
                                  [](const Curve& a, const Curve& b) { return a.indices == b.indices; });
    tally.iou_auto += t::area_iou(s, r);
    tally.iou_off += t::area_iou(s, all);
  }

  auto percent = [](std::size_t a, std::size_t b) { return b == 0 ? 100.0 : 100.0 * static_cast<double>(a) / static_cast<double>(b); };
  std::printf("\n| shape | strays | cases | far strays found | near strays found | curve points taken | "
              "unchanged | IoU with the shape | IoU with noise off |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  Tally total;
  Tally none;  // cases without strays
  for (std::size_t f = 0; f < std::size(kFamilies); ++f) {
    for (std::size_t k = 0; k < std::size(kStrays); ++k) {
      const Tally& x = tallies[f * std::size(kStrays) + k];
      std::printf("| %s | %g%% | %zu | %zu of %zu (%.1f%%) | %zu of %zu | %zu of %zu (%.3f%%) | %zu | %.4f | %.4f |\n",
                  kFamilies[f], 100 * kStrays[k], x.cases, x.far_found, x.far, percent(x.far_found, x.far),
                  x.near_found, x.near, x.taken, x.curve_points, percent(x.taken, x.curve_points), x.unchanged,
                  x.iou_auto / static_cast<double>(x.cases), x.iou_off / static_cast<double>(x.cases));
      for (Tally* sum : {&total, k == 0 ? &none : nullptr}) {
        if (sum == nullptr) continue;
        sum->cases += x.cases;
        sum->curve_points += x.curve_points;
        sum->taken += x.taken;
        sum->far += x.far;
        sum->far_found += x.far_found;
        sum->unchanged += x.unchanged;
        sum->iou_auto += k == 0 ? 0 : x.iou_auto;
        sum->iou_off += k == 0 ? 0 : x.iou_off;
      }
    }
  }
  const double with_strays = static_cast<double>(total.cases - none.cases);
  std::printf("\nfar strays found: %zu of %zu (%.1f%%); curve points taken for strays: %zu of %zu (%.3f%%); "
              "without strays, %zu of %zu results unchanged; with strays, mean IoU with the shape %.4f "
              "(noise off: %.4f)\n\n",
              total.far_found, total.far, percent(total.far_found, total.far), total.taken, total.curve_points,
              percent(total.taken, total.curve_points), none.unchanged, none.cases, total.iou_auto / with_strays,
              total.iou_off / with_strays);
  EXPECT_GE(percent(total.far_found, total.far), 80.0);
  EXPECT_LE(percent(total.taken, total.curve_points), 0.1);
  EXPECT_GE(static_cast<double>(none.unchanged), 0.95 * static_cast<double>(none.cases));
  EXPECT_GT(total.iou_auto, total.iou_off);
}

// The public sets have no stray points: noise handling must leave every one of them as it is.
TEST(Outliers, NoneInThePublicSets) {
  std::size_t sets = 0;
  for (const char* sub : {"eps-sampled", "author-sets"}) {
    const fs::path dir = fs::path(CONNECT2D_SHARED_DATA) / sub;
    if (!fs::is_directory(dir)) GTEST_SKIP() << "benchmark data not found at " << dir << "; skipping";
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string ext = e.path().extension().string();
      if (ext == ".xy" || ext == ".txt" || ext == ".p2d") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) {
      const std::vector<Point> points = t::read_xy(f.string());
      Result r;
      try {
        r = reconstruct(points);
      } catch (const Error&) {
        continue;  // not a point set the closed pipeline takes (too few, collinear)
      }
      ++sets;
      EXPECT_TRUE(r.outliers.empty()) << f.filename() << ": " << r.outliers.size() << " outliers";
    }
  }
  std::printf("%zu public sets, none with an outlier found\n", sets);
  EXPECT_GT(sets, 44u);
}

}  // namespace
