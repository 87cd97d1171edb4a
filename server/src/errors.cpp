#include "errors.hpp"

#include <new>

#include "connect2d/io/json.hpp"
#include "connect2d/io/points.hpp"
#include "connect2d/sampling/json.hpp"
#include "connect2d/sampling/sampling.hpp"
#include "connect2d/types.hpp"

namespace connect2d::server {
namespace {

nlohmann::json error_body(const std::string& code, const std::string& message, nlohmann::json details) {
  if (!details.is_object()) details = nlohmann::json::object();
  return {{"error", {{"code", code}, {"message", message}, {"details", std::move(details)}}}};
}

// io::error_to_json leaves "details" out when there are none; the server always sends it.
nlohmann::json with_details(nlohmann::json body) {
  nlohmann::json& e = body["error"];
  if (!e.contains("details")) e["details"] = nlohmann::json::object();
  return body;
}

int status_of(ErrorCode code) {
  switch (code) {
    case ErrorCode::invalid_option:
      return 400;
    case ErrorCode::too_few_points:
    case ErrorCode::collinear:
    case ErrorCode::non_finite:
    case ErrorCode::engine_unavailable:
    case ErrorCode::triangulation_failed:
    case ErrorCode::out_of_range:
    case ErrorCode::cancelled:
      return 422;
  }
  return 422;
}

int status_of(sampling::ImageErrorCode code) {
  switch (code) {
    case sampling::ImageErrorCode::too_large:
      return 413;
    case sampling::ImageErrorCode::unsupported_format:
      return 415;
    case sampling::ImageErrorCode::not_an_image:
    case sampling::ImageErrorCode::truncated:
    case sampling::ImageErrorCode::empty:
    case sampling::ImageErrorCode::invalid_option:
      return 400;
  }
  return 400;
}

ErrorResponse from_api(const ApiError& e) {
  ErrorResponse out;
  out.status = e.status();
  out.code = e.code();
  out.body = error_body(e.code(), e.what(), e.details());
  out.headers = e.headers();
  if (out.status == 503) out.headers.emplace_back("Retry-After", std::to_string(retry_after_seconds));
  return out;
}

}  // namespace

ApiError::ApiError(int status, std::string code, const std::string& message, nlohmann::json details,
                   HeaderList headers)
    : std::runtime_error(message),
      status_(status),
      code_(std::move(code)),
      details_(std::move(details)),
      headers_(std::move(headers)) {}

ErrorResponse map_exception(const std::exception_ptr& error) noexcept {
  try {
    try {
      std::rethrow_exception(error);
    } catch (const ApiError& e) {
      return from_api(e);
    } catch (const io::ParseError& e) {
      ErrorResponse out;
      out.status = 400;
      out.code = "parse_error";
      out.body = with_details(io::error_to_json(e));
      return out;
    } catch (const sampling::ImageError& e) {
      ErrorResponse out;
      out.status = status_of(e.code());
      out.code = sampling::to_string(e.code());
      out.body = with_details(sampling::error_to_json(e));
      return out;
    } catch (const Error& e) {
      ErrorResponse out;
      if (e.code() == ErrorCode::cancelled) {  // only the server cancels: its compute budget ran out
        return from_api(ApiError(422, "over_time_budget",
                                 "the request needs more computing time than the server gives one request "
                                 "(--max-request-seconds)"));
      }
      out.status = status_of(e.code());
      out.code = to_string(e.code());
      out.body = with_details(io::error_to_json(e));
      return out;
    } catch (const nlohmann::json::exception& e) {
      return from_api(ApiError(400, "parse_error", std::string("invalid JSON: ") + e.what()));
    } catch (const std::bad_alloc&) {
      return from_api(ApiError(503, "out_of_memory", "not enough memory for this request now; retry later"));
    } catch (const std::exception& e) {
      return from_api(ApiError(500, "internal", std::string("internal error: ") + e.what()));
    } catch (...) {
      return from_api(ApiError(500, "internal", "internal error"));
    }
  } catch (...) {
    // Building the answer itself failed (memory); send the smallest one there is.
    ErrorResponse out;
    out.status = 503;
    out.code = "out_of_memory";
    return out;
  }
}

ErrorResponse map_status(int status) noexcept {
  switch (status) {
    case 400:
      return map_exception(std::make_exception_ptr(ApiError(400, "bad_request", "malformed HTTP request")));
    case 404:
      return map_exception(std::make_exception_ptr(ApiError(404, "not_found", "no such endpoint")));
    case 408:
      return map_exception(std::make_exception_ptr(
          ApiError(408, "request_timeout", "the request did not arrive within the server's read timeout")));
    case 413:
      return map_exception(std::make_exception_ptr(ApiError(413, "body_too_large", "request body too large")));
    case 414:
      return map_exception(std::make_exception_ptr(ApiError(414, "uri_too_long", "request URI too long")));
    case 415:
      return map_exception(
          std::make_exception_ptr(ApiError(415, "unsupported_media_type", "unsupported media type")));
    case 431:
      return map_exception(std::make_exception_ptr(ApiError(
          431, "headers_too_large", "the request line and headers are too large")));
    case 416:
      return map_exception(
          std::make_exception_ptr(ApiError(416, "range_not_satisfiable", "malformed Range header")));
    default:
      break;
  }
  if (status >= 500)
    return map_exception(std::make_exception_ptr(ApiError(status, "internal", "internal error")));
  return map_exception(std::make_exception_ptr(
      ApiError(status, "http_" + std::to_string(status), "request failed with HTTP status " + std::to_string(status))));
}

}  // namespace connect2d::server
