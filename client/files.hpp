// Whole-file input and output for the command line, with errors that say which file and why.
#pragma once

#include <string>
#include <string_view>

namespace connect2d::cli {

// "-" means standard input. Throws IoError.
std::string read_input(const std::string& path);

// The name to show for `path` in messages ("<stdin>" for "-").
std::string display_name(const std::string& path);

// Writes `data` to `path` ("-": standard output) and checks that it reached the file. Throws IoError.
void write_output(const std::string& path, std::string_view data);

}  // namespace connect2d::cli
