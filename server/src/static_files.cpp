#include "static_files.hpp"

#include <string>

namespace connect2d::server {
namespace {

// The page loads only its own scripts, styles and the API of the same origin; pictures may also
// be data: and blob: URLs (the image the user dropped, downloads built in the page).
constexpr const char* content_security_policy =
    "default-src 'self'; img-src 'self' data: blob:; object-src 'none'; base-uri 'none'; "
    "form-action 'none'; frame-ancestors 'none'";

// True when the If-None-Match list names `etag` (weak comparison, RFC 9110 13.1.2) or is "*".
bool etag_matches(const std::string& if_none_match, std::string_view etag) {
  auto opaque = [](std::string_view tag) {
    if (tag.substr(0, 2) == "W/") tag.remove_prefix(2);
    return tag;
  };
  const std::string_view wanted = opaque(etag);
  std::string_view list = if_none_match;
  while (!list.empty()) {
    const auto comma = list.find(',');
    std::string_view item = list.substr(0, comma);
    list = comma == std::string_view::npos ? std::string_view() : list.substr(comma + 1);
    while (!item.empty() && (item.front() == ' ' || item.front() == '\t')) item.remove_prefix(1);
    while (!item.empty() && (item.back() == ' ' || item.back() == '\t')) item.remove_suffix(1);
    if (item == "*" || (!item.empty() && opaque(item) == wanted)) return true;
  }
  return false;
}

}  // namespace

const StaticFile* find_static_file(std::string_view path) {
  for (const StaticFile* f = static_files(); f->path; ++f)
    if (path == std::string_view(f->path)) return f;
  return nullptr;
}

void answer_static_file(const StaticFile& file, const httplib::Request& req, httplib::Response& res) {
  res.set_header("ETag", file.etag);
  // Revalidate every time: the files change with the binary, and a 304 costs one round trip.
  res.set_header("Cache-Control", "no-cache");
  res.set_header("X-Content-Type-Options", "nosniff");
  res.set_header("Content-Security-Policy", content_security_policy);
  res.set_header("Referrer-Policy", "no-referrer");
  // cpp-httplib compresses text answers for clients that accept gzip.
  res.set_header("Vary", "Accept-Encoding");
  for (std::size_t i = 0; i < req.get_header_value_count("If-None-Match"); ++i) {
    if (etag_matches(req.get_header_value("If-None-Match", i), file.etag)) {
      res.status = 304;
      return;
    }
  }
  res.status = 200;
  res.body.assign(file.body.data(), file.body.size());
  res.set_header("Content-Type", file.content_type);
}

}  // namespace connect2d::server
