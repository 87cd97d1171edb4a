// Reading point sets: plain text (one "x y" per line) and JSON, with errors that name the place.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "connect2d/types.hpp"

namespace connect2d::io {

// Malformed input. what() is one line, "source:line: reason"; JSON syntax errors add the column
// ("source:line:column: reason"), since a JSON document may be a single long line, and errors
// without a line, such as a wrong JSON type, read "source: reason". The parts are kept so that
// callers can report them in their own format.
class ParseError : public std::runtime_error {
 public:
  ParseError(std::string source, std::size_t line, std::size_t column, std::string field, std::string reason,
             bool column_in_message = false);

  const std::string& source() const { return source_; }
  std::size_t line() const { return line_; }           // 1-based; 0 when not known
  std::size_t column() const { return column_; }       // 1-based byte offset in the line; 0 when not known
  const std::string& field() const { return field_; }  // JSON path such as "points[3][1]"; empty for text
  const std::string& reason() const { return reason_; }

 private:
  std::string source_;
  std::size_t line_;
  std::size_t column_;
  std::string field_;
  std::string reason_;
};

// Reads points from `text`, choosing the format by its first non-space character: `{` or `[` is
// JSON (see parse_points_json), anything else plain text (see parse_points_text). `source_name`
// (a file name, "<stdin>", ...) only appears in error messages. Throws ParseError.
std::vector<Point> parse_points(std::string_view text, std::string_view source_name);

// Plain text: one point per line, two numbers separated by spaces, tabs or one comma ("1.5, 2").
// `#` starts a comment, to the end of the line; blank lines are ignored; CRLF line ends and a
// UTF-8 byte order mark are tolerated. A first non-comment line of exactly two non-numeric words
// (a header such as "x y") is skipped. Non-finite values (nan, inf) and numbers beyond the range
// of a double (1e400) are errors; numbers too small for a double become 0 or subnormal.
std::vector<Point> parse_points_text(std::string_view text, std::string_view source_name);

// JSON: {"points": [[x, y], ...]}, {"x": [...], "y": [...]}, or a bare [[x, y], ...]. Other keys
// of the top-level object are ignored, so a request may carry more than points. Streams the
// document (no DOM), so large inputs cost little more than the points themselves.
std::vector<Point> parse_points_json(std::string_view text, std::string_view source_name);

// parse_points_json, and for a reader of the document's other members (a request's options, say)
// the document with its point list written as [] in `rest`, when the list is in the usual form
// (the whole document, or "points" as the first key, with plain numbers); else `rest` is empty
// and the document itself is the one to read. Either gives a reader the same members.
struct PointsAndRest {
  std::vector<Point> points;
  std::string rest;
};
PointsAndRest parse_points_json_and_rest(std::string_view text, std::string_view source_name);

// The same forms and checks for a document that is already parsed (a request body, say). Errors
// carry the field but no line.
std::vector<Point> points_from_json(const nlohmann::json& document, std::string_view source_name);

}  // namespace connect2d::io
