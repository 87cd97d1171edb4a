// A connect2d-server process for tests that need the real daemon: its own process, its own port,
// real sockets. Starts on a free loopback port and knows it from the daemon's "listening" log line.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

extern char** environ;

namespace connect2d::testing {

class Daemon {
 public:
  // Starts `binary` with `args`, adding `--host 127.0.0.1` and `--port 0` unless they are given.
  // `env` entries ("NAME=value") take precedence over this process's environment. Returns once
  // the daemon listens; throws std::runtime_error, with its log, when it exits or does not start
  // listening within `startup`.
  explicit Daemon(std::string binary, std::vector<std::string> args = {}, std::vector<std::string> env = {},
                  std::chrono::milliseconds startup = std::chrono::seconds(30))
      : binary_(std::move(binary)), args_(std::move(args)), env_(std::move(env)), startup_(startup) {
    static std::atomic<int> counter{0};
    log_path_ = std::filesystem::temp_directory_path() /
                ("connect2d-daemon-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".log");
    if (!has_option("--host")) args_.insert(args_.end(), {"--host", "127.0.0.1"});
    if (!has_option("--port")) {
      args_.insert(args_.end(), {"--port", "0"});
      chosen_port_index_ = args_.size() - 1;
    }
    start();
  }

  ~Daemon() {
    kill();
    std::error_code ignored;
    std::filesystem::remove(log_path_, ignored);
  }

  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  int port() const { return port_; }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  pid_t pid() const { return pid_; }

  // Everything the daemon wrote to standard error, over all its starts.
  std::string log() const {
    std::ifstream in(log_path_, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  bool running() {
    if (pid_ <= 0) return false;
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == 0) return true;
    record_exit(r == pid_ ? status : -1);
    return false;
  }

  // The exit status of the last process, once it has exited: its exit code, or -1 when it was
  // killed by a signal.
  int exit_status() const { return exit_status_; }

  // SIGTERM (the daemon drains), then waits up to `timeout`. Returns the exit code, or -1 when the
  // daemon was killed by a signal or had to be killed because it did not exit in time.
  int terminate(std::chrono::milliseconds timeout = std::chrono::seconds(30)) {
    if (!running()) return exit_status_;
    ::kill(pid_, SIGTERM);
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      if (!running()) return exit_status_;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    kill();
    return -1;
  }

  // SIGKILL and reap: the daemon gets no chance to answer anything.
  void kill() {
    if (!running()) return;
    ::kill(pid_, SIGKILL);
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, 0);
    record_exit(r == pid_ ? status : -1);
  }

  // Starts the daemon again with the same arguments on the same port (after kill() or terminate()).
  void restart() {
    kill();
    if (chosen_port_index_ != 0) args_[chosen_port_index_] = std::to_string(port_);
    start();
  }

 private:
  bool has_option(const std::string& name) const {
    for (const std::string& a : args_)
      if (a == name || a.rfind(name + "=", 0) == 0) return true;
    return false;
  }

  void record_exit(int status) {
    exit_status_ = (status >= 0 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1;
    pid_ = -1;
  }

  void start() {
    const auto offset = static_cast<std::size_t>(std::filesystem::exists(log_path_) ? std::filesystem::file_size(log_path_) : 0);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, log_path_.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, log_path_.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    std::vector<std::string> argv_storage = {binary_};
    argv_storage.insert(argv_storage.end(), args_.begin(), args_.end());
    std::vector<char*> argv;
    for (std::string& s : argv_storage) argv.push_back(s.data());
    argv.push_back(nullptr);
    // glibc's getenv takes the first match, so the given entries go first.
    std::vector<std::string> env_storage = env_;
    for (char** e = environ; *e != nullptr; ++e) env_storage.emplace_back(*e);
    std::vector<char*> envp;
    for (std::string& s : env_storage) envp.push_back(s.data());
    envp.push_back(nullptr);
    pid_t pid = 0;
    const int spawned = ::posix_spawn(&pid, binary_.c_str(), &actions, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    if (spawned != 0) throw std::runtime_error("cannot start " + binary_ + ": " + std::strerror(spawned));
    pid_ = pid;

    const auto deadline = std::chrono::steady_clock::now() + startup_;
    for (;;) {
      const std::string text = log();
      const int port = listening_port(text.size() > offset ? text.substr(offset) : std::string());
      if (port > 0) {
        port_ = port;
        return;
      }
      if (!running()) {
        throw std::runtime_error(binary_ + " exited with status " + std::to_string(exit_status_) +
                                 " before listening:\n" + text.substr(std::min(offset, text.size())));
      }
      if (std::chrono::steady_clock::now() > deadline) {
        kill();
        throw std::runtime_error(binary_ + " did not start listening in time:\n" + text.substr(std::min(offset, text.size())));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

  // The port of the daemon's "listening" event, in the text or the JSON log format; 0 if absent.
  static int listening_port(const std::string& text) {
    for (const char* marker : {"address=http://", "\"address\":\"http://"}) {
      const auto at = text.find(marker);
      if (at == std::string::npos) continue;
      const auto host_end = text.find(':', at + std::char_traits<char>::length(marker));
      if (host_end == std::string::npos) continue;
      int port = 0;
      std::size_t i = host_end + 1;
      for (; i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])); ++i) port = port * 10 + (text[i] - '0');
      // A port is complete only when the character after it has been written too.
      if (i < text.size() && port > 0) return port;
    }
    return 0;
  }

  std::string binary_;
  std::vector<std::string> args_;
  std::vector<std::string> env_;
  std::chrono::milliseconds startup_;
  std::filesystem::path log_path_;
  std::size_t chosen_port_index_ = 0;  // index of the "0" after an added --port
  pid_t pid_ = -1;
  int port_ = 0;
  int exit_status_ = -1;
};

}  // namespace connect2d::testing
