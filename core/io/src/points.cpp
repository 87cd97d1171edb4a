#include "connect2d/io/points.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <system_error>
#include <thread>
#include <utility>

#include <nlohmann/json.hpp>

namespace connect2d::io {
namespace {

std::string location_prefix(const std::string& source, std::size_t line, std::size_t column,
                            bool with_column) {
  std::string out = source.empty() ? std::string("<input>") : source;
  if (line > 0) {
    out += ':' + std::to_string(line);
    if (with_column && column > 0) out += ':' + std::to_string(column);
  }
  return out + ": ";
}

// Quotes a piece of input for a one-line message: control bytes become '?', long text is cut.
std::string quote(std::string_view text) {
  constexpr std::size_t max_chars = 48;
  std::string out = "\"";
  for (std::size_t i = 0; i < text.size() && i < max_chars; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    out += (c < 0x20 || c == 0x7f) ? '?' : static_cast<char>(c);
  }
  if (text.size() > max_chars) out += "...";
  return out + '"';
}

enum class NumberStatus { ok, not_a_number, non_finite, out_of_range };

// For a decimal literal that std::from_chars found out of range: whether it is below 1 in
// magnitude (an underflow) rather than above (an overflow). Only the sign of the decimal order is
// needed, and out-of-range literals are far from order 0 (above 1e308 or below 1e-324).
bool decimal_order_is_negative(std::string_view t) {
  std::size_t i = 0;
  if (i < t.size() && (t[i] == '-' || t[i] == '+')) ++i;
  long long int_digits = 0;      // digits before the decimal point
  long long first_nonzero = -1;  // position of the first non-zero digit among all mantissa digits
  long long digits = 0;
  bool after_point = false;
  for (; i < t.size() && t[i] != 'e' && t[i] != 'E'; ++i) {
    if (t[i] == '.') {
      after_point = true;
      continue;
    }
    if (first_nonzero < 0 && t[i] != '0') first_nonzero = digits;
    ++digits;
    if (!after_point) ++int_digits;
  }
  if (first_nonzero < 0) return true;
  long long exponent = 0;
  bool negative_exponent = false;
  if (i < t.size()) ++i;  // the 'e'
  if (i < t.size() && (t[i] == '-' || t[i] == '+')) negative_exponent = t[i++] == '-';
  for (; i < t.size() && exponent < 1000000000; ++i) exponent = exponent * 10 + (t[i] - '0');
  return int_digits - 1 - first_nonzero + (negative_exponent ? -exponent : exponent) < 0;
}

NumberStatus parse_number(std::string_view token, double& out) {
  std::string_view t = token;
  // std::from_chars does not take a leading '+', which people do write.
  if (t.size() > 1 && t.front() == '+' && t[1] != '-' && t[1] != '+') t.remove_prefix(1);
  if (t.empty()) return NumberStatus::not_a_number;
  const char* first = t.data();
  const char* last = first + t.size();
  double value = 0;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ptr != last) return NumberStatus::not_a_number;
  if (ec == std::errc::result_out_of_range) {
    // libstdc++ reports underflow (1e-400) like overflow; a number too small for a double is 0.
    if (!decimal_order_is_negative(t)) return NumberStatus::out_of_range;
    out = t.front() == '-' ? -0.0 : 0.0;
    return NumberStatus::ok;
  }
  if (ec != std::errc()) return NumberStatus::not_a_number;
  if (!std::isfinite(value)) return NumberStatus::non_finite;
  out = value;
  return NumberStatus::ok;
}

bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\v' || c == '\f';
}

struct Token {
  std::string_view text;
  std::size_t column;  // 1-based
};

// Splits a comment-free line into fields separated by blanks or by one comma (with optional blanks
// around it). Returns false for an empty field (",1 2", "1,,2", "1 2,"). Stops after three fields:
// that is already one too many.
bool split_fields(std::string_view line, std::vector<Token>& fields) {
  fields.clear();
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (i < n && is_blank(line[i])) ++i;
  while (i < n && fields.size() < 3) {
    if (line[i] == ',') return false;
    const std::size_t start = i;
    while (i < n && !is_blank(line[i]) && line[i] != ',') ++i;
    fields.push_back({line.substr(start, i - start), start + 1});
    while (i < n && is_blank(line[i])) ++i;
    if (i < n && line[i] == ',') {
      ++i;
      while (i < n && is_blank(line[i])) ++i;
      if (i == n) return false;
    }
  }
  return true;
}

std::string_view trim_blanks(std::string_view s) {
  std::size_t b = 0;
  std::size_t e = s.size();
  while (b < e && is_blank(s[b])) ++b;
  while (e > b && is_blank(s[e - 1])) --e;
  return s.substr(b, e - b);
}

std::string wrong_shape(std::string_view line) {
  return "expected two numbers, got " + quote(trim_blanks(line));
}

// 1-based line and column of the byte at `offset`.
std::pair<std::size_t, std::size_t> line_and_column(std::string_view text, std::size_t offset) {
  const std::string_view before = text.substr(0, offset);
  const std::size_t line = 1 + static_cast<std::size_t>(std::count(before.begin(), before.end(), '\n'));
  const std::size_t line_start = before.rfind('\n');
  return {line, offset - (line_start == std::string_view::npos ? 0 : line_start + 1) + 1};
}

[[noreturn]] void fail_line(const std::string& source, std::size_t line, std::size_t column,
                            std::string reason) {
  throw ParseError(source, line, column, "", std::move(reason));
}

std::size_t skip_space_and_bom(std::string_view text) {
  std::size_t i = 0;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") i = 3;
  while (i < text.size() && (is_blank(text[i]) || text[i] == '\r' || text[i] == '\n')) ++i;
  return i;
}

// Messages shared by the streaming and the DOM JSON readers.
std::string not_a_number(const std::string& field) {
  return field + " is not a number";
}
std::string not_a_pair(const std::string& field) {
  return field + " is not an [x, y] pair";
}
std::string not_an_array(const std::string& key) {
  return "\"" + key + "\" is not an array";
}

std::string point_field(std::size_t i) {
  return "points[" + std::to_string(i) + "]";
}
std::string point_field(std::size_t i, std::size_t j) {
  return point_field(i) + "[" + std::to_string(j) + "]";
}
std::string coord_field(const std::string& axis, std::size_t i) {
  return axis + "[" + std::to_string(i) + "]";
}

std::string pair_size_message(const std::string& field, std::size_t size) {
  return field + " has " + std::to_string(size) + (size == 1 ? " value" : " values") + ", expected 2 (x, y)";
}

class JsonErrors {
 public:
  explicit JsonErrors(std::string_view source) : source_(source) {}
  [[noreturn]] void fail(const std::string& field, const std::string& reason) const {
    throw ParseError(source_, 0, 0, field, reason);
  }
  void check_finite(double v, const std::string& field, const std::string* literal) const {
    if (std::isfinite(v)) return;
    fail(field, field + (literal ? " = " + *literal : std::string()) + " is out of range for a double");
  }
  // The top-level object is complete: exactly one of the two forms must be there.
  void check_object_form(bool has_points, bool has_x, bool has_y, std::size_t nx, std::size_t ny) const {
    if (has_points && (has_x || has_y)) fail("", "both \"points\" and \"x\"/\"y\" are given; use one form");
    if (!has_points && !has_x && !has_y) {
      fail("", "expected {\"points\": [[x, y], ...]} or {\"x\": [...], \"y\": [...]}");
    }
    if (has_x != has_y) {
      const std::string given = has_x ? "x" : "y";
      const std::string missing = has_x ? "y" : "x";
      fail(missing, "\"" + given + "\" is given without \"" + missing + "\"");
    }
    if (nx != ny) {
      fail("y", "\"x\" has " + std::to_string(nx) + " values but \"y\" has " + std::to_string(ny));
    }
  }
  [[noreturn]] void duplicate_key(const std::string& key) const {
    fail(key, "\"" + key + "\" is given more than once");
  }

 private:
  std::string source_;
};

// Streaming reader: builds the points straight from the parser's events, keeping only a small
// stack of where it is in the document.
class PointsSax {
 public:
  using json = nlohmann::json;
  using number_integer_t = json::number_integer_t;
  using number_unsigned_t = json::number_unsigned_t;
  using number_float_t = json::number_float_t;
  using string_t = json::string_t;
  using binary_t = json::binary_t;

  PointsSax(std::string_view text, std::string_view source, std::vector<Point>& out)
      : text_(text), source_(source), errors_(source), out_(out) {}

  bool null() { return other_value(); }
  bool boolean(bool) { return other_value(); }
  bool string(string_t&) { return other_value(); }
  bool binary(binary_t&) { return other_value(); }
  bool number_integer(number_integer_t v) { return number(static_cast<double>(v), nullptr); }
  bool number_unsigned(number_unsigned_t v) { return number(static_cast<double>(v), nullptr); }
  bool number_float(number_float_t v, const string_t& literal) { return number(v, &literal); }

  bool start_object(std::size_t) {
    if (stack_.empty()) {
      push(Ctx::root_object, 0);
    } else if (stack_.back().ctx == Ctx::root_object || stack_.back().ctx == Ctx::skip) {
      other_value();
      push(Ctx::skip, 0);
    } else {
      wrong_type(stack_.back());
    }
    return true;
  }

  bool key(string_t& k) {
    if (stack_.size() == 1 && stack_.back().ctx == Ctx::root_object) key_ = k;
    return true;
  }

  bool end_object() {
    const Frame top = pop();
    if (top.ctx != Ctx::root_object) return true;
    errors_.check_object_form(has_points_, has_x_, has_y_, xs_.size(), ys_.size());
    if (has_x_) {
      out_.reserve(xs_.size());
      for (std::size_t i = 0; i < xs_.size(); ++i) out_.push_back({xs_[i], ys_[i]});
    }
    return true;
  }

  bool start_array(std::size_t) {
    if (stack_.empty()) {  // the bare [[x, y], ...] form
      has_points_ = true;
      push(Ctx::point_list, 0);
      return true;
    }
    Frame& top = stack_.back();
    switch (top.ctx) {
      case Ctx::root_object:
        if (key_ == "points" || key_ == "x" || key_ == "y") {
          bool& seen = key_ == "points" ? has_points_ : key_ == "x" ? has_x_ : has_y_;
          if (seen) errors_.duplicate_key(key_);
          seen = true;
          push(key_ == "points" ? Ctx::point_list : key_ == "x" ? Ctx::coord_x : Ctx::coord_y, 0);
        } else {
          push(Ctx::skip, 0);
        }
        return true;
      case Ctx::point_list: {
        const std::size_t index = top.count++;
        push(Ctx::point, index);
        return true;
      }
      case Ctx::skip:
        push(Ctx::skip, 0);
        return true;
      case Ctx::point:
      case Ctx::coord_x:
      case Ctx::coord_y:
        wrong_type(top);
    }
    return true;
  }

  bool end_array() {
    const Frame top = pop();
    if (top.ctx == Ctx::point) {
      if (top.count != 2)
        errors_.fail(point_field(top.index), pair_size_message(point_field(top.index), top.count));
      out_.push_back({top.x, top.y});
    }
    return true;
  }

  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& ex) {
    // `position` counts the characters read, the offending one included.
    const std::size_t offset = std::min(position > 0 ? position - 1 : 0, text_.size());
    const auto [line, column] = line_and_column(text_, offset);
    constexpr int number_overflow = 406;  // nlohmann's out_of_range.406, "number overflow parsing"
    if (ex.id == number_overflow) {
      // Reported once the whole literal is read: point at its start.
      const std::size_t start = column > last_token.size() ? column - last_token.size() + 1 : 1;
      const std::string field = current_field();
      throw ParseError(
          source_, line, start, field,
          (field.empty() ? "number" : field + " =") + " " + last_token + " is out of range for a double",
          true);
    }
    // nlohmann's message is "[json.exception.parse_error.101] parse error at line L, column C: what";
    // keep only "what", the location is ours.
    std::string what = ex.what();
    const std::size_t at = what.find("column");
    const std::size_t colon = at == std::string::npos ? std::string::npos : what.find(": ", at);
    if (colon != std::string::npos) {
      what.erase(0, colon + 2);
    } else if (what.rfind("[json.exception.", 0) == 0 && what.find("] ") != std::string::npos) {
      what.erase(0, what.find("] ") + 2);
    }
    if (what.size() > 160) what = what.substr(0, 160) + "...";
    throw ParseError(source_, line, column, "", "invalid JSON: " + what, true);
  }

 private:
  enum class Ctx { root_object, point_list, point, coord_x, coord_y, skip };
  struct Frame {
    Ctx ctx;
    std::size_t index;      // for a point: its position in the list
    std::size_t count = 0;  // values seen so far
    double x = 0;
    double y = 0;
  };

  void push(Ctx c, std::size_t index) { stack_.push_back({c, index}); }
  Frame pop() {
    Frame f = stack_.back();
    stack_.pop_back();
    return f;
  }

  // The value being read, for messages about it ("points[3][1]", "x[2]"); empty elsewhere.
  std::string current_field() const {
    if (stack_.empty()) return "";
    const Frame& top = stack_.back();
    switch (top.ctx) {
      case Ctx::point:
        return point_field(top.index, top.count);
      case Ctx::point_list:
        return point_field(top.count);
      case Ctx::coord_x:
        return coord_field("x", top.count);
      case Ctx::coord_y:
        return coord_field("y", top.count);
      case Ctx::root_object:
        return key_;
      case Ctx::skip:
        break;
    }
    return "";
  }

  // A value that is not a number where `top` expects one (or not an array where it expects a pair).
  [[noreturn]] void wrong_type(const Frame& top) const {
    const std::string field = current_field();
    switch (top.ctx) {
      case Ctx::point_list:
        errors_.fail(field, not_a_pair(field));
      case Ctx::point:
      case Ctx::coord_x:
      case Ctx::coord_y:
        errors_.fail(field, not_a_number(field));
      case Ctx::root_object:
      case Ctx::skip:
        break;
    }
    errors_.fail(key_, not_an_array(key_));
  }

  bool number(double v, const string_t* literal) {
    if (stack_.empty()) return true;  // a bare number is rejected before parsing starts
    Frame& top = stack_.back();
    switch (top.ctx) {
      case Ctx::root_object:
      case Ctx::skip:
        return other_value();
      case Ctx::point_list:
        wrong_type(top);
      case Ctx::point:
        if (top.count >= 2) {
          errors_.fail(point_field(top.index),
                       point_field(top.index) + " has more than 2 values, expected 2 (x, y)");
        }
        errors_.check_finite(v, point_field(top.index, top.count), literal);
        (top.count == 0 ? top.x : top.y) = v;
        break;
      case Ctx::coord_x:
      case Ctx::coord_y:
        errors_.check_finite(v, coord_field(top.ctx == Ctx::coord_x ? "x" : "y", top.count), literal);
        (top.ctx == Ctx::coord_x ? xs_ : ys_).push_back(v);
        break;
    }
    ++top.count;
    return true;
  }

  // A scalar that is not a number, or any value directly in the top-level object or in skipped parts.
  bool other_value() {
    if (stack_.empty() || stack_.back().ctx == Ctx::skip) return true;
    if (stack_.back().ctx == Ctx::root_object) {
      if (key_ == "points" || key_ == "x" || key_ == "y") errors_.fail(key_, not_an_array(key_));
      return true;
    }
    wrong_type(stack_.back());
  }

  std::string_view text_;
  std::string source_;
  JsonErrors errors_;
  std::vector<Point>& out_;
  std::vector<Frame> stack_;
  std::string key_;
  bool has_points_ = false;
  bool has_x_ = false;
  bool has_y_ = false;
  std::vector<double> xs_;
  std::vector<double> ys_;
};

double json_number(const nlohmann::json& v, const std::string& field, const JsonErrors& errors) {
  if (!v.is_number()) errors.fail(field, not_a_number(field));
  const double d = v.get<double>();
  errors.check_finite(d, field, nullptr);
  return d;
}

std::vector<Point> points_from_list(const nlohmann::json& list, const JsonErrors& errors) {
  std::vector<Point> out;
  out.reserve(list.size());
  for (std::size_t i = 0; i < list.size(); ++i) {
    const nlohmann::json& p = list[i];
    if (!p.is_array()) errors.fail(point_field(i), not_a_pair(point_field(i)));
    if (p.size() != 2) errors.fail(point_field(i), pair_size_message(point_field(i), p.size()));
    out.push_back(
        {json_number(p[0], point_field(i, 0), errors), json_number(p[1], point_field(i, 1), errors)});
  }
  return out;
}

// The plain form of most documents, read without the general parser: numbers as JSON writes them
// (nlohmann's reader would convert each with strtod, the better part of the time of a request).
// Anything else makes these give up, and the general reader decides, with its messages.
bool is_json_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}
bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

void skip_json_space(std::string_view text, std::size_t& i) {
  while (i < text.size() && is_json_space(text[i])) ++i;
}

// A finite JSON number at text[i], with the value nlohmann's reader gives it: integers go through
// 64-bit integers as there (so that -0 is 0), the rest and larger integers are rounded to nearest.
bool plain_number(std::string_view text, std::size_t& i, double& value) {
  const std::size_t start = i, n = text.size();
  const bool negative = i < n && text[i] == '-';
  if (negative) ++i;
  if (i < n && text[i] == '0') {
    ++i;
  } else if (i < n && text[i] >= '1' && text[i] <= '9') {
    while (i < n && is_digit(text[i])) ++i;
  } else {
    return false;
  }
  bool integer = true;
  if (i < n && text[i] == '.') {
    integer = false;
    if (++i == n || !is_digit(text[i])) return false;
    while (i < n && is_digit(text[i])) ++i;
  }
  if (i < n && (text[i] == 'e' || text[i] == 'E')) {
    integer = false;
    if (++i < n && (text[i] == '+' || text[i] == '-')) ++i;
    if (i == n || !is_digit(text[i])) return false;
    while (i < n && is_digit(text[i])) ++i;
  }
  const char* first = text.data() + start;
  const char* last = text.data() + i;
  if (integer) {
    if (negative) {
      std::int64_t v = 0;
      const auto [end, ec] = std::from_chars(first, last, v);
      if (ec == std::errc() && end == last) return value = static_cast<double>(v), true;
    } else {
      std::uint64_t v = 0;
      const auto [end, ec] = std::from_chars(first, last, v);
      if (ec == std::errc() && end == last) return value = static_cast<double>(v), true;
    }
  }
  const auto [end, ec] = std::from_chars(first, last, value);
  return ec == std::errc() && end == last && std::isfinite(value);
}

// The list of [x, y] pairs at text[i] (its '['), appended to `out`. Returns the position after its
// ']', or npos when the list is not plainly such a list.
std::size_t plain_point_list(std::string_view text, std::size_t i, std::vector<Point>& out) {
  constexpr std::size_t npos = std::string_view::npos;
  const std::size_t n = text.size();
  if (i >= n || text[i] != '[') return npos;
  ++i;
  skip_json_space(text, i);
  if (i < n && text[i] == ']') return i + 1;
  while (true) {
    Point p;
    if (i >= n || text[i] != '[') return npos;
    skip_json_space(text, ++i);
    if (!plain_number(text, i, p.x)) return npos;
    skip_json_space(text, i);
    if (i >= n || text[i] != ',') return npos;
    skip_json_space(text, ++i);
    if (!plain_number(text, i, p.y)) return npos;
    skip_json_space(text, i);
    if (i >= n || text[i] != ']') return npos;
    skip_json_space(text, ++i);
    out.push_back(p);
    if (i < n && text[i] == ']') return i + 1;
    if (i >= n || text[i] != ',') return npos;
    skip_json_space(text, ++i);
  }
}

// The point list of a document in its plain form: the whole document, or the value of "points"
// when that is the first key of the top-level object. Returns the list's span [begin, end), or
// nothing (and no points) when the document is not in that form.
std::optional<std::pair<std::size_t, std::size_t>> plain_points(std::string_view text, std::size_t first,
                                                                std::vector<Point>& out) {
  std::size_t i = first;
  if (text[i] == '{') {
    constexpr std::string_view key = "\"points\"";
    skip_json_space(text, ++i);
    if (text.substr(i, key.size()) != key) return std::nullopt;
    i += key.size();
    skip_json_space(text, i);
    if (i >= text.size() || text[i] != ':') return std::nullopt;
    skip_json_space(text, ++i);
  }
  const std::size_t end = plain_point_list(text, i, out);
  if (end == std::string_view::npos) {
    out.clear();
    return std::nullopt;
  }
  return std::pair{i, end};
}

}  // namespace

ParseError::ParseError(std::string source, std::size_t line, std::size_t column, std::string field,
                       std::string reason, bool column_in_message)
    : std::runtime_error(location_prefix(source, line, column, column_in_message) + reason),
      source_(std::move(source)),
      line_(line),
      column_(column),
      field_(std::move(field)),
      reason_(std::move(reason)) {}

std::vector<Point> parse_points(std::string_view text, std::string_view source_name) {
  const std::size_t first = skip_space_and_bom(text);
  if (first < text.size() && (text[first] == '{' || text[first] == '['))
    return parse_points_json(text, source_name);
  return parse_points_text(text, source_name);
}

namespace {

// Reads the lines of `text` (the first one numbered first_line) into `points`; the first data line
// may be a header when `header_allowed`. Returns whether there was a data line. Throws ParseError.
bool parse_text_lines(std::string_view text, std::size_t first_line, bool header_allowed,
                      const std::string& source, std::vector<Point>& points) {
  std::vector<Token> fields;
  bool first_data_line = header_allowed;
  bool data = false;
  std::size_t line_no = first_line - 1;
  std::size_t pos = 0;
  while (pos < text.size()) {
    ++line_no;
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);

    const bool well_formed = split_fields(line, fields);
    if (well_formed && fields.empty()) continue;
    const bool header_candidate = first_data_line && well_formed && fields.size() == 2;
    first_data_line = false;
    data = true;

    if (!well_formed || fields.size() != 2) {
      fail_line(source, line_no, well_formed && fields.size() > 2 ? fields[2].column : 1, wrong_shape(line));
    }
    double v[2] = {0, 0};
    NumberStatus status[2];
    for (std::size_t k = 0; k < 2; ++k) status[k] = parse_number(fields[k].text, v[k]);
    if (header_candidate && status[0] == NumberStatus::not_a_number &&
        status[1] == NumberStatus::not_a_number) {
      continue;
    }
    for (std::size_t k = 0; k < 2; ++k) {
      const Token& f = fields[k];
      switch (status[k]) {
        case NumberStatus::ok:
          break;
        case NumberStatus::not_a_number:
          fail_line(source, line_no, f.column, wrong_shape(line));
        case NumberStatus::non_finite:
          fail_line(source, line_no, f.column,
                    "non-finite coordinate " + quote(f.text) + "; only finite numbers are accepted");
        case NumberStatus::out_of_range:
          fail_line(source, line_no, f.column, "number " + quote(f.text) + " is out of range for a double");
      }
    }
    points.push_back({v[0], v[1]});
  }
  return data;
}

// Texts from this size are read in two halves on two cores (a million points are about 40 MB).
constexpr std::size_t kTextInHalvesFrom = std::size_t{4} << 20;

}  // namespace

std::vector<Point> parse_points_text(std::string_view text, std::string_view source_name) {
  const std::string source(source_name);
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  std::vector<Point> points;
  points.reserve(text.size() / 16);  // a typical line is a little longer than this
  // Two halves, split at a line end: the second's header rule and line numbers depend on the
  // first, so the halves are kept only when neither found an error and the first had a data line;
  // otherwise the text is read again in one go, which reports the first error as always.
  const std::size_t cut = text.size() >= kTextInHalvesFrom && std::thread::hardware_concurrency() > 1
                              ? text.find('\n', text.size() / 2)
                              : std::string_view::npos;
  if (cut != std::string_view::npos) {
    std::vector<Point> second;
    bool second_read = false;
    std::thread other([&] {
      try {
        second.reserve((text.size() - cut) / 16);
        parse_text_lines(text.substr(cut + 1), 1, false, source, second);
        second_read = true;
      } catch (...) {
      }
    });
    bool first_read = false;
    try {
      first_read = parse_text_lines(text.substr(0, cut + 1), 1, true, source, points);
    } catch (...) {
    }
    other.join();
    if (first_read && second_read) {
      points.insert(points.end(), second.begin(), second.end());
      return points;
    }
    points.clear();
  }
  parse_text_lines(text, 1, true, source, points);
  return points;
}

std::vector<Point> parse_points_json(std::string_view text, std::string_view source_name) {
  return parse_points_json_and_rest(text, source_name).points;
}

PointsAndRest parse_points_json_and_rest(std::string_view text, std::string_view source_name) {
  PointsAndRest out;
  const std::size_t first = skip_space_and_bom(text);
  if (first >= text.size() || (text[first] != '{' && text[first] != '[')) {
    throw ParseError(std::string(source_name), 0, 0, "", "expected a JSON object or array of points");
  }
  // nlohmann's reader takes a NUL byte for the end of the input and would ignore what follows; no
  // JSON text contains one.
  const std::size_t nul = text.find('\0');
  if (nul != std::string_view::npos) {
    const auto [line, column] = line_and_column(text, nul);
    throw ParseError(std::string(source_name), line, column, "", "invalid JSON: a NUL byte", true);
  }
  // The plain form first; the rest of the document (its other members) is then checked by the
  // general reader with the list written as [], and when that finds anything wrong, the general
  // reader reads the whole document again, so that its message and location are those it gives.
  if (const auto span = plain_points(text, first, out.points)) {
    out.rest.reserve(text.size() - (span->second - span->first) + 2);
    out.rest.append(text.substr(0, span->first)).append("[]").append(text.substr(span->second));
    std::vector<Point> none;
    try {
      PointsSax rest(out.rest, source_name, none);
      nlohmann::json::sax_parse(out.rest.begin(), out.rest.end(), &rest);
      return out;
    } catch (const ParseError&) {
      out.points.clear();
      out.rest.clear();
    }
  }
  PointsSax sax(text, source_name, out.points);
  nlohmann::json::sax_parse(text.begin(), text.end(), &sax);
  return out;
}

std::vector<Point> points_from_json(const nlohmann::json& document, std::string_view source_name) {
  const JsonErrors errors(source_name);
  if (document.is_array()) return points_from_list(document, errors);
  if (!document.is_object()) errors.fail("", "expected a JSON object or array of points");
  const auto p = document.find("points");
  const auto x = document.find("x");
  const auto y = document.find("y");
  const bool has_points = p != document.end();
  const bool has_x = x != document.end();
  const bool has_y = y != document.end();
  if (has_points && !p->is_array()) errors.fail("points", not_an_array("points"));
  if (has_x && !x->is_array()) errors.fail("x", not_an_array("x"));
  if (has_y && !y->is_array()) errors.fail("y", not_an_array("y"));
  errors.check_object_form(has_points, has_x, has_y, has_x ? x->size() : 0, has_y ? y->size() : 0);
  if (has_points) return points_from_list(*p, errors);
  std::vector<Point> out;
  out.reserve(x->size());
  for (std::size_t i = 0; i < x->size(); ++i) {
    out.push_back({json_number((*x)[i], coord_field("x", i), errors),
                   json_number((*y)[i], coord_field("y", i), errors)});
  }
  return out;
}

}  // namespace connect2d::io
