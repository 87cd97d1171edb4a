#include "request.hpp"

#include <optional>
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

RequestOptions parse_options(const std::string& body) {
  RequestOptions request;
  Options& options = request.geometry;
  const auto first = body.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || body[first] != '{') return request;
  const json doc = json::parse(
      body, [](int depth, json::parse_event_t event, json& parsed) {
        if (depth == 1 && event == json::parse_event_t::key) return parsed == "options";
        return true;
      });
  const auto it = doc.find("options");
  if (it == doc.end() || it->is_null()) return request;
  if (!it->is_object()) bad_option("options", "options must be an object");
  for (const auto& [key, value] : it->items()) {
    const std::string field = "options." + key;
    if (key == "mode") {
      const auto mode = value.is_string() ? parse_mode(value.get<std::string>()) : std::nullopt;
      if (!mode) bad_option(field, field + " must be \"single\" or \"components\"", {{"allowed", {"single", "components"}}});
      options.mode = *mode;
    } else if (key == "delaunay") {
      const auto engine = value.is_string() ? parse_engine(value.get<std::string>()) : std::nullopt;
      if (!engine)
        bad_option(field, field + " must be \"auto\", \"subdiv2d\" or \"cgal\"", {{"allowed", {"auto", "subdiv2d", "cgal"}}});
      options.delaunay = *engine;
    } else if (key == "stages") {
      if (!value.is_boolean()) bad_option(field, field + " must be true or false");
      options.stages = value.get<bool>();
    } else if (key == "times") {
      if (!value.is_boolean()) bad_option(field, field + " must be true or false");
      request.times = value.get<bool>();
    } else {
      bad_option(field, field + " is not an option; known: mode, delaunay, stages, times");
    }
  }
  return request;
}

}  // namespace connect2d::server
