#include "requests.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace connect2d::client::detail {
namespace {

void put_number(std::string& out, double v) {
  // "-0" would read back as the integer 0; keep the sign the local run sees.
  if (v == 0 && std::signbit(v)) {
    out += "-0.0";
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

std::string number_text(double v) {
  std::string out;
  put_number(out, v);
  return out;
}

}  // namespace

std::string points_request(const std::vector<Point>& points, const Options& options, bool with_times) {
  const Options defaults;
  if (options.prune != defaults.prune || options.repair != defaults.repair || options.cgal_above != defaults.cgal_above ||
      options.seed != defaults.seed) {
    throw std::invalid_argument(
        "the server takes only the mode, the Delaunay engine, the stages, denoise and noise; prune, repair, cgal_above and seed must "
        "keep their defaults");
  }
  std::string out;
  out.reserve(points.size() * 24 + 128);
  out += "{\"points\":[";
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!std::isfinite(points[i].x) || !std::isfinite(points[i].y)) {
      // JSON has no NaN or infinity; the local reconstruct() refuses them the same way.
      throw Error(ErrorCode::non_finite, "point " + std::to_string(i) + " has a non-finite coordinate",
                  static_cast<Index>(i));
    }
    if (i > 0) out += ',';
    out += '[';
    put_number(out, points[i].x);
    out += ',';
    put_number(out, points[i].y);
    out += ']';
  }
  out += "],\"options\":{\"mode\":\"";
  out += to_string(options.mode);
  out += "\",\"delaunay\":\"";
  out += to_string(options.delaunay);
  out += options.stages ? "\",\"stages\":true" : "\",\"stages\":false";
  if (options.denoise) out += ",\"denoise\":true";
  if (options.noise == NoiseHandling::off) {
    out += ",\"noise\":\"off\"";
  } else if (options.noise_scale > 0) {
    out += ",\"noise\":";
    put_number(out, options.noise_scale);
  }
  out += with_times ? ",\"times\":true}}" : ",\"times\":false}}";
  return out;
}

std::string image_query(const sampling::SamplingOptions& s, Mode mode, bool with_times, bool with_stages) {
  std::string q = "mode=" + std::string(to_string(mode));
  if (s.method != sampling::Method::silhouette) q += "&method=" + std::string(sampling::to_string(s.method));
  if (s.threshold) q += "&threshold=" + number_text(*s.threshold);
  if (s.invert) q += "&invert=true";
  if (s.largest_only) q += "&largest_only=true";
  if (s.spacing) q += "&spacing=" + number_text(*s.spacing);
  // Only when changed: a server started with a lower --max-points refuses a larger value.
  if (s.max_points != sampling::SamplingOptions{}.max_points) q += "&max_points=" + std::to_string(s.max_points);
  if (s.canny_low) q += "&canny_low=" + number_text(*s.canny_low);
  if (s.canny_high) q += "&canny_high=" + number_text(*s.canny_high);
  q += "&seed=" + std::to_string(s.seed);
  if (with_stages) q += "&stages=true";
  if (!with_times) q += "&times=false";
  return q;
}

std::string image_media_type(std::string_view b) {
  const auto starts = [&](std::string_view magic, std::size_t at = 0) { return b.substr(at, magic.size()) == magic; };
  if (starts("\x89PNG")) return "image/png";
  if (starts("\xFF\xD8")) return "image/jpeg";
  if (starts("BM")) return "image/bmp";
  if (starts(std::string_view("II*\0", 4)) || starts(std::string_view("MM\0*", 4))) return "image/tiff";
  if (starts("RIFF") && starts("WEBP", 8)) return "image/webp";
  // The server reads the format from the bytes whatever the type says, so for anything else it
  // names what is wrong with them (not_an_image, truncated, ...) as a local run would.
  return "image/png";
}

}  // namespace connect2d::client::detail
