#include "connect2d/sampling/json.hpp"

#include "connect2d/io/json.hpp"

namespace connect2d::sampling {

nlohmann::json to_json(const ImageReconstruction& r, bool with_stages, bool with_times) {
  const SampledImage& s = r.sampled;
  nlohmann::json out = io::to_json(r.result, with_stages, with_times);

  nlohmann::json image = {{"width", s.image.width},
                          {"height", s.image.height},
                          {"channels", s.image.channels},
                          {"bit_depth", s.image.bit_depth}};
  if (s.image.format != ImageFormat::unknown) image["format"] = to_string(s.image.format);
  out["image"] = std::move(image);

  nlohmann::json points = nlohmann::json::array();
  points.get_ref<nlohmann::json::array_t&>().reserve(s.points.size());
  for (const Point& p : s.points) points.push_back({p.x, p.y});
  out["points"] = std::move(points);
  out["spacing"] = s.spacing;

  const bool edges = s.method == Method::edges;
  nlohmann::json sampling = {
      {"method", to_string(s.method)},
      {"threshold", s.threshold},
      {"source", s.from_alpha ? "alpha" : "gray"},
  };
  if (with_times) {
    sampling["times_ms"] = {{"decode", s.times.decode_ms}, {"mask", s.times.mask_ms}, {"sample", s.times.sample_ms}};
  }
  if (edges) {
    sampling["canny"] = {s.canny_low, s.canny_high};
  } else {
    sampling["boundaries"] = s.boundaries;
  }
  out["sampling"] = std::move(sampling);
  return out;
}

nlohmann::json error_to_json(const ImageError& error) {
  return {{"error", {{"code", to_string(error.code())}, {"message", error.what()}}}};
}

}  // namespace connect2d::sampling
