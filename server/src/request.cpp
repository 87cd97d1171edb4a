#include "request.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>
#include <utility>

#include <nlohmann/json.hpp>

#include "errors.hpp"

namespace connect2d::server {
namespace {

using json = nlohmann::json;

[[noreturn]] void bad_option(const std::string& field, const std::string& message, json details = json::object()) {
  details["field"] = field;
  throw ApiError(400, "invalid_option", message, std::move(details));
}

}  // namespace

const std::vector<std::string>& mode_names() {
  static const std::vector<std::string> names = {to_string(Mode::single), to_string(Mode::components),
                                                 to_string(Mode::curves)};
  return names;
}

std::string mode_choices(bool quote) {
  const std::vector<std::string>& names = mode_names();
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
    out += quote ? "\"" + names[i] + "\"" : names[i];
  }
  return out;
}

RequestOptions parse_options(const std::string& body) {
  RequestOptions request;
  Options& options = request.geometry;
  // A UTF-8 byte-order mark is skipped, as the point parser skips it.
  const std::size_t start = body.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  const auto first = body.find_first_not_of(" \t\r\n", start);
  if (first == std::string::npos || body[first] != '{') return request;
  // Only `options` is kept. It, or a key in it, given twice is refused: JSON parsers disagree on
  // which one counts. (The point parser refuses `points`, `x` and `y` given twice.)
  std::vector<std::string> top_keys;
  std::vector<std::string> option_keys;
  bool in_options = false;  // the last key of the top-level object was "options"
  auto once = [](std::vector<std::string>& seen, const std::string& key, const std::string& field) {
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) bad_option(field, field + " is given twice");
    seen.push_back(key);
  };
  const json doc = json::parse(body.begin() + static_cast<std::ptrdiff_t>(start), body.end(),
                               [&](int depth, json::parse_event_t event, json& parsed) {
                                 if (event != json::parse_event_t::key) return true;
                                 if (depth == 1) {
                                   const std::string key = parsed.get<std::string>();
                                   in_options = key == "options";
                                   if (in_options) once(top_keys, key, key);
                                   return in_options;
                                 }
                                 if (depth == 2 && in_options) {
                                   const std::string key = parsed.get<std::string>();
                                   once(option_keys, key, "options." + key);
                                 }
                                 return true;
                               });
  const auto it = doc.find("options");
  if (it == doc.end() || it->is_null()) return request;
  if (!it->is_object()) bad_option("options", "options must be an object");
  for (const auto& [key, value] : it->items()) {
    const std::string field = "options." + key;
    if (key == "mode") {
      const auto mode = value.is_string() ? parse_mode(value.get<std::string>()) : std::nullopt;
      if (!mode) bad_option(field, field + " must be " + mode_choices(true), {{"allowed", mode_names()}});
      options.mode = *mode;
    } else if (key == "delaunay") {
      const auto engine = value.is_string() ? parse_engine(value.get<std::string>()) : std::nullopt;
      if (!engine)
        bad_option(field, field + " must be \"auto\", \"subdiv2d\" or \"cgal\"", {{"allowed", {"auto", "subdiv2d", "cgal"}}});
      options.delaunay = *engine;
    } else if (key == "stages") {
      if (!value.is_boolean()) bad_option(field, field + " must be true or false");
      options.stages = value.get<bool>();
    } else if (key == "denoise") {
      if (!value.is_boolean()) bad_option(field, field + " must be true or false");
      options.denoise = value.get<bool>();
    } else if (key == "noise") {
      if (value.is_string() && value.get<std::string>() == "off") {
        options.noise = NoiseHandling::off;
      } else if (value.is_number() && value.get<double>() > 0 && std::isfinite(value.get<double>())) {
        options.noise_scale = value.get<double>();
      } else if (!value.is_string() || value.get<std::string>() != "auto") {
        bad_option(field, field + " must be \"auto\", \"off\" or a positive noise scale",
                   {{"allowed", {"auto", "off", "a number above 0"}}});
      }
    } else if (key == "times") {
      if (!value.is_boolean()) bad_option(field, field + " must be true or false");
      request.times = value.get<bool>();
    } else {
      bad_option(field, field + " is not an option; known: mode, delaunay, stages, denoise, noise, times");
    }
  }
  return request;
}

}  // namespace connect2d::server
