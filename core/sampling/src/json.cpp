#include "connect2d/sampling/json.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "connect2d/io/json.hpp"

namespace connect2d::sampling {
namespace {

using nlohmann::json;

// Type checks for reconstruction_from_json; each failure is an io::ParseError naming the field.
class Reader {
 public:
  explicit Reader(std::string_view source) : source_(source) {}

  [[noreturn]] void fail(const std::string& field, const std::string& reason) const {
    throw io::ParseError(source_, 0, 0, field, field + " " + reason);
  }

  const json& member(const json& object, const std::string& field) const {
    const std::size_t dot = field.rfind('.');
    const auto it = object.find(dot == std::string::npos ? field : field.substr(dot + 1));
    if (it == object.end()) fail(field, "is missing");
    return *it;
  }

  const json* optional_member(const json& object, const char* key) const {
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  }

  void object(const json& v, const std::string& field) const {
    if (!v.is_object()) fail(field, "is not an object");
  }

  double number(const json& v, const std::string& field) const {
    if (!v.is_number()) fail(field, "is not a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(field, "is not finite");
    return d;
  }

  int whole(const json& v, const std::string& field) const {
    if (!v.is_number_integer() || v.get<std::int64_t>() < 0 || v.get<std::int64_t>() > std::numeric_limits<int>::max())
      fail(field, "is not a whole number of at least 0");
    return static_cast<int>(v.get<std::int64_t>());
  }

  std::string string(const json& v, const std::string& field) const {
    if (!v.is_string()) fail(field, "is not a string");
    return v.get<std::string>();
  }

 private:
  std::string source_;
};

ImageFormat parse_format(const Reader& r, const std::string& name) {
  for (ImageFormat f : {ImageFormat::png, ImageFormat::jpeg, ImageFormat::bmp, ImageFormat::tiff, ImageFormat::webp}) {
    if (name == to_string(f)) return f;
  }
  r.fail("image.format", "= \"" + name + "\" is not an image format");
}

void read_sampling(const Reader& r, const json& v, SampledImage& s) {
  r.object(v, "sampling");
  if (const json* m = r.optional_member(v, "method")) {
    const std::string name = r.string(*m, "sampling.method");
    const std::optional<Method> method = parse_method(name);
    if (!method) r.fail("sampling.method", "= \"" + name + "\" is not a sampling method");
    s.method = *method;
  }
  if (const json* m = r.optional_member(v, "threshold")) s.threshold = r.number(*m, "sampling.threshold");
  if (const json* m = r.optional_member(v, "source")) {
    const std::string source = r.string(*m, "sampling.source");
    if (source != "alpha" && source != "gray") r.fail("sampling.source", "is not \"alpha\" or \"gray\"");
    s.from_alpha = source == "alpha";
  }
  if (const json* m = r.optional_member(v, "boundaries")) {
    s.boundaries = static_cast<std::size_t>(r.whole(*m, "sampling.boundaries"));
  }
  if (const json* m = r.optional_member(v, "smoothing")) s.smoothing = r.number(*m, "sampling.smoothing");
  if (const json* m = r.optional_member(v, "specks")) s.specks = static_cast<std::size_t>(r.whole(*m, "sampling.specks"));
  if (const json* m = r.optional_member(v, "canny")) {
    if (!m->is_array() || m->size() != 2) r.fail("sampling.canny", "is not a pair [low, high]");
    s.canny_low = r.number((*m)[0], "sampling.canny[0]");
    s.canny_high = r.number((*m)[1], "sampling.canny[1]");
  }
  if (const json* t = r.optional_member(v, "times_ms")) {
    r.object(*t, "sampling.times_ms");
    if (const json* m = r.optional_member(*t, "decode")) s.times.decode_ms = r.number(*m, "sampling.times_ms.decode");
    if (const json* m = r.optional_member(*t, "mask")) s.times.mask_ms = r.number(*m, "sampling.times_ms.mask");
    if (const json* m = r.optional_member(*t, "sample")) s.times.sample_ms = r.number(*m, "sampling.times_ms.sample");
  }
}

}  // namespace

nlohmann::json to_json(const ImageReconstruction& r, bool with_stages, bool with_times) {
  const SampledImage& s = r.sampled;
  nlohmann::json out = io::to_json(s.points, r.result, with_stages, with_times);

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
  out["mode"] = to_string(r.mode);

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
    sampling["smoothing"] = s.smoothing;
    sampling["specks"] = s.specks;
  }
  out["sampling"] = std::move(sampling);
  return out;
}

ImageReconstruction reconstruction_from_json(const nlohmann::json& document, std::string_view source_name) {
  const Reader r(source_name);
  r.object(document, "the document");
  ImageReconstruction out;
  SampledImage& s = out.sampled;

  const json& image = r.member(document, "image");
  r.object(image, "image");
  s.image.width = r.whole(r.member(image, "image.width"), "image.width");
  s.image.height = r.whole(r.member(image, "image.height"), "image.height");
  s.image.channels = r.whole(r.member(image, "image.channels"), "image.channels");
  s.image.bit_depth = r.whole(r.member(image, "image.bit_depth"), "image.bit_depth");
  if (const json* f = r.optional_member(image, "format")) s.image.format = parse_format(r, r.string(*f, "image.format"));

  const json& points = r.member(document, "points");
  if (!points.is_array()) r.fail("points", "is not an array");
  s.points.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string field = "points[" + std::to_string(i) + "]";
    const json& p = points[i];
    if (!p.is_array() || p.size() != 2) r.fail(field, "is not an [x, y] pair");
    s.points.push_back({r.number(p[0], field + "[0]"), r.number(p[1], field + "[1]")});
  }
  s.spacing = r.number(r.member(document, "spacing"), "spacing");
  if (const json* m = r.optional_member(document, "sampling")) read_sampling(r, *m, s);
  if (const json* m = r.optional_member(document, "mode")) {
    const std::string name = r.string(*m, "mode");
    const std::optional<Mode> mode = parse_mode(name);
    if (!mode) r.fail("mode", "= \"" + name + "\" is not a reconstruction mode");
    out.mode = *mode;
  }

  out.result = io::result_from_json(document, s.points.size(), source_name);
  return out;
}

nlohmann::json error_to_json(const ImageError& error) {
  return {{"error", {{"code", to_string(error.code())}, {"message", error.what()}}}};
}

}  // namespace connect2d::sampling
