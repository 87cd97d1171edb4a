#include "files.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include <sys/stat.h>

#include "cli.hpp"

namespace connect2d::cli {
namespace {

std::string reason(int err) {
  return std::strerror(err);
}

}  // namespace

std::string display_name(const std::string& path) {
  return path == "-" ? "<stdin>" : path;
}

std::string read_input(const std::string& path) {
  const bool is_stdin = path == "-";
  std::FILE* file = is_stdin ? stdin : std::fopen(path.c_str(), "rb");
  if (file == nullptr) throw IoError("cannot open " + path + ": " + reason(errno));
  std::string data;
  // A regular file is read straight into a string of its size: growing one by appending copies
  // the text several times and touches twice its memory (tens of megabytes for a million points).
  struct stat info {};
  std::size_t size = 0;
  if (!is_stdin && fstat(fileno(file), &info) == 0 && S_ISREG(info.st_mode) && info.st_size > 0) {
    size = static_cast<std::size_t>(info.st_size);
  }
  data.resize(size);
  std::size_t got = size > 0 ? std::fread(data.data(), 1, size, file) : 0;
  data.resize(got);
  if (got == size) {  // the rest, if the file grew or its size was not known
    char buffer[1 << 16];
    for (;;) {
      const std::size_t n = std::fread(buffer, 1, sizeof buffer, file);
      data.append(buffer, n);
      if (n < sizeof buffer) break;
    }
  }
  const bool failed = std::ferror(file) != 0;
  const int err = errno;
  if (!is_stdin) std::fclose(file);
  if (failed) throw IoError("cannot read " + display_name(path) + ": " + reason(err));
  return data;
}

void write_output(const std::string& path, std::string_view data) {
  const bool is_stdout = path == "-";
  const std::string name = is_stdout ? "standard output" : path;
  std::FILE* file = is_stdout ? stdout : std::fopen(path.c_str(), "wb");
  if (file == nullptr) throw IoError("cannot open " + name + " for writing: " + reason(errno));
  const bool written = std::fwrite(data.data(), 1, data.size(), file) == data.size();
  int err = errno;
  bool closed = true;
  if (is_stdout) {
    closed = std::fflush(file) == 0;
  } else {
    closed = std::fclose(file) == 0;  // a full disk often shows only here
  }
  if (written && !closed) err = errno;
  if (!written || !closed) throw IoError("cannot write " + name + ": " + reason(err));
}

}  // namespace connect2d::cli
