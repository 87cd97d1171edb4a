// Point files: plain text and JSON through parse_points, and each format's parser on its own, so
// that the text parser also sees bytes that start like JSON. Every point returned must be finite
// (the parsers promise to reject nan, inf and numbers beyond a double), and the only accepted
// failure is io::ParseError. JSON documents are also read with a key put before their point
// list, which leaves them to the general reader: it must agree with the reader of the usual form,
// bit for bit, and on whether the document is accepted.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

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

using Points = std::vector<connect2d::Point>;

template <typename Read>
std::optional<Points> points_or_nothing(Read read) {
  try {
    return read();
  } catch (const connect2d::io::ParseError&) {
    return std::nullopt;
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

// The same document read without the reader of the usual form: an object with a key put first
// (which keeps its meaning), an array through nlohmann's DOM parser and the DOM reader. False when
// the document is neither.
bool read_generally(std::string_view text, std::optional<Points>& out) {
  std::size_t first = text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
  while (first < text.size() && (text[first] == ' ' || text[first] == '\t' || text[first] == '\r' || text[first] == '\n'))
    ++first;
  if (first >= text.size()) return false;
  if (text[first] == '{') {
    const std::string keyed = "{\"~\": 0, " + std::string(text.substr(first + 1));
    out = points_or_nothing([&] { return connect2d::io::parse_points_json(keyed, "fuzz"); });
    return true;
  }
  if (text[first] == '[') {
    out = points_or_nothing([&] {
      return connect2d::io::points_from_json(nlohmann::json::parse(text.substr(first)), "fuzz");
    });
    return true;
  }
  return false;
}

void compare_readers(std::string_view text) {
  if (text.find('\0') != std::string_view::npos) return;  // refused alike, at different places
  std::optional<Points> general;
  if (!read_generally(text, general)) return;
  const auto usual = points_or_nothing([&] { return connect2d::io::parse_points_json(text, "fuzz"); });
  if (usual.has_value() != general.has_value()) std::abort();
  if (!usual) return;
  if (usual->size() != general->size()) std::abort();
  for (std::size_t i = 0; i < usual->size(); ++i) {
    if (std::memcmp(&(*usual)[i], &(*general)[i], sizeof(connect2d::Point)) != 0) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  run(connect2d::io::parse_points, text);
  run(connect2d::io::parse_points_text, text);
  run(connect2d::io::parse_points_json, text);
  compare_readers(text);
  return 0;
}
