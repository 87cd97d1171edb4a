// connect2d-server: flags, signals, and the Server.
#include <fcntl.h>
#include <malloc.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "connect2d/delaunay.hpp"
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

// With --log-format json every line on standard error must be JSON, but libpng, libjpeg, libtiff
// and OpenCV write their own warnings there. Standard error then becomes a pipe: the server's log
// goes to the real standard error, and a thread passes each line that arrives on the pipe to the
// log as an event of its own.
class StandardErrorCapture {
 public:
  StandardErrorCapture() = default;
  StandardErrorCapture(const StandardErrorCapture&) = delete;
  StandardErrorCapture& operator=(const StandardErrorCapture&) = delete;
  ~StandardErrorCapture() { finish(); }

  // False (and nothing changed) when the pipe cannot be made.
  bool start() {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) return false;
    original_ = ::fcntl(STDERR_FILENO, F_DUPFD_CLOEXEC, 3);
    if (original_ < 0 || ::dup2(fds[1], STDERR_FILENO) < 0) {
      ::close(fds[0]);
      ::close(fds[1]);
      if (original_ >= 0) ::close(original_);
      original_ = -1;
      return false;
    }
    ::close(fds[1]);
    reader_ = std::thread([this, in = fds[0]] { read(in); });
    return true;
  }
  // Where captured lines go from now on; before, they are written as they came.
  void forward(std::function<void(const std::string&)> to) {
    std::lock_guard<std::mutex> lock(mutex_);
    forward_ = std::move(to);
  }
  // One line of the server's own log, on the real standard error.
  void write_line(const std::string& line) {
    const std::string out = line + "\n";
    std::lock_guard<std::mutex> lock(write_mutex_);
    [[maybe_unused]] const ssize_t n = ::write(original_ >= 0 ? original_ : STDERR_FILENO, out.data(), out.size());
  }
  // Restores standard error and waits until every captured line is passed on.
  void finish() {
    if (original_ < 0) return;
    std::fflush(stderr);
    ::dup2(original_, STDERR_FILENO);  // closes the pipe's last write end: the reader sees its end
    if (reader_.joinable()) reader_.join();
    ::close(original_);
    original_ = -1;
  }

 private:
  void read(int in) {
    std::string pending;
    char buf[4096];
    for (;;) {
      const ssize_t n = ::read(in, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      pending.append(buf, static_cast<std::size_t>(n));
      for (std::size_t end; (end = pending.find('\n')) != std::string::npos;) {
        pass_on(pending.substr(0, end));
        pending.erase(0, end + 1);
      }
    }
    if (!pending.empty()) pass_on(pending);
    ::close(in);
  }
  void pass_on(std::string line) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) return;
    std::function<void(const std::string&)> to;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      to = forward_;
    }
    if (to) {
      to(line);
    } else {
      write_line(line);
    }
  }

  int original_ = -1;
  std::thread reader_;
  std::mutex mutex_;
  std::function<void(const std::string&)> forward_;
  std::mutex write_mutex_;
};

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
    std::string engines;
    for (connect2d::DelaunayEngine e : {connect2d::DelaunayEngine::subdiv2d, connect2d::DelaunayEngine::cgal}) {
      if (!connect2d::engine_available(e)) continue;
      if (!engines.empty()) engines += ", ";
      engines += connect2d::to_string(e);
    }
    std::printf("connect2d-server %s (Delaunay engines: %s)\n", CONNECT2D_VERSION, engines.c_str());
    return exit_ok;
  }
  ensure_decoder_limit(argv, cmd.config.max_image_pixels);

  // Buffers of up to 32 MiB (the most glibc allows) come from the heaps and are reused by the next
  // request instead of being mapped and faulted in afresh (a 10,000-point request: about a quarter
  // of its time), and up to 16 MiB freed at a heap's top stays there; what large requests leave
  // behind is given back by malloc_trim after them (see memory.cpp). malloc_trim does not shrink
  // the top of a worker thread's heap, only this threshold does, so it bounds what a large request
  // leaves resident (with 64 MiB, two 600,000-point requests left 41 to 77 MiB). A fixed threshold
  // also ends glibc's own adjustment, which made resident memory after a request depend on which
  // buffer happened to be freed first.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 16 << 20);

  // Signals are taken synchronously by this thread; every thread started later inherits the mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  ::signal(SIGPIPE, SIG_IGN);

  StandardErrorCapture capture;
  if (cmd.config.log_format == LogFormat::json && capture.start()) {
    cmd.config.log_sink = [&capture](const std::string& line) { capture.write_line(line); };
  }
  Server server(cmd.config);
  capture.forward([&server](const std::string& line) { server.log_message("stderr", line); });
  try {
    server.start();
  } catch (const std::exception& e) {
    capture.forward(nullptr);
    capture.finish();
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
      capture.finish();
      std::_Exit(exit_failure);
    }
  }
  // Threads may still run requests that did not finish in time; do not wait for them.
  capture.finish();
  std::fflush(stderr);
  std::_Exit(result.load());
}
