// Shared pieces of the connect2d command line: exit statuses, error kinds, the command table.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace connect2d::cli {

// The process exit status. Scripts rely on these values; keep them stable.
enum ExitStatus : int {
  exit_ok = 0,
  exit_internal = 1,   // a bug or resource exhaustion, not the user's doing
  exit_usage = 2,      // unknown command or option, bad option value, missing argument
  exit_bad_input = 3,  // the input cannot be parsed or reconstructed
  exit_io = 4,         // a file cannot be opened, read or written; no server, or a server failure
};

// Wrong command line. main() adds the pointer to --help.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Input that parses but cannot be reconstructed, or that does not parse; what() is the complete
// message, naming the source (and the line when known).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file or stream that cannot be opened, read or written; what() names it and says why.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A subcommand: `connect2d NAME ARGS...`. run() gets the arguments after NAME, writes its results
// and returns an ExitStatus; failures are thrown as the errors above and reported by main().
// New commands are one more entry in the table in main.cpp; the remote mode (--server URL, see
// remote.hpp) is a per-command option that swaps the local reconstruct() call for a request.
struct Command {
  const char* name;
  const char* summary;
  int (*run)(const std::vector<std::string>& args);
};

int run_reconstruct(const std::vector<std::string>& args);
int run_image(const std::vector<std::string>& args);
int run_video(const std::vector<std::string>& args);
int run_health(const std::vector<std::string>& args);

}  // namespace connect2d::cli
