// `connect2d health`: whether a connect2d-server answers, for scripts and container health checks.
// One request, no retries, nothing printed but "ok" or one line on failure.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "args.hpp"
#include "cli.hpp"
#include "connect2d/client/client.hpp"
#include "image_args.hpp"
#include "remote.hpp"

namespace connect2d::cli {
namespace {

constexpr const char* kDefaultServer = "http://127.0.0.1:8080";

ArgParser health_parser() {
  ArgParser p;
  p.option("server", 0, "URL",
           std::string("the server to ask (default: the first URL in CONNECT2D_SERVER, else ") + kDefaultServer + ")")
      .option("timeout", 0, "SECONDS", "connection and answer timeout (default 3)")
      .flag("ready", 0, "ask GET /readyz instead, which answers 503 while the server drains")
      .flag("help", 'h', "show this help");
  return p;
}

void print_help(const ArgParser& parser) {
  std::string text =
      "usage: connect2d health [--server URL] [--timeout SECONDS] [--ready]\n"
      "\n"
      "Asks a connect2d-server whether it is alive (GET URL/healthz) and prints \"ok\" when it\n"
      "answers 200; otherwise prints one line on standard error saying why (cannot connect, timed\n"
      "out, HTTP status). One request, no retries: suitable as a container HEALTHCHECK command.\n"
      "\n"
      "Options:\n";
  text += parser.help();
  text +=
      "\n"
      "Exit status: 0 healthy (or ready), 2 usage error, 4 not healthy or no answer.\n";
  std::fputs(text.c_str(), stdout);
}

}  // namespace

int run_health(const std::vector<std::string>& argv) {
  const ArgParser parser = health_parser();
  const ParsedArgs args = parser.parse(argv);
  if (args.has("help")) {
    print_help(parser);
    return exit_ok;
  }
  if (!args.positionals.empty()) throw UsageError("unexpected argument '" + args.positionals.front() + "'");
  if (args.all("server").size() > 1) throw UsageError("health asks one server; give --server once");
  std::string url = kDefaultServer;
  if (auto s = args.value("server")) {
    url = *s;
  } else if (const char* env = std::getenv("CONNECT2D_SERVER")) {
    const std::vector<std::string> urls = server_list(env);
    if (!urls.empty()) url = urls.front();
  }
  const double timeout = number_option(args, "timeout", 3);
  if (!(timeout > 0 && timeout <= 3600)) throw UsageError("--timeout must be above 0 and at most 3600 seconds");

  client::ClientOptions o;
  o.servers = {url};
  const auto ms = std::chrono::milliseconds(std::max<long long>(1, std::llround(timeout * 1000)));
  o.connection_timeout = ms;
  o.read_timeout = ms;
  o.write_timeout = ms;
  o.max_attempts = 1;
  std::unique_ptr<client::Client> c;
  try {
    c = std::make_unique<client::Client>(std::move(o));
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const client::Probe probe = args.has("ready") ? c->readiness() : c->health();
  if (!probe.ok) throw IoError(probe.server + ": " + (args.has("ready") ? "not ready: " : "not healthy: ") + probe.message);
  std::puts("ok");
  return exit_ok;
}

}  // namespace connect2d::cli
