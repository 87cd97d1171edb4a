#include "entry.hpp"

#include <malloc.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <new>
#include <system_error>

#include "cli.hpp"

namespace connect2d::cli {
namespace {

// Errors are one line: a message with a newline inside would break log parsers.
void report(const std::string& message) {
  std::string line = message;
  for (char& c : line) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  std::fprintf(stderr, "connect2d: %s\n", line.c_str());
}

[[noreturn]] void exec_program(const std::string& name, const std::vector<std::string>& args) {
  // Next to this program, both in the build tree and where it is installed (one bin directory).
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw IoError("cannot find the " + name + " program: /proc/self/exe: " + ec.message());
  const std::string program = (self.parent_path() / name).string();
  std::vector<std::string> words = {name};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  ::execv(program.c_str(), argv.data());
  throw IoError("cannot run " + program + ": " + std::strerror(errno));
}

}  // namespace

void keep_freed_memory() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

int run_reporting_errors(int (*command)(const std::vector<std::string>& args), const std::vector<std::string>& args) {
  try {
    return command(args);
  } catch (const UsageError& e) {
    report(std::string(e.what()) + " (see connect2d --help)");
    return exit_usage;
  } catch (const InputError& e) {
    report(e.what());
    return exit_bad_input;
  } catch (const IoError& e) {
    report(e.what());
    return exit_io;
  } catch (const std::bad_alloc&) {
    report("out of memory");
    return exit_internal;
  } catch (const std::exception& e) {
    report(std::string("internal error: ") + e.what());
    return exit_internal;
  }
}

int exec_video(const std::vector<std::string>& args) { exec_program("connect2d-video", args); }
}  // namespace connect2d::cli
