// The one place where failures become HTTP answers: every error the server sends is built here,
// as {"error": {"code": "...", "message": "...", "details": {...}}}.
#pragma once

#include <exception>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace connect2d::server {

using HeaderList = std::vector<std::pair<std::string, std::string>>;

// An error decided by the server itself (limits, media types, authentication, routing, ...).
class ApiError : public std::runtime_error {
 public:
  ApiError(int status, std::string code, const std::string& message, nlohmann::json details = nlohmann::json::object(),
           HeaderList headers = {});
  int status() const { return status_; }
  const std::string& code() const { return code_; }
  const nlohmann::json& details() const { return details_; }
  const HeaderList& headers() const { return headers_; }

 private:
  int status_;
  std::string code_;
  nlohmann::json details_;
  HeaderList headers_;
};

struct ErrorResponse {
  int status = 500;
  std::string code;     // also the reason label of the rejection metric
  nlohmann::json body;  // {"error": {...}}
  HeaderList headers;   // Allow, Retry-After, WWW-Authenticate
};

// Maps any exception: ApiError as given; io::ParseError 400; connect2d::Error 422 for degenerate
// geometry (too_few_points, collinear, non_finite) and for engine failures, 400 for invalid_option;
// sampling::ImageError by its code (too_large 413, unsupported_format 415, not_an_image, truncated,
// empty and invalid_option 400); nlohmann::json errors 400; std::bad_alloc 503; anything else 500 (a bug, never user input).
ErrorResponse map_exception(const std::exception_ptr& error) noexcept;

// For statuses that cpp-httplib sets by itself before a handler runs (malformed request line 400,
// URI too long 414, bad Range 416, ...), and for the 408 and 431 the server puts in place of
// cpp-httplib's 400 when the request timed out or its head was too large.
ErrorResponse map_status(int status) noexcept;

// Seconds a client should wait before retrying a 503.
constexpr int retry_after_seconds = 1;

}  // namespace connect2d::server
