// Reconstruction of the samples people actually send: independent random positions along a curve
// (gaps from near zero to several times the mean), optionally rounded to a grid as writing a few
// decimals or snapping to pixels does. Seeded cases over four families of closed curves (smooth,
// sharp-cornered, narrow, spiral), n from 50 to 20,000, scored against the true polygon through the
// same points: area IoU, length ratio and faithful order. Where the samples are dense enough for a
// person to see the curve (largest gap below half the smallest feature), the result must match:
// IoU >= 0.99 and length ratio <= 1.02 in at least 99% of the cases. Prints the table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <tuple>

#include "connect2d/delaunay.hpp"
#include "connect2d/denoise.hpp"
#include "connect2d/invariants.hpp"
#include "connect2d/reconstruct.hpp"
#include "connect2d/testing/quality.hpp"
#include "connect2d/testing/shapes.hpp"

using namespace connect2d;
namespace t = connect2d::testing;

namespace {

struct Family {
  const char* name;
  std::function<t::Shape(std::uint64_t seed, t::Rng& rng)> make;
};

const std::vector<Family>& families() {
  static const std::vector<Family> all = {
      {"smooth",
       [](std::uint64_t seed, t::Rng& rng) {
         switch (seed % 4) {
           case 0: return t::blob(seed, 5, rng.uniform(0.1, 0.35));
           case 1: return t::ellipse(1.0, rng.uniform(0.4, 1.0));
           case 2: return t::flower(3 + static_cast<int>(rng.below(5)), rng.uniform(0.1, 0.25));
           default: return t::superellipse(1.0, rng.uniform(0.5, 1.0), rng.uniform(2.5, 5.0));
         }
       }},
      {"sharp",
       [](std::uint64_t seed, t::Rng& rng) {
         switch (seed % 3) {
           case 0: return t::random_star(seed, 4 + static_cast<int>(rng.below(5)), 0.45, 0.7);
           case 1: return t::random_polygon(seed, 6 + static_cast<int>(rng.below(10)), 0.45);
           default: return t::regular_star(4 + static_cast<int>(rng.below(4)), 1.0, rng.uniform(0.5, 0.7));
         }
       }},
      {"narrow",
       [](std::uint64_t seed, t::Rng& rng) {
         switch (seed % 3) {
           case 0: return t::l_shape(2.0, 1.5, rng.uniform(0.15, 0.3));
           case 1: return t::u_shape(2.0, 1.5, rng.uniform(0.15, 0.3));
           default: return t::rectangle(2.0, rng.uniform(0.1, 0.25));
         }
       }},
      {"spiral",
       [](std::uint64_t, t::Rng& rng) {
         const double pitch = rng.uniform(0.25, 0.4);
         return t::spiral_band(rng.uniform(1.2, 2.5), pitch, pitch * rng.uniform(0.35, 0.6));
       }},
  };
  return all;
}

struct PooledShape {
  t::Shape shape;
  double feature = 0;  // t::feature_size
  double size = 0;     // bounding-box diagonal
};

double diagonal(const t::Shape& shape) {
  double lo_x = INFINITY, lo_y = INFINITY, hi_x = -INFINITY, hi_y = -INFINITY;
  for (int i = 0; i < 2048; ++i) {
    const Point p = shape.at_length(shape.length() * i / 2048);
    lo_x = std::min(lo_x, p.x);
    lo_y = std::min(lo_y, p.y);
    hi_x = std::max(hi_x, p.x);
    hi_y = std::max(hi_y, p.y);
  }
  return std::hypot(hi_x - lo_x, hi_y - lo_y);
}

constexpr std::size_t kShapesPerFamily = 8;

const std::vector<std::vector<PooledShape>>& pool() {
  static const std::vector<std::vector<PooledShape>> shapes = [] {
    std::vector<std::vector<PooledShape>> out;
    for (const Family& f : families()) {
      std::vector<PooledShape> list;
      for (std::uint64_t k = 0; k < kShapesPerFamily; ++k) {
        t::Rng rng(k * 1000003 + 11);
        t::Shape shape = f.make(k, rng);
        const double feature = t::feature_size(shape);
        const double size = diagonal(shape);
        list.push_back({std::move(shape), feature, size});
      }
      out.push_back(std::move(list));
    }
    return out;
  }();
  return shapes;
}

// Grid steps relative to the shape's size; 0 keeps full precision.
const double kRounding[] = {0, 1e-6, 1e-4, 1e-3, 1.0 / 500};

// Drops points that coincide after rounding (the first along the curve stays), so that the true
// polygon visits each distinct point once.
t::Sample distinct(const t::Sample& s) {
  std::vector<Index> by_position(s.order);
  std::stable_sort(by_position.begin(), by_position.end(), [&](Index a, Index b) {
    const Point& p = s.points[a];
    const Point& q = s.points[b];
    return p.x != q.x ? p.x < q.x : p.y < q.y;
  });
  std::vector<std::uint8_t> keep(s.points.size(), 1);
  for (std::size_t i = 1; i < by_position.size(); ++i) {
    if (s.points[by_position[i]] == s.points[by_position[i - 1]]) keep[by_position[i]] = 0;
  }
  t::Sample out;
  std::vector<Index> renumber(s.points.size(), 0);
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    if (!keep[i]) continue;
    renumber[i] = static_cast<Index>(out.points.size());
    out.points.push_back(s.points[i]);
  }
  for (Index v : s.order) {
    if (keep[v]) out.order.push_back(renumber[v]);
  }
  return out;
}

struct Case {
  std::size_t family = 0, rounding = 0, n = 0;
  bool dense = false;
  double iou = 0, length = 0;
  bool faithful = false;
  std::size_t uncovered = 0;
  std::uint64_t seed = 0;
  int engines = -1;  // compared: 1 when subdiv2d and cgal agree, 0 when not; -1 not compared
};

Case run_case(std::uint64_t seed) {
  t::Rng rng(seed * 0x9e3779b97f4a7c15ULL + 7);
  Case c;
  c.seed = seed;
  c.family = static_cast<std::size_t>(seed % families().size());
  const PooledShape& ps = pool()[c.family][(seed / families().size()) % kShapesPerFamily];
  c.n = static_cast<std::size_t>(std::lround(50.0 * std::pow(400.0, rng.uniform())));
  c.rounding = static_cast<std::size_t>(rng.below(std::size(kRounding)));
  t::Sample s = t::sample_random(ps.shape, c.n, seed);
  c.dense = t::largest_gap(s) < 0.5 * ps.feature;
  // Place the shape as users' coordinates come: a few hundred units across, anywhere.
  const double scale = 200.0 * std::pow(10.0, rng.uniform(-1, 1));
  s = t::rotate(std::move(s), rng.uniform(0, 6.283185307179586));
  s = t::scale(std::move(s), scale);
  s = t::translate(std::move(s), {rng.uniform(-1000, 1000), rng.uniform(-1000, 1000)});
  if (kRounding[c.rounding] > 0) t::round_to_grid(s.points, kRounding[c.rounding] * ps.size * scale);
  s = distinct(t::shuffle(std::move(s), seed + 1));
  const Result r = reconstruct(s.points);
  const InvariantReport report = check_invariants(s.points, r);
  EXPECT_TRUE(report.ok()) << "case " << seed << ": " << report.summary();
  EXPECT_EQ(r.curves.size(), 1u) << "case " << seed;
  c.iou = t::area_iou(s, r);
  c.length = t::length_ratio(s, r);
  c.faithful = t::faithful(s, r);
  c.uncovered = r.uncovered.size();
  // Every eighth case also runs both engines explicitly: where Subdiv2D's grid is exact, the curve
  // must be the same.
  if (seed % 8 == 0 && engine_available(DelaunayEngine::cgal)) {
    Options a, b;
    a.delaunay = DelaunayEngine::subdiv2d;
    b.delaunay = DelaunayEngine::cgal;
    const Result ra = reconstruct(s.points, a);
    if (ra.stats.fallback_reason.empty()) {
      const Result rb = reconstruct(s.points, b);
      bool same = ra.curves.size() == rb.curves.size();
      for (std::size_t i = 0; same && i < ra.curves.size(); ++i) same = ra.curves[i].indices == rb.curves[i].indices;
      c.engines = same ? 1 : 0;
      EXPECT_EQ(c.engines, 1) << "case " << seed << ": the engines disagree";
    }
  }
  // CONNECT2D_ROBUSTNESS_DUMP=DIR writes the points of every failing case to DIR/case-SEED.txt.
  if (const char* dir = std::getenv("CONNECT2D_ROBUSTNESS_DUMP");
      dir != nullptr && ((c.dense && !(c.iou >= 0.99 && c.length <= 1.02)) || !report.ok())) {
    std::ofstream out(std::string(dir) + "/case-" + std::to_string(seed) + ".txt");
    out.precision(17);
    for (const Point& p : s.points) out << p.x << ' ' << p.y << '\n';
  }
  return c;
}

bool good(const Case& c) { return c.iou >= 0.99 && c.length <= 1.02; }

double percent(std::size_t part, std::size_t whole) {
  return 100.0 * static_cast<double>(part) / static_cast<double>(std::max<std::size_t>(whole, 1));
}

}  // namespace

TEST(Robustness, RandomAndRoundedSamplesOfFourFamilies) {
#ifdef CONNECT2D_SANITIZED
  const std::uint64_t cases = 240;  // the same cases, fewer of them: sanitizers slow this down ~10x
#else
  const std::uint64_t cases = 2400;
#endif
  std::vector<Case> all;
  for (std::uint64_t seed = 0; seed < cases; ++seed) all.push_back(run_case(seed));

  // family, density, rounding -> cases
  std::map<std::tuple<std::size_t, bool, std::size_t>, std::vector<const Case*>> table;
  for (const Case& c : all) table[{c.family, c.dense, c.rounding}].push_back(&c);
  std::printf("\n| family | density | grid / size | cases | IoU >= 0.99 and length <= 1.02 | faithful | mean IoU | worst IoU | uncovered |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& [key, list] : table) {
    const auto& [family, dense, rounding] = key;
    std::size_t ok = 0, faithful = 0, uncovered = 0;
    double sum = 0, worst = 1;
    for (const Case* c : list) {
      ok += good(*c);
      faithful += c->faithful;
      uncovered += c->uncovered;
      sum += c->iou;
      worst = std::min(worst, c->iou);
    }
    std::printf("| %s | %s | %g | %zu | %.1f%% | %.1f%% | %.4f | %.4f | %zu |\n", families()[family].name,
                dense ? "dense" : "sparse", kRounding[rounding], list.size(), percent(ok, list.size()),
                percent(faithful, list.size()), sum / static_cast<double>(list.size()), worst, uncovered);
  }
  std::size_t dense = 0, dense_ok = 0, uncovered = 0, compared = 0, agreed = 0;
  for (const Case& c : all) {
    uncovered += c.uncovered;
    compared += c.engines >= 0;
    agreed += c.engines == 1;
    if (!c.dense) continue;
    ++dense;
    dense_ok += good(c);
    if (!good(c)) {
      std::printf("dense case %llu (%s, n %zu, grid %g): IoU %.4f, length ratio %.4f\n",
                  static_cast<unsigned long long>(c.seed), families()[c.family].name, c.n, kRounding[c.rounding],
                  c.iou, c.length);
    }
  }
  std::printf("\ndense: %zu of %zu cases right (%.2f%%); %zu cases in all, %zu points uncovered\n", dense_ok, dense,
              percent(dense_ok, dense), all.size(), uncovered);
  std::printf("engines: subdiv2d and cgal give the same curve in %zu of %zu cases compared\n", agreed, compared);
  ASSERT_GT(dense, all.size() / 4) << "too few dense cases for the measure to mean anything";
  EXPECT_GE(static_cast<double>(dense_ok), 0.99 * static_cast<double>(dense));
  EXPECT_EQ(uncovered, 0u);
}

// ---- Noisy samples: the same families, every point moved by Gaussian noise of 0.1 to 0.5 times
// the mean spacing, and up to 3% of them thrown further (outliers, 1 to 3 spacings away). No
// polygon through noisy points can enclose the true shape exactly; the true order through them
// zigzags, and at half a spacing of noise its region differs from the shape by a few percent. So
// the result is held to what the true order achieves: its area IoU with the shape (the polygon
// through the clean samples) at most 0.02 below that of the true order through the noisy points,
// and no slit or ribbon (length at most 1.15 times the true order's). Where the clean samples
// would be dense (as above), in at least 99% of the cases. The area IoU with the true order
// through the noisy points is printed too.

namespace {

// Box-Muller over Rng, so that the same seed gives the same noise everywhere.
Point gaussian(t::Rng& rng, double sigma) {
  const double u = 1.0 - rng.uniform();  // (0, 1]
  const double v = rng.uniform();
  const double r = sigma * std::sqrt(-2.0 * std::log(u));
  return {r * std::cos(6.283185307179586 * v), r * std::sin(6.283185307179586 * v)};
}

const double kNoise[] = {0.1, 0.2, 0.3, 0.5};   // sigma over the mean spacing
const double kOutliers[] = {0, 0.01, 0.03};      // fraction of the points

struct NoisyCase {
  std::size_t family = 0, noise = 0, outliers = 0, n = 0;
  bool dense = false;
  double iou = 0;          // with the true order through the noisy points
  double shape_iou = 0;    // with the shape
  double truth_shape_iou = 0;  // of the true order through the noisy points with the shape
  double length = 0;
  double input_distance = 0;   // mean distance of the noisy points to the true curve
  double fitted_distance = 0;  // the same for the positions denoise() fits
  double spacing = 0;          // mean spacing of the clean samples
  std::uint64_t seed = 0;
};

// Distance from q to the true curve, as a polyline 16 times denser than the samples, near the
// place `anchor` of that polyline (32 of its points each way).
double distance_to_curve(const Point& q, const std::vector<Point>& dense, std::size_t anchor) {
  const std::size_t m = dense.size();
  double best = INFINITY;
  for (std::size_t d = 0; d < 64; ++d) {
    const Point& a = dense[(anchor + m - 32 + d) % m];
    const Point& b = dense[(anchor + m - 31 + d) % m];
    const double ex = b.x - a.x, ey = b.y - a.y, len2 = ex * ex + ey * ey;
    const double u = std::clamp(len2 > 0 ? ((q.x - a.x) * ex + (q.y - a.y) * ey) / len2 : 0.0, 0.0, 1.0);
    best = std::min(best, std::hypot(q.x - a.x - u * ex, q.y - a.y - u * ey));
  }
  return best;
}

bool good(const NoisyCase& c) { return c.shape_iou >= c.truth_shape_iou - 0.02 && c.length <= 1.15; }

NoisyCase run_noisy_case(std::uint64_t seed) {
  t::Rng rng(seed * 0xd1b54a32d192ed03ULL + 5);
  NoisyCase c;
  c.seed = seed;
  c.family = static_cast<std::size_t>(seed % families().size());
  const PooledShape& ps = pool()[c.family][(seed / families().size()) % kShapesPerFamily];
  c.n = static_cast<std::size_t>(std::lround(50.0 * std::pow(100.0, rng.uniform())));
  c.noise = static_cast<std::size_t>(rng.below(std::size(kNoise)));
  c.outliers = static_cast<std::size_t>(rng.below(std::size(kOutliers)));
  t::Sample s = t::sample_random(ps.shape, c.n, seed);
  c.dense = t::largest_gap(s) < 0.5 * ps.feature;
  const std::vector<Point> clean = s.points;
  const double spacing = ps.shape.length() / static_cast<double>(c.n);
  for (Point& p : s.points) {
    const Point d = gaussian(rng, kNoise[c.noise] * spacing);
    p = {p.x + d.x, p.y + d.y};
  }
  const auto thrown = static_cast<std::size_t>(std::lround(kOutliers[c.outliers] * static_cast<double>(c.n)));
  for (std::size_t k = 0; k < thrown; ++k) {
    Point& p = s.points[rng.below(s.points.size())];
    const double r = spacing * rng.uniform(1.0, 3.0), a = rng.uniform(0, 6.283185307179586);
    p = {p.x + r * std::cos(a), p.y + r * std::sin(a)};
  }
  const double scale = 200.0 * std::pow(10.0, rng.uniform(-1, 1));
  const double angle = rng.uniform(0, 6.283185307179586);
  const Point offset{rng.uniform(-1000, 1000), rng.uniform(-1000, 1000)};
  s = t::translate(t::scale(t::rotate(std::move(s), angle), scale), offset);
  c.spacing = spacing * scale;
  // The clean samples, placed and numbered the same way (the shuffle depends only on the count
  // and the seed), after the noisy ones: the shape is the polygon through them in the true order.
  t::Sample placed = t::translate(t::scale(t::rotate(t::Sample{clean, s.order}, angle), scale), offset);
  s = t::shuffle(std::move(s), seed + 1);
  placed = t::shuffle(std::move(placed), seed + 1);
  std::vector<Point> both = s.points;
  both.insert(both.end(), placed.points.begin(), placed.points.end());
  std::vector<Index> shape_order;
  for (Index v : placed.order) shape_order.push_back(v + static_cast<Index>(s.points.size()));
  c.truth_shape_iou = t::area_iou(both, {s.order}, {shape_order});

  const Result r = reconstruct(s.points);
  const InvariantReport report = check_invariants(s.points, r);
  EXPECT_TRUE(report.ok()) << "noisy case " << seed << ": " << report.summary();
  EXPECT_EQ(r.curves.size(), 1u) << "noisy case " << seed;
  EXPECT_TRUE(r.uncovered.empty()) << "noisy case " << seed;
  c.iou = t::area_iou(s, r);
  c.length = t::length_ratio(s, r);
  std::vector<std::vector<Index>> curves;
  for (const Curve& curve : r.curves) curves.push_back(curve.indices);
  c.shape_iou = t::area_iou(both, curves, {shape_order});
  // Fitted positions with the connectivity found, against the true curve.
  const std::vector<Point> fitted = denoise(s.points, r.curves);
  t::Sample dense;
  const std::size_t steps = 16 * c.n;
  for (std::size_t j = 0; j < steps; ++j) {
    dense.points.push_back(ps.shape.at_length(ps.shape.length() * static_cast<double>(j) / static_cast<double>(steps)));
  }
  dense = t::translate(t::scale(t::rotate(std::move(dense), angle), scale), offset);
  // Each clean sample's place on the dense polyline: its nearest point there, from a grid of
  // cells one spacing wide (the sample lies on the curve, so a neighbouring cell holds it).
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<std::size_t>> grid;
  auto cell = [&](const Point& p) {
    return std::make_pair(static_cast<std::int64_t>(std::floor(p.x / c.spacing)),
                          static_cast<std::int64_t>(std::floor(p.y / c.spacing)));
  };
  for (std::size_t j = 0; j < steps; ++j) grid[cell(dense.points[j])].push_back(j);
  for (Index v = 0; v < static_cast<Index>(s.points.size()); ++v) {
    const Point& p = placed.points[v];
    const auto [cx, cy] = cell(p);
    std::size_t at = 0;
    double best = INFINITY;
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const auto it = grid.find({cx + dx, cy + dy});
        if (it == grid.end()) continue;
        for (std::size_t j : it->second) {
          const double g = std::hypot(dense.points[j].x - p.x, dense.points[j].y - p.y);
          if (g < best) {
            best = g;
            at = j;
          }
        }
      }
    }
    c.input_distance += distance_to_curve(s.points[v], dense.points, at);
    c.fitted_distance += distance_to_curve(fitted[v], dense.points, at);
  }
  c.input_distance /= static_cast<double>(s.points.size());
  c.fitted_distance /= static_cast<double>(s.points.size());
  if (const char* dir = std::getenv("CONNECT2D_ROBUSTNESS_DUMP"); dir != nullptr && c.dense && !good(c)) {
    std::ofstream out(std::string(dir) + "/noisy-" + std::to_string(seed) + ".txt");
    out.precision(17);
    for (const Point& p : s.points) out << p.x << ' ' << p.y << '\n';
  }
  return c;
}

}  // namespace

// A sharp shape, 11,398 samples rounded to 1e-6: one sample ended on a slit 2,000 spacings long
// whose removal became possible only once an exchange elsewhere had put its two neighbours next
// to each other; the repair now looks again at spikes next to every exchange.
TEST(Robustness, ASlitThatAnExchangeElsewhereFreesIsRemoved) {
  const Case c = run_case(673);
  ASSERT_TRUE(c.dense);
  EXPECT_GE(c.iou, 0.99);
  EXPECT_LE(c.length, 1.02);
}

TEST(Robustness, NoisySamplesWithOutliersOfFourFamilies) {
#ifdef CONNECT2D_SANITIZED
  const std::uint64_t cases = 120;
#else
  const std::uint64_t cases = 1200;
#endif
  std::vector<NoisyCase> all;
  for (std::uint64_t seed = 0; seed < cases; ++seed) all.push_back(run_noisy_case(seed));
  std::map<std::tuple<std::size_t, bool, std::size_t>, std::vector<const NoisyCase*>> table;
  for (const NoisyCase& c : all) table[{c.family, c.dense, c.noise}].push_back(&c);
  std::printf("\n| family | density | noise / spacing | cases | as close to the shape as the true order, no slit | mean IoU with the shape (true order) | mean IoU with the true order | worst | mean length ratio |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& [key, list] : table) {
    const auto& [family, dense, noise] = key;
    std::size_t ok = 0;
    double sum = 0, worst = 1, length = 0, shape = 0, truth = 0;
    for (const NoisyCase* c : list) {
      ok += good(*c);
      sum += c->iou;
      worst = std::min(worst, c->iou);
      length += c->length;
      shape += c->shape_iou;
      truth += c->truth_shape_iou;
    }
    const auto k = static_cast<double>(list.size());
    std::printf("| %s | %s | %g | %zu | %.1f%% | %.4f (%.4f) | %.4f | %.4f | %.3f |\n", families()[family].name,
                dense ? "dense" : "sparse", kNoise[noise], list.size(), percent(ok, list.size()), shape / k,
                truth / k, sum / k, worst, length / k);
  }
  std::size_t dense = 0, dense_ok = 0;
  for (const NoisyCase& c : all) {
    if (!c.dense) continue;
    ++dense;
    dense_ok += good(c);
    if (!good(c)) {
      std::printf("dense noisy case %llu (%s, n %zu, noise %g, outliers %g): IoU with the shape %.4f (true order "
                  "%.4f), with the true order %.4f, length ratio %.4f\n",
                  static_cast<unsigned long long>(c.seed), families()[c.family].name, c.n, kNoise[c.noise],
                  kOutliers[c.outliers], c.shape_iou, c.truth_shape_iou, c.iou, c.length);
    }
  }
  std::printf("\nnoisy, dense: %zu of %zu cases right (%.2f%%); %zu cases in all\n", dense_ok, dense,
              percent(dense_ok, dense), all.size());
  // denoise(): by noise level, over the dense cases without outliers and with them.
  std::printf("\n| denoise, dense cases | cases | mean distance to the curve, input / spacing | fitted / spacing | fitted over input | cases at most half |\n|---|---:|---:|---:|---:|---:|\n");
  std::size_t halved = 0;
  for (std::size_t level = 0; level < std::size(kNoise); ++level) {
    std::size_t k = 0, half = 0;
    double in = 0, out = 0;
    for (const NoisyCase& c : all) {
      if (!c.dense || c.noise != level) continue;
      ++k;
      in += c.input_distance / c.spacing;
      out += c.fitted_distance / c.spacing;
      half += c.fitted_distance <= 0.5 * c.input_distance;
    }
    halved += half;
    std::printf("| noise %g | %zu | %.4f | %.4f | %.3f | %zu |\n", kNoise[level], k, in / static_cast<double>(k),
                out / static_cast<double>(k), out / in, half);
    // Across the curve the fit averages the noise; at low noise what is left is its bias at bends
    // and corners, so the bound is looser there.
    EXPECT_LE(out / in, kNoise[level] >= 0.3 ? 0.5 : 0.6) << "noise " << kNoise[level];
  }
  std::printf("denoise: fitted positions at most half as far from the curve as the input in %zu of %zu dense cases\n",
              halved, dense);
  ASSERT_GT(dense, all.size() / 4) << "too few dense cases for the measure to mean anything";
  EXPECT_GE(static_cast<double>(dense_ok), 0.99 * static_cast<double>(dense));
}
