// The address of a connect2d-server: http://HOST[:PORT][/PREFIX] (https too).
#pragma once

#include <string>

namespace connect2d::client {

struct ServerUrl {
  std::string origin;  // "http://host:port", what the HTTP client connects to
  std::string prefix;  // "" or "/connect2d": the API is at PREFIX/v1/..., behind a proxy that adds it
  std::string text;    // as given, for messages
};

// Throws std::invalid_argument for anything but http:// or https:// followed by a host. Trailing
// slashes of the prefix are dropped ("http://h/" is "http://h").
ServerUrl parse_server_url(const std::string& url);

}  // namespace connect2d::client
