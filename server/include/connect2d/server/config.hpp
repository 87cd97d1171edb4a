// Settings of connect2d-server. Every setting is a command-line flag and an environment variable;
// a flag wins over the variable, the variable over the default.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace connect2d::server {

enum class LogFormat { text, json };

struct Config {
  std::string host = "127.0.0.1";
  int port = 8080;                    // 0: any free port
  std::size_t threads = 0;            // workers; 0 means the number of cores
  std::size_t max_body_bytes = 16u << 20;
  std::size_t max_points = 2000000;
  std::size_t max_image_pixels = 40000000;
  // Memory all requests together may reserve (see docs/reliability.md); 0: no limit; unset: 3/4
  // of the cgroup's memory limit, or no limit without one.
  std::optional<std::uint64_t> max_memory;
  std::chrono::milliseconds read_timeout{5000};
  // The whole request (head and body) must arrive within this, plus 2 s per MiB of declared body.
  std::chrono::milliseconds request_timeout{10000};
  std::chrono::milliseconds write_timeout{5000};
  // Computing time one request may take (checked between the stages); 0: no limit.
  std::chrono::milliseconds max_request_time{60000};
  std::size_t keep_alive_max_count = 100;  // requests per connection
  std::chrono::milliseconds keep_alive_timeout{5000};
  std::size_t queue = 128;  // connections with a request waiting for a worker
  std::string token;        // bearer token; empty: no authentication
  std::vector<std::string> cors_origins;  // empty: no CORS headers; "*": any origin
  LogFormat log_format = LogFormat::text;
  std::chrono::milliseconds drain_timeout{10000};
  bool page = true;  // serve the web page at / and the JavaScript client at /js/connect2d.js
  // Where request log lines go; defaults to standard error. Tests capture them here.
  std::function<void(const std::string& line)> log_sink;

  std::size_t worker_threads() const;
};

// A bad flag or environment value: what() names it and says what is expected.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ParsedCommandLine {
  Config config;
  bool help = false;
  bool version = false;
};

// Reads the environment through `getenv` (std::getenv when null) and then the flags in `args`
// (without the program name): --name VALUE or --name=VALUE. Throws ConfigError.
ParsedCommandLine parse_command_line(const std::vector<std::string>& args,
                                     const std::function<const char*(const char*)>& getenv = nullptr);

// The --help text: every flag with its environment variable and default.
std::string help_text();

}  // namespace connect2d::server
