// `connect2d reconstruct`: points from a file or stdin, curves as JSON or GeoJSON, optionally a picture.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "args.hpp"
#include "cli.hpp"
#include "connect2d/io/geojson.hpp"
#include "connect2d/io/json.hpp"
#include "connect2d/io/points.hpp"
#include "connect2d/io/svg.hpp"
#include "connect2d/reconstruct.hpp"
#include "files.hpp"
#include "remote.hpp"

namespace connect2d::cli {
namespace {

ArgParser reconstruct_parser() {
  ArgParser p;
  p.option("mode", 0, "single|components|curves",
           "single: one closed curve through all points (default); components: one per cluster; curves: "
           "open and closed curves, for strokes, scans and edge maps",
           {"single", "components", "curves"})
      .option("delaunay", 0, "auto|subdiv2d|cgal", "Delaunay engine (default auto)",
              {"auto", "subdiv2d", "cgal"})
      .flag("stages", 0, "include the intermediate graphs (BC0, B_e, inflated, sculptured) in the JSON and SVG")
      .option("noise", 0, "auto|off|SCALE",
              "auto (default): stray points far from every curve are left off the curves and listed in "
              "\"outliers\" (not in --mode curves); off: every point goes on a curve; SCALE: as auto, the "
              "noise scale in input units, and no point within 4 times it of a curve is an outlier")
      .flag("denoise", 0, "also fit denoised positions along the curves found (\"fitted\" in the JSON; used by GeoJSON and the SVG)")
      .option("format", 0, "json|geojson", "output format (default json)", {"json", "geojson"})
      .flag("pretty", 0, "indent the output instead of one compact line")
      .flag("no-times", 0, "leave out stats.times_ms, so that equal inputs give byte-identical output")
      .option("output", 'o', "FILE", "write the output to FILE instead of standard output")
      .option("svg", 0, "FILE", "also write a picture of the result to FILE");
  add_remote_options(p, "reconstruct on the connect2d-server at URL instead of here");
  p.flag("help", 'h', "show this help");
  return p;
}

void print_help(const ArgParser& parser) {
  std::string text =
      "usage: connect2d reconstruct [OPTIONS] [FILE|-]\n"
      "\n"
      "Reads 2D points from FILE (standard input when FILE is - or missing), reconstructs the\n"
      "closed boundary through them and prints it as JSON: curves as lists of input indices\n"
      "(0-based, interior on the left), uncovered points, outliers (stray points far from every\n"
      "curve, left off the curves; see --noise), duplicates and statistics. With --mode\n"
      "curves a curve may also be open (\"closed\": false): its indices run from one end to the\n"
      "other, and an isolated point is an open curve of one point. In GeoJSON an open curve is a\n"
      "LineString (a Point when it has one point), in the SVG an unfilled stroke with marked ends.\n"
      "\n"
      "Input, detected from the first character:\n"
      "  text   one point per line, \"x y\" separated by spaces, tabs or a comma; # starts a\n"
      "         comment; an optional first line of two words (\"x y\") is a header\n"
      "  JSON   {\"points\": [[x, y], ...]}, {\"x\": [...], \"y\": [...]} or [[x, y], ...]\n"
      "\n"
      "Remote mode (--server URL, or CONNECT2D_SERVER=URL,URL,...): the points are read here and\n"
      "sent to URL/v1/reconstruct; the answer is written with the same writers, so the output is\n"
      "the same as without --server (byte for byte with --no-times; otherwise only the times\n"
      "differ). A request that fails with 502, 503, 504 or a connection error is retried, on the\n"
      "next server when there are several, after a growing pause that honours Retry-After (at\n"
      "most 2 x servers + 2 attempts). The server's limits apply (--max-points, --max-body-bytes).\n"
      "\n"
      "Options:\n";
  text += parser.help();
  text +=
      "\n"
      "Exit status: 0 success, 2 usage error, 3 bad input (also when a server refuses it), 4 I/O\n"
      "error, no server answered, or a server failure (401 without the right token, 5xx).\n";
  std::fputs(text.c_str(), stdout);
}

}  // namespace

int run_reconstruct(const std::vector<std::string>& argv) {
  const ArgParser parser = reconstruct_parser();
  const ParsedArgs args = parser.parse(argv);
  if (args.has("help")) {
    print_help(parser);
    return exit_ok;
  }
  if (args.positionals.size() > 1)
    throw UsageError("expected one input file, got " + std::to_string(args.positionals.size()));
  const std::string input = args.positionals.empty() ? "-" : args.positionals.front();
  if (args.value("svg") == "-" && args.value("output").value_or("-") == "-") {
    throw UsageError("--svg - would mix the picture with the JSON on standard output; use --output FILE");
  }

  const std::unique_ptr<client::Client> remote = remote_client(args);

  Options options;
  if (auto mode = args.value("mode")) options.mode = *parse_mode(*mode);
  if (auto engine = args.value("delaunay")) options.delaunay = *parse_engine(*engine);
  options.stages = args.has("stages");
  options.denoise = args.has("denoise");
  if (auto noise = args.value("noise")) {
    if (*noise == "off") {
      options.noise = NoiseHandling::off;
    } else if (*noise != "auto") {
      char* end = nullptr;
      const double scale = std::strtod(noise->c_str(), &end);
      if (noise->empty() || end != noise->c_str() + noise->size() || !(scale > 0) || !std::isfinite(scale))
        throw UsageError("invalid value '" + *noise + "' for --noise (expected auto, off or a positive noise scale)");
      options.noise_scale = scale;
    }
  }
  const bool geojson = args.value("format").value_or("json") == "geojson";
  const int indent = args.has("pretty") ? 2 : -1;

  const std::string source = display_name(input);
  const std::string text = read_input(input);
  std::vector<Point> points;
  try {
    points = io::parse_points(text, source);
  } catch (const io::ParseError& e) {
    throw InputError(e.what());
  }

  const bool with_times = !args.has("no-times");
  Result result;
  try {
    result = remote ? remote->reconstruct(points, options, with_times) : reconstruct(points, options);
  } catch (const Error& e) {
    throw InputError(source + ": " + e.what());
  } catch (const client::ClientError& e) {
    rethrow_remote(e, source);
  }

  const nlohmann::json document =
      geojson ? io::to_geojson(points, result) : io::to_json(points, result, options.stages, with_times);
  // Replace invalid UTF-8 rather than throw: nothing user-controlled should reach the output, but a
  // failure here must not lose a long computation.
  std::string serialized = document.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
  serialized += '\n';

  if (auto svg_path = args.value("svg")) {
    io::SvgOptions svg;
    svg.show_time = with_times;
    svg.draw_stages = options.stages;
    svg.title = source;
    write_output(*svg_path, io::to_svg(points, result, svg));
  }
  write_output(args.value("output").value_or("-"), serialized);
  return exit_ok;
}

}  // namespace connect2d::cli
