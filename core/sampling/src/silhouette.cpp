// Silhouette sampling: foreground mask, its boundary chains, samples every `spacing` pixels of arc
// length, each refined to the sub-pixel position where the lightly smoothed field crosses the
// foreground level.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <optional>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "internal.hpp"

namespace connect2d::sampling::detail {
namespace {

constexpr double kSigma = 0.8;   // of the Gaussian the field is smoothed with before refinement
constexpr int kRadius = 3;       // of its kernel
constexpr int kPatch = 3;        // smoothed values are needed within +-kPatch pixels of a sample
constexpr double kSearch = 1.5;  // the level crossing is searched within +-kSearch pixels
constexpr double kSqrt2 = 1.4142135623730950488;

// Noisy pictures (see silhouette()). A boundary enclosing less than kSpeckArea spacings squared
// is a speck; a picture is noisy with kNoisySpecks specks or more, or with a pixel noise (below) of
// kPixelNoise or more. The mask of a noisy picture comes from the field smoothed with the first
// kSmoothing sigma (pixels) that leaves fewer specks, and not below kSigmaPerNoise times the pixel
// noise (white noise of relative deviation 0.2, a contrast-to-noise ratio of 2.5 per pixel: sigma
// 2, which brings it to about 0.03).
constexpr double kSpeckArea = 6;
constexpr std::size_t kNoisySpecks = 8;
constexpr std::array<double, 3> kSmoothing = {1.0, 2.0, 3.0};
constexpr double kPixelNoise = 0.05;
constexpr double kSigmaPerNoise = 10;

// Pixel noise, relative to the contrast: the mean absolute difference between the field and its
// 3x3 median (`median`: a buffer), over the difference between the mean levels above and below
// `level` (0..255; 255 for masks), over every other row. About 0.01 or less for clean pictures,
// where only edge pixels differ from their median.
double pixel_noise(const cv::Mat& f8, double level, bool is_mask, cv::Mat& median) {
  cv::medianBlur(f8, median, 3);
  std::array<std::uint64_t, 256> histogram{};
  std::uint64_t difference = 0;
  std::uint64_t pixels = 0;
  for (int y = 0; y < f8.rows; y += 2) {
    pixels += static_cast<std::uint64_t>(f8.cols);
    const std::uint8_t* row = f8.ptr<std::uint8_t>(y);
    const std::uint8_t* m = median.ptr<std::uint8_t>(y);
    for (int x = 0; x < f8.cols; ++x) {
      ++histogram[row[x]];
      difference += static_cast<std::uint64_t>(std::abs(row[x] - m[x]));
    }
  }
  double contrast = 255;
  if (!is_mask) {
    double sum[2] = {0, 0};
    double count[2] = {0, 0};
    for (int v = 0; v < 256; ++v) {
      const int side = v > level ? 1 : 0;
      sum[side] += static_cast<double>(histogram[v]) * v;
      count[side] += static_cast<double>(histogram[v]);
    }
    if (count[0] == 0 || count[1] == 0) return 0;
    contrast = sum[1] / count[1] - sum[0] / count[0];
  }
  return contrast > 0 && pixels > 0 ? static_cast<double>(difference) / static_cast<double>(pixels) / contrast : 0;
}

struct Kernel {
  std::array<double, 2 * kRadius + 1> w{};
  Kernel() {
    double sum = 0;
    for (int k = -kRadius; k <= kRadius; ++k) {
      w[k + kRadius] = std::exp(-0.5 * k * k / (kSigma * kSigma));
      sum += w[k + kRadius];
    }
    for (double& v : w) v /= sum;
  }
};

const Kernel& kernel() {
  static const Kernel k;
  return k;
}

// The field around one pixel, smoothed, minus the level and signed so that the foreground is
// positive: v(x, y) for |x - cx|, |y - cy| <= kPatch, borders replicated.
template <typename T>
class Patch {
 public:
  static constexpr int kSize = 2 * kPatch + 1;

  Patch(const cv::Mat& field, int cx, int cy, double level, double sign) : cx_(cx), cy_(cy) {
    constexpr int kSrc = kSize + 2 * kRadius;
    const Kernel& g = kernel();
    // Horizontal pass over kSrc rows, kSize columns.
    std::array<std::array<double, kSize>, kSrc> rows{};
    for (int r = 0; r < kSrc; ++r) {
      const int y = std::clamp(cy - kPatch - kRadius + r, 0, field.rows - 1);
      const T* row = field.ptr<T>(y);
      for (int c = 0; c < kSize; ++c) {
        double acc = 0;
        for (int k = -kRadius; k <= kRadius; ++k) {
          const int x = std::clamp(cx - kPatch + c + k, 0, field.cols - 1);
          acc += g.w[k + kRadius] * static_cast<double>(row[x]);
        }
        rows[r][c] = acc;
      }
    }
    for (int r = 0; r < kSize; ++r) {
      for (int c = 0; c < kSize; ++c) {
        double acc = 0;
        for (int k = 0; k <= 2 * kRadius; ++k) acc += g.w[k] * rows[r + k][c];
        v_[r][c] = sign * (acc - level);
      }
    }
  }

  // Bilinear interpolation at (x, y), clamped to the patch.
  double at(double x, double y) const {
    const double fx = std::clamp(x - (cx_ - kPatch), 0.0, kSize - 1.0);
    const double fy = std::clamp(y - (cy_ - kPatch), 0.0, kSize - 1.0);
    const int ix = std::min(static_cast<int>(fx), kSize - 2);
    const int iy = std::min(static_cast<int>(fy), kSize - 2);
    const double tx = fx - ix;
    const double ty = fy - iy;
    const double top = v_[iy][ix] + tx * (v_[iy][ix + 1] - v_[iy][ix]);
    const double bottom = v_[iy + 1][ix] + tx * (v_[iy + 1][ix + 1] - v_[iy + 1][ix]);
    return top + ty * (bottom - top);
  }

 private:
  int cx_;
  int cy_;
  std::array<std::array<double, kSize>, kSize> v_{};
};

struct Chain {
  const std::vector<cv::Point>* pixels = nullptr;
  std::vector<double> cumulative;  // arc length at each pixel; the closing step last
  double length() const { return cumulative.back(); }
};

Chain make_chain(const std::vector<cv::Point>& pixels) {
  Chain c;
  c.pixels = &pixels;
  c.cumulative.resize(pixels.size() + 1);
  c.cumulative[0] = 0;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const cv::Point& a = pixels[i];
    const cv::Point& b = pixels[(i + 1) % pixels.size()];
    const int manhattan = std::abs(a.x - b.x) + std::abs(a.y - b.y);
    c.cumulative[i + 1] = c.cumulative[i] + (manhattan == 2 ? kSqrt2 : manhattan == 1 ? 1.0 : 0.0);
  }
  return c;
}

// The position at arc length s along the closed chain (0 <= s < length), starting the search for
// its segment at `hint`.
Point chain_at(const Chain& c, double s, std::size_t& hint) {
  const std::vector<cv::Point>& px = *c.pixels;
  const std::size_t n = px.size();
  s = std::fmod(s, c.length());
  if (s < 0) s += c.length();
  if (hint >= n || c.cumulative[hint] > s) hint = 0;
  while (hint + 1 < n && c.cumulative[hint + 1] <= s) ++hint;
  const cv::Point& a = px[hint];
  const cv::Point& b = px[(hint + 1) % n];
  const double step = c.cumulative[hint + 1] - c.cumulative[hint];
  const double t = step > 0 ? (s - c.cumulative[hint]) / step : 0;
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
}

bool foreground(const cv::Mat& mask, double x, double y) {
  const int ix = static_cast<int>(std::lround(x));
  const int iy = static_cast<int>(std::lround(y));
  if (ix < 0 || iy < 0 || ix >= mask.cols || iy >= mask.rows) return false;
  return mask.at<std::uint8_t>(iy, ix) != 0;
}

// The outward normal at chain position p from the chain's tangent: of the two normals, the one
// pointing off the mask. Zero when the tangent is.
Point outward_normal(const cv::Mat& mask, Point p, Point tangent) {
  const double tl = std::hypot(tangent.x, tangent.y);
  if (!(tl > 0)) return {0, 0};
  Point normal{tangent.y / tl, -tangent.x / tl};
  const bool plus = foreground(mask, p.x + normal.x, p.y + normal.y);
  const bool minus = foreground(mask, p.x - normal.x, p.y - normal.y);
  if (plus && !minus) normal = {-normal.x, -normal.y};
  return normal;
}

// The t in [-range, range] at which f(p + t d) goes from positive (inside) to not positive: the
// crossing nearest to `target` of those bracketed on a grid of quarter pixels, then bisected.
template <typename F>
std::optional<double> crossing(const F& f, Point p, Point d, double range, double target) {
  const int steps = static_cast<int>(std::lround(8 * range));
  const double step = 2 * range / steps;
  double best_lo = 0;
  double best_distance = INFINITY;
  double prev_t = -range;
  double prev = f(p.x + prev_t * d.x, p.y + prev_t * d.y);
  for (int i = 1; i <= steps; ++i) {
    const double t = -range + i * step;
    const double v = f(p.x + t * d.x, p.y + t * d.y);
    if (prev > 0 && v <= 0) {
      const double distance = std::abs(prev_t + 0.5 * step - target);
      if (distance < best_distance) {
        best_distance = distance;
        best_lo = prev_t;
      }
    }
    prev_t = t;
    prev = v;
  }
  if (!std::isfinite(best_distance)) return std::nullopt;
  double lo = best_lo;
  double hi = best_lo + step;
  for (int i = 0; i < 20; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (f(p.x + mid * d.x, p.y + mid * d.y) > 0) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

// Refines the chain position p (on a boundary pixel of the mask), given the chain's tangent there:
// along the gradient of the smoothed field, to where it crosses the level nearest to half a pixel
// outward; failing that, half a pixel outward.
template <typename T>
Point refine(const cv::Mat& field, const cv::Mat& mask, double level, double sign, Point p, Point tangent) {
  const int cx = static_cast<int>(std::lround(p.x));
  const int cy = static_cast<int>(std::lround(p.y));
  const Patch<T> patch(field, cx, cy, level, sign);
  const Point normal = outward_normal(mask, p, tangent);

  // Search direction: down the gradient of the smoothed field (it grows into the foreground).
  const double gx = 0.5 * (patch.at(p.x + 1, p.y) - patch.at(p.x - 1, p.y));
  const double gy = 0.5 * (patch.at(p.x, p.y + 1) - patch.at(p.x, p.y - 1));
  const double gl = std::hypot(gx, gy);
  Point d = normal;
  if (gl > 1e-6) d = {-gx / gl, -gy / gl};
  if (d.x == 0 && d.y == 0) return p;

  const auto f = [&](double x, double y) { return patch.at(x, y); };
  if (const auto t = crossing(f, p, d, kSearch, 0.5)) return {p.x + *t * d.x, p.y + *t * d.y};
  const Point out = (normal.x != 0 || normal.y != 0) ? normal : d;
  return {p.x + 0.5 * out.x, p.y + 0.5 * out.y};
}

// For a mask from elsewhere (a background subtractor) with the frame it came from as `guide`
// (8-bit gray): the position near p where the guide crosses the midpoint between its values just
// inside and just outside the mask, when those differ by at least kMinContrast.
std::optional<Point> refine_guided(const cv::Mat& guide, const cv::Mat& mask, Point p, Point tangent) {
  constexpr double kMinContrast = 24;
  constexpr double kReach = 2.5;  // inside and outside values are taken this far along the normal
  const Point n = outward_normal(mask, p, tangent);
  if (n.x == 0 && n.y == 0) return std::nullopt;
  const Patch<std::uint8_t> patch(guide, static_cast<int>(std::lround(p.x)),
                                  static_cast<int>(std::lround(p.y)), 0, 1);
  const double inside = patch.at(p.x - kReach * n.x, p.y - kReach * n.y);
  const double outside = patch.at(p.x + kReach * n.x, p.y + kReach * n.y);
  if (std::abs(inside - outside) < kMinContrast) return std::nullopt;
  const double level = 0.5 * (inside + outside);
  const double sign = inside > outside ? 1.0 : -1.0;
  const auto f = [&](double x, double y) { return sign * (patch.at(x, y) - level); };
  // Along the guide's gradient when it roughly agrees with the mask's normal.
  Point d = n;
  const double gx = 0.5 * (f(p.x + 1, p.y) - f(p.x - 1, p.y));
  const double gy = 0.5 * (f(p.x, p.y + 1) - f(p.x, p.y - 1));
  const double gl = std::hypot(gx, gy);
  if (gl > 1e-6 && -(gx * n.x + gy * n.y) / gl > 0.7) d = {-gx / gl, -gy / gl};
  const auto t = crossing(f, p, d, 2.0, 0.0);
  if (!t) return std::nullopt;
  return Point{p.x + *t * d.x, p.y + *t * d.y};
}

// Area enclosed by a chain of pixel centres (shoelace), unsigned.
double chain_area(const std::vector<cv::Point>& c) {
  double twice = 0;
  for (std::size_t i = 0, n = c.size(); i < n; ++i) {
    const cv::Point& a = c[i];
    const cv::Point& b = c[(i + 1) % n];
    twice += static_cast<double>(a.x) * b.y - static_cast<double>(b.x) * a.y;
  }
  return std::abs(twice) / 2;
}

// 3x3 opening and closing: removes specks, pinholes and one- or two-pixel spurs and bridges. What
// the opening cut from the objects it kept (the last pixels of a sharp tip) is grown back within
// the original mask for kRestore pixels (geodesic dilation), so tips stay sharp.
void clean_up(cv::Mat& mask, cv::Mat& opened) {
  constexpr int kRestore = 3;
  const cv::Mat k3 = cv::getStructuringElement(cv::MORPH_RECT, {3, 3});
  cv::morphologyEx(mask, opened, cv::MORPH_OPEN, k3);
  for (int i = 0; i < kRestore; ++i) {
    cv::dilate(opened, opened, k3);
    cv::bitwise_and(opened, mask, opened);
  }
  cv::morphologyEx(opened, mask, cv::MORPH_CLOSE, k3);
}

// Arc-length positions of the samples on a chain: n equally spaced, except that each sharp corner
// (turning by more than kCornerAngle over kCornerReach pixels on each side, a local maximum) takes
// the place of the sample nearest to it, so that tips and corners are on the curve.
std::vector<double> sample_positions(const Chain& c, std::size_t n) {
  constexpr int kCornerReach = 3;
  constexpr double kCornerAngle = 1.0;  // radians, about 57 degrees
  const double step = c.length() / static_cast<double>(n);
  std::vector<double> s(n);
  for (std::size_t k = 0; k < n; ++k) s[k] = static_cast<double>(k) * step;

  const std::vector<cv::Point>& px = *c.pixels;
  const auto m = static_cast<int>(px.size());
  if (m < 4 * kCornerReach) return s;
  std::vector<double> turn(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) {
    const cv::Point& a = px[static_cast<std::size_t>((i - kCornerReach + m) % m)];
    const cv::Point& p = px[static_cast<std::size_t>(i)];
    const cv::Point& b = px[static_cast<std::size_t>((i + kCornerReach) % m)];
    const cv::Point u = p - a;
    const cv::Point v = b - p;
    turn[static_cast<std::size_t>(i)] =
        std::abs(std::atan2(static_cast<double>(u.cross(v)), static_cast<double>(u.dot(v))));
  }
  std::vector<double> claimed(n, 0.0);  // turning of the corner that took each sample
  for (int i = 0; i < m; ++i) {
    const double t = turn[static_cast<std::size_t>(i)];
    if (t < kCornerAngle) continue;
    bool peak = true;
    for (int d = -kCornerReach; d <= kCornerReach && peak; ++d) {
      if (d == 0) continue;
      const double other = turn[static_cast<std::size_t>((i + d + m) % m)];
      // Ties go to the first pixel of a plateau.
      peak = d < 0 ? other < t : other <= t;
    }
    if (!peak) continue;
    const double at = c.cumulative[static_cast<std::size_t>(i)];
    const auto k = static_cast<std::size_t>(std::lround(at / step)) % n;
    if (t > claimed[k]) {
      claimed[k] = t;
      s[k] = at;
    }
  }
  return s;
}

}  // namespace

SampledImage silhouette(const Field& field, const SamplingOptions& o, bool is_mask, const cv::Mat* guide) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const cv::Mat& values = field.values;
  SampledImage out;
  out.image.width = values.cols;
  out.image.height = values.rows;
  out.from_alpha = field.from_alpha;

  double lo = 0;
  double hi = 0;
  cv::minMaxLoc(values, &lo, &hi);
  if (!(lo < hi)) {
    throw ImageError(ImageErrorCode::empty, "nothing to sample: the image has the same value everywhere");
  }

  // The level, on the 0..255 scale, and the mask: foreground above it (below it with invert).
  const bool invert = o.invert && !is_mask;
  double level255 = 127.5;
  if (!is_mask) {
    if (o.threshold) {
      level255 = *o.threshold;
    } else if (!field.from_alpha) {
      level255 =
          otsu(field_8bit(field)) + 0.5;  // between the last background value and the first foreground one
    }
  }
  out.threshold = level255;
  const double level = level255 * field.scale;
  const double nominal_spacing = o.spacing.value_or(default_spacing(values.cols, values.rows));
  const double speck_area = kSpeckArea * nominal_spacing * nominal_spacing;

  // The mask of `f` (the field or a smoothed copy), cleaned up, and its boundary chains.
  cv::Mat& mask = scratch().mask;
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  auto find_boundaries = [&](const cv::Mat& f) {
    cv::threshold(f, mask, std::floor(level), 255, invert ? cv::THRESH_BINARY_INV : cv::THRESH_BINARY);
    if (mask.depth() != CV_8U) mask.convertTo(mask, CV_8U);
    clean_up(mask, scratch().opened);
    contours.clear();
    hierarchy.clear();
    cv::findContours(mask, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);
  };

  // Noise: when the mask breaks up into many specks (objects or holes too small to be drawn at the
  // spacing), grain or pixel noise is larger than the clean-up removes; strong pixel noise also
  // makes every boundary ragged. Then the mask comes from the field smoothed with the smallest
  // Gaussian that leaves few specks, and the specks left are not sampled. The samples are still
  // refined on the field itself, near the smoothed mask's boundary: smoothing moves the level
  // crossings inward on curved and thin parts.
  auto specks = [&] {
    std::size_t small = 0;
    for (const auto& c : contours) small += chain_area(c) < speck_area ? 1 : 0;
    return small;
  };
  find_boundaries(values);
  std::size_t small = specks();
  const double eta = pixel_noise(field_8bit(field), level255, is_mask, scratch().smooth);
  const double min_sigma = eta >= kPixelNoise ? kSigmaPerNoise * eta : 0;
  const bool noisy = small >= kNoisySpecks || min_sigma > 0;
  if (noisy) {
    cv::Mat& smooth = scratch().smooth;
    for (const double sigma : kSmoothing) {
      if (sigma < min_sigma && sigma != kSmoothing.back()) continue;
      cv::GaussianBlur(values, smooth, {0, 0}, sigma, sigma, cv::BORDER_REPLICATE);
      find_boundaries(smooth);
      out.smoothing = sigma;
      small = specks();
      if (small < kNoisySpecks) break;
    }
  }
  const auto t1 = clock::now();
  out.times.mask_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();

  // Which chains to sample: all (without specks when the picture is noisy), or the largest object
  // (outer boundary minus holes) and its holes.
  std::vector<std::size_t> chosen;
  if (o.largest_only) {
    int best = -1;
    double best_area = -1;
    for (std::size_t i = 0; i < contours.size(); ++i) {
      if (hierarchy[i][3] >= 0) continue;  // a hole
      double area = chain_area(contours[i]);
      for (int h = hierarchy[i][2]; h >= 0; h = hierarchy[h][0]) area -= chain_area(contours[h]);
      if (area > best_area) {
        best_area = area;
        best = static_cast<int>(i);
      }
    }
    if (best >= 0) {
      chosen.push_back(static_cast<std::size_t>(best));
      for (int h = hierarchy[best][2]; h >= 0; h = hierarchy[h][0]) {
        if (!noisy || chain_area(contours[h]) >= speck_area) chosen.push_back(static_cast<std::size_t>(h));
      }
    }
  } else {
    for (std::size_t i = 0; i < contours.size(); ++i) {
      if (!noisy || chain_area(contours[i]) >= speck_area) chosen.push_back(i);
    }
  }
  out.specks = noisy ? small : 0;

  std::vector<Chain> chains;
  chains.reserve(chosen.size());
  for (std::size_t i : chosen) {
    if (contours[i].size() >= 3) chains.push_back(make_chain(contours[i]));
  }

  // Spacing, raised until the samples fit in max_points.
  double spacing = o.spacing.value_or(default_spacing(values.cols, values.rows));
  auto count_samples = [&](double s) {
    std::size_t total = 0;
    for (const Chain& c : chains) {
      const auto n = static_cast<std::size_t>(std::floor(c.length() / s));
      if (n >= 4) total += n;
    }
    return total;
  };
  for (int round = 0; round < 64; ++round) {
    const std::size_t total = count_samples(spacing);
    if (total <= o.max_points) break;
    spacing *= std::max(1.0 + 1e-9, static_cast<double>(total) / static_cast<double>(o.max_points));
  }
  out.spacing = spacing;

  out.points.reserve(count_samples(spacing));
  const bool sixteen = values.depth() == CV_16U;
  const double sign = invert ? -1.0 : 1.0;
  for (const Chain& c : chains) {
    const auto n = static_cast<std::size_t>(std::floor(c.length() / spacing));
    if (n < 4) continue;
    ++out.boundaries;
    std::size_t hint = 0;
    std::size_t hint_before = 0;
    std::size_t hint_after = 0;
    for (const double s : sample_positions(c, n)) {
      const Point p = chain_at(c, s, hint);
      const Point before = chain_at(c, s - 2.0, hint_before);
      const Point after = chain_at(c, s + 2.0, hint_after);
      const Point tangent{after.x - before.x, after.y - before.y};
      if (guide != nullptr) {
        if (const auto q = refine_guided(*guide, mask, p, tangent)) {
          out.points.push_back(*q);
          continue;
        }
      }
      out.points.push_back(sixteen ? refine<std::uint16_t>(values, mask, level, sign, p, tangent)
                                   : refine<std::uint8_t>(values, mask, level, sign, p, tangent));
    }
  }
  shuffle(out.points, o.seed);
  out.times.sample_ms = ms_since(t1);
  return out;
}

}  // namespace connect2d::sampling::detail
