#include "remote.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "cli.hpp"
#include "image_args.hpp"

namespace connect2d::cli {

void add_remote_options(ArgParser& p, const std::string& server_help) {
  p.option("server", 0, "URL",
           server_help + " (repeatable: several are used in turn, with failover; default: the comma-separated "
                         "list in CONNECT2D_SERVER, if set)")
      .option("server-timeout", 0, "SECONDS",
              "--server: connection, send and receive timeout per request (default 30)")
      .option("token", 0, "TOKEN",
              "--server: send 'Authorization: Bearer TOKEN' (default: CONNECT2D_TOKEN; prefer the variable)");
}

std::vector<std::string> server_list(const std::string& text) {
  std::vector<std::string> urls;
  std::stringstream list(text);
  for (std::string url; std::getline(list, url, ',');) {
    url.erase(0, url.find_first_not_of(" \t"));
    url.erase(url.find_last_not_of(" \t") + 1);
    if (!url.empty()) urls.push_back(url);
  }
  return urls;
}

std::unique_ptr<client::Client> remote_client(const ParsedArgs& args) {
  std::vector<std::string> urls = args.all("server");
  if (urls.empty()) {
    if (const char* env = std::getenv("CONNECT2D_SERVER")) urls = server_list(env);
  }
  if (urls.empty()) {
    if (args.has("server-timeout") || args.has("token")) {
      throw UsageError("--server-timeout and --token go with --server URL (or CONNECT2D_SERVER)");
    }
    return nullptr;
  }
  const double timeout = number_option(args, "server-timeout", 30);
  if (!(timeout > 0 && timeout <= 86400)) {
    throw UsageError("--server-timeout must be above 0 and at most 86400 seconds");
  }
  client::ClientOptions o;
  o.servers = urls;
  if (auto t = args.value("token")) {
    o.token = *t;
  } else if (const char* env = std::getenv("CONNECT2D_TOKEN")) {
    o.token = env;
  }
  const auto ms = std::chrono::milliseconds(std::max<long long>(1, std::llround(timeout * 1000)));
  o.connection_timeout = ms;
  o.read_timeout = ms;
  o.write_timeout = ms;
  try {
    return std::make_unique<client::Client>(std::move(o));
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

void rethrow_remote(const client::ClientError& error, const std::string& source) {
  if (const auto* e = dynamic_cast<const client::ServerError*>(&error)) {
    const int s = e->status();
    if (s == 400 && (e->code() == "invalid_option" || e->code() == "invalid_parameter")) {
      throw UsageError(e->server() + " refused an option: " + e->message());
    }
    if (s == 400 || s == 413 || s == 415 || s == 422) {
      throw InputError(source + ": " + e->message() + " [" + e->code() + "]");
    }
    if (s == 401) {
      throw IoError(std::string(e->what()) + " (give the token with --token or CONNECT2D_TOKEN)");
    }
  }
  throw IoError(error.what());
}

}  // namespace connect2d::cli
