#include "connect2d/client/server_url.hpp"

#include <stdexcept>

namespace connect2d::client {

ServerUrl parse_server_url(const std::string& url) {
  const std::size_t scheme_end = url.find("://");
  const std::string scheme = scheme_end == std::string::npos ? std::string() : url.substr(0, scheme_end);
  if (scheme != "http" && scheme != "https") {
    throw std::invalid_argument("invalid server URL '" + url + "' (expected http://HOST[:PORT][/PATH])");
  }
  const std::size_t path_start = url.find('/', scheme_end + 3);
  ServerUrl s;
  s.text = url;
  s.origin = url.substr(0, path_start);
  if (s.origin.size() <= scheme_end + 3 || s.origin[scheme_end + 3] == ':') {
    throw std::invalid_argument("invalid server URL '" + url + "' (no host)");
  }
  if (path_start != std::string::npos) s.prefix = url.substr(path_start);
  while (!s.prefix.empty() && s.prefix.back() == '/') s.prefix.pop_back();
  return s;
}

}  // namespace connect2d::client
