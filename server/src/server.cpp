#include "connect2d/server/server.hpp"

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <limits>
#include <mutex>
#include <optional>
#include <string_view>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "connect2d/delaunay.hpp"
#include "connect2d/io/geojson.hpp"
#include "connect2d/io/json.hpp"
#include "connect2d/io/points.hpp"
#include "connect2d/reconstruct.hpp"
#include "connect2d/sampling/json.hpp"
#include "connect2d/sampling/sampling.hpp"
#include "connection.hpp"
#include "errors.hpp"
#include "memory.hpp"
#include "metrics.hpp"
#include "openapi.hpp"
#include "request.hpp"
#include "static_files.hpp"

#ifndef CONNECT2D_VERSION
#define CONNECT2D_VERSION "0"
#endif

namespace connect2d::server {
namespace {

using json = nlohmann::json;
using httplib::Request;
using httplib::Response;
using HandlerResponse = httplib::Server::HandlerResponse;

// Bytes allowed for a request line and its headers.
constexpr std::size_t head_limit = 64 * 1024;
// How long the server keeps reading (and discarding) after an early answer before it closes.
constexpr std::chrono::milliseconds linger_time{1000};
// Requests that reserve at least this much return freed memory to the system afterwards.
constexpr std::uint64_t large_request_bytes = 64u << 20;

// The connection the current worker thread is serving.
thread_local Connection* t_connection = nullptr;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

// The media type without parameters, lower case.
std::string media_type_of(const std::string& content_type) { return lower(trim(content_type.substr(0, content_type.find(';')))); }

bool constant_time_equal(const std::string& a, const std::string& b) {
  // Runs over the longer input whatever the contents; only the lengths show in the timing.
  const std::size_t n = std::max(a.size(), b.size());
  volatile unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff = static_cast<unsigned char>(diff | (x ^ y));
  }
  return diff == 0;
}

std::string utc_now() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
  return buf;
}

// Request text for a log line: printable ASCII, the rest escaped, bounded.
std::string printable(const std::string& s) {
  std::string out;
  for (char ch : s.substr(0, 512)) {
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x21 && c < 0x7F && c != '"' && c != '\\') {
      out.push_back(ch);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  return out;
}

const char* status_text(int status) {
  switch (status) {
    case 200: return "OK";
    case 414: return "URI Too Long";
    case 503: return "Service Unavailable";
    default: return "Error";
  }
}

std::optional<double> number_param(const Request& req, const char* name, double min, double max) {
  if (!req.has_param(name)) return std::nullopt;
  const std::string v = req.get_param_value(name);
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || end != v.c_str() + v.size() || errno == ERANGE || !std::isfinite(d) || d < min || d > max) {
    auto text = [](double x) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g", x);
      return std::string(buf);
    };
    const std::string range = max == std::numeric_limits<double>::max() ? "at least " + text(min)
                                                                         : "from " + text(min) + " to " + text(max);
    throw ApiError(400, "invalid_parameter", std::string("query parameter '") + name + "' must be a number " + range,
                   {{"parameter", name}, {"value", v}});
  }
  return d;
}

// Refuses a query parameter that is not in `accepted`, or that has no value: a misspelt one, such
// as the command line's --largest-only for largest_only, would otherwise be ignored without a
// word, and `invert=` read as a choice nobody made.
void check_param_names(const Request& req, const std::vector<std::string>& accepted) {
  std::string list;
  for (const std::string& a : accepted) list += (list.empty() ? "" : ", ") + a;
  for (const auto& [name, value] : req.params) {
    if (std::find(accepted.begin(), accepted.end(), name) == accepted.end()) {
      std::string message = "query parameter '" + name + "' is not accepted here; accepted: " + list;
      std::string underscored = name;
      std::replace(underscored.begin(), underscored.end(), '-', '_');
      if (underscored != name && std::find(accepted.begin(), accepted.end(), underscored) != accepted.end()) {
        message += " (the command line's --" + name + " is " + underscored + " here)";
      }
      throw ApiError(400, "invalid_parameter", message, {{"parameter", name}, {"value", value}, {"accepted", accepted}});
    }
    if (value.empty()) {
      throw ApiError(400, "invalid_parameter", "query parameter '" + name + "' has no value",
                     {{"parameter", name}, {"value", value}, {"accepted", accepted}});
    }
  }
}

bool bool_param(const Request& req, const char* name) {
  if (!req.has_param(name)) return false;
  const std::string v = lower(req.get_param_value(name));
  if (v == "1" || v == "true" || v == "yes") return true;
  if (v == "0" || v == "false" || v == "no") return false;
  throw ApiError(400, "invalid_parameter", std::string("query parameter '") + name + "' must be true or false",
                 {{"parameter", name}, {"value", v}});
}

Mode mode_param(const Request& req, Mode fallback) {
  if (!req.has_param("mode")) return fallback;
  const std::string v = req.get_param_value("mode");
  if (auto m = parse_mode(v)) return *m;
  throw ApiError(400, "invalid_parameter", "query parameter 'mode' must be " + mode_choices(false),
                 {{"parameter", "mode"}, {"value", v}, {"allowed", mode_names()}});
}

// The image media types the image endpoint takes (lower case, without parameters).
bool is_image_media_type(const std::string& type) {
  return type == "image/png" || type == "image/jpeg" || type == "image/jpg" || type == "image/bmp" ||
         type == "image/x-ms-bmp" || type == "image/tiff" || type == "image/webp";
}

std::string dump(const json& doc) { return doc.dump(-1, ' ', false, json::error_handler_t::replace); }

void set_body(Response& res, std::string body, const char* content_type) {
  res.body = std::move(body);
  res.set_header("Content-Type", content_type);
}

enum class BodyKind { none, json_points, image };

struct Route {
  const char* method;
  const char* path;
  bool authenticated;
  BodyKind body;
  void (*handle)(struct ServerState&, const Request&, Response&);
};

}  // namespace

// ---------------------------------------------------------------------------------------------

// cpp-httplib's server with the connection handling replaced: accepted sockets go to the state's
// adopt(), which serves one request at a time through process_request().
class HttpLayer final : public httplib::Server {
 public:
  std::function<void(socket_t)> adopt;

  bool serve_request(httplib::Stream& stream, bool close_connection, bool& connection_closed) {
    return process_request(stream, close_connection, connection_closed, setup_);
  }
  // cpp-httplib listens with a backlog of 5 (a compile-time constant of the library); a burst of
  // clients would see dropped SYNs and one-second retries.
  void widen_backlog() {
    const socket_t s = svr_sock_;
    if (s != INVALID_SOCKET) ::listen(s, 1024);
  }

 private:
  bool process_and_close_socket(socket_t sock) override {
    adopt(sock);
    return true;
  }
  // Range requests make no sense for computed answers; ignore the header rather than send 206.
  const std::function<void(Request&)> setup_ = [](Request& req) { req.ranges.clear(); };
};

namespace {

struct ServerState {
  explicit ServerState(Config c);

  Config config;
  std::vector<Route> routes;
  Metrics metrics;
  HttpLayer http;
  std::unique_ptr<WorkerPool> pool;
  std::unique_ptr<Poller> poller;
  std::string openapi_text;
  std::string health_body;  // {"status": "ok", "version", "engines"}
  MemoryBudget memory;
  std::atomic<bool> draining{false};
  std::atomic<Clock::rep> read_cutoff{0};  // see SocketStream::set_cutoff
  std::atomic<long> open_connections{0};
  std::mutex log_mutex;

  const Route* find_route(const std::string& path) const {
    for (const Route& r : routes)
      if (path == r.path) return &r;
    return nullptr;
  }

  // ---- logging
  void emit(const std::string& line) {
    if (config.log_sink) {
      config.log_sink(line);
      return;
    }
    const std::string out = line + "\n";
    std::lock_guard<std::mutex> lock(log_mutex);
    [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, out.data(), out.size());
  }

  void log_event(const std::string& message, json fields = json::object()) {
    if (config.log_format == LogFormat::json) {
      fields["time"] = utc_now();
      fields["event"] = message;
      emit(dump(fields));
    } else {
      std::string line = utc_now() + " " + message;
      for (const auto& [k, v] : fields.items()) line += " " + k + "=" + (v.is_string() ? v.get<std::string>() : v.dump());
      emit(line);
    }
  }

  void log_request(const std::string& remote, const std::string& method, const std::string& path, int status,
                   double ms, std::uint64_t in, std::uint64_t out) {
    if (config.log_format == LogFormat::json) {
      emit(dump({{"time", utc_now()}, {"remote", remote}, {"method", method}, {"path", path}, {"status", status},
                 {"duration_ms", std::round(ms * 1000.0) / 1000.0}, {"bytes_in", in}, {"bytes_out", out}}));
    } else {
      char buf[96];
      std::snprintf(buf, sizeof buf, " %d %.3fms in=%llu out=%llu", status, ms, static_cast<unsigned long long>(in),
                    static_cast<unsigned long long>(out));
      emit(utc_now() + " " + (remote.empty() ? "-" : remote) + " " + printable(method.empty() ? "-" : method) + " " +
           printable(path.empty() ? "-" : path) + buf);
    }
  }

  // ---- answers
  void write_error(Response& res, const ErrorResponse& e) {
    res.status = e.status;
    if (e.body.is_null()) {
      set_body(res, R"({"error":{"code":"out_of_memory","message":"out of memory","details":{}}})", "application/json");
    } else {
      set_body(res, dump(e.body), "application/json");
    }
    for (const auto& [k, v] : e.headers) res.set_header(k, v);
    if (t_connection) t_connection->error_code = e.code;
  }

  bool origin_allowed(const std::string& origin) const {
    for (const std::string& o : config.cors_origins)
      if (o == "*" || o == origin) return true;
    return false;
  }

  void add_cors(const Request& req, Response& res) const {
    if (config.cors_origins.empty() || res.has_header("Access-Control-Allow-Origin")) return;
    const std::string origin = req.get_header_value("Origin");
    if (origin.empty() || !origin_allowed(origin)) return;
    const bool any = std::find(config.cors_origins.begin(), config.cors_origins.end(), "*") != config.cors_origins.end();
    res.set_header("Access-Control-Allow-Origin", any ? "*" : origin);
    if (!any) res.set_header("Vary", "Origin");
    res.set_header("Access-Control-Expose-Headers", "Retry-After, WWW-Authenticate");
  }

  static std::string allow_header(const Route& route) {
    return std::string(route.method) == "GET" ? "GET, HEAD, OPTIONS" : std::string(route.method) + ", OPTIONS";
  }

  // Options::cancel for a request that starts now: true once it has computed for longer than
  // --max-request-seconds.
  std::function<bool()> time_budget() const {
    if (config.max_request_time.count() == 0) return nullptr;
    const auto deadline = Clock::now() + config.max_request_time;
    return [deadline] { return Clock::now() > deadline; };
  }

  // Reserves `bytes` for the current request until the returned reservation goes, or throws
  // 503 memory_busy (other requests hold too much now) or 413 over_memory_budget.
  MemoryBudget::Reservation reserve_memory(std::uint64_t bytes) {
    MemoryBudget::Refusal why{};
    std::optional<MemoryBudget::Reservation> r = memory.reserve(bytes, why);
    const auto mib = [](std::uint64_t b) { return std::to_string((b + (1u << 20) - 1) >> 20) + " MiB"; };
    const json details = {{"estimated_bytes", bytes}, {"max_memory", memory.total()}};
    if (!r && why == MemoryBudget::Refusal::too_large) {
      throw ApiError(413, "over_memory_budget",
                     "the request needs about " + mib(bytes) + ", more than the server's memory budget of " +
                         mib(memory.total()),
                     details);
    }
    if (!r) {
      throw ApiError(503, "memory_busy",
                     "the request needs about " + mib(bytes) + " and other requests hold the memory now; retry later",
                     details, {{"Retry-After", "1"}});
    }
    // Large requests give their memory back to the system when they are done.
    if (t_connection && bytes >= large_request_bytes) t_connection->trim_after = true;
    return std::move(*r);
  }

  // ---- the front gate: runs once a request's line and headers are read, before any body is read
  HandlerResponse gate(const Request& req, Response& res);
  void check_body_headers(const Request& req, const Route& route);
  void check_token(const Request& req) const;
  void account(const Request& req, const Response& res);

  // ---- connections
  void adopt(socket_t fd);
  // A connection with a request to read: the probes are answered at once, anything else goes to
  // the pool (or gets a 503 when the queue is full).
  void ready(const std::shared_ptr<Connection>& connection);
  enum class Probe { not_one, answered, answered_close };
  Probe answer_probe(Connection& connection);
  std::string readiness() const;
  void serve(const std::shared_ptr<Connection>& connection);
  void finish(const std::shared_ptr<Connection>& connection);
  void reject(const std::shared_ptr<Connection>& connection);
  // An answer written on the socket directly, not through cpp-httplib: sent without waiting (the
  // poller writes them too), counted and logged. `headers` are complete lines; `close` adds
  // Connection: close, else the keep-alive header. False when the socket did not take it whole.
  bool send_direct(Connection& c, int status, const std::string& body, const std::string& headers, bool close,
                   const std::string& method, const std::string& path, const std::string& code, Clock::time_point start,
                   bool head_only = false);
  // An error answered on the socket directly (no request was parsed), and the connection closed.
  void answer_raw(Connection& c, const ErrorResponse& e, const std::string& method, const std::string& path,
                  Clock::time_point start);
};

// ---- handlers

// Whether the answer is GeoJSON: ?format=json|geojson, or without it an Accept naming
// application/geo+json. The same for points and pictures, so that both routes answer alike.
bool wants_geojson(const Request& req) {
  if (!req.has_param("format")) {
    return lower(req.get_header_value("Accept")).find("application/geo+json") != std::string::npos;
  }
  const std::string f = req.get_param_value("format");
  if (f != "json" && f != "geojson") {
    throw ApiError(400, "invalid_parameter", "query parameter 'format' must be json or geojson",
                   {{"parameter", "format"}, {"value", f}, {"allowed", {"json", "geojson"}}});
  }
  return f == "geojson";
}

void handle_reconstruct(ServerState& s, const Request& req, Response& res) {
  check_param_names(req, {"format"});  // the options travel in the body
  const bool geojson = wants_geojson(req);
  // The options are read from what is left of the body without its point list, when the point
  // reader could leave it out: a second full parse would convert every coordinate again.
  const io::PointsAndRest parsed = io::parse_points_json_and_rest(req.body, "request body");
  const std::vector<Point>& points = parsed.points;
  if (points.size() > s.config.max_points) {
    throw ApiError(413, "too_many_points",
                   std::to_string(points.size()) + " points; at most " + std::to_string(s.config.max_points) +
                       " are accepted",
                   {{"points", points.size()}, {"max_points", s.config.max_points}});
  }
  const RequestOptions request = parse_options(parsed.rest.empty() ? req.body : parsed.rest);
  Options options = request.geometry;
  options.cancel = s.time_budget();
  const MemoryBudget::Reservation memory = s.reserve_memory(points_request_bytes(points.size()));
  const Result result = reconstruct(points, options);
  s.metrics.add_points(points.size());
  if (geojson) {
    set_body(res, dump(io::to_geojson(points, result)), "application/geo+json");
  } else {
    set_body(res, dump(io::to_json(points, result, options.stages, request.times)), "application/json");
  }
}

// The integer query parameter `name`, from min to max (as `connect2d image` reads its flags).
std::optional<std::int64_t> integer_param(const Request& req, const char* name, std::int64_t min, std::int64_t max) {
  if (!req.has_param(name)) return std::nullopt;
  const std::string v = req.get_param_value(name);
  char* end = nullptr;
  errno = 0;
  const long long n = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || end != v.c_str() + v.size() || errno == ERANGE || n < min || n > max) {
    throw ApiError(400, "invalid_parameter",
                   std::string("query parameter '") + name + "' must be a whole number from " + std::to_string(min) +
                       " to " + std::to_string(max),
                   {{"parameter", name}, {"value", v}});
  }
  return n;
}

// The sampling options of an image request, from the query parameters named like the flags of
// `connect2d image` (method, threshold, invert, largest_only, spacing, max_points, canny_low,
// canny_high, seed). Each bad value is a 400 naming its parameter.
sampling::SamplingOptions sampling_params(const ServerState& s, const Request& req) {
  constexpr std::int64_t int64_max = std::numeric_limits<std::int64_t>::max();
  constexpr double unbounded = std::numeric_limits<double>::max();
  sampling::SamplingOptions o;
  if (req.has_param("method")) {
    const std::string v = req.get_param_value("method");
    const auto method = sampling::parse_method(v);
    if (!method)
      throw ApiError(400, "invalid_parameter", "query parameter 'method' must be silhouette or edges",
                     {{"parameter", "method"}, {"value", v}, {"allowed", {"silhouette", "edges"}}});
    o.method = *method;
  }
  o.threshold = number_param(req, "threshold", 0, 255);
  o.invert = bool_param(req, "invert");
  o.largest_only = bool_param(req, "largest_only");
  o.spacing = number_param(req, "spacing", 1, unbounded);
  // The server's --max-points bounds the sampled points as it bounds posted ones.
  const auto max_points_limit = static_cast<std::int64_t>(
      std::min<std::size_t>(s.config.max_points, static_cast<std::size_t>(int64_max)));
  o.max_points = std::min<std::size_t>(o.max_points, s.config.max_points);
  if (auto n = integer_param(req, "max_points", 3, std::max<std::int64_t>(3, max_points_limit)))
    o.max_points = static_cast<std::size_t>(*n);
  o.canny_low = number_param(req, "canny_low", 0, unbounded);
  o.canny_high = number_param(req, "canny_high", 0, unbounded);
  if (o.canny_high && *o.canny_high <= 0)
    throw ApiError(400, "invalid_parameter", "query parameter 'canny_high' must be a number above 0",
                   {{"parameter", "canny_high"}, {"value", req.get_param_value("canny_high")}});
  if (o.canny_low && o.canny_high && *o.canny_low > *o.canny_high)
    throw ApiError(400, "invalid_parameter", "query parameter 'canny_low' must not exceed 'canny_high'",
                   {{"parameter", "canny_low"}, {"value", req.get_param_value("canny_low")}});
  if (auto n = integer_param(req, "seed", 0, int64_max)) o.seed = static_cast<std::uint64_t>(*n);
  o.max_pixels = s.config.max_image_pixels;
  return o;
}

void handle_image(ServerState& s, const Request& req, Response& res) {
  static const std::vector<std::string> accepted = {"method", "mode", "threshold", "invert", "largest_only", "spacing",
                                                    "max_points", "canny_low", "canny_high", "seed", "stages", "times",
                                                    "format"};
  check_param_names(req, accepted);
  const bool geojson = wants_geojson(req);
  const sampling::SamplingOptions options = sampling_params(s, req);
  Options geometry = sampling::image_options(options.method);
  geometry.mode = mode_param(req, geometry.mode);
  geometry.stages = req.has_param("stages") && bool_param(req, "stages");
  geometry.cancel = s.time_budget();

  // The format is read from the bytes (sampling::probe checks the header, and the declared size
  // against --max-image-pixels, before anything is decoded).
  std::string_view data = req.body;
  if (req.is_multipart_form_data()) {
    const auto file = req.files.find("image");
    if (file == req.files.end())
      throw ApiError(400, "missing_field", "the multipart body has no file field 'image'", {{"field", "image"}});
    data = file->second.content;
  }
  const MemoryBudget::Reservation memory =
      s.reserve_memory(image_request_bytes(sampling::probe(data), options.max_points));
  const sampling::ImageReconstruction r = sampling::reconstruct_image(data, options, geometry);
  s.metrics.add_points(r.sampled.points.size());
  const bool times = !req.has_param("times") || bool_param(req, "times");
  if (geojson) {
    set_body(res, dump(io::to_geojson(r.sampled.points, r.result)), "application/geo+json");
  } else {
    set_body(res, dump(sampling::to_json(r, geometry.stages, times)), "application/json");
  }
}

void handle_healthz(ServerState& s, const Request&, Response& res) { set_body(res, s.health_body, "application/json"); }

void handle_readyz(ServerState& s, const Request&, Response& res) {
  if (s.draining) throw ApiError(503, "draining", "the server is shutting down");
  set_body(res, s.readiness(), "application/json");
}

void handle_metrics(ServerState& s, const Request&, Response& res) {
  std::string text =
      s.metrics.render(s.pool ? s.pool->queued() : 0, s.pool ? s.pool->busy() : 0, s.pool ? s.pool->threads() : 0,
                       static_cast<std::size_t>(std::max(0L, s.open_connections.load())), !s.draining);
  const auto gauge = [&text](const char* name, const char* help, std::uint64_t value) {
    text += std::string("# HELP ") + name + " " + help + "\n# TYPE " + name + " gauge\n" + name + " " +
            std::to_string(value) + "\n";
  };
  gauge("connect2d_memory_reserved_bytes", "Memory reserved by the requests being computed.", s.memory.reserved());
  gauge("connect2d_memory_budget_bytes", "Memory all requests together may reserve (0: no limit).", s.memory.total());
  set_body(res, text, "text/plain; version=0.0.4; charset=utf-8");
}

void handle_openapi(ServerState& s, const Request&, Response& res) { set_body(res, s.openapi_text, "application/json"); }

// The metrics label of the web page's files (served by the gate, not routes of the API).
constexpr const char* page_route_label = "page";

const std::vector<Route> route_table = {
    {"POST", "/v1/reconstruct", true, BodyKind::json_points, handle_reconstruct},
    {"POST", "/v1/reconstruct/image", true, BodyKind::image, handle_image},
    {"GET", "/healthz", false, BodyKind::none, handle_healthz},
    {"GET", "/readyz", false, BodyKind::none, handle_readyz},
    {"GET", "/metrics", false, BodyKind::none, handle_metrics},
    {"GET", "/openapi.json", true, BodyKind::none, handle_openapi},
};

std::vector<std::string> route_names() {
  std::vector<std::string> names;
  for (const Route& r : route_table) names.emplace_back(r.path);
  names.emplace_back(page_route_label);
  return names;
}

std::uint64_t memory_budget(const Config& config) {
  if (config.max_memory) return *config.max_memory;
  return cgroup_memory_limit() / 4 * 3;
}

ServerState::ServerState(Config c)
    : config(std::move(c)), routes(route_table), metrics(route_names()), memory(memory_budget(config)) {
  openapi_text = dump(openapi_document(config, CONNECT2D_VERSION));
  json engines = json::array();
  for (DelaunayEngine e : {DelaunayEngine::subdiv2d, DelaunayEngine::cgal})
    if (engine_available(e)) engines.push_back(to_string(e));
  health_body = dump({{"status", "ok"}, {"version", CONNECT2D_VERSION}, {"engines", engines}});
}

// ---- the gate

void ServerState::check_token(const Request& req) const {
  const std::string header = req.get_header_value("Authorization");
  const std::string prefix = "bearer ";
  const bool bearer = header.size() > prefix.size() && lower(header.substr(0, prefix.size())) == prefix;
  const std::string given = bearer ? trim(header.substr(prefix.size())) : std::string();
  if (!bearer || !constant_time_equal(given, config.token)) {
    throw ApiError(401, "unauthorized",
                   bearer ? "the bearer token is wrong" : "this endpoint needs 'Authorization: Bearer <token>'",
                   json::object(), {{"WWW-Authenticate", "Bearer realm=\"connect2d\""}});
  }
}

void ServerState::check_body_headers(const Request& req, const Route& route) {
  if (req.has_header("Transfer-Encoding")) {
    throw ApiError(411, "length_required",
                   "Transfer-Encoding is not accepted; send the body with a Content-Length",
                   {{"transfer_encoding", req.get_header_value("Transfer-Encoding")}});
  }
  for (std::size_t i = 0; i < req.get_header_value_count("Content-Encoding"); ++i) {
    const std::string enc = lower(trim(req.get_header_value("Content-Encoding", i)));
    if (!enc.empty() && enc != "identity") {
      throw ApiError(415, "unsupported_encoding",
                     "Content-Encoding '" + enc + "' is not accepted; send the body uncompressed",
                     {{"content_encoding", enc}, {"supported", {"identity"}}});
    }
  }
  const std::size_t lengths = req.get_header_value_count("Content-Length");
  if (lengths == 0) throw ApiError(411, "length_required", "a POST needs a Content-Length header");
  const std::string first = trim(req.get_header_value("Content-Length", 0));
  for (std::size_t i = 1; i < lengths; ++i) {
    if (trim(req.get_header_value("Content-Length", i)) != first)
      throw ApiError(400, "bad_request", "conflicting Content-Length headers");
  }
  if (first.empty() || first.size() > 19 ||
      !std::all_of(first.begin(), first.end(), [](char c) { return c >= '0' && c <= '9'; }))
    throw ApiError(400, "bad_request", "Content-Length is not a number", {{"content_length", first}});
  const std::uint64_t length = std::stoull(first);
  if (length > config.max_body_bytes) {
    throw ApiError(413, "body_too_large",
                   "the body has " + first + " bytes; at most " + std::to_string(config.max_body_bytes) +
                       " are accepted",
                   {{"content_length", length}, {"max_body_bytes", config.max_body_bytes}});
  }
  const std::string type = media_type_of(req.get_header_value("Content-Type"));
  if (route.body == BodyKind::json_points) {
    if (!type.empty() && type != "application/json")
      throw ApiError(415, "unsupported_media_type", "send the points as application/json",
                     {{"content_type", type}, {"supported", {"application/json"}}});
  } else if (route.body == BodyKind::image) {
    const bool multipart =
        type == "multipart/form-data" && req.get_header_value("Content-Type").find("boundary=") != std::string::npos;
    if (!multipart && !is_image_media_type(type)) {
      throw ApiError(415, "unsupported_media_type",
                     "send the image as image/png, image/jpeg, image/bmp, image/tiff or image/webp, or as "
                     "multipart/form-data with a file field 'image'",
                     {{"content_type", type},
                      {"supported",
                       {"image/png", "image/jpeg", "image/bmp", "image/tiff", "image/webp", "multipart/form-data"}}});
    }
  }
  if (t_connection) t_connection->stream.allow_body(length);
}

// cpp-httplib compresses an answer with brotli whenever the client accepts it (every browser
// does), at brotli's slowest quality: 1.3 s for the 290 KB answer to 50,000 points, against 0.16 s
// with gzip or none. The br coding is taken out of Accept-Encoding before httplib reads it, so
// that such clients get gzip.
void without_brotli(Request& req) {
  for (auto [it, end] = req.headers.equal_range("Accept-Encoding"); it != end; ++it) {
    std::string kept;
    std::size_t from = 0;
    const std::string& value = it->second;
    while (from <= value.size()) {
      const std::size_t comma = std::min(value.find(',', from), value.size());
      const std::string coding = trim(value.substr(from, comma - from));
      const std::string name = lower(trim(coding.substr(0, coding.find(';'))));
      if (!coding.empty() && name != "br") kept += (kept.empty() ? "" : ", ") + coding;
      from = comma + 1;
    }
    it->second = kept;
  }
}

HandlerResponse ServerState::gate(const Request& req, Response& res) {
  Connection* c = t_connection;
  const Route* route = find_route(req.path);
  const StaticFile* page_file = route || !config.page ? nullptr : find_static_file(req.path);
  if (c) {
    if (!c->counted) {
      c->counted = true;
      metrics.request_started();
    }
    c->route = metrics.route_index(route ? route->path : page_file ? page_route_label : "");
  }
  add_cors(req, res);
  if (c && c->stream.head_defect()) {
    // Nothing of such a request is trusted, its framing included: answer and close.
    c->close_after = c->linger = true;
    res.set_header("Connection", "close");
    write_error(res, map_exception(std::make_exception_ptr(
                         ApiError(400, "bad_request", std::string("malformed request head: ") + c->stream.head_defect()))));
    return HandlerResponse::Handled;
  }
  const std::string length = trim(req.get_header_value("Content-Length"));
  const bool declares_body = req.has_header("Transfer-Encoding") || (!length.empty() && length != "0");
  // A body left unread (or a POST whose body has no framing) would be parsed as the next request:
  // answer, then close.
  auto close_unread = [&](bool always) {
    if (c && (declares_body || always)) {
      c->close_after = c->linger = true;
      res.set_header("Connection", "close");
    }
  };
  try {
    if (page_file) {
      // The page is open to everyone (the API it calls asks for the token), and answered here:
      // it is not part of the API the route table and /openapi.json describe.
      close_unread(false);
      if (req.method == "OPTIONS") {
        res.status = 204;
        res.set_header("Allow", "GET, HEAD, OPTIONS");
        return HandlerResponse::Handled;
      }
      if (req.method != "GET" && req.method != "HEAD") {
        throw ApiError(405, "method_not_allowed", req.method + " is not allowed on " + req.path,
                       {{"allow", "GET, HEAD, OPTIONS"}}, {{"Allow", "GET, HEAD, OPTIONS"}});
      }
      answer_static_file(*page_file, req, res);
      return HandlerResponse::Handled;
    }
    if (req.method == "OPTIONS") {
      close_unread(false);
      if (!route) throw ApiError(404, "not_found", "no such endpoint", {{"path", req.path}});
      res.status = 204;
      res.set_header("Allow", allow_header(*route));
      if (res.has_header("Access-Control-Allow-Origin") && req.has_header("Access-Control-Request-Method")) {
        res.set_header("Access-Control-Allow-Methods", allow_header(*route));
        res.set_header("Access-Control-Allow-Headers", "Authorization, Content-Type, Accept");
        res.set_header("Access-Control-Max-Age", "600");
      }
      return HandlerResponse::Handled;
    }
    if (!route) throw ApiError(404, "not_found", "no such endpoint", {{"path", req.path}});
    const bool allowed = req.method == route->method || (req.method == "HEAD" && std::string(route->method) == "GET");
    if (!allowed) {
      throw ApiError(405, "method_not_allowed", req.method + " is not allowed on " + route->path,
                     {{"allow", allow_header(*route)}}, {{"Allow", allow_header(*route)}});
    }
    if (route->authenticated && !config.token.empty()) check_token(req);
    if (draining && route->body != BodyKind::none) throw ApiError(503, "draining", "the server is shutting down");
    if (route->body != BodyKind::none) {
      check_body_headers(req, *route);
    } else {
      close_unread(false);  // cpp-httplib does not read a GET body; the connection cannot be reused
    }
    return HandlerResponse::Unhandled;
  } catch (...) {
    close_unread(req.method != "GET" && req.method != "HEAD");
    write_error(res, map_exception(std::current_exception()));
    return HandlerResponse::Handled;
  }
}

void ServerState::account(const Request& req, const Response& res) {
  Connection* c = t_connection;
  double ms = 0;
  std::size_t route = metrics.route_index("");
  if (c) {
    ms = std::chrono::duration<double, std::milli>(Clock::now() - c->started).count();
    route = c->route;
  }
  metrics.record_request(route, res.status, ms / 1000.0, req.body.size(), res.body.size());
  if (res.status >= 400) metrics.record_rejection(c && !c->error_code.empty() ? c->error_code : "http_" + std::to_string(res.status));
  if (c && c->counted) {
    c->counted = false;
    metrics.request_finished();
  }
  log_request(req.remote_addr, req.method, req.path, res.status, ms, req.body.size(), res.body.size());
}

// ---- connections

void ServerState::adopt(socket_t fd) {
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  ++open_connections;
  std::shared_ptr<Connection> connection(
      new Connection(fd, config.read_timeout, config.write_timeout, config.request_timeout), [this](Connection* c) {
        delete c;
        --open_connections;
      });
  connection->stream.set_cutoff(&read_cutoff);
  poller->hold(std::move(connection), Poller::Purpose::fresh, Clock::now() + config.read_timeout);
}

void ServerState::ready(const std::shared_ptr<Connection>& connection) {
  if (const Probe probe = answer_probe(*connection); probe != Probe::not_one) {
    if (probe == Probe::answered_close) {
      // Closing with unread requests behind would reset the connection under the answers sent.
      connection->linger = true;
      finish(connection);
    } else {
      poller->hold(connection, Poller::Purpose::idle, Clock::now() + config.keep_alive_timeout);
    }
    return;
  }
  connection->queued_at = Clock::now();
  if (!pool->try_submit([this, connection] { serve(connection); })) reject(connection);
}

std::string ServerState::readiness() const {
  // Busy is not unready: a full queue answers 503 to work, and taking the replica out of the
  // balancer for it would only move the load onto the others.
  return pool && pool->queued() >= pool->capacity() ? R"({"status":"busy"})" : R"({"status":"ready"})";
}

// The liveness and readiness probes, answered without a worker so that they say the truth about
// the process whatever the workers are doing. Only a plain, complete request is answered here: a
// request line `GET|HEAD /healthz|/readyz HTTP/1.x`, well-formed headers, no body, no Origin.
// Anything else (a partial head, a body, an odd header) is left to the full parser, which answers
// it or refuses it as for any other path.
ServerState::Probe ServerState::answer_probe(Connection& c) {
  if (c.stream.has_buffered() || !c.stream.is_open()) return Probe::not_one;
  constexpr std::size_t probe_head_max = 8192;
  char buf[probe_head_max];
  ssize_t n;
  do {
    n = ::recv(c.stream.socket(), buf, sizeof buf, MSG_PEEK | MSG_DONTWAIT);
  } while (n < 0 && errno == EINTR);
  if (n <= 0) return Probe::not_one;
  const std::string_view text(buf, static_cast<std::size_t>(n));
  const auto head_end = text.find("\r\n\r\n");
  if (head_end == std::string_view::npos) return Probe::not_one;
  const std::string_view head = text.substr(0, head_end + 2);
  if (head.find('\0') != std::string_view::npos) return Probe::not_one;

  auto line_end = head.find("\r\n");
  const std::string_view line = head.substr(0, line_end);
  std::string_view method, path;
  bool http10 = false;
  if (line.rfind("GET ", 0) == 0) {
    method = "GET";
  } else if (line.rfind("HEAD ", 0) == 0) {
    method = "HEAD";
  } else {
    return Probe::not_one;
  }
  const std::string_view rest = line.substr(method.size() + 1);
  if (rest == "/healthz HTTP/1.1" || rest == "/readyz HTTP/1.1") {
    path = rest.substr(0, rest.size() - 9);
  } else if (rest == "/healthz HTTP/1.0" || rest == "/readyz HTTP/1.0") {
    path = rest.substr(0, rest.size() - 9);
    http10 = true;
  } else {
    return Probe::not_one;
  }
  bool close = http10;
  for (std::size_t pos = line_end + 2; pos < head.size();) {
    line_end = head.find("\r\n", pos);
    const std::string_view header = head.substr(pos, line_end - pos);
    pos = line_end + 2;
    const auto colon = header.find(':');
    if (colon == 0 || colon == std::string_view::npos) return Probe::not_one;
    for (std::size_t i = 0; i < colon; ++i)
      if (!is_token_char(header[i])) return Probe::not_one;
    const std::string name = lower(std::string(header.substr(0, colon)));
    const std::string value = lower(trim(std::string(header.substr(colon + 1))));
    if (name == "content-length" || name == "transfer-encoding" || name == "expect" || name == "origin") return Probe::not_one;
    if (name == "connection") {
      if (value == "close") {
        close = true;
      } else if (value == "keep-alive") {
        close = false;
      } else {
        return Probe::not_one;
      }
    }
  }

  const auto start = Clock::now();
  // Take the head off the socket: exactly what was peeked, so a pipelined request stays.
  std::size_t taken = 0;
  while (taken < head_end + 4) {
    const ssize_t m = ::recv(c.stream.socket(), buf, head_end + 4 - taken, MSG_DONTWAIT);
    if (m < 0 && errno == EINTR) continue;
    if (m <= 0) return Probe::not_one;  // cannot happen after the peek; the full parser would see the same
    taken += static_cast<std::size_t>(m);
  }
  ++c.requests_served;
  if (draining || c.requests_served >= config.keep_alive_max_count) close = true;
  int status = 200;
  std::string body = health_body;
  std::string code;
  std::string headers;
  if (path == "/readyz") {
    if (draining) {
      const ErrorResponse e =
          map_exception(std::make_exception_ptr(ApiError(503, "draining", "the server is shutting down")));
      status = e.status;
      body = dump(e.body);
      code = e.code;
      for (const auto& [k, v] : e.headers) headers += k + ": " + v + "\r\n";
    } else {
      body = readiness();
    }
  }
  // A client that does not read its answers (pipelined probes filling the socket buffer) loses its
  // connection rather than stall the poller.
  const bool sent = send_direct(c, status, body, headers, close, std::string(method), std::string(path), code, start,
                                method == "HEAD");
  return sent && !close ? Probe::answered : Probe::answered_close;
}

void ServerState::serve(const std::shared_ptr<Connection>& connection) {
  Connection& c = *connection;
  for (;;) {
    if (!c.stream.readable_now()) {
      if (draining) break;
      const auto wait = c.requests_served == 0 ? config.read_timeout : config.keep_alive_timeout;
      poller->hold(connection, Poller::Purpose::idle, Clock::now() + wait);
      return;
    }
    c.started = c.queued_at != Clock::time_point{} ? c.queued_at : Clock::now();
    c.queued_at = {};
    c.counted = false;
    c.close_after = false;
    c.linger = false;
    c.error_code.clear();
    c.route = metrics.route_index("");
    c.stream.begin_request(head_limit);
    const bool last = c.requests_served + 1 >= config.keep_alive_max_count || draining;
    bool closed = false;
    bool ok = false;
    t_connection = &c;
    try {
      ok = http.serve_request(c.stream, last, closed);
    } catch (...) {
      ok = false;
    }
    if (!c.stream.flush()) ok = false;  // the answer, sent whole
    t_connection = nullptr;
    if (!ok && c.stream.request_line_too_long()) {
      // cpp-httplib gives up on such a line without an answer.
      answer_raw(c, map_exception(std::make_exception_ptr(ApiError(
                        414, "uri_too_long", "the request line is longer than " + std::to_string(head_limit >> 10) + " KiB"))),
                 "", "", c.started);
      c.linger = true;
    }
    if (c.trim_after) {  // the request and its answer are freed by now
      c.trim_after = false;
      return_free_memory();
    }
    ++c.requests_served;
    if (c.counted) {  // no answer was written (the client went away)
      c.counted = false;
      metrics.request_finished();
    }
    if (!ok || closed || last || c.close_after || draining) break;
    // Fairness: with other connections waiting, this one's next request goes to the back of the
    // queue instead of taking the worker again.
    if (c.stream.readable_now() && pool->queued() > 0) {
      c.queued_at = Clock::now();
      if (!pool->try_submit([this, connection] { serve(connection); })) reject(connection);
      return;
    }
  }
  finish(connection);
}

void ServerState::finish(const std::shared_ptr<Connection>& connection) {
  if (connection->linger) {
    // An answer was sent before the body was read: stop sending, and take in (and drop) what the
    // client still sends for a moment, so that closing does not reset the connection under the
    // answer.
    connection->stream.shutdown_write();
    poller->hold(connection, Poller::Purpose::linger, Clock::now() + linger_time);
  } else {
    connection->stream.close();
  }
}

bool ServerState::send_direct(Connection& c, int status, const std::string& body, const std::string& headers,
                              bool close, const std::string& method, const std::string& path, const std::string& code,
                              Clock::time_point start, bool head_only) {
  std::string response = "HTTP/1.1 " + std::to_string(status) + " " + status_text(status) +
                         "\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) +
                         "\r\n" + headers;
  if (close) {
    response += "Connection: close\r\n";
  } else {
    response += "Keep-Alive: timeout=" + std::to_string(std::max<long long>(1, config.keep_alive_timeout.count() / 1000)) +
                ", max=" + std::to_string(config.keep_alive_max_count) + "\r\n";
  }
  response += "\r\n";
  const std::size_t out = head_only ? 0 : body.size();
  if (out) response += body;
  ssize_t written = -1;
  if (c.stream.is_open()) {
    do {
      written = ::send(c.stream.socket(), response.data(), response.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
    } while (written < 0 && errno == EINTR);
  }
  const double secs = std::chrono::duration<double>(Clock::now() - start).count();
  const Route* route = find_route(path);
  metrics.record_request(metrics.route_index(route ? route->path : ""), status, secs, 0, out);
  if (!code.empty()) metrics.record_rejection(code);
  std::string remote;
  int port = 0;
  if (c.stream.is_open()) c.stream.get_remote_ip_and_port(remote, port);
  log_request(remote, method, path, status, secs * 1000.0, 0, out);
  return written == static_cast<ssize_t>(response.size());
}

void ServerState::answer_raw(Connection& c, const ErrorResponse& e, const std::string& method, const std::string& path,
                             Clock::time_point start) {
  std::string headers;
  for (const auto& [k, v] : e.headers) headers += k + ": " + v + "\r\n";
  send_direct(c, e.status, e.body.is_null() ? std::string("{}") : dump(e.body), headers, true, method, path, e.code,
              start);
}

void ServerState::reject(const std::shared_ptr<Connection>& connection) {
  Connection& c = *connection;
  const auto start = Clock::now();
  // Read what has arrived, without waiting, to log the request line.
  std::string head;
  char buf[4096];
  while (head.size() < 16384 && c.stream.is_open()) {
    const ssize_t n = ::recv(c.stream.socket(), buf, sizeof buf, MSG_DONTWAIT);
    if (n <= 0) break;
    head.append(buf, static_cast<std::size_t>(n));
  }
  std::string method, path;
  const auto line_end = head.find("\r\n");
  if (line_end != std::string::npos) {
    const std::string line = head.substr(0, line_end);
    const auto sp1 = line.find(' ');
    const auto sp2 = sp1 == std::string::npos ? std::string::npos : line.find(' ', sp1 + 1);
    if (sp2 != std::string::npos) {
      method = line.substr(0, sp1);
      path = line.substr(sp1 + 1, sp2 - sp1 - 1);
      path = path.substr(0, path.find('?'));
    }
  }
  const ErrorResponse e = map_exception(std::make_exception_ptr(
      draining.load() ? ApiError(503, "draining", "the server is shutting down")
                      : ApiError(503, "queue_full", "the server is busy; retry later")));
  answer_raw(c, e, method, path, start);
  c.linger = true;
  finish(connection);
}

}  // namespace

// ---------------------------------------------------------------------------------------------

struct Server::Impl {
  explicit Impl(Config config) : state(std::move(config)) {}

  ServerState state;
  std::thread listener;
  std::mutex mutex;
  std::condition_variable cv;
  bool started = false;
  bool listen_done = false;
  bool stopped = false;
  int port = -1;
};

Server::Server(Config config) : impl_(std::make_unique<Impl>(std::move(config))) {}

Server::~Server() {
  try {
    stop();
  } catch (...) {
  }
}

int Server::start() {
  Impl& im = *impl_;
  ServerState& s = im.state;
  const Config& cfg = s.config;
  if (im.started) return im.port;

  auto to_sec_usec = [](std::chrono::milliseconds d) {
    return std::make_pair(static_cast<time_t>(d.count() / 1000), static_cast<time_t>((d.count() % 1000) * 1000));
  };
  // The library's own limits, as a second line behind the gate.
  s.http.set_payload_max_length(cfg.max_body_bytes);
  const auto [rs, ru] = to_sec_usec(cfg.read_timeout);
  s.http.set_read_timeout(rs, ru);
  const auto [ws, wu] = to_sec_usec(cfg.write_timeout);
  s.http.set_write_timeout(ws, wu);
  s.http.set_keep_alive_max_count(cfg.keep_alive_max_count);
  s.http.set_keep_alive_timeout(std::max<time_t>(1, static_cast<time_t>(cfg.keep_alive_timeout.count() / 1000)));
  s.http.set_tcp_nodelay(true);
  // SO_REUSEADDR only: the library's default adds SO_REUSEPORT, which lets a second daemon bind the
  // same port silently.
  s.http.set_socket_options([](socket_t sock) {
    const int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });

  for (const Route& r : s.routes) {
    std::string pattern;
    for (const char* p = r.path; *p; ++p) {
      if (*p == '.') pattern += '\\';
      pattern += *p;
    }
    ServerState* state = &s;
    auto handler = [state, &r](const Request& req, Response& res) {
      try {
        r.handle(*state, req, res);
        if (res.status < 0) res.status = 200;
      } catch (...) {
        state->write_error(res, map_exception(std::current_exception()));
      }
      if (state->draining) {
        res.set_header("Connection", "close");
        if (t_connection) t_connection->close_after = true;
      }
    };
    if (std::string(r.method) == "GET") {
      s.http.Get(pattern, handler);
    } else {
      s.http.Post(pattern, handler);
    }
  }
  s.http.set_pre_routing_handler([&s](const Request& req, Response& res) {
    // The handlers see the request as const; httplib's Request object itself is not.
    without_brotli(const_cast<Request&>(req));
    return s.gate(req, res);
  });
  s.http.set_expect_100_continue_handler([&s](const Request& req, Response& res) {
    // Refuse before the client sends the body, with the same checks as the gate.
    return s.gate(req, res) == HandlerResponse::Handled ? res.status : 100;
  });
  s.http.set_error_handler(httplib::Server::HandlerWithResponse([&s](const Request& req, Response& res) {
    if (!res.body.empty()) return HandlerResponse::Unhandled;  // already one of ours
    // cpp-httplib's own refusals (malformed request line or headers, URI too long) leave the
    // connection in an unknown state: close it, after taking in what the client still sends, so
    // that the close does not reset the connection under the answer.
    if (t_connection) {
      t_connection->close_after = t_connection->linger = true;
      // cpp-httplib says 400 for a head or body that did not arrive in time, and for a head over
      // its limits.
      if (res.status == 400 && t_connection->stream.timed_out()) res.status = 408;
      if (res.status == 400 && t_connection->stream.head_too_large()) res.status = 431;
    }
    if (lower(req.get_header_value("Connection")) != "close") res.set_header("Connection", "close");
    s.write_error(res, map_status(res.status));
    return HandlerResponse::Handled;
  }));
  s.http.set_exception_handler([&s](const Request&, Response& res, std::exception_ptr ep) {
    s.write_error(res, map_exception(ep));
  });
  s.http.set_logger([&s](const Request& req, const Response& res) { s.account(req, res); });
  s.http.adopt = [&s](socket_t fd) { s.adopt(fd); };

  s.poller = std::make_unique<Poller>([&s](std::shared_ptr<Connection> c) { s.ready(c); });
  s.pool = std::make_unique<WorkerPool>(cfg.worker_threads(), cfg.queue);
  s.http.new_task_queue = [&s] { return new TaskQueueHandle(*s.pool); };
  s.poller->start();

  if (cfg.port == 0) {
    im.port = s.http.bind_to_any_port(cfg.host);
  } else {
    im.port = s.http.bind_to_port(cfg.host, cfg.port) ? cfg.port : -1;
  }
  if (im.port <= 0) {
    s.poller->stop();
    s.pool->shutdown();
    throw std::runtime_error("cannot listen on " + cfg.host + ":" + std::to_string(cfg.port) + ": " +
                             std::strerror(errno));
  }
  s.http.widen_backlog();
  im.listener = std::thread([&im] {
    im.state.http.listen_after_bind();
    std::lock_guard<std::mutex> lock(im.mutex);
    im.listen_done = true;
    im.cv.notify_all();
  });
  // stop() is a no-op until the accept loop runs; wait for it so that a quick stop is not lost.
  while (!s.http.is_running()) {
    {
      std::lock_guard<std::mutex> lock(im.mutex);
      if (im.listen_done) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  im.started = true;
  s.log_event("listening", {{"address", "http://" + cfg.host + ":" + std::to_string(im.port)},
                            {"threads", cfg.worker_threads()},
                            {"queue", cfg.queue},
                            {"pid", static_cast<long>(::getpid())},
                            {"version", CONNECT2D_VERSION}});
  return im.port;
}

int Server::port() const { return impl_->port; }

bool Server::drain(std::chrono::milliseconds timeout) {
  Impl& im = *impl_;
  ServerState& s = im.state;
  if (!im.started) return true;
  const auto deadline = Clock::now() + timeout;
  if (!s.draining.exchange(true)) {
    // Requests still arriving get 408 when three quarters of the drain time are gone, so that
    // they end before it does.
    s.read_cutoff = (Clock::now() + timeout * 3 / 4).time_since_epoch().count();
    s.log_event("draining", {{"in_flight", s.metrics.in_flight()}});
    s.poller->close_idle();
    s.http.stop();  // closes the listening socket; the accept loop then shuts the pool down
  }
  std::unique_lock<std::mutex> lock(im.mutex);
  if (!im.cv.wait_until(lock, deadline, [&] { return im.listen_done; })) {
    s.log_event("drain timed out", {{"in_flight", s.metrics.in_flight()}});
    return false;
  }
  lock.unlock();
  if (!im.stopped) {
    im.stopped = true;
    if (im.listener.joinable()) im.listener.join();
    s.poller->stop();
    s.log_event("stopped");
  }
  return true;
}

void Server::stop() {
  if (!impl_->started) return;
  drain(std::chrono::hours(24 * 365));
}

bool Server::ready() const { return impl_->started && !impl_->state.draining; }

void Server::log_message(const std::string& source, const std::string& text) {
  impl_->state.log_event("message", {{"source", source}, {"message", text}});
}

long Server::in_flight() const { return impl_->state.metrics.in_flight(); }

std::vector<RouteInfo> Server::routes() const {
  std::vector<RouteInfo> out;
  for (const Route& r : impl_->state.routes) out.push_back({r.method, r.path, r.authenticated});
  return out;
}

}  // namespace connect2d::server
