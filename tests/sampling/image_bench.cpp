// connect2d_image_bench: per-stage times (decode, mask or edge map, sampling, reconstruction) of
// reconstruct_image on generated silhouettes, and the frame rate of `connect2d video`.
//
//   connect2d_image_bench [--quick] [--repeat N] [--video-frames N] [--threads N] [--no-video]
//                         [--tuned-malloc]
//
// --tuned-malloc keeps freed memory in the heap (mallopt), as a long-running server would after
// warming up; without it every call pays the page faults of fresh multi-megabyte buffers, which on
// some virtual machines costs more than the computation. Times are medians; the machine may be
// shared, so compare runs with care.
#include <fcntl.h>
#include <malloc.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "connect2d/sampling/sampling.hpp"

extern char** environ;

namespace {

using clock_type = std::chrono::steady_clock;

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// A smooth blob: r(theta) = base * (1 + sum of a few harmonics), fixed coefficients.
std::vector<cv::Point> blob(cv::Point2d centre, double base, double phase, int shift) {
  std::vector<cv::Point> out;
  const double scale = 1 << shift;
  for (int k = 0; k < 1024; ++k) {
    const double t = 2 * M_PI * k / 1024;
    const double r = base * (1 + 0.18 * std::cos(3 * t + phase) + 0.1 * std::sin(5 * t + 2 * phase) +
                             0.05 * std::cos(7 * t - phase));
    out.emplace_back(static_cast<int>(std::lround((centre.x + r * std::cos(t)) * scale)),
                     static_cast<int>(std::lround((centre.y + r * std::sin(t)) * scale)));
  }
  return out;
}

// A silhouette picture: a large blob with a hole and two small objects, anti-aliased.
cv::Mat silhouette(cv::Size size, int frame = 0) {
  cv::Mat image(size, CV_8UC1, cv::Scalar(25));
  const double s = std::min(size.width, size.height);
  const double dx = frame * s / 400.0;
  constexpr int kShift = 4;
  const cv::Scalar fg(235);
  const cv::Scalar bg(25);
  cv::fillPoly(image,
               std::vector<std::vector<cv::Point>>{
                   blob({size.width * 0.45 + dx, size.height * 0.5}, 0.3 * s, 0.1 * frame, kShift)},
               fg, cv::LINE_AA, kShift);
  cv::fillPoly(image,
               std::vector<std::vector<cv::Point>>{
                   blob({size.width * 0.45 + dx, size.height * 0.5}, 0.08 * s, 0.5, kShift)},
               bg, cv::LINE_AA, kShift);
  cv::fillPoly(image,
               std::vector<std::vector<cv::Point>>{
                   blob({size.width * 0.85, size.height * 0.2}, 0.07 * s, 1.0, kShift)},
               fg, cv::LINE_AA, kShift);
  cv::fillPoly(image,
               std::vector<std::vector<cv::Point>>{
                   blob({size.width * 0.82, size.height * 0.8}, 0.05 * s, 2.0, kShift)},
               fg, cv::LINE_AA, kShift);
  return image;
}

std::string encode_png(const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  cv::imencode(".png", image, bytes);
  return std::string(bytes.begin(), bytes.end());
}

void bench_images(const std::vector<cv::Size>& sizes, int repeat) {
  std::printf(
      "reconstruct_image on generated silhouettes (PNG, Method::silhouette, default spacing), median of %d\n",
      repeat);
  std::printf("%-10s %-5s %9s %7s %8s %9s %9s %9s %8s %9s\n", "size", "png", "KiB", "points", "decode",
              "mask", "sampling", "reconstr", "total", "wall ms");
  for (const cv::Size& size : sizes) {
    const cv::Mat gray = silhouette(size);
    cv::Mat colour;
    cv::cvtColor(gray, colour, cv::COLOR_GRAY2BGR);
    for (const auto& [kind, image] : {std::pair<const char*, cv::Mat>{"gray", gray}, {"BGR", colour}}) {
      const std::string png = encode_png(image);
      std::vector<double> decode, mask, sample, geometry, total, wall;
      std::size_t points = 0;
      connect2d::sampling::reconstruct_image(png);  // warm-up
      for (int r = 0; r < repeat; ++r) {
        const auto start = clock_type::now();
        const connect2d::sampling::ImageReconstruction result = connect2d::sampling::reconstruct_image(png);
        wall.push_back(std::chrono::duration<double, std::milli>(clock_type::now() - start).count());
        const auto& t = result.sampled.times;
        decode.push_back(t.decode_ms);
        mask.push_back(t.mask_ms);
        sample.push_back(t.sample_ms);
        geometry.push_back(result.result.stats.times.total_ms);
        total.push_back(t.decode_ms + t.mask_ms + t.sample_ms + result.result.stats.times.total_ms);
        points = result.sampled.points.size();
      }
      char label[32];
      std::snprintf(label, sizeof label, "%dx%d", size.width, size.height);
      std::printf("%-10s %-5s %9.1f %7zu %8.2f %9.2f %9.2f %9.2f %8.2f %9.2f\n", label, kind,
                  static_cast<double>(png.size()) / 1024.0, points, median(decode), median(mask),
                  median(sample), median(geometry), median(total), median(wall));
    }
  }
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `connect2d ARGS`, stderr to `err_path`; returns the wall time in seconds (or -1).
double run_cli(const std::vector<std::string>& args, const std::string& err_path) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> storage = {CONNECT2D_CLI};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  argv.reserve(storage.size() + 1);
  for (std::string& s : storage) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const auto start = clock_type::now();
  if (posix_spawn(&pid, CONNECT2D_CLI, &actions, nullptr, argv.data(), environ) != 0) return -1;
  posix_spawn_file_actions_destroy(&actions);
  int status = 0;
  waitpid(pid, &status, 0);
  const double seconds = std::chrono::duration<double>(clock_type::now() - start).count();
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? seconds : -1;
}

void bench_video(cv::Size size, int frames, const std::string& threads) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("connect2d-image-bench-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string video = (dir / "moving.avi").string();
  {
    cv::VideoWriter writer(video, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30, size, true);
    if (!writer.isOpened()) {
      std::printf("cannot write an MJPG video; video benchmark skipped\n");
      return;
    }
    cv::Mat colour;
    for (int i = 0; i < frames; ++i) {
      cv::cvtColor(silhouette(size, i), colour, cv::COLOR_GRAY2BGR);
      writer.write(colour);
    }
  }
  std::printf(
      "\nconnect2d video, %dx%d MJPG, %d frames, --threads %s (wall: the whole process, with start-up and "
      "the median background; pipeline: as the command reports it)\n",
      size.width, size.height, frames, threads.c_str());
  std::printf("%-34s %9s %10s %13s\n", "foreground", "wall s", "wall fps", "pipeline fps");
  const std::string out = (dir / "out.ndjson").string();
  const std::string err = (dir / "stderr.txt").string();
  const std::vector<std::pair<std::string, std::vector<std::string>>> modes = {
      {"background subtraction (MOG2)", {}},
      {"threshold (--threshold 128)", {"--threshold", "128"}},
  };
  for (const auto& [name, extra] : modes) {
    std::vector<std::string> args = {"video", video, "--out", out, "--threads", threads};
    args.insert(args.end(), extra.begin(), extra.end());
    const double seconds = run_cli(args, err);
    const std::string summary = slurp(err);
    double pipeline_fps = 0;
    const std::size_t open = summary.rfind(" (");
    if (open != std::string::npos) pipeline_fps = std::atof(summary.c_str() + open + 2);
    if (seconds < 0) {
      std::printf("%-34s failed: %s\n", name.c_str(), summary.c_str());
      continue;
    }
    std::printf("%-34s %9.2f %10.1f %13.1f\n", name.c_str(), seconds, frames / seconds, pipeline_fps);
  }
  std::error_code ignored;
  std::filesystem::remove_all(dir, ignored);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  bool video = true;
  int repeat = 21;
  int video_frames = 300;
  std::string threads = std::to_string(std::max(1u, std::thread::hardware_concurrency()));
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      quick = true;
    } else if (a == "--no-video") {
      video = false;
    } else if (a == "--tuned-malloc") {
      mallopt(M_MMAP_THRESHOLD, 64 << 20);
      mallopt(M_TRIM_THRESHOLD, 256 << 20);
    } else if (a == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--video-frames" && i + 1 < argc) {
      video_frames = std::max(10, std::atoi(argv[++i]));
    } else if (a == "--threads" && i + 1 < argc) {
      threads = argv[++i];
    } else {
      std::fprintf(stderr,
                   "usage: connect2d_image_bench [--quick] [--repeat N] [--video-frames N] [--threads N] "
                   "[--no-video] [--tuned-malloc]\n");
      return 2;
    }
  }
  if (quick) {
    bench_images({{640, 480}}, 3);
    if (video) bench_video({640, 480}, 20, threads);
    return 0;
  }
  bench_images({{640, 480}, {1280, 720}, {1920, 1080}}, repeat);
  if (video) bench_video({1280, 720}, video_frames, threads);
  return 0;
}
