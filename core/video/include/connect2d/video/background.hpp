// The foreground of a static camera's video: a background estimate and a subtractor whose memory
// is bounded, so that any frame range reproduces a whole run.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/background_segm.hpp>
#include <opencv2/videoio.hpp>

namespace connect2d::video {

// The background subtractor (MOG2, shadows removed) with a bounded memory. One model learns from
// every frame it sees, so a frame's mask would depend on every frame before it, and a range
// (--start/--end) would not give the lines a whole run gives. Instead a fresh model, started from
// the background estimate, serves each block of `block` frames (from frame numbers that are
// multiples of it) and learns on the `warm_up` frames before its block first: the mask of frame f
// depends only on the estimate and the frames from max(0, floor(f / block) * block - warm_up) to
// f, whatever frame the run started at.
class BackgroundModel {
 public:
  BackgroundModel(int history, double var_threshold, cv::Mat background, double rate, std::int64_t block,
                  std::int64_t warm_up)
      : history_(history),
        var_threshold_(var_threshold),
        background_(std::move(background)),
        rate_(rate),
        block_(block),
        warm_up_(warm_up) {}

  // The first frame to read for the mask of frame `start`.
  std::int64_t first_frame(std::int64_t start) const {
    return std::max<std::int64_t>(0, start / block_ * block_ - warm_up_);
  }

  // Frames in order from first_frame(start): the foreground of frame `frame`, 0/255.
  void apply(std::int64_t frame, const cv::Mat& image, cv::Mat& mask) {
    const std::int64_t b = frame / block_;
    if (current_.empty() || current_block_ != b) {
      current_ = !next_.empty() && next_block_ == b ? next_ : fresh();
      current_block_ = b;
      next_.release();
    }
    if (next_.empty() && frame >= (b + 1) * block_ - warm_up_) {
      next_ = fresh();
      next_block_ = b + 1;
    }
    current_->apply(image, mask, rate_);
    if (!next_.empty()) next_->apply(image, warming_, rate_);
    cv::threshold(mask, mask, 200, 255, cv::THRESH_BINARY);  // shadows are 127
  }

 private:
  cv::Ptr<cv::BackgroundSubtractorMOG2> fresh() const {
    cv::Ptr<cv::BackgroundSubtractorMOG2> m = cv::createBackgroundSubtractorMOG2(history_, var_threshold_, true);
    if (!background_.empty()) {
      cv::Mat ignored;
      m->apply(background_, ignored, 1.0);
    }
    return m;
  }

  int history_;
  double var_threshold_;
  cv::Mat background_;
  double rate_;
  std::int64_t block_;
  std::int64_t warm_up_;
  cv::Ptr<cv::BackgroundSubtractorMOG2> current_;
  cv::Ptr<cv::BackgroundSubtractorMOG2> next_;
  std::int64_t current_block_ = -1;
  std::int64_t next_block_ = -1;
  cv::Mat warming_;
};

// The per-pixel median of up to `count` frames spread evenly over [start, end): the empty scene,
// wherever moving objects cover a pixel in fewer than half of those frames. Empty when the video
// cannot seek. Leaves `capture` at an unspecified position. `progress`, when given, is called with
// the number of frames read so far and the number to read, after each frame (seeking on a long
// video can take a second per frame).
cv::Mat median_background(cv::VideoCapture& capture, std::int64_t start, std::int64_t end, int count,
                          const std::function<void(int read, int count)>& progress = {});

// Positions `capture` on frame `start`: a seek when the backend reports landing there, otherwise
// reading and dropping frames from the beginning.
// `moved`: the capture may be anywhere (not just opened).
bool seek(cv::VideoCapture& capture, const std::string& input, std::int64_t start, bool moved);

}  // namespace connect2d::video
