#include "connect2d/client/client.hpp"

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdlib>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>

#include <httplib.h>

#include "connect2d/io/json.hpp"
#include "connect2d/sampling/json.hpp"
#include "requests.hpp"

namespace connect2d::client {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

std::string failure_text(httplib::Error e) {
  switch (e) {
    case httplib::Error::Connection:
      return "cannot connect";
    case httplib::Error::ConnectionTimeout:
      return "connection timed out";
    case httplib::Error::Read:
      return "no complete answer (closed or timed out)";
    case httplib::Error::Write:
      return "cannot send the request (closed or timed out)";
    default:
      return httplib::to_string(e);
  }
}

// The server's {"error": {...}} as a ServerError; anything else as "http_<status>".
ServerError server_error(const ServerUrl& server, int status, const std::string& body) {
  const nlohmann::json doc = nlohmann::json::parse(body, nullptr, false);
  std::string code = "http_" + std::to_string(status);
  std::string message = "request failed with HTTP status " + std::to_string(status);
  nlohmann::json details = nlohmann::json::object();
  if (doc.is_object() && doc.contains("error") && doc["error"].is_object()) {
    const nlohmann::json& e = doc["error"];
    if (e.contains("code") && e["code"].is_string()) code = e["code"].get<std::string>();
    if (e.contains("message") && e["message"].is_string()) message = e["message"].get<std::string>();
    if (e.contains("details") && e["details"].is_object()) details = e["details"];
  }
  return ServerError(server.text, status, std::move(code), std::move(message), std::move(details));
}

// "HTTP 503: queue_full: the server is busy; retry later".
std::string status_text(const ServerUrl& server, int status, const std::string& body) {
  const ServerError e = server_error(server, status, body);
  return "HTTP " + std::to_string(status) + ": " + e.code() + ": " + e.message();
}

// Retry-After in seconds (the HTTP-date form is not used by connect2d-server), capped.
std::optional<milliseconds> retry_after(const httplib::Response& res, milliseconds cap) {
  if (!res.has_header("Retry-After")) return std::nullopt;
  const std::string v = res.get_header_value("Retry-After");
  char* end = nullptr;
  const long seconds = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || end != v.c_str() + v.size() || seconds < 0) return std::nullopt;
  return std::min<milliseconds>(cap, milliseconds(std::min<long>(seconds, 86400) * 1000));
}

void set_timeouts(httplib::Client& c, const ClientOptions& o) {
  c.set_connection_timeout(o.connection_timeout);
  c.set_read_timeout(o.read_timeout);
  c.set_write_timeout(o.write_timeout);
}

nlohmann::json parse_answer(const ServerUrl& server, const std::string& body) {
  nlohmann::json doc = nlohmann::json::parse(body, nullptr, false);
  if (doc.is_discarded()) throw ProtocolError(server.text + ": the answer is not JSON");
  return doc;
}

}  // namespace

struct Client::Impl {
  struct Answer {
    std::size_t server = 0;
    std::string body;
  };

  explicit Impl(ClientOptions o) : options(std::move(o)) {
    if (options.servers.empty()) throw std::invalid_argument("no server URL given");
    for (const std::string& url : options.servers) servers.push_back(parse_server_url(url));
    attempts = options.max_attempts > 0 ? options.max_attempts : 2 * servers.size() + 2;
    not_before.assign(servers.size(), Clock::time_point{});
    if (options.ignore_sigpipe) {
      // Only when nothing else handles it: a program's own handler stays.
      struct sigaction current {};
      if (::sigaction(SIGPIPE, nullptr, &current) == 0 && current.sa_handler == SIG_DFL) std::signal(SIGPIPE, SIG_IGN);
    }
  }

  // One client per thread and server, made on first use; the map is only touched under the mutex,
  // each client only by its own thread.
  httplib::Client& client_for(std::size_t server) const {
    std::lock_guard<std::mutex> lock(mutex);
    auto& mine = clients[std::this_thread::get_id()];
    if (mine.empty()) mine.resize(servers.size());
    auto& client = mine[server];
    if (!client) {
      client = std::make_unique<httplib::Client>(servers[server].origin);
      set_timeouts(*client, options);
      client->set_keep_alive(true);
    }
    return *client;
  }

  httplib::Headers headers() const {
    httplib::Headers h;
    if (!options.token.empty()) h.emplace("Authorization", "Bearer " + options.token);
    return h;
  }

  // The pause before attempt `attempt` (1 for the first retry) on `server`.
  milliseconds pause_before(std::size_t attempt, std::size_t server) const {
    const std::size_t doublings = std::min<std::size_t>(attempt - 1, 20);
    milliseconds pause = std::min(options.max_backoff, options.initial_backoff * (std::int64_t{1} << doublings));
    std::lock_guard<std::mutex> lock(mutex);
    const auto now = Clock::now();
    if (not_before[server] > now) {
      pause = std::max(pause, std::chrono::duration_cast<milliseconds>(not_before[server] - now) + milliseconds(1));
    }
    return std::min(pause, std::max(options.max_backoff, options.max_retry_after));
  }

  // POSTs `body` to PREFIX + `path` until a server gives an answer that is not retried. Returns a
  // 200's body; throws ServerError for other answers and UnavailableError when the attempts run out.
  Answer post(const std::string& path, const std::string& body, const std::string& content_type) const {
    const std::size_t n = servers.size();
    std::size_t server = next.fetch_add(1) % n;
    std::string last_failure;
    int last_status = 0;
    for (std::size_t attempt = 0; attempt < attempts; ++attempt) {
      if (attempt > 0) {
        const std::size_t failed = server;
        server = (server + 1) % n;
        RetryEvent event;
        event.attempt = attempt;
        event.failed_server = servers[failed].text;
        event.next_server = servers[server].text;
        event.reason = last_failure.substr(servers[failed].text.size() + 2);
        event.pause = pause_before(attempt, server);
        if (options.on_retry) options.on_retry(event);
        std::this_thread::sleep_for(event.pause);
      }
      const httplib::Result res = client_for(server).Post(servers[server].prefix + path, headers(), body, content_type);
      if (!res) {
        last_failure = servers[server].text + ": " + failure_text(res.error());
        last_status = 0;
        continue;
      }
      const int status = res->status;
      if (status == 502 || status == 503 || status == 504) {
        last_failure = servers[server].text + ": " + status_text(servers[server], status, res->body);
        last_status = status;
        if (const auto wait = retry_after(*res, options.max_retry_after)) {
          std::lock_guard<std::mutex> lock(mutex);
          not_before[server] = std::max(not_before[server], Clock::now() + *wait);
        }
        continue;
      }
      if (status != 200) throw server_error(servers[server], status, res->body);
      return {server, res->body};
    }
    throw UnavailableError(attempts, last_failure, last_status);
  }

  Probe probe(const std::string& path) const {
    Probe out;
    for (std::size_t server = 0; server < servers.size(); ++server) {
      out.server = servers[server].text;
      const httplib::Result res = client_for(server).Get(servers[server].prefix + path, headers());
      if (!res) {
        out.status = 0;
        out.message = failure_text(res.error());
        continue;
      }
      out.status = res->status;
      if (res->status == 200) {
        out.ok = true;
        out.message = "ok";
        return out;
      }
      out.message = status_text(servers[server], res->status, res->body);
    }
    return out;
  }

  ClientOptions options;
  std::vector<ServerUrl> servers;
  std::size_t attempts = 0;
  mutable std::atomic<std::size_t> next{0};
  mutable std::mutex mutex;
  mutable std::map<std::thread::id, std::vector<std::unique_ptr<httplib::Client>>> clients;
  mutable std::vector<Clock::time_point> not_before;  // per server, from its last Retry-After
};

Client::Client(ClientOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}

Client::~Client() = default;

const std::vector<ServerUrl>& Client::servers() const { return impl_->servers; }

Result Client::reconstruct(const std::vector<Point>& points, const Options& options, bool with_times) const {
  const std::string body = detail::points_request(points, options, with_times);
  const Impl::Answer answer = impl_->post("/v1/reconstruct", body, "application/json");
  const ServerUrl& server = impl_->servers[answer.server];
  const nlohmann::json doc = parse_answer(server, answer.body);
  try {
    return io::result_from_json(doc, points.size(), server.text);
  } catch (const io::ParseError& e) {
    throw ProtocolError(std::string("unexpected answer from ") + e.what());
  }
}

sampling::ImageReconstruction Client::reconstruct_image(std::string_view encoded,
                                                        const sampling::SamplingOptions& sampling,
                                                        std::optional<Mode> mode, bool with_times,
                                                        bool with_stages) const {
  // Sent even when it is the default, so that the answer does not depend on the server's default.
  const Mode sent = mode.value_or(sampling::image_options(sampling.method).mode);
  const std::string path = "/v1/reconstruct/image?" + detail::image_query(sampling, sent, with_times, with_stages);
  const Impl::Answer answer = impl_->post(path, std::string(encoded), detail::image_media_type(encoded));
  const ServerUrl& server = impl_->servers[answer.server];
  const nlohmann::json doc = parse_answer(server, answer.body);
  try {
    return sampling::reconstruction_from_json(doc, server.text);
  } catch (const io::ParseError& e) {
    throw ProtocolError(std::string("unexpected answer from ") + e.what());
  }
}

Probe Client::health() const { return impl_->probe("/healthz"); }

Probe Client::readiness() const { return impl_->probe("/readyz"); }

}  // namespace connect2d::client
