// Noisy pictures and grainy masks: salt-and-pepper and Gaussian pixel noise, grainy textures on both
// sides of the outline, and speckled foreground masks such as a background subtractor gives, over
// scenes with thin rings, nested objects and objects a few pixels apart, from 480p to 1080p. The
// reconstruction must find one curve per object and per hole of the noise-free scene, follow that
// scene (IoU) at least as closely as the obvious OpenCV cleaning of the same picture does, and have
// no chord (an edge much longer than the spacing). The IoU against the cleaned mask is printed too.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "connect2d/io/curve_roles.hpp"
#include "connect2d/sampling/json.hpp"
#include "connect2d/sampling/opencv.hpp"
#include "connect2d/sampling/sampling.hpp"
#include "pictures.hpp"

namespace {

using namespace connect2d;
using namespace connect2d::test_pictures;

// A scene: its true mask and the same drawn anti-aliased (0..255).
struct Scene {
  std::string name;
  cv::Mat truth;
  cv::Mat coverage;
};

Scene make_scene(const std::string& name, cv::Size size) {
  Scene s;
  s.name = name;
  s.truth = cv::Mat::zeros(size, CV_8UC1);
  s.coverage = cv::Mat::zeros(size, CV_8UC1);
  const double h = size.height;
  const double w = size.width;
  auto add = [&](const Polygon& p, bool object) {
    fill(s.truth, p, cv::Scalar(object ? 255 : 0), Render::hard);
    fill(s.coverage, p, cv::Scalar(object ? 255 : 0));
  };
  if (name == "objects") {
    // A hexagon with a hole, a star, and a ring with a disc inside its hole.
    Polygon hex;
    for (const cv::Point2d& p : std::vector<cv::Point2d>{
             {0.08, 0.12}, {0.42, 0.08}, {0.47, 0.38}, {0.33, 0.52}, {0.24, 0.33}, {0.06, 0.46}})
      hex.push_back({p.x * w + 0.31, p.y * h + 0.17});
    add(hex, true);
    add(disc({0.25 * w + 0.2, 0.2 * h + 0.4}, 0.06 * h), false);
    add(star({0.74 * w + 0.3, 0.28 * h + 0.1}, 0.22 * h, 0.1 * h, 5), true);
    const cv::Point2d c{0.3 * w + 0.4, 0.76 * h + 0.3};
    add(disc(c, 0.2 * h), true);
    add(disc(c, 0.13 * h), false);
    add(disc(c, 0.07 * h), true);
  } else {
    // Thin rings (2% and 4% of the height wide) and two discs 2% of the height apart.
    for (int k = 0; k < 2; ++k) {
      const cv::Point2d c{(0.2 + 0.35 * k) * w + 0.3, 0.3 * h + 0.2};
      add(disc(c, 0.2 * h), true);
      add(disc(c, (0.2 - 0.02 * (k + 1)) * h), false);
    }
    add(disc({0.62 * w + 0.1, 0.76 * h + 0.3}, 0.15 * h), true);
    add(disc({0.62 * w + 0.1 + 0.32 * h, 0.76 * h + 0.3}, 0.15 * h), true);
  }
  return s;
}

enum class Noise { salt_and_pepper, gaussian, grainy, speckled_mask };

const char* name_of(Noise n) {
  switch (n) {
    case Noise::salt_and_pepper: return "salt-and-pepper 5%";
    case Noise::gaussian: return "gaussian sigma 40";
    case Noise::grainy: return "grainy texture";
    case Noise::speckled_mask: return "speckled mask";
  }
  return "";
}

// White noise blurred to grains of about `grain` pixels, scaled to a standard deviation of 1.
cv::Mat grain_field(cv::Size size, double grain, cv::RNG& rng) {
  cv::Mat n(size, CV_32F);
  rng.fill(n, cv::RNG::NORMAL, 0, 1);
  cv::GaussianBlur(n, n, {0, 0}, grain);
  cv::Scalar mean;
  cv::Scalar sd;
  cv::meanStdDev(n, mean, sd);
  return n / sd[0];
}

// The scene as an 8-bit gray picture (objects bright, contrast 130 levels) or, for speckled_mask,
// as a foreground mask.
cv::Mat picture(const Scene& s, Noise noise, std::uint64_t seed) {
  cv::RNG rng(seed);
  const cv::Size size = s.truth.size();
  cv::Mat f;
  s.coverage.convertTo(f, CV_32F, 1.0 / 255);
  cv::Mat out;
  if (noise == Noise::speckled_mask) {
    // A background subtractor's mask: the object with a ragged edge, pinholes and speckles.
    const cv::Mat v = f + 0.35 * grain_field(size, 1.0, rng);
    out = v > 0.5;
    cv::Mat u(size, CV_32F);
    rng.fill(u, cv::RNG::UNIFORM, 0, 1);
    out.setTo(255, u < 0.02);
    out.setTo(0, u > 0.98);
    return out;
  }
  cv::Mat img = 60 + 130 * f;
  if (noise == Noise::gaussian) {
    cv::Mat n(size, CV_32F);
    rng.fill(n, cv::RNG::NORMAL, 0, 40);
    img += n;
  } else if (noise == Noise::grainy) {
    img += 35 * grain_field(size, 1.5, rng);
  }
  img.convertTo(out, CV_8U);
  if (noise == Noise::salt_and_pepper) {
    cv::Mat u(size, CV_32F);
    rng.fill(u, cv::RNG::UNIFORM, 0, 1);
    out.setTo(0, u < 0.025);
    out.setTo(255, u > 0.975);
  }
  return out;
}

// The obvious cleaning with OpenCV alone: a Gaussian blur (sigma 2 px), Otsu's threshold (the
// middle level for masks), a 3x3 opening and closing, and cv::findContours, drawn back filled
// without the boundaries that enclose less than `speck_area`.
cv::Mat cleaned_mask(const cv::Mat& image, bool is_mask, double speck_area) {
  cv::Mat blurred;
  cv::GaussianBlur(image, blurred, {0, 0}, 2.0);
  cv::Mat mask;
  if (is_mask) {
    cv::threshold(blurred, mask, 127, 255, cv::THRESH_BINARY);
  } else {
    cv::threshold(blurred, mask, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  }
  const cv::Mat k3 = cv::getStructuringElement(cv::MORPH_RECT, {3, 3});
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, k3);
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, k3);
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(mask, contours, hierarchy, cv::RETR_TREE, cv::CHAIN_APPROX_NONE);
  // Outermost first: each boundary enclosing enough area filled as an object (even depth) or a
  // hole (odd depth), a hole's own boundary pixels staying in the object around it.
  std::vector<std::pair<int, std::size_t>> order;
  for (std::size_t i = 0; i < contours.size(); ++i) {
    int depth = 0;
    for (int p = hierarchy[i][3]; p >= 0; p = hierarchy[p][3]) ++depth;
    order.push_back({depth, i});
  }
  std::sort(order.begin(), order.end());
  cv::Mat out = cv::Mat::zeros(image.size(), CV_8UC1);
  for (const auto& [depth, i] : order) {
    if (cv::contourArea(contours[i]) < speck_area) continue;
    const int at = static_cast<int>(i);
    if (depth % 2 == 0) {
      cv::drawContours(out, contours, at, cv::Scalar(255), cv::FILLED);
    } else {
      cv::drawContours(out, contours, at, cv::Scalar(0), cv::FILLED);
      cv::drawContours(out, contours, at, cv::Scalar(255), 1);
    }
  }
  return out;
}

// Outer boundaries and holes of a mask, as cv::findContours sees them.
std::size_t contour_count(const cv::Mat& mask) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);
  return contours.size();
}

double longest_edge(const sampling::ImageReconstruction& r) {
  double longest = 0;
  for (const Curve& c : r.result.curves) {
    const std::size_t m = c.indices.size();
    for (std::size_t i = 0; i + (c.closed ? 0 : 1) < m; ++i) {
      const Point& a = r.sampled.points[c.indices[i]];
      const Point& b = r.sampled.points[c.indices[(i + 1) % m]];
      longest = std::max(longest, std::hypot(a.x - b.x, a.y - b.y));
    }
  }
  return longest;
}

struct Outcome {
  std::size_t curves = 0;
  std::size_t expected = 0;       // boundaries of the noise-free scene
  std::size_t opencv_curves = 0;  // boundaries of the cleaned mask
  double iou = 0;                 // against the noise-free scene
  double iou_opencv = 0;          // the cleaned mask against the noise-free scene
  double iou_cleaned = 0;         // against the cleaned mask
  double longest = 0;             // the longest edge, in spacings
  double smoothing = 0;
  double ms = 0;
};

Outcome run(const Scene& s, Noise noise, std::uint64_t seed) {
  const cv::Mat image = picture(s, noise, seed);
  const bool is_mask = noise == Noise::speckled_mask;
  const sampling::ImageReconstruction r = is_mask ? sampling::reconstruct_mask(image) : sampling::reconstruct_image(image);
  if (const char* dir = std::getenv("CONNECT2D_NOISY_PICTURES_DIR")) {
    // Each case drawn at twice the size, the curves in red over the picture, for looking at.
    constexpr int k = 2;
    cv::Mat view;
    cv::cvtColor(image, view, cv::COLOR_GRAY2BGR);
    cv::resize(view, view, {}, k, k, cv::INTER_NEAREST);
    for (const Curve& c : r.result.curves) {
      std::vector<cv::Point> pts;
      for (Index i : c.indices) pts.push_back(fixed(r.sampled.points[i].x * k, r.sampled.points[i].y * k));
      cv::polylines(view, std::vector<std::vector<cv::Point>>{pts}, c.closed, cv::Scalar(0, 0, 255), 1, cv::LINE_AA,
                    kShift);
    }
    cv::imwrite(std::string(dir) + "/" + s.name + "-" + std::to_string(s.truth.rows) + "-" + std::to_string(seed) + ".png",
                view);
  }
  const cv::Mat ours = rasterise(r.sampled.points, r.result, s.truth.size());
  const double spacing = r.sampled.spacing;
  const cv::Mat cleaned = cleaned_mask(image, is_mask, 6 * spacing * spacing);
  Outcome o;
  o.curves = r.result.curves.size();
  o.expected = contour_count(s.truth);
  o.opencv_curves = contour_count(cleaned);
  o.iou = iou(ours, s.truth);
  o.iou_opencv = iou(cleaned, s.truth);
  o.iou_cleaned = iou(ours, cleaned);
  o.longest = longest_edge(r) / spacing;
  o.smoothing = r.sampled.smoothing;
  o.ms = r.sampled.times.mask_ms + r.sampled.times.sample_ms + r.result.stats.times.total_ms;
  return o;
}

TEST(NoisyPictures, OneCurvePerObjectAndHoleWithoutChords) {
  const std::vector<cv::Size> sizes = {{640, 480}, {1280, 720}, {1920, 1080}};
  const std::vector<Noise> noises = {Noise::salt_and_pepper, Noise::gaussian, Noise::grainy, Noise::speckled_mask};
  std::printf("\n%-8s %-10s %-19s %6s %6s %6s %7s %7s %8s %7s %6s %7s\n", "scene", "size", "noise", "curves", "truth",
              "opencv", "IoU", "IoU cv", "vs clean", "edge/sp", "sigma", "ms");
  int failures = 0;
  std::uint64_t seed = 1;
  for (const std::string name : {"objects", "rings"}) {
    for (const cv::Size& size : sizes) {
      const Scene s = make_scene(name, size);
      for (Noise noise : noises) {
        const Outcome o = run(s, noise, seed++);
        const bool ok = o.curves == o.expected && o.iou >= 0.95 && o.iou >= o.iou_opencv - 0.005 && o.longest <= 4;
        failures += ok ? 0 : 1;
        std::printf("%-8s %4dx%-5d %-19s %6zu %6zu %6zu %7.4f %7.4f %8.4f %7.2f %6.1f %7.1f%s\n", name.c_str(),
                    size.width, size.height, name_of(noise), o.curves, o.expected, o.opencv_curves, o.iou,
                    o.iou_opencv, o.iou_cleaned, o.longest, o.smoothing, o.ms, ok ? "" : "  FAIL");
        const std::string where = name + " " + std::to_string(size.height) + "p " + name_of(noise);
        EXPECT_EQ(o.curves, o.expected) << where;
        EXPECT_GE(o.iou, 0.95) << where;
        EXPECT_GE(o.iou, o.iou_opencv - 0.005) << where;
        EXPECT_LE(o.longest, 4.0) << where;
      }
    }
  }
  std::printf("%d of %zu cases fail (IoU: against the noise-free scene; IoU cv: the cleaned mask against it;\n"
              "vs clean: ours against the cleaned mask; sigma: the smoothing chosen)\n\n",
              failures, 2 * sizes.size() * noises.size());
}

TEST(NoisyPictures, CleanPicturesAreNotSmoothedAndTheJsonSaysWhich) {
  const Scene s = make_scene("objects", {640, 480});
  const cv::Mat clean = picture(s, Noise::salt_and_pepper, 7);  // 5% of the pixels flipped: the 3x3 clean-up copes
  cv::Mat plain;
  s.coverage.convertTo(plain, CV_8U, 130.0 / 255, 60);
  for (const cv::Mat& image : {plain, clean}) {
    const sampling::ImageReconstruction r = sampling::reconstruct_image(image);
    EXPECT_EQ(r.sampled.smoothing, 0.0);
    EXPECT_EQ(r.sampled.specks, 0u);
    EXPECT_EQ(sampling::to_json(r)["sampling"]["smoothing"], 0.0);
  }
  const sampling::ImageReconstruction grainy = sampling::reconstruct_image(picture(s, Noise::grainy, 7));
  EXPECT_GT(grainy.sampled.smoothing, 0.0);
  EXPECT_GT(grainy.sampled.specks, 0u);
  const nlohmann::json doc = sampling::to_json(grainy);
  EXPECT_EQ(doc["sampling"]["smoothing"], grainy.sampled.smoothing);
  EXPECT_EQ(doc["sampling"]["specks"], grainy.sampled.specks);
  const sampling::ImageReconstruction back = sampling::reconstruction_from_json(doc);
  EXPECT_EQ(back.sampled.smoothing, grainy.sampled.smoothing);
  EXPECT_EQ(back.sampled.specks, grainy.sampled.specks);
}

// A walking figure (body, head, two legs) as a background subtractor would see it: every frame's
// mask speckled and ragged afresh. Every frame must give the one figure and nothing else: no holes,
// no ribbons.
TEST(NoisyPictures, FlickeringMasksGiveTheFigureInEveryFrame) {
  const cv::Size size(640, 480);
  int wrong = 0;
  double worst = 1;
  for (int frame = 0; frame < 30; ++frame) {
    const double x = 200 + 6.0 * frame;
    Scene s;
    s.truth = cv::Mat::zeros(size, CV_8UC1);
    s.coverage = cv::Mat::zeros(size, CV_8UC1);
    std::vector<Polygon> parts = {regular_polygon({x, 250}, 60, 180), disc({x + 4, 168}, 34)};
    const double swing = 15 + 20 * std::sin(frame * 0.4);  // the feet at least 16 px apart
    for (const double side : {-1.0, 1.0}) {
      const cv::Point2d hip{x + 22 * side, 290};
      const cv::Point2d foot{x + 22 * side + side * swing, 430};
      const cv::Point2d d = foot - hip;
      const cv::Point2d n = cv::Point2d(-d.y, d.x) * (9 / std::hypot(d.x, d.y));
      parts.push_back({hip + n, foot + n, foot - n, hip - n});
    }
    for (const Polygon& p : parts) {
      fill(s.truth, p, cv::Scalar(255), Render::hard);
      fill(s.coverage, p, cv::Scalar(255));
    }
    const cv::Mat mask = picture(s, Noise::speckled_mask, 100 + static_cast<std::uint64_t>(frame));
    cv::Mat guide;
    s.coverage.convertTo(guide, CV_8U, 120.0 / 255, 70);
    for (const bool guided : {false, true}) {
      const sampling::ImageReconstruction r = sampling::reconstruct_mask(mask, {}, sampling::image_options(),
                                                                         guided ? guide : cv::Mat());
      const std::vector<io::CurveRole> roles = io::curve_roles(r.sampled.points, r.result.curves);
      const double overlap = iou(rasterise(r.sampled.points, r.result, size), s.truth);
      worst = std::min(worst, overlap);
      const bool ok = roles.size() == 1 && roles[0] == io::CurveRole::outer && overlap >= 0.95;
      wrong += ok ? 0 : 1;
      EXPECT_TRUE(ok) << "frame " << frame << (guided ? " guided" : "") << ": " << roles.size() << " curves, IoU "
                      << overlap;
    }
  }
  std::printf("flickering masks: %d of 60 frames wrong, worst IoU %.4f\n", wrong, worst);
}

}  // namespace
