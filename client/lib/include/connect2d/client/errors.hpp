// What can go wrong when talking to connect2d-server, as a small hierarchy under ClientError.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace connect2d::client {

// Base of every failure of a request. what() is one line that names the server.
class ClientError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The server answered, and refused: any status but 200 that is not retried (400, 401, 413, 422,
// ...). Carries the server's {"error": {"code", "message", "details"}}; for answers that are not in
// that form (a proxy's page, say) the code is "http_<status>" and the message the status text.
class ServerError : public ClientError {
 public:
  ServerError(std::string server, int status, std::string code, std::string message, nlohmann::json details);

  const std::string& server() const { return server_; }  // the URL, as given
  int status() const { return status_; }
  const std::string& code() const { return code_; }       // "unauthorized", "collinear", ...
  const std::string& message() const { return message_; } // the server's message alone
  const nlohmann::json& details() const { return details_; }  // an object, possibly empty

 private:
  std::string server_;
  int status_;
  std::string code_;
  std::string message_;
  nlohmann::json details_;
};

// Every attempt failed with a retried condition: no connection, a timeout, or 502, 503 or 504.
class UnavailableError : public ClientError {
 public:
  UnavailableError(std::size_t attempts, std::string last_failure, int last_status);

  std::size_t attempts() const { return attempts_; }
  // "URL: cannot connect", "URL: HTTP 503: queue_full: ...".
  const std::string& last_failure() const { return last_failure_; }
  // The status of the last answer, 0 when the last attempt got none.
  int last_status() const { return last_status_; }

 private:
  std::size_t attempts_;
  std::string last_failure_;
  int last_status_;
};

// A 200 answer that is not what the API documents (not JSON, a missing member, an index out of
// range): a server of another version, or something else listening at the URL.
class ProtocolError : public ClientError {
 public:
  using ClientError::ClientError;
};

}  // namespace connect2d::client
