// `connect2d video`: the closed boundaries of the moving shapes in a video, one JSON line per frame.
//
// Pipeline: the reader (this thread) decodes frames and, by default, runs the background
// subtractor (sequential by nature: each frame updates the model the next one is judged by); a
// small pool samples and reconstructs frames in parallel; a writer thread puts the results out
// strictly in frame order, draws the overlay video and shows progress. At most a few frames per
// worker are between reading and writing, so memory stays bounded on long videos.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "args.hpp"
#include "cli.hpp"
#include "connect2d/sampling/opencv.hpp"
#include "connect2d/sampling/sampling.hpp"
#include "connect2d/video/background.hpp"
#include "connect2d/video/frame.hpp"
#include "connect2d/video/overlay.hpp"
#include "connect2d/video/pipeline.hpp"
#include "image_args.hpp"
#include "remote.hpp"

namespace connect2d::cli {
namespace {

using video::BackgroundModel;
using video::FrameJob;
using video::FrameOutcome;
using video::FrameProcessor;
using video::LocalProcessor;
using video::Overlay;
using video::Pipeline;

// 128 + SIGINT, as shells report a process stopped by Ctrl-C; the output is complete up to a frame.
constexpr int kExitInterrupted = 130;

volatile std::sig_atomic_t g_interrupted = 0;

void on_interrupt(int) {
  g_interrupted = 1;
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C stops at once
}

ArgParser video_parser() {
  ArgParser p;
  p.option("out", 0, "FILE", "write one JSON line per frame to FILE (- for standard output)")
      .option("format", 0, "json|geojson", "what each line is (default json)", {"json", "geojson"})
      .option("overlay", 0, "FILE",
              "also write the video with the boundaries drawn (mp4v; MJPG .avi if not available)")
      .option("threads", 0, "N",
              "frames sampled and reconstructed in parallel (default: the number of cores)")
      .option("start", 0, "N", "first frame to process (default 0)")
      .option("end", 0, "M", "stop before frame M (default: the end of the video)");
  add_sampling_options(p, false);
  p.option("history", 0, "N", "background subtractor: frames of history (default 500)")
      .option("var-threshold", 0, "V",
              "background subtractor: squared distance to call a pixel foreground (default 16)")
      .option("learning-rate", 0, "R", "background subtractor: model update rate, 0-1 (default automatic)")
      .option("reset-every", 0, "B",
              "background subtractor: start the model afresh every B frames (default 250), so that a frame's "
              "result depends on a bounded window of frames and --start/--end parts join into one run")
      .option("warm-up", 0, "W",
              "background subtractor: frames each fresh model learns from before its first frame (default 50, "
              "less than --reset-every)")
      .option("background", 0, "median|none|FILE",
              "what the background model starts from: the per-pixel median of frames spread over the video "
              "(median, the default), nothing (none: it learns from the first frames), or an image of the "
              "empty scene")
      .option("save-background", 0, "FILE.png",
              "also write the median estimate to FILE.png; alone (without --out), only that. Parts run with "
              "--background FILE.png then skip the estimate and give the same lines");
  add_remote_options(p, "send every frame to the connect2d-server at URL");
  p.flag("quiet", 'q', "no progress or summary on standard error")
      .flag("help", 'h', "show this help");
  return p;
}

void print_help(const ArgParser& parser) {
  std::string text =
      "usage: connect2d video INPUT --out FILE [OPTIONS]\n"
      "\n"
      "Reads a video (anything OpenCV's video I/O opens), finds the moving shapes in every frame\n"
      "and writes their closed boundaries, one JSON line per frame, in frame order:\n"
      "  {\"frame\":0,\"time_ms\":0.0,\"width\":W,\"height\":H,\"points\":[[x,y],...],\n"
      "   \"curves\":[{\"closed\":true,\"role\":\"outer\",\"indices\":[...]}]}\n"
      "as the image command's JSON: \"points\" are the sampled points in pixel coordinates (x right,\n"
      "y down; shortest round-trip decimals) and each curve lists its points' indices, with its role\n"
      "(outer, hole, or open). A frame with nothing in it has no curves. With --mode curves a curve\n"
      "may be open (\"closed\": false, \"role\": \"open\", from one end to the other).\n"
      "With --format geojson every line is instead an RFC 7946 FeatureCollection, as the image\n"
      "command's --format geojson writes it (a Polygon per outer boundary with its holes as inner\n"
      "rings, in pixel coordinates), with \"frame\", \"time_ms\", \"width\" and \"height\" beside\n"
      "\"features\": newline-delimited GeoJSON, which GDAL reads as GeoJSONSeq.\n"
      "\n"
      "Foreground: by default a background subtractor (MOG2, shadows removed) for a static camera.\n"
      "Its model starts from the per-pixel median of up to 25 frames spread over the video (an\n"
      "estimate of the empty scene, as long as nothing stays put for half the video) and then learns\n"
      "slowly; see --background. A fresh model serves each block of 250 frames (--reset-every) and\n"
      "first learns on the 50 frames before it (--warm-up), so a frame's result depends only on the\n"
      "estimate and those frames: parts run with --start/--end join into the lines of one run, byte\n"
      "for byte. The estimate reads frames across the whole video, which takes seconds on a long one:\n"
      "--save-background FILE.png writes it once, and parts started with --background FILE.png skip\n"
      "it and still give the same lines. With --threshold T every frame is thresholded on its own instead\n"
      "(bright objects; dark ones with --invert). Frames are sampled and reconstructed in parallel.\n"
      "\n"
      "Remote mode (--server URL, or CONNECT2D_SERVER=URL,URL,...): the foreground is still found\n"
      "here (background subtraction needs the whole sequence), but each frame's foreground mask (or,\n"
      "with --threshold, the frame itself) is sent as a PNG to URL/v1/reconstruct/image with the same\n"
      "sampling options, and the curves come back from the server; the output is the same format.\n"
      "A mask is sent shaded near its edge by the frame's brightness, so that the server puts the\n"
      "boundary where the local mode's refinement on the frame would (close, not bit-identical).\n"
      "Several servers are used in turn, one connection per thread and server; a request that\n"
      "fails with 502, 503, 504 or a connection error is retried on the next server after a growing\n"
      "pause that honours Retry-After (at most 2 x servers + 2 attempts). A frame that still fails,\n"
      "or that the server refuses (401, 413, ...), ends the run with exit status 4, the output\n"
      "complete up to the frame before.\n"
      "\n"
      "Ctrl-C stops reading, finishes the frames under way and leaves the output complete up to a\n"
      "frame (exit status 130).\n"
      "\n"
      "Options:\n";
  text += parser.help();
  text +=
      "\n"
      "Exit status: 0 success, 2 usage error, 3 unreadable video, 4 I/O error or server failure,\n"
      "130 interrupted.\n";
  std::fputs(text.c_str(), stdout);
}

// The foreground mask as a gray picture for the server, which has no guide frame: 255 inside and
// 0 outside, except in a band around the mask's edge, where the value follows the frame's
// brightness from the mean just outside (0) to the mean just inside (255) wherever those differ by
// 24 levels or more. Its silhouette at level 127.5 then has its edge where the brightness crosses
// midway, as the local path places a mask's samples with the frame as guide.
cv::Mat guided_mask(const cv::Mat& mask, const cv::Mat& frame) {
  constexpr double kMinContrast = 24;
  cv::Mat gray;
  if (frame.channels() == 3) {
    cv::cvtColor(frame, gray, cv::COLOR_BGR2GRAY);
  } else if (frame.channels() == 4) {
    cv::cvtColor(frame, gray, cv::COLOR_BGRA2GRAY);
  } else {
    gray = frame;
  }
  if (gray.type() != CV_8UC1 || gray.size() != mask.size()) return mask;
  const cv::Mat k5 = cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5});
  cv::Mat inner;
  cv::Mat outer;
  cv::erode(mask, inner, k5);
  cv::dilate(mask, outer, k5);
  cv::Mat g;
  gray.convertTo(g, CV_32F);
  cv::Mat in_w;   // 1 well inside the mask
  cv::Mat out_w;  // 1 well outside it
  inner.convertTo(in_w, CV_32F, 1.0 / 255);
  outer.convertTo(out_w, CV_32F, -1.0 / 255, 1.0);
  const cv::Size window(9, 9);
  cv::Mat in_sum;
  cv::Mat in_count;
  cv::Mat out_sum;
  cv::Mat out_count;
  cv::boxFilter(g.mul(in_w), in_sum, CV_32F, window, {-1, -1}, false);
  cv::boxFilter(in_w, in_count, CV_32F, window, {-1, -1}, false);
  cv::boxFilter(g.mul(out_w), out_sum, CV_32F, window, {-1, -1}, false);
  cv::boxFilter(out_w, out_count, CV_32F, window, {-1, -1}, false);
  cv::Mat field = mask.clone();
  for (int y = 0; y < mask.rows; ++y) {
    const std::uint8_t* in_row = inner.ptr<std::uint8_t>(y);
    const std::uint8_t* out_row = outer.ptr<std::uint8_t>(y);
    const std::uint8_t* g_row = gray.ptr<std::uint8_t>(y);
    std::uint8_t* f_row = field.ptr<std::uint8_t>(y);
    for (int x = 0; x < mask.cols; ++x) {
      if (in_row[x] != 0 || out_row[x] == 0) continue;  // not in the band
      const float ni = in_count.at<float>(y, x);
      const float no = out_count.at<float>(y, x);
      if (ni < 0.5f || no < 0.5f) continue;
      const double inside = in_sum.at<float>(y, x) / ni;
      const double outside = out_sum.at<float>(y, x) / no;
      if (std::abs(inside - outside) < kMinContrast) continue;
      const double v = 255 * (g_row[x] - outside) / (inside - outside);
      f_row[x] = static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 255.0)));
    }
  }
  return field;
}

// Sends each frame to connect2d-server's POST /v1/reconstruct/image through connect2d::client,
// which spreads the frames over the servers and retries elsewhere when one is overloaded or down.
// The foreground mask is sent as an 8-bit gray PNG (guided_mask) with threshold 127.5, the level at
// which the local path cuts a mask; with --threshold the frame itself is sent with the options as
// given, so the server samples exactly what the local path would.
class RemoteProcessor : public FrameProcessor {
 public:
  RemoteProcessor(const client::Client& client, const sampling::SamplingOptions& sampling, const Options& geometry,
                  video::LineFormat format)
      : client_(client), frame_options_(sampling), mask_options_(sampling), mode_(geometry.mode), format_(format) {
    mask_options_.threshold = 127.5;
    mask_options_.invert = false;
  }

  FrameOutcome process(const FrameJob& job) const override {
    std::vector<uchar> png;
    const cv::Mat picture = job.mask.empty() ? job.image : guided_mask(job.mask, job.image);
    if (!cv::imencode(".png", picture, png, {cv::IMWRITE_PNG_COMPRESSION, 1})) {
      throw IoError("frame " + std::to_string(job.frame) + ": cannot encode it as PNG");
    }
    const std::string_view body(reinterpret_cast<const char*>(png.data()), png.size());
    const sampling::SamplingOptions& options = job.mask.empty() ? frame_options_ : mask_options_;
    const std::string where = "frame " + std::to_string(job.frame) + ": ";
    std::string code;
    std::string message;
    sampling::ImageReconstruction r;
    try {
      r = client_.reconstruct_image(body, options, mode_, false);
    } catch (const client::ServerError& e) {
      // A 422 (points that cannot be reconstructed) and a 400 for a frame with nothing in it are
      // per-frame results, as in the local mode; any other refusal would refuse every frame, so it
      // ends the run.
      if (e.status() == 422) {
        code = e.code();
        message = e.message();
      } else if (!(e.status() == 400 && e.code() == sampling::to_string(sampling::ImageErrorCode::empty))) {
        throw IoError(where + e.server() + " refused the frame: HTTP " + std::to_string(e.status()) + ": " +
                      e.code() + ": " + e.message());
      }
    } catch (const client::ClientError& e) {
      throw IoError(where + e.what());
    }
    return video::outcome(job, r, code, message, format_);
  }

 private:
  const client::Client& client_;
  sampling::SamplingOptions frame_options_;
  sampling::SamplingOptions mask_options_;
  Mode mode_;
  video::LineFormat format_;
};

// --- Progress ------------------------------------------------------------------------------

std::string clock_text(double seconds) {
  const auto s = static_cast<long long>(std::llround(std::max(0.0, seconds)));
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", s / 3600, s / 60 % 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lld:%02lld", s / 60, s % 60);
  }
  return buf;
}

class Progress {
 public:
  Progress(bool enabled, std::int64_t total)
      : enabled_(enabled), tty_(::isatty(STDERR_FILENO) == 1), total_(total) {}

  void update(std::int64_t done, bool final = false) {
    if (!due(final)) return;
    const auto now = last_;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double fps = elapsed > 0 ? static_cast<double>(done) / elapsed : 0;
    char stats[128];
    std::string line;
    if (total_ > 0) {
      const double left = fps > 0 ? static_cast<double>(std::max<std::int64_t>(total_ - done, 0)) / fps : 0;
      std::snprintf(stats, sizeof stats, "%lld/%lld frames  %.1f fps  %s left", static_cast<long long>(done),
                    static_cast<long long>(total_), fps, clock_text(left).c_str());
      if (tty_) {
        constexpr int kWidth = 30;
        const auto filled =
            static_cast<int>(kWidth * std::min(1.0, static_cast<double>(done) / static_cast<double>(total_)));
        line = "[" + std::string(static_cast<std::size_t>(filled), '#') +
               std::string(static_cast<std::size_t>(kWidth - filled), '.') + "] ";
      }
    } else {
      std::snprintf(stats, sizeof stats, "%lld frames  %.1f fps", static_cast<long long>(done), fps);
    }
    line += stats;
    if (tty_) {
      std::fprintf(stderr, "\r%s\x1b[K%s", line.c_str(), final ? "\n" : "");
    } else if (!final) {
      std::fprintf(stderr, "connect2d video: %s\n", line.c_str());
    }
    std::fflush(stderr);
  }

  // The background estimate, before any frame is processed.
  void estimate(int read, int count) {
    const bool final = read == count;
    if (!due(final)) return;
    char line[96];
    if (final) {
      std::snprintf(line, sizeof line, "background estimated from %d frames in %.1f s", count, elapsed_seconds());
    } else {
      std::snprintf(line, sizeof line, "estimating the background: %d/%d frames", read, count);
    }
    if (tty_) {
      std::fprintf(stderr, "\r%s\x1b[K%s", line, final ? "\n" : "");
    } else {
      std::fprintf(stderr, "connect2d video: %s\n", line);
    }
    std::fflush(stderr);
  }

  double elapsed_seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  // Whether to show a line now: on a terminal every 0.1 s; in a log the first after a second,
  // then one every 5 s; the final one always.
  bool due(bool final) {
    if (!enabled_) return false;
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (!final && since < (tty_ ? 0.1 : (reported_ ? 5.0 : 1.0))) return false;
    last_ = now;
    reported_ = true;
    return true;
  }

  bool enabled_;
  bool tty_;
  std::int64_t total_;
  bool reported_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_ = start_;
};

std::string lower_extension(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

// Refuses, before any work, an output whose directory does not exist or cannot be written.
void check_directory_of(const std::string& path) {
  const std::filesystem::path p(path);
  const std::filesystem::path dir = p.parent_path().empty() ? std::filesystem::path(".") : p.parent_path();
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw IoError("cannot write " + path + ": no directory " + dir.string());
  if (::access(dir.c_str(), W_OK) != 0) throw IoError("cannot write " + path + ": " + std::strerror(errno));
}

// The containers the overlay writer can put mp4v (or, failing that, MJPG in .avi) into.
constexpr const char* kOverlayExtensions[] = {".mp4", ".m4v", ".mov", ".mkv", ".avi"};

// Refuses, before any work, an overlay the writer could not produce where asked: an extension it
// has no container for (it would write something else, elsewhere) or a directory that does not
// exist or cannot be written.
void check_overlay_path(const std::string& path) {
  const std::string extension = lower_extension(path);
  if (std::find(std::begin(kOverlayExtensions), std::end(kOverlayExtensions), extension) ==
      std::end(kOverlayExtensions)) {
    throw UsageError("--overlay " + path + ": cannot write " + (extension.empty() ? "a file without extension" : extension) +
                     " videos (use .mp4, .m4v, .mov, .mkv or .avi)");
  }
  check_directory_of(path);
}

// --save-background: PNG only, so that a model started from the file is the one a run estimating
// the background starts from, bit for bit. Checked before any work, as the overlay's path is.
void check_background_path(const std::string& path) {
  const std::string extension = lower_extension(path);
  if (extension != ".png") {
    throw UsageError("--save-background " + path + ": must be a .png (lossless, so that --background " + path +
                     " starts the same model)");
  }
  check_directory_of(path);
}

// Written under a temporary name and renamed, so that parts started at the same time, each
// writing the same estimate, never read half a file.
void write_background(const std::string& path, const cv::Mat& background) {
  const std::string partial = path + ".partial-" + std::to_string(::getpid()) + ".png";
  bool written = false;
  try {
    written = cv::imwrite(partial, background);
  } catch (const cv::Exception&) {
    written = false;
  }
  std::error_code ec;
  if (!written) {
    std::filesystem::remove(partial, ec);
    throw IoError("cannot write " + path);
  }
  std::filesystem::rename(partial, path, ec);
  if (ec) {
    std::filesystem::remove(partial, ec);
    throw IoError("cannot write " + path + ": " + ec.message());
  }
}

}  // namespace

int run_video(const std::vector<std::string>& argv) {
  const ArgParser parser = video_parser();
  const ParsedArgs args = parser.parse(argv);
  if (args.has("help")) {
    print_help(parser);
    return exit_ok;
  }
  const std::string input = sole_input(args, "input video");
  const std::optional<std::string> out_path = args.value("out");
  const std::optional<std::string> save_background = args.value("save-background");
  if (!out_path && !save_background) {
    throw UsageError("--out FILE is required (- for standard output), or --save-background FILE alone");
  }

  const sampling::SamplingOptions sampling_opts = sampling_options(args);
  const Options geometry = geometry_options(args, sampling_opts.method);
  const video::LineFormat format =
      args.value("format") == "geojson" ? video::LineFormat::geojson : video::LineFormat::json;
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const auto threads = static_cast<std::size_t>(integer_option(args, "threads", cores, 1, 256));
  const std::int64_t start = integer_option(args, "start", 0, 0, std::int64_t{1} << 40);
  const std::int64_t end = integer_option(args, "end", -1, 1, std::int64_t{1} << 40);
  if (args.has("end") && end <= start) {
    throw UsageError("--end (" + std::to_string(end) + ") must be after --start (" + std::to_string(start) +
                     ")");
  }
  const bool use_threshold = sampling_opts.threshold.has_value();
  // The background subtractor finds what moves, whether brighter or darker than the scene.
  if (sampling_opts.invert && !use_threshold) throw UsageError("--invert needs --threshold");
  const int history = static_cast<int>(integer_option(args, "history", 500, 1, 1'000'000));
  const double var_threshold = number_option(args, "var-threshold", 16);
  if (!(var_threshold > 0)) throw UsageError("--var-threshold must be above 0");
  const bool rate_given = args.has("learning-rate");
  const double learning_rate = number_option(args, "learning-rate", -1);
  if (rate_given && !(learning_rate >= 0 && learning_rate <= 1)) {
    throw UsageError("--learning-rate must be between 0 and 1");
  }
  const std::int64_t block = integer_option(args, "reset-every", 250, 2, std::int64_t{1} << 40);
  const std::int64_t warm_up = integer_option(args, "warm-up", std::min<std::int64_t>(50, block - 1), 0, block - 1);
  if (use_threshold && (args.has("background") || args.has("history") || args.has("var-threshold") ||
                        args.has("learning-rate") || args.has("reset-every") || args.has("warm-up"))) {
    throw UsageError("--threshold replaces the background subtractor; drop its options");
  }
  const std::string start_from = args.value("background").value_or("median");
  if (save_background && (use_threshold || start_from != "median")) {
    throw UsageError("--save-background writes the median estimate, which " +
                     std::string(use_threshold ? "--threshold" : "--background " + start_from) + " does not make");
  }
  if (save_background) check_background_path(*save_background);
  const bool quiet = args.has("quiet");

  const std::unique_ptr<client::Client> remote = remote_client(args);
  const std::optional<std::string> overlay_path = args.value("overlay");
  if (overlay_path) check_overlay_path(*overlay_path);
  // Failures are reported in our words (IoError, InputError); OpenCV's own log lines only repeat
  // them, several per failure.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);

  std::error_code ec;
  if (!std::filesystem::exists(input, ec)) throw IoError("cannot open " + input + ": no such file");
  cv::VideoCapture capture;
  try {
    // FFmpeg first: it opens files quickly and seeks exactly; then whatever else is built in.
    if (!capture.open(input, cv::CAP_FFMPEG)) capture.open(input, cv::CAP_ANY);
  } catch (const cv::Exception& e) {
    throw InputError(input + ": cannot read it as a video: " + e.err);
  }
  if (!capture.isOpened()) throw InputError(input + ": cannot read it as a video");
  const double fps = capture.get(cv::CAP_PROP_FPS);
  const auto frame_count =
      static_cast<std::int64_t>(std::llround(std::max(0.0, capture.get(cv::CAP_PROP_FRAME_COUNT))));
  if (!video::seek(capture, input, start, false)) {
    throw InputError(input + ": cannot go to frame " + std::to_string(start) + " (the video is shorter)");
  }
  std::int64_t total = 0;  // frames expected, for the progress display; 0 when unknown
  if (frame_count > 0)
    total = std::max<std::int64_t>(0, (end > 0 ? std::min(end, frame_count) : frame_count) - start);
  if (frame_count <= 0 && end > 0) total = end - start;

  // Before the background estimate, so that a bad path fails at once.
  const bool to_stdout = out_path == "-";
  std::FILE* out = !out_path ? nullptr : to_stdout ? stdout : std::fopen(out_path->c_str(), "wb");
  if (out_path && out == nullptr) {
    throw IoError("cannot open " + *out_path + " for writing: " + std::strerror(errno));
  }
  const std::string out_name = to_stdout ? "standard output" : out_path.value_or("");

  std::unique_ptr<BackgroundModel> subtractor;
  if (!use_threshold) {
    cv::Mat background;
    if (start_from == "median") {
      // Over the whole video, not just the range: the scene is the same, and a short range may
      // hold a slow object at every sampled frame.
      const int count = static_cast<int>(std::min<std::int64_t>(25, frame_count));
      if (!quiet) {
        std::fprintf(stderr, "connect2d video: %s: estimating the background from %d frames\n", input.c_str(),
                     count);
      }
      Progress estimate(!quiet, 0);
      if (frame_count > 0) {
        background = video::median_background(capture, 0, frame_count, 25,
                                              [&estimate](int read, int n) { estimate.estimate(read, n); });
      }
      if (background.empty() && save_background) {
        throw InputError(input + ": cannot estimate the background (the video does not seek)");
      }
      if (background.empty() && !quiet) {
        std::fprintf(stderr,
                     "connect2d video: cannot estimate the background (the video does not seek); "
                     "the model learns from the first frames\n");
      }
      if (save_background) {
        write_background(*save_background, background);
        if (!quiet) std::fprintf(stderr, "connect2d video: wrote the background to %s\n", save_background->c_str());
        if (!out_path) return exit_ok;
      }
    } else if (start_from != "none") {
      background = cv::imread(start_from, cv::IMREAD_COLOR);
      if (background.empty()) throw IoError("cannot read " + start_from + " as an image");
      const int width = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_WIDTH));
      const int height = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_HEIGHT));
      if (width > 0 && height > 0 && background.size() != cv::Size(width, height)) {
        throw UsageError("--background is " + std::to_string(background.cols) + "x" +
                         std::to_string(background.rows) + ", the video " + std::to_string(width) + "x" +
                         std::to_string(height));
      }
    }
    // A model started from the estimate is complete, so it can learn slowly; the automatic rate
    // is fast at first.
    const double rate =
        rate_given ? learning_rate : background.empty() ? -1 : 1.0 / static_cast<double>(history);
    subtractor = std::make_unique<BackgroundModel>(history, var_threshold, std::move(background), rate, block, warm_up);
  }
  // Where the reading starts: the frame asked for, or the warm-up of its background model before it.
  const std::int64_t first = subtractor ? subtractor->first_frame(start) : start;
  if ((first != start || !use_threshold) && !video::seek(capture, input, first, true)) {
    throw InputError(input + ": cannot go to frame " + std::to_string(first));
  }

  std::unique_ptr<Overlay> overlay;
  if (overlay_path) overlay = std::make_unique<Overlay>(*overlay_path, fps);

  g_interrupted = 0;
  const auto previous_handler = std::signal(SIGINT, on_interrupt);
  Progress progress(!quiet, total);
  std::unique_ptr<FrameProcessor> processor;
  if (remote) {
    processor = std::make_unique<RemoteProcessor>(*remote, sampling_opts, geometry, format);
  } else {
    processor = std::make_unique<LocalProcessor>(sampling_opts, geometry, format);
  }
  std::exception_ptr failure;
  std::int64_t written = 0;
  bool interrupted = false;
  {
    Pipeline pipeline(*processor, threads, out, out_name, overlay.get(),
                      [&progress](std::int64_t done) { progress.update(done); });
    try {
      for (std::int64_t frame = first; end < 0 || frame < end; ++frame) {
        if (g_interrupted) {
          interrupted = true;
          break;
        }
        FrameJob job;
        job.frame = frame;
        if (!capture.read(job.image) || job.image.empty()) break;
        job.time_ms =
            fps > 0 ? static_cast<double>(frame) * 1000.0 / fps : capture.get(cv::CAP_PROP_POS_MSEC);
        if (subtractor) subtractor->apply(frame, job.image, job.mask);
        if (frame < start) continue;  // the model's warm-up
        if (!pipeline.push(std::move(job))) break;
      }
    } catch (...) {
      failure = std::current_exception();
    }
    pipeline.finish();
    written = pipeline.written();
    if (!failure) {
      try {
        pipeline.rethrow();
      } catch (...) {
        failure = std::current_exception();
      }
    }
  }
  std::signal(SIGINT, previous_handler == SIG_ERR ? SIG_DFL : previous_handler);
  if (g_interrupted) interrupted = true;
  const bool closed = to_stdout ? std::fflush(out) == 0 : std::fclose(out) == 0;
  if (failure) {
    try {
      std::rethrow_exception(failure);
    } catch (const video::OutputError& e) {
      throw IoError(e.what());
    }
  }
  if (!closed) throw IoError("cannot write " + out_name);

  if (!quiet) {
    progress.update(written, true);
    if (overlay && overlay->path() != *overlay_path) {
      std::fprintf(stderr, "connect2d video: no mp4v writer for %s; wrote the overlay as MJPG to %s\n",
                   overlay_path->c_str(), overlay->path().c_str());
    }
    const double seconds = progress.elapsed_seconds();
    std::fprintf(stderr, "connect2d video: %s%lld frames in %.2f s (%.1f fps) to %s%s%s\n",
                 interrupted ? "interrupted; " : "", static_cast<long long>(written), seconds,
                 seconds > 0 ? static_cast<double>(written) / seconds : 0.0, out_name.c_str(),
                 overlay ? ", overlay " : "", overlay ? overlay->path().c_str() : "");
  }
  return interrupted ? kExitInterrupted : exit_ok;
}

}  // namespace connect2d::cli
