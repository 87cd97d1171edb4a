// The body of POST /v1/reconstruct, parsed as the server does: the streaming point parser, then
// the "options" member. Whatever the bytes, each step either succeeds or throws an error that the
// server maps to a 4xx answer; a 500 (an exception nobody expected) or a crash is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <string>

#include "connect2d/io/points.hpp"
#include "errors.hpp"
#include "request.hpp"

namespace {

// Aborts (a crash for libFuzzer) unless the error in flight maps to a client error.
void require_client_error() {
  const connect2d::server::ErrorResponse answer = connect2d::server::map_exception(std::current_exception());
  if (answer.status < 400 || answer.status >= 500) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string body(reinterpret_cast<const char*>(data), size);
  try {
    for (const connect2d::Point& p : connect2d::io::parse_points_json(body, "request body")) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) std::abort();
    }
  } catch (...) {
    require_client_error();
  }
  // The server stops after a bad point list; the option parser still sees every body here, so
  // that a body the point parser rejects early cannot hide a bug in it.
  try {
    const connect2d::server::RequestOptions request = connect2d::server::parse_options(body);
    (void)request;
  } catch (...) {
    require_client_error();
  }
  return 0;
}
