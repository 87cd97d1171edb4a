// One frame of `connect2d video`: what the reader hands on (FrameJob), what comes back
// (FrameOutcome: the output line and the curves to draw), and what turns one into the other
// (FrameProcessor; LocalProcessor samples and reconstructs in this process).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "connect2d/reconstruct.hpp"
#include "connect2d/sampling/sampling.hpp"

namespace connect2d::video {

// How each frame's line is written: the image command's JSON, or an RFC 7946 FeatureCollection
// (io::to_geojson) with the frame's number, time and size as foreign members.
enum class LineFormat { json, geojson };

struct FrameJob {
  std::int64_t frame = 0;
  double time_ms = 0;
  cv::Mat image;  // the decoded frame (BGR); with a mask, the guide for placing its boundary
  cv::Mat mask;   // the background subtractor's foreground, 0/255; empty with --threshold
};

struct FrameOutcome {
  std::string line;                              // the JSON line, newline included
  std::vector<std::vector<cv::Point2d>> curves;  // for the overlay
  std::vector<bool> closed;                      // per curve; false for the strokes of --mode curves
};

// Turns one frame into its curves. LocalProcessor samples and reconstructs in this process; the
// command's remote processor (--server URL) sends the frame, or its foreground mask, as a PNG to
// the daemon's POST /v1/reconstruct/image and reads the curves back. The reader, the pool and the
// ordered writer are the same for both. A processor throws to end the run.
class FrameProcessor {
 public:
  virtual ~FrameProcessor() = default;
  // Called from several threads at once.
  virtual FrameOutcome process(const FrameJob& job) const = 0;
};

// The frame's line (see frame_line and frame_geojson_line) and overlay curves from a
// reconstruction (no curves when `code` says why not).
FrameOutcome outcome(const FrameJob& job, const sampling::ImageReconstruction& r, const std::string& code,
                     const std::string& message, LineFormat format = LineFormat::json);

// One line of the output, the curves given as the image JSON gives them: "points" holds the sampled
// points (pixel coordinates, shortest round-trip doubles) and each curve indexes them, with its
// role (outer, hole or open).
std::string frame_line(const FrameJob& job, const std::vector<Point>& points, const std::vector<Curve>& curves,
                       const std::string& error_code, const std::string& error_message);

// The same frame as one GeoJSON FeatureCollection (io::to_geojson: a Polygon per outer boundary
// with its holes as inner rings, LineStrings for open curves, pixel coordinates with y down) and the
// members "frame", "time_ms", "width", "height" and, when the frame failed, "error", as in
// frame_line. A frame without curves has no features.
std::string frame_geojson_line(const FrameJob& job, const std::vector<Point>& points, const Result& result,
                               const std::string& error_code, const std::string& error_message);

class LocalProcessor : public FrameProcessor {
 public:
  LocalProcessor(const sampling::SamplingOptions& sampling, const Options& geometry,
                 LineFormat format = LineFormat::json)
      : sampling_(sampling), geometry_(geometry), format_(format) {}

  FrameOutcome process(const FrameJob& job) const override;

 private:
  sampling::SamplingOptions sampling_;
  Options geometry_;
  LineFormat format_;
};

}  // namespace connect2d::video
