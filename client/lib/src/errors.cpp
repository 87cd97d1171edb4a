#include "connect2d/client/errors.hpp"

#include <utility>

namespace connect2d::client {

ServerError::ServerError(std::string server, int status, std::string code, std::string message,
                         nlohmann::json details)
    : ClientError(server + ": HTTP " + std::to_string(status) + ": " + code + ": " + message),
      server_(std::move(server)),
      status_(status),
      code_(std::move(code)),
      message_(std::move(message)),
      details_(details.is_object() ? std::move(details) : nlohmann::json::object()) {}

UnavailableError::UnavailableError(std::size_t attempts, std::string last_failure, int last_status)
    : ClientError("no server answered after " + std::to_string(attempts) +
                  (attempts == 1 ? " attempt" : " attempts") + " (last: " + last_failure + ")"),
      attempts_(attempts),
      last_failure_(std::move(last_failure)),
      last_status_(last_status) {}

}  // namespace connect2d::client
