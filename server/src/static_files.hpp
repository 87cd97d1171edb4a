// The web page served at / (client/web) and the JavaScript client (client/js), embedded in the
// binary at build time by static_files.cmake.
#pragma once

#include <string_view>

#include <httplib.h>

namespace connect2d::server {

struct StaticFile {
  const char* path;          // exact request path, e.g. "/" or "/app.js"
  const char* content_type;  // with charset for text
  const char* etag;          // W/"<digest of the contents>"
  std::string_view body;
};

// The generated table, ended by an entry whose path is null.
const StaticFile* static_files();

// The file served at `path`, compared byte for byte (after cpp-httplib's percent-decoding), or
// null. No path is ever joined or normalised, so "/../x", "/js/../../x" or a NUL cannot reach
// anything but the listed files.
const StaticFile* find_static_file(std::string_view path);

// A 200 with the file (HEAD: the same headers), or a 304 when If-None-Match names its ETag.
void answer_static_file(const StaticFile& file, const httplib::Request& req, httplib::Response& res);

}  // namespace connect2d::server
