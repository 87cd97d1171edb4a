// connect2d-video: `connect2d video` as its own program, so that only video work loads OpenCV's
// videoio (see exec_video in entry.hpp). Same arguments, output and exit statuses.
#include <cstdio>
#include <string>
#include <vector>

#include "cli.hpp"
#include "entry.hpp"

#ifndef CONNECT2D_VERSION
#define CONNECT2D_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() == 1 && args.front() == "--version") {
    std::puts("connect2d-video " CONNECT2D_VERSION);
    return 0;
  }
  connect2d::cli::keep_freed_memory();
  return connect2d::cli::run_reporting_errors(connect2d::cli::run_video, args);
}
