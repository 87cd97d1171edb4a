// Side by side with the obvious alternative, cv::findContours + cv::approxPolyDP at the same
// number of vertices: Hausdorff distance to the true outline and time, printed as a table. Times
// are reported, not asserted (the machine is shared).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "connect2d/sampling/opencv.hpp"
#include "pictures.hpp"

namespace {

using namespace connect2d;
using namespace connect2d::test_pictures;

using clock_type = std::chrono::steady_clock;

template <typename F>
double median_ms(F&& f, int runs = 15) {
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) {
    const auto start = clock_type::now();
    f();
    t.push_back(std::chrono::duration<double, std::milli>(clock_type::now() - start).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// The largest closed curve of a reconstruction as a polygon.
Polygon largest_curve(const sampling::ImageReconstruction& r) {
  Polygon best;
  for (const Curve& c : r.result.curves) {
    Polygon p;
    for (Index i : c.indices) p.push_back({r.sampled.points[i].x, r.sampled.points[i].y});
    if (polygon_area(p) > polygon_area(best)) best = p;
  }
  return best;
}

std::vector<cv::Point> outer_contour(const cv::Mat& gray) {
  cv::Mat mask;
  cv::threshold(gray, mask, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  return *std::max_element(contours.begin(), contours.end(),
                           [](const auto& a, const auto& b) { return a.size() < b.size(); });
}

// approxPolyDP's epsilon giving `vertices` vertices (or the nearest count it reaches), by bisection.
double epsilon_for(const std::vector<cv::Point>& contour, std::size_t vertices) {
  double lo = 0.01;
  double hi = 50;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    std::vector<cv::Point> approx;
    cv::approxPolyDP(contour, approx, mid, true);
    if (approx.size() > vertices) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return hi;
}

struct Row {
  std::string shape;
  std::string method;
  std::size_t vertices;
  double hausdorff;
  double ms;
};

TEST(Comparison, AgainstFindContoursAndApproxPolyDP) {
  const cv::Size size(400, 300);
  const std::vector<std::pair<std::string, Polygon>> shapes = {
      {"disc r=110", disc({200.4, 150.3}, 110)},
      {"star 5 spikes", star({200.4, 155.3}, 130, 55, 5)},
  };
  std::vector<Row> rows;
  for (const auto& [name, outline] : shapes) {
    cv::Mat image(size, CV_8UC1, cv::Scalar(20));
    fill(image, outline, cv::Scalar(235));
    sampling::SamplingOptions o;
    o.spacing = 4;

    const sampling::ImageReconstruction ours = sampling::reconstruct_image(image, o);
    const Polygon ours_polygon = largest_curve(ours);
    const double ours_ms = median_ms([&] { sampling::reconstruct_image(image, o); });

    const std::vector<cv::Point> contour = outer_contour(image);
    const double eps = epsilon_for(contour, ours_polygon.size());
    std::vector<cv::Point> approx;
    cv::approxPolyDP(contour, approx, eps, true);
    Polygon theirs;
    for (const cv::Point& p : approx) theirs.push_back({static_cast<double>(p.x), static_cast<double>(p.y)});
    const double theirs_ms = median_ms([&] {
      std::vector<cv::Point> a;
      cv::approxPolyDP(outer_contour(image), a, eps, true);
    });

    const double h_ours = hausdorff(ours_polygon, outline);
    const double h_theirs = hausdorff(theirs, outline);
    rows.push_back({name, "connect2d (sub-pixel samples + Connect2D)", ours_polygon.size(), h_ours, ours_ms});
    rows.push_back({name, "findContours + approxPolyDP", theirs.size(), h_theirs, theirs_ms});

    // Both follow the outline; the vertex counts match within a few.
    EXPECT_LT(h_ours, 3.0) << name;
    EXPECT_LT(h_theirs, 3.0) << name;
    EXPECT_NEAR(static_cast<double>(theirs.size()), static_cast<double>(ours_polygon.size()),
                0.05 * static_cast<double>(ours_polygon.size()) + 2)
        << name;
  }
  std::printf("\n%-14s %-44s %8s %12s %9s\n", "shape", "method", "vertices", "Hausdorff px", "time ms");
  for (const Row& r : rows) {
    std::printf("%-14s %-44s %8zu %12.3f %9.3f\n", r.shape.c_str(), r.method.c_str(), r.vertices, r.hausdorff,
                r.ms);
  }
  std::printf(
      "(400x300 8-bit gray, anti-aliased; spacing 4 px; median of 15 runs; ours includes sampling, "
      "reconstruction and the geometry core's checks)\n\n");
}

}  // namespace
