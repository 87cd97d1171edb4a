#include "connect2d/video/frame.hpp"

#include <nlohmann/json.hpp>

#include "connect2d/io/curve_roles.hpp"
#include "connect2d/io/geojson.hpp"
#include "connect2d/sampling/opencv.hpp"

namespace connect2d::video {

FrameOutcome outcome(const FrameJob& job, const sampling::ImageReconstruction& r, const std::string& code,
                     const std::string& message, LineFormat format) {
  FrameOutcome out;
  for (const Curve& c : r.result.curves) {
    std::vector<cv::Point2d> pts;
    pts.reserve(c.indices.size());
    for (Index i : c.indices) pts.emplace_back(r.sampled.points[i].x, r.sampled.points[i].y);
    out.curves.push_back(std::move(pts));
    out.closed.push_back(c.closed);
  }
  out.line = format == LineFormat::geojson ? frame_geojson_line(job, r.sampled.points, r.result, code, message)
                                           : frame_line(job, r.sampled.points, r.result.curves, code, message);
  return out;
}

namespace {

// The members every line starts with, and the frame's error when there is one.
void frame_members(nlohmann::json& line, const FrameJob& job, const std::string& error_code,
                   const std::string& error_message) {
  line["frame"] = job.frame;
  line["time_ms"] = job.time_ms;
  line["width"] = job.image.cols;
  line["height"] = job.image.rows;
  if (!error_code.empty()) line["error"] = {{"code", error_code}, {"message", error_message}};
}

std::string dump_line(const nlohmann::json& line) {
  return line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + '\n';
}

}  // namespace

std::string frame_line(const FrameJob& job, const std::vector<Point>& points, const std::vector<Curve>& curves,
                       const std::string& error_code, const std::string& error_message) {
  nlohmann::json line = nlohmann::json::object();
  frame_members(line, job, error_code, error_message);
  nlohmann::json coordinates = nlohmann::json::array();
  for (const Point& p : points) coordinates.push_back({p.x, p.y});
  const std::vector<io::CurveRole> roles = io::curve_roles(points, curves);
  nlohmann::json curve_list = nlohmann::json::array();
  for (std::size_t k = 0; k < curves.size(); ++k) {
    curve_list.push_back(
        {{"closed", curves[k].closed}, {"role", io::to_string(roles[k])}, {"indices", curves[k].indices}});
  }
  line["points"] = std::move(coordinates);
  line["curves"] = std::move(curve_list);
  return dump_line(line);
}

std::string frame_geojson_line(const FrameJob& job, const std::vector<Point>& points, const Result& result,
                               const std::string& error_code, const std::string& error_message) {
  nlohmann::json line = io::to_geojson(points, result);
  frame_members(line, job, error_code, error_message);
  return dump_line(line);
}

FrameOutcome LocalProcessor::process(const FrameJob& job) const {
  std::string code;
  std::string message;
  sampling::ImageReconstruction r;
  try {
    r = job.mask.empty() ? sampling::reconstruct_image(job.image, sampling_, geometry_)
                         : sampling::reconstruct_mask(job.mask, sampling_, geometry_, job.image);
  } catch (const sampling::ImageError& e) {
    if (e.code() != sampling::ImageErrorCode::empty) {  // an empty frame simply has no curves
      code = sampling::to_string(e.code());
      message = e.what();
    }
  } catch (const Error& e) {
    code = to_string(e.code());
    message = e.what();
  }
  return outcome(job, r, code, message, format_);
}

}  // namespace connect2d::video
