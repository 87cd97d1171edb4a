// Generated pictures with known shapes, and the checks the sampling tests and the benchmark share:
// rasterising a reconstruction back into a mask and comparing it with the drawn one.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "connect2d/reconstruct.hpp"

namespace connect2d::test_pictures {

constexpr int kShift = 8;  // fractional bits for cv::fillPoly / cv::circle
constexpr double kOne = 1 << kShift;

inline cv::Point fixed(double x, double y) {
  return {static_cast<int>(std::lround(x * kOne)), static_cast<int>(std::lround(y * kOne))};
}

// A polygon in pixel coordinates (pixel centres at integers).
using Polygon = std::vector<cv::Point2d>;

inline std::vector<cv::Point> to_fixed(const Polygon& polygon) {
  std::vector<cv::Point> out;
  out.reserve(polygon.size());
  for (const cv::Point2d& p : polygon) out.push_back(fixed(p.x, p.y));
  return out;
}

enum class Render {
  hard,       // LINE_8: a pixel is in when its centre is (the truth masks)
  coverage,   // anti-aliased by area coverage: 8x8 supersampling, then INTER_AREA
  opencv_aa,  // cv::fillPoly with LINE_AA, which also strokes the outline and so grows the shape by
              // about half a pixel
};

// Fills `polygon` with `value` (any depth and channel count).
inline void fill(cv::Mat& image, const Polygon& polygon, const cv::Scalar& value,
                 Render render = Render::coverage) {
  if (render != Render::coverage) {
    const std::vector<std::vector<cv::Point>> polys = {to_fixed(polygon)};
    cv::fillPoly(image, polys, value, render == Render::opencv_aa ? cv::LINE_AA : cv::LINE_8, kShift);
    return;
  }
  constexpr int k = 8;
  Polygon big;
  for (const cv::Point2d& p : polygon) big.push_back({(p.x + 0.5) * k - 0.5, (p.y + 0.5) * k - 0.5});
  cv::Mat hi = cv::Mat::zeros(image.rows * k, image.cols * k, CV_8UC1);
  const std::vector<std::vector<cv::Point>> polys = {to_fixed(big)};
  cv::fillPoly(hi, polys, cv::Scalar(255), cv::LINE_8, kShift);
  cv::Mat coverage;
  cv::resize(hi, coverage, image.size(), 0, 0, cv::INTER_AREA);
  cv::Mat alpha;
  coverage.convertTo(alpha, CV_32F, 1.0 / 255);
  std::vector<cv::Mat> planes;
  cv::split(image, planes);
  for (std::size_t c = 0; c < planes.size(); ++c) {
    cv::Mat f;
    planes[c].convertTo(f, CV_32F);
    f = f.mul(1.0f - alpha) + alpha * static_cast<float>(value[static_cast<int>(c)]);
    f.convertTo(planes[c], image.depth());
  }
  cv::merge(planes, image);
}

inline Polygon regular_polygon(cv::Point2d centre, double radius, int sides, double phase = 0) {
  Polygon p;
  for (int i = 0; i < sides; ++i) {
    const double a = phase + 2 * M_PI * i / sides;
    p.push_back({centre.x + radius * std::cos(a), centre.y + radius * std::sin(a)});
  }
  return p;
}

// A disc as a fine polygon (fillPoly gives the same rasterisation rules as the reconstructed
// polygons, unlike cv::circle).
inline Polygon disc(cv::Point2d centre, double radius) {
  return regular_polygon(centre, radius, 720);
}

inline Polygon star(cv::Point2d centre, double outer, double inner, int spikes, double phase = -M_PI / 2) {
  Polygon p;
  for (int i = 0; i < 2 * spikes; ++i) {
    const double a = phase + M_PI * i / spikes;
    const double r = i % 2 == 0 ? outer : inner;
    p.push_back({centre.x + r * std::cos(a), centre.y + r * std::sin(a)});
  }
  return p;
}

inline std::string encode(const cv::Mat& image, const std::string& extension = ".png",
                          const std::vector<int>& params = {}) {
  std::vector<std::uint8_t> bytes;
  cv::imencode(extension, image, bytes, params);
  return std::string(bytes.begin(), bytes.end());
}

// The closed curves of a reconstruction filled even-odd (XOR), so that holes stay empty.
inline cv::Mat rasterise(const std::vector<Point>& points, const Result& result, cv::Size size) {
  cv::Mat acc = cv::Mat::zeros(size, CV_8UC1);
  cv::Mat one(size, CV_8UC1);
  for (const Curve& c : result.curves) {
    if (!c.closed || c.indices.size() < 3) continue;
    Polygon poly;
    for (Index i : c.indices) poly.push_back({points[i].x, points[i].y});
    one.setTo(0);
    fill(one, poly, cv::Scalar(255), Render::hard);
    cv::bitwise_xor(acc, one, acc);
  }
  return acc;
}

inline double iou(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat inter;
  cv::Mat uni;
  cv::bitwise_and(a, b, inter);
  cv::bitwise_or(a, b, uni);
  const int u = cv::countNonZero(uni);
  return u == 0 ? 1.0 : static_cast<double>(cv::countNonZero(inter)) / u;
}

inline double polygon_area(const Polygon& p) {
  double twice = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const cv::Point2d& a = p[i];
    const cv::Point2d& b = p[(i + 1) % p.size()];
    twice += a.x * b.y - b.x * a.y;
  }
  return std::abs(twice) / 2;
}

// Distance from q to the segment ab.
inline double segment_distance(const cv::Point2d& q, const cv::Point2d& a, const cv::Point2d& b) {
  const cv::Point2d ab = b - a;
  const double len2 = ab.dot(ab);
  const double t = len2 > 0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  const cv::Point2d d = q - (a + t * ab);
  return std::sqrt(d.dot(d));
}

inline double distance_to_polygon(const cv::Point2d& q, const Polygon& p) {
  double best = INFINITY;
  for (std::size_t i = 0; i < p.size(); ++i)
    best = std::min(best, segment_distance(q, p[i], p[(i + 1) % p.size()]));
  return best;
}

// Points every `step` along the closed polygon.
inline Polygon densify(const Polygon& p, double step) {
  Polygon out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const cv::Point2d a = p[i];
    const cv::Point2d b = p[(i + 1) % p.size()];
    const double len = std::sqrt((b - a).dot(b - a));
    const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
    for (int k = 0; k < n; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / n));
  }
  return out;
}

// Symmetric Hausdorff distance between two closed polygons, sampled every 0.05 px.
inline double hausdorff(const Polygon& a, const Polygon& b) {
  double h = 0;
  for (const cv::Point2d& q : densify(a, 0.05)) h = std::max(h, distance_to_polygon(q, b));
  for (const cv::Point2d& q : densify(b, 0.05)) h = std::max(h, distance_to_polygon(q, a));
  return h;
}

}  // namespace connect2d::test_pictures
