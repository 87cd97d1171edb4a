// `connect2d image`: a picture in (PNG, JPEG, BMP, TIFF, WebP), the boundaries of the shapes in it
// (or, with --mode curves, its strokes) out, as JSON, optionally drawn over the picture in an SVG.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "args.hpp"
#include "cli.hpp"
#include "connect2d/io/geojson.hpp"
#include "connect2d/io/svg.hpp"
#include "connect2d/sampling/json.hpp"
#include "connect2d/sampling/opencv.hpp"
#include "connect2d/sampling/sampling.hpp"
#include "files.hpp"
#include "image_args.hpp"
#include "remote.hpp"

namespace connect2d::cli {
namespace {

ArgParser image_parser() {
  ArgParser p;
  add_sampling_options(p, true);
  p.option("format", 0, "json|geojson", "output format (default json)", {"json", "geojson"})
      .option("svg", 0, "FILE", "also draw the curves and points over the picture into FILE")
      .flag("stages", 0, "include the intermediate graphs of the reconstruction (BC0, B_e, inflated, sculptured) in the JSON")
      .flag("pretty", 0, "indent the JSON instead of one compact line")
      .flag("no-times", 0, "leave out the times_ms members, so that equal inputs give byte-identical output")
      .option("output", 'o', "FILE", "write the JSON to FILE instead of standard output")
      .option("max-pixels", 0, "N",
              "largest accepted image, width x height (default 40000000; with --server, the server's limit)");
  add_remote_options(p, "sample and reconstruct on the connect2d-server at URL instead of here");
  p.flag("help", 'h', "show this help");
  return p;
}

void print_help(const ArgParser& parser) {
  std::string text =
      "usage: connect2d image [OPTIONS] FILE|-\n"
      "\n"
      "Reads a picture (PNG, JPEG, BMP, TIFF or WebP; 8 or 16 bits; gray, colour, with or without\n"
      "alpha), samples the boundaries of the shapes in it and reconstructs them: one closed curve\n"
      "per object and one per hole (--mode components), or, by default for --method edges, open\n"
      "and closed curves (--mode curves), so that an edge that does not close stays a stroke.\n"
      "Prints JSON: the curves (indices into \"points\"; \"closed\": false for a stroke, listed from\n"
      "one end to the other), the sampled points in pixel coordinates (x right, y down, pixel\n"
      "centres at whole numbers), the image size, the spacing and the mode used, and statistics.\n"
      "With --format geojson, an RFC 7946 FeatureCollection instead, in the same pixel coordinates\n"
      "(unflipped: exteriors are counter-clockwise as written, so clockwise on the screen).\n"
      "\n"
      "Methods:\n"
      "  silhouette  the foreground is the alpha channel when it varies, otherwise the pixels\n"
      "              brighter than the threshold (Otsu's by default; darker with --invert); its\n"
      "              boundary is sampled every --spacing pixels and refined to sub-pixel precision\n"
      "  edges       Canny edges (thresholds from Otsu's by default), one point per grid cell\n"
      "\n"
      "Remote mode (--server URL, or CONNECT2D_SERVER=URL,URL,...): the file is sent as it is to\n"
      "URL/v1/reconstruct/image with the sampling options, and the answer is written with the same\n"
      "writers, so the JSON and the SVG are the same as without --server (byte for byte with\n"
      "--no-times; otherwise only the times differ). A request that fails with 502, 503, 504 or a\n"
      "connection error is retried, on the next server when there are several, after a growing\n"
      "pause that honours Retry-After (at most 2 x servers + 2 attempts).\n"
      "\n"
      "Options:\n";
  text += parser.help();
  text +=
      "\n"
      "Exit status: 0 success, 2 usage error, 3 bad image (also when a server refuses it), 4 I/O\n"
      "error, no server answered, or a server failure (401 without the right token, 5xx).\n";
  std::fputs(text.c_str(), stdout);
}

std::string base64(std::string_view data) {
  static const char* const kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((data.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < data.size(); i += 3) {
    const auto v = (static_cast<unsigned>(static_cast<unsigned char>(data[i])) << 16) |
                   (static_cast<unsigned>(static_cast<unsigned char>(data[i + 1])) << 8) |
                   static_cast<unsigned>(static_cast<unsigned char>(data[i + 2]));
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < data.size()) {
    unsigned v = static_cast<unsigned>(static_cast<unsigned char>(data[i])) << 16;
    if (i + 1 < data.size()) v |= static_cast<unsigned>(static_cast<unsigned char>(data[i + 1])) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < data.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

// The picture as a data: URI. PNG and JPEG files are embedded as they are; other formats, which
// SVG viewers do not all show, are re-encoded as PNG.
std::string data_uri(const std::string& bytes, const sampling::ImageInfo& info,
                     const sampling::SamplingOptions& options) {
  if (info.format == sampling::ImageFormat::png) return "data:image/png;base64," + base64(bytes);
  if (info.format == sampling::ImageFormat::jpeg) return "data:image/jpeg;base64," + base64(bytes);
  const std::vector<unsigned char> png = sampling::encode_png(sampling::decode(bytes, options));
  return "data:image/png;base64," +
         base64(std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

[[noreturn]] void rethrow_image_error(const sampling::ImageError& e, const std::string& source) {
  if (e.code() == sampling::ImageErrorCode::invalid_option) throw UsageError(e.what());
  throw InputError(source + ": " + e.what() + " [" + sampling::to_string(e.code()) + "]");
}

}  // namespace

void add_sampling_options(ArgParser& p, bool with_edges) {
  if (with_edges) {
    p.option("method", 0, "silhouette|edges", "how the picture is sampled (default silhouette)",
             {"silhouette", "edges"});
  }
  p.option("mode", 0, "single|components|curves",
           with_edges ? "components: one closed curve per object and hole (default for silhouette); single: "
                        "one through all points; curves: open and closed curves, for strokes, scans and "
                        "edge maps (default for edges)"
                      : "components: one closed curve per object and hole (default); single: one through "
                        "all points; curves: open and closed curves, for strokes, scans and edge maps",
           {"single", "components", "curves"})
      .option("threshold", 0, "T", "foreground level, 0-255 (default Otsu's; 127.5 on alpha)")
      .flag("invert", 0, "dark objects on a light background")
      .flag("largest-only", 0, "keep only the largest object (and its holes)")
      .option("spacing", 0, "N", "pixels between samples (default max(2, min(width, height) / 200))")
      .option("max-points", 0, "N", "most points to sample; the spacing grows to fit (default 200000)")
      .option("seed", 0, "N", "seed for the order of the points (and the jitter of edge points)");
  if (with_edges) {
    p.option("canny-low", 0, "L", "edges: lower Canny threshold (default half the upper one)")
        .option("canny-high", 0, "H", "edges: upper Canny threshold (default Otsu's threshold)");
  }
}

double number_option(const ParsedArgs& args, const std::string& name, double fallback) {
  const std::optional<std::string> text = args.value(name);
  if (!text) return fallback;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text->c_str(), &end);
  if (text->empty() || end != text->c_str() + text->size() || errno == ERANGE || !std::isfinite(v)) {
    throw UsageError("invalid value '" + *text + "' for --" + name + " (expected a number)");
  }
  return v;
}

std::int64_t integer_option(const ParsedArgs& args, const std::string& name, std::int64_t fallback,
                            std::int64_t min, std::int64_t max) {
  const std::optional<std::string> text = args.value(name);
  if (!text) return fallback;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text->c_str(), &end, 10);
  if (text->empty() || end != text->c_str() + text->size() || errno == ERANGE || v < min || v > max) {
    throw UsageError("invalid value '" + *text + "' for --" + name + " (expected a whole number from " +
                     std::to_string(min) + " to " + std::to_string(max) + ")");
  }
  return v;
}

sampling::SamplingOptions sampling_options(const ParsedArgs& args) {
  sampling::SamplingOptions o;
  if (auto m = args.value("method")) o.method = *sampling::parse_method(*m);
  if (args.has("threshold")) o.threshold = number_option(args, "threshold", 0);
  o.invert = args.has("invert");
  o.largest_only = args.has("largest-only");
  if (args.has("spacing")) o.spacing = number_option(args, "spacing", 0);
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  o.max_points = static_cast<std::size_t>(integer_option(args, "max-points", 200000, 3, kMax));
  o.max_pixels = static_cast<std::size_t>(integer_option(args, "max-pixels", 40'000'000, 1, kMax));
  if (args.has("seed")) o.seed = static_cast<std::uint64_t>(integer_option(args, "seed", 0, 0, kMax));
  if (args.has("canny-low")) o.canny_low = number_option(args, "canny-low", 0);
  if (args.has("canny-high")) o.canny_high = number_option(args, "canny-high", 0);
  try {
    sampling::validate(o);
  } catch (const sampling::ImageError& e) {
    throw UsageError(e.what());
  }
  return o;
}

Options geometry_options(const ParsedArgs& args, sampling::Method method) {
  Options o = sampling::image_options(method);
  if (auto mode = args.value("mode")) o.mode = *parse_mode(*mode);
  o.stages = args.has("stages");
  return o;
}

int run_image(const std::vector<std::string>& argv) {
  const ArgParser parser = image_parser();
  const ParsedArgs args = parser.parse(argv);
  if (args.has("help")) {
    print_help(parser);
    return exit_ok;
  }
  const std::string input = sole_input(args, "input image", " (FILE, or - for standard input)");
  if (args.value("svg") == "-" && args.value("output").value_or("-") == "-") {
    throw UsageError("--svg - would mix the picture with the JSON on standard output; use --output FILE");
  }
  const sampling::SamplingOptions sampling_opts = sampling_options(args);
  const Options geometry = geometry_options(args, sampling_opts.method);
  const int indent = args.has("pretty") ? 2 : -1;
  const bool with_times = !args.has("no-times");
  const std::unique_ptr<client::Client> remote = remote_client(args);

  const std::string source = display_name(input);
  const std::string bytes = read_input(input);
  sampling::ImageReconstruction r;
  try {
    r = remote ? remote->reconstruct_image(bytes, sampling_opts, geometry.mode, with_times, geometry.stages)
               : sampling::reconstruct_image(bytes, sampling_opts, geometry);
  } catch (const sampling::ImageError& e) {
    rethrow_image_error(e, source);
  } catch (const Error& e) {
    throw InputError(source + ": " + e.what());
  } catch (const client::ClientError& e) {
    rethrow_remote(e, source);
  }

  const nlohmann::json document = args.value("format") == "geojson" ? io::to_geojson(r.sampled.points, r.result)
                                                                     : sampling::to_json(r, geometry.stages, with_times);
  std::string serialized = document.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
  serialized += '\n';

  if (auto svg_path = args.value("svg")) {
    io::SvgOptions svg;
    svg.show_time = with_times;
    svg.title = source;
    svg.y_down = true;
    svg.draw_stages = false;
    svg.width_px = std::clamp(static_cast<double>(r.sampled.image.width), 400.0, 1600.0);
    try {
      svg.background_href = data_uri(bytes, r.sampled.image, sampling_opts);
    } catch (const sampling::ImageError& e) {
      rethrow_image_error(e, source);
    }
    svg.background_x = -0.5;
    svg.background_y = -0.5;
    svg.background_width = r.sampled.image.width;
    svg.background_height = r.sampled.image.height;
    write_output(*svg_path, io::to_svg(r.sampled.points, r.result, svg));
  }
  write_output(args.value("output").value_or("-"), serialized);
  return exit_ok;
}

}  // namespace connect2d::cli
