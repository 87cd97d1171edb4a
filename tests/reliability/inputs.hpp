// Inputs of the reliability tests: seeded point sets, request bodies, pictures, and the few things
// the tests need to know about a running process.
#pragma once

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "connect2d/testing/shapes.hpp"

namespace connect2d::reliability {

using json = nlohmann::json;

// n points on a wavy closed curve, each moved by up to `jitter` (seeded), so that the input is not
// too regular for the triangulation; dense versions make slow requests.
inline std::vector<std::vector<double>> flower(std::size_t n, std::uint64_t seed = 1, double jitter = 0.01,
                                               double cx = 0) {
  testing::Rng rng(seed);
  std::vector<std::vector<double>> pts;
  pts.reserve(n);
  const double pi = std::acos(-1.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2 * pi * static_cast<double>(i) / static_cast<double>(n);
    const double r = 100 + 12 * std::sin(5 * a);
    pts.push_back({cx + r * std::cos(a) + rng.uniform(-jitter, jitter), r * std::sin(a) + rng.uniform(-jitter, jitter)});
  }
  return pts;
}

inline std::string points_body(const std::vector<std::vector<double>>& pts, json options = json::object()) {
  if (!options.contains("times")) options["times"] = false;
  return json{{"points", pts}, {"options", options}}.dump();
}

// A picture: a filled disc with a hole and a bar, light on dark.
inline cv::Mat picture(int width = 240, int height = 200) {
  cv::Mat img(height, width, CV_8UC1, cv::Scalar(0));
  cv::circle(img, {width / 2, height / 2}, height / 2 - 20, cv::Scalar(255), cv::FILLED);
  cv::circle(img, {width / 2, height / 2}, height / 5, cv::Scalar(0), cv::FILLED);
  cv::rectangle(img, {8, 8}, {40, 24}, cv::Scalar(255), cv::FILLED);
  return img;
}

inline std::string encode(const cv::Mat& img, const char* ext) {
  std::vector<unsigned char> buf;
  cv::imencode(ext, img, buf);
  return std::string(buf.begin(), buf.end());
}

// The resident set of a process in KiB, from /proc/PID/status (0 if it cannot be read).
inline long rss_kib(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return 0;
}

// Writes `data` to a new temporary file and returns its path.
inline std::string temp_file(const std::string& data, const std::string& suffix) {
  std::string pattern = "/tmp/connect2d-reliability-XXXXXX" + suffix;
  const int fd = ::mkstemps(pattern.data(), static_cast<int>(suffix.size()));
  if (fd < 0) return "";
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  return pattern;
}

// Runs a program with arguments (no shell) and returns its standard output; `status` gets its
// exit code, or -1 when it did not exit normally.
inline std::string run_program(const std::vector<std::string>& argv, int& status) {
  int out[2];
  status = -1;
  // Built before fork(): the child of a threaded process may only make async-signal-safe calls.
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  if (::pipe2(out, O_CLOEXEC) != 0) return "";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(out[1], 1);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  ::close(out[1]);
  std::string text;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(out[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    text.append(buf, static_cast<std::size_t>(n));
  }
  ::close(out[0]);
  int raw = 0;
  if (pid > 0 && ::waitpid(pid, &raw, 0) == pid && WIFEXITED(raw)) status = WEXITSTATUS(raw);
  return text;
}

}  // namespace connect2d::reliability
