// Point files: plain text and JSON through parse_points, and each format's parser on its own, so
// that the text parser also sees bytes that start like JSON. Every point returned must be finite
// (the parsers promise to reject nan, inf and numbers beyond a double), and the only accepted
// failure is io::ParseError.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "connect2d/io/points.hpp"

namespace {

using Parser = std::vector<connect2d::Point> (*)(std::string_view, std::string_view);

void run(Parser parse, std::string_view text) {
  try {
    for (const connect2d::Point& p : parse(text, "fuzz")) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) std::abort();
    }
  } catch (const connect2d::io::ParseError& e) {
    // The message must name the source, as callers print it as it is.
    if (std::string_view(e.what()).substr(0, 4) != "fuzz") std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  run(connect2d::io::parse_points, text);
  run(connect2d::io::parse_points_text, text);
  run(connect2d::io::parse_points_json, text);
  return 0;
}
