// connect2d: command-line front end of the connect2d library. Dispatches to subcommands and turns
// their failures into one line on stderr and a documented exit status.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "args.hpp"
#include "cli.hpp"
#include "entry.hpp"
#include "connect2d/delaunay.hpp"

#ifndef CONNECT2D_VERSION
#define CONNECT2D_VERSION "unknown"
#endif

namespace connect2d::cli {
namespace {

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {"reconstruct", "closed boundary through a point set, or strokes too with --mode curves (text or JSON in; JSON, "
       "GeoJSON, SVG out)",
       run_reconstruct},
      {"image", "closed boundaries of the shapes in a picture (PNG, JPEG, BMP, TIFF, WebP; JSON, SVG out)",
       run_image},
      {"video", "closed boundaries of the moving shapes in a video, one JSON line per frame", exec_video},
      {"health", "whether a connect2d-server answers (prints ok; for health checks)", run_health},
  };
  return table;
}

ArgParser global_parser() {
  ArgParser p;
  p.flag("help", 'h', "show this help").flag("version", 0, "show the version").stop_at_positional();
  return p;
}

void print_help() {
  std::string text = "connect2d " CONNECT2D_VERSION
                     ": closed boundaries through unorganised 2D points (Connect2D)\n"
                     "\n"
                     "usage: connect2d [--help] [--version] COMMAND [ARGS...]\n"
                     "\n"
                     "Commands:\n";
  for (const Command& c : commands()) {
    std::string name = c.name;
    name.resize(std::max<std::size_t>(name.size() + 2, 14), ' ');
    text += "  " + name + c.summary + '\n';
  }
  text +=
      "\n"
      "Options:\n" +
      global_parser().help() +
      "\n"
      "reconstruct, image and video run here, on the embedded library, or with --server URL (or\n"
      "CONNECT2D_SERVER=URL,URL,...) on connect2d-server daemons, with the same output.\n"
      "Run 'connect2d COMMAND --help' for the options of a command.\n"
      "Exit status: 0 success, 2 usage error, 3 bad input, 4 I/O error or server failure.\n";
  std::fputs(text.c_str(), stdout);
}

void print_version() {
  std::string engines;
  for (DelaunayEngine e : {DelaunayEngine::subdiv2d, DelaunayEngine::cgal}) {
    if (!engine_available(e)) continue;
    if (!engines.empty()) engines += ", ";
    engines += to_string(e);
  }
  std::printf("connect2d %s (Delaunay engines: %s)\n", CONNECT2D_VERSION, engines.c_str());
}

int run(const std::vector<std::string>& argv) {
  const ParsedArgs global = global_parser().parse(argv);
  if (global.has("help")) {
    print_help();
    return exit_ok;
  }
  if (global.has("version")) {
    print_version();
    return exit_ok;
  }
  if (global.rest.empty()) throw UsageError("missing command");
  const std::string& name = global.rest.front();
  for (const Command& c : commands()) {
    if (name == c.name) return c.run(std::vector<std::string>(global.rest.begin() + 1, global.rest.end()));
  }
  throw UsageError("unknown command '" + name + "'");
}

}  // namespace
}  // namespace connect2d::cli

int main(int argc, char** argv) {
  connect2d::cli::keep_freed_memory();
  return connect2d::cli::run_reporting_errors(connect2d::cli::run,
                                              std::vector<std::string>(argv + 1, argv + argc));
}
