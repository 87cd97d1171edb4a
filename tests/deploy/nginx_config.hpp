// docker/nginx.conf read as nginx reads it (directives and blocks), and the same file adapted to
// run on this machine as an ordinary process: every directive kept, only addresses and paths
// changed.
#pragma once

#include <string>
#include <vector>

#include "deploy_support.hpp"

namespace connect2d::deploy_test {

struct NginxDirective {
  std::string name;
  std::vector<std::string> args;       // quotes removed
  std::vector<NginxDirective> block;   // the directives inside { }, if it has a block
  int line = 0;
};

// Throws std::runtime_error on unbalanced braces or a missing ';'.
std::vector<NginxDirective> parse_nginx(const std::string& text);

// The first directive called `name` (with first argument `arg`, when given) among `in`; nullptr
// when there is none.
const NginxDirective* find_directive(const std::vector<NginxDirective>& in, const std::string& name,
                                     const std::string& arg = "");
// All directives called `name` at any depth.
std::vector<const NginxDirective*> find_all(const std::vector<NginxDirective>& in, const std::string& name);

// "16m" -> 16777216, "1k" -> 1024, "100" -> 100; -1 when unreadable.
long long nginx_size(const std::string& text);

struct LocalNginx {
  fs::path dir;                    // pid, logs and temporary files go here
  int listen_port = 0;             // replaces the server's listen port, on 127.0.0.1
  std::vector<int> upstream_ports; // each replaces the upstream's server, on 127.0.0.1, same parameters
};

// docker/nginx.conf with: the upstream server line repeated once per local port, listen on the
// local port, pid and logs in `dir`, the temporary paths of every module in `dir`, and, when run
// as root, workers as nobody (the image's "nginx" user does not exist here) instead of the image's user.
// Throws std::runtime_error when a directive it must change is missing.
std::string adapt_nginx_config(const std::string& text, const LocalNginx& local);

// The access log file of an adapted configuration.
fs::path access_log_path(const LocalNginx& local);

}  // namespace connect2d::deploy_test
