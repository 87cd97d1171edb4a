// Edge sampling: Canny edges, thinned to one point per spacing x spacing cell (the edge pixel
// nearest the cell centre), jittered by a few hundredths of a pixel so that no point sits on the
// integer grid.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "internal.hpp"

namespace connect2d::sampling::detail {
namespace {

constexpr double kJitter = 0.03;  // largest offset of an edge point from its pixel centre, per axis

struct Best {
  float distance2 = std::numeric_limits<float>::infinity();
  int x = 0;
  int y = 0;
};

// Edge pixels thinned on a grid of `spacing` cells, in row-major cell order: in each cell the edge
// pixel nearest its centre, unless it is within kMinGap * spacing of the pixel kept in an earlier
// neighbouring cell (a curve clipping the corners of two cells would otherwise give two points
// almost together, and the uneven spacing would mislead the reconstruction).
std::vector<cv::Point> thin(const cv::Mat& edges, double spacing) {
  constexpr double kMinGap = 0.6;
  const double min_gap2 = kMinGap * kMinGap * spacing * spacing;
  std::vector<cv::Point> out;
  const int cols = static_cast<int>(std::ceil(edges.cols / spacing));
  std::vector<Best> band(static_cast<std::size_t>(cols));
  std::vector<int> previous(static_cast<std::size_t>(cols), -1);  // kept point per cell of the band above
  std::vector<int> current(static_cast<std::size_t>(cols), -1);
  int band_index = 0;
  auto too_close = [&](int k, const cv::Point& p) {
    if (k < 0) return false;
    const cv::Point d = out[static_cast<std::size_t>(k)] - p;
    return static_cast<double>(d.dot(d)) < min_gap2;
  };
  auto flush = [&](bool adjacent_band) {
    if (!adjacent_band) std::fill(previous.begin(), previous.end(), -1);
    for (int cx = 0; cx < cols; ++cx) {
      Best& b = band[static_cast<std::size_t>(cx)];
      current[static_cast<std::size_t>(cx)] = -1;
      if (!std::isfinite(b.distance2)) continue;
      const cv::Point p(b.x, b.y);
      b = Best{};
      bool keep = !(cx > 0 && too_close(current[static_cast<std::size_t>(cx - 1)], p));
      for (int dx = -1; dx <= 1 && keep; ++dx) {
        const int nx = cx + dx;
        if (nx >= 0 && nx < cols && too_close(previous[static_cast<std::size_t>(nx)], p)) keep = false;
      }
      if (!keep) continue;
      current[static_cast<std::size_t>(cx)] = static_cast<int>(out.size());
      out.push_back(p);
    }
    std::swap(previous, current);
  };
  int last_flushed = -2;
  for (int y = 0; y < edges.rows; ++y) {
    const int cy = static_cast<int>(std::floor(y / spacing));
    if (cy != band_index) {
      flush(last_flushed == band_index - 1);
      last_flushed = band_index;
      band_index = cy;
    }
    const double centre_y = (cy + 0.5) * spacing - 0.5;
    const std::uint8_t* row = edges.ptr<std::uint8_t>(y);
    for (int x = 0; x < edges.cols; ++x) {
      if (row[x] == 0) continue;
      const int cx = std::min(static_cast<int>(std::floor(x / spacing)), cols - 1);
      const double dx = x - ((cx + 0.5) * spacing - 0.5);
      const double dy = y - centre_y;
      const auto d2 = static_cast<float>(dx * dx + dy * dy);
      Best& b = band[static_cast<std::size_t>(cx)];
      if (d2 < b.distance2) b = {d2, x, y};
    }
  }
  flush(last_flushed == band_index - 1);
  return out;
}

}  // namespace

SampledImage edges(const Field& field, const SamplingOptions& o) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  SampledImage out;
  out.image.width = field.values.cols;
  out.image.height = field.values.rows;
  out.from_alpha = field.from_alpha;
  out.method = Method::edges;

  cv::Mat& gray = scratch().mask;
  cv::GaussianBlur(field_8bit(field), gray, {5, 5}, 1.0, 1.0, cv::BORDER_REPLICATE);
  double high = 0;
  double low = 0;
  if (o.canny_high && o.canny_low) {
    high = *o.canny_high;
    low = *o.canny_low;
  } else {
    const double level = otsu(gray);
    out.threshold = level;
    high = o.canny_high.value_or(std::max(level, 1.0));
    low = o.canny_low.value_or(0.5 * high);
    if (low > high) high = low;
  }
  out.canny_low = low;
  out.canny_high = high;
  cv::Mat& edge_map = scratch().opened;
  cv::Canny(gray, edge_map, low, high, 3, true);
  const auto t1 = clock::now();
  out.times.mask_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();

  double spacing = o.spacing.value_or(default_spacing(field.values.cols, field.values.rows));
  std::vector<cv::Point> kept = thin(edge_map, spacing);
  for (int round = 0; round < 64 && kept.size() > o.max_points; ++round) {
    // Edge cells grow like 1/spacing along curves and 1/spacing^2 in textured regions.
    spacing *=
        std::max(1.0 + 1e-9, std::sqrt(static_cast<double>(kept.size()) / static_cast<double>(o.max_points)));
    kept = thin(edge_map, spacing);
  }
  out.spacing = spacing;

  Rng jitter(o.seed ^ 0x6a69747465724544ULL);
  out.points.reserve(kept.size());
  for (const cv::Point& p : kept) {
    const double jx = (2 * jitter.uniform() - 1) * kJitter;
    const double jy = (2 * jitter.uniform() - 1) * kJitter;
    out.points.push_back({p.x + jx, p.y + jy});
  }
  shuffle(out.points, o.seed);
  out.times.sample_ms = ms_since(t1);
  return out;
}

}  // namespace connect2d::sampling::detail
