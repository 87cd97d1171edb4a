// connect2d-server: flags, signals, and the Server.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "connect2d/server/config.hpp"
#include "connect2d/server/server.hpp"

#ifndef CONNECT2D_VERSION
#define CONNECT2D_VERSION "0"
#endif

namespace {

constexpr int exit_ok = 0;
constexpr int exit_failure = 1;
constexpr int exit_usage = 2;

// OpenCV reads OPENCV_IO_MAX_IMAGE_PIXELS once, while its library loads, before main() runs; a
// setenv() here would come too late. So the variable is set and the program started again, once.
void ensure_decoder_limit(char** argv, std::size_t max_pixels) {
  const std::string wanted = std::to_string(max_pixels);
  const char* current = std::getenv("OPENCV_IO_MAX_IMAGE_PIXELS");
  if (current != nullptr && wanted == current) return;
  ::setenv("OPENCV_IO_MAX_IMAGE_PIXELS", wanted.c_str(), 1);
  ::execv("/proc/self/exe", argv);
  // No /proc: go on with the server's own checks of the declared image size, which come first anyway.
}

}  // namespace

int main(int argc, char** argv) {
  using namespace connect2d::server;
  ParsedCommandLine cmd;
  try {
    cmd = parse_command_line(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "connect2d-server: %s\n(see connect2d-server --help)\n", e.what());
    return exit_usage;
  }
  if (cmd.help) {
    std::fputs(help_text().c_str(), stdout);
    return exit_ok;
  }
  if (cmd.version) {
    std::printf("connect2d-server %s\n", CONNECT2D_VERSION);
    return exit_ok;
  }
  ensure_decoder_limit(argv, cmd.config.max_image_pixels);

  // Signals are taken synchronously by this thread; every thread started later inherits the mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  ::signal(SIGPIPE, SIG_IGN);

  Server server(cmd.config);
  try {
    server.start();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "connect2d-server: %s\n", e.what());
    return exit_failure;
  }

  int sig = 0;
  while (sigwait(&signals, &sig) != 0) {
  }

  // Drain on another thread, so that a second signal can cut it short.
  std::atomic<int> result{-1};
  std::thread drainer([&] { result = server.drain(cmd.config.drain_timeout) ? exit_ok : exit_failure; });
  drainer.detach();
  for (;;) {
    timespec tick{0, 50 * 1000 * 1000};
    const int again = sigtimedwait(&signals, nullptr, &tick);
    if (result.load() >= 0) break;
    if (again == SIGTERM || again == SIGINT) {
      std::fputs("connect2d-server: second signal, exiting without waiting\n", stderr);
      std::_Exit(exit_failure);
    }
  }
  // Threads may still run requests that did not finish in time; do not wait for them.
  std::fflush(stderr);
  std::_Exit(result.load());
}
