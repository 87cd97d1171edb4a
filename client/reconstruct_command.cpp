// `connect2d reconstruct`: points from a file or stdin, curves as JSON or GeoJSON, optionally a picture.
#include <cstdio>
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

namespace connect2d::cli {
namespace {

ArgParser reconstruct_parser() {
  ArgParser p;
  p.option("mode", 0, "single|components", "one curve through all points (default), or one per cluster",
           {"single", "components"})
      .option("delaunay", 0, "auto|subdiv2d|cgal", "Delaunay engine (default auto)",
              {"auto", "subdiv2d", "cgal"})
      .flag("stages", 0, "include the intermediate graphs (BC0, B_e, inflated) in the JSON and SVG")
      .option("format", 0, "json|geojson", "output format (default json)", {"json", "geojson"})
      .flag("pretty", 0, "indent the output instead of one compact line")
      .flag("no-times", 0, "leave out stats.times_ms, so that equal inputs give byte-identical output")
      .option("output", 'o', "FILE", "write the output to FILE instead of standard output")
      .option("svg", 0, "FILE", "also write a picture of the result to FILE")
      .flag("help", 'h', "show this help");
  return p;
}

void print_help(const ArgParser& parser) {
  std::string text =
      "usage: connect2d reconstruct [OPTIONS] [FILE|-]\n"
      "\n"
      "Reads 2D points from FILE (standard input when FILE is - or missing), reconstructs the\n"
      "closed boundary through them and prints it as JSON: curves as lists of input indices\n"
      "(0-based, interior on the left), uncovered points, duplicates and statistics.\n"
      "\n"
      "Input, detected from the first character:\n"
      "  text   one point per line, \"x y\" separated by spaces, tabs or a comma; # starts a\n"
      "         comment; an optional first line of two words (\"x y\") is a header\n"
      "  JSON   {\"points\": [[x, y], ...]}, {\"x\": [...], \"y\": [...]} or [[x, y], ...]\n"
      "\n"
      "Options:\n";
  text += parser.help();
  text +=
      "\n"
      "Exit status: 0 success, 2 usage error, 3 bad input, 4 I/O error.\n";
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

  Options options;
  if (auto mode = args.value("mode")) options.mode = *parse_mode(*mode);
  if (auto engine = args.value("delaunay")) options.delaunay = *parse_engine(*engine);
  options.stages = args.has("stages");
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

  Result result;
  try {
    result = reconstruct(points, options);
  } catch (const Error& e) {
    throw InputError(source + ": " + e.what());
  }

  const nlohmann::json document =
      geojson ? io::to_geojson(points, result) : io::to_json(result, options.stages, !args.has("no-times"));
  // Replace invalid UTF-8 rather than throw: nothing user-controlled should reach the output, but a
  // failure here must not lose a long computation.
  std::string serialized = document.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
  serialized += '\n';

  if (auto svg_path = args.value("svg")) {
    io::SvgOptions svg;
    svg.draw_stages = options.stages;
    svg.title = source;
    write_output(*svg_path, io::to_svg(points, result, svg));
  }
  write_output(args.value("output").value_or("-"), serialized);
  return exit_ok;
}

}  // namespace connect2d::cli
