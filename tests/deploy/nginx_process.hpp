// Debian's nginx run by a test as an ordinary child process, with docker/nginx.conf adapted to
// local ports and a scratch directory (see adapt_nginx_config).
#pragma once

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "deploy_support.hpp"
#include "nginx_config.hpp"

extern char** environ;

namespace connect2d::deploy_test {

class NginxProcess {
 public:
  // Starts nginx in the foreground (master and workers) and returns once it accepts connections.
  NginxProcess(const std::string& binary, std::vector<int> upstream_ports)
      : dir_("nginx"), local_{dir_.path(), free_port(), std::move(upstream_ports)} {
    // Workers run as nobody when the test runs as root: they must reach the temporary paths.
    fs::permissions(dir_.path(), fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                     fs::perms::others_read | fs::perms::others_exec);
    spill(dir_ / "nginx.conf", adapt_nginx_config(slurp(source_path("docker/nginx.conf")), local_));
    std::vector<std::string> args = {binary, "-p", dir_.path().string(), "-e", (dir_ / "error.log").string(),
                                     "-c", (dir_ / "nginx.conf").string(), "-g", "daemon off;"};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    const std::string output = (dir_ / "output.log").string();
    posix_spawn_file_actions_addopen(&actions, 1, output.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, output.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    const int spawned = ::posix_spawn(&pid_, binary.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (spawned != 0) throw std::runtime_error("cannot start " + binary);
    if (!wait_for_port(local_.listen_port, pid_)) {
      stop();
      throw std::runtime_error("nginx did not start:\n" + slurp(output) + error_log());
    }
  }

  ~NginxProcess() { stop(); }
  NginxProcess(const NginxProcess&) = delete;
  NginxProcess& operator=(const NginxProcess&) = delete;

  int port() const { return local_.listen_port; }
  std::string access_log() const { return read_if_there(access_log_path(local_)); }
  std::string error_log() const { return read_if_there(dir_ / "error.log"); }

  // Fast shutdown (SIGTERM): the master stops its workers and exits.
  void stop() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
  }

 private:
  static std::string read_if_there(const fs::path& p) { return fs::exists(p) ? slurp(p) : std::string(); }

  ScratchDir dir_;
  LocalNginx local_;
  pid_t pid_ = -1;
};

}  // namespace connect2d::deploy_test
