// Three daemons behind nginx configured by docker/nginx.conf: load from several client threads,
// each answer compared byte for byte with the reconstruction computed here, while one daemon and
// then another is killed (SIGKILL) and restarted on its port. nginx must hide both: every request
// is answered, correctly.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <iostream>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "connect2d/io/json.hpp"
#include "connect2d/io/points.hpp"
#include "connect2d/reconstruct.hpp"
#include "connect2d/testing/daemon.hpp"
#include "connect2d/testing/shapes.hpp"
#include "nginx_process.hpp"

namespace connect2d::deploy_test {
namespace {

using nlohmann::json;
using connect2d::testing::Daemon;

const char* const kNginx = "/usr/sbin/nginx";

struct Case {
  std::string body;      // the request
  std::string expected;  // the answer, byte for byte
};

// Different point sets, sizes and modes: one curve, or two clusters in components mode.
std::vector<Case> cases() {
  std::vector<Case> out;
  for (std::uint64_t k = 0; k < 12; ++k) {
    std::vector<Point> points = connect2d::testing::dense_curve(300 + 150 * k, 1000 + k).points;
    const bool two = k % 3 == 2;
    if (two) {
      std::vector<Point> other = connect2d::testing::dense_curve(200 + 20 * k, 2000 + k).points;
      connect2d::testing::translate(other, Point{5000, 0});
      points.insert(points.end(), other.begin(), other.end());
    }
    json doc = {{"points", json::array()}, {"options", {{"times", false}}}};
    for (const Point& p : points) doc["points"].push_back({p.x, p.y});
    if (two) doc["options"]["mode"] = "components";
    Case c;
    c.body = doc.dump();
    // As the daemon does it: the body's points through the same parser, then the library.
    Options options;
    options.mode = two ? Mode::components : Mode::single;
    const std::vector<Point> parsed = io::parse_points_json(c.body, "request body");
    const Result result = reconstruct(parsed, options);
    c.expected = io::to_json(parsed, result, false, false).dump(-1, ' ', false, json::error_handler_t::replace);
    out.push_back(std::move(c));
  }
  return out;
}

// Counts over nginx's access log (format "upstream" of docker/nginx.conf).
struct AccessLog {
  int requests = 0;
  int retried = 0;                     // answered after more than one attempt
  std::map<std::string, int> attempts; // upstream status of each attempt -> count
  std::map<std::string, int> answered_by;
};

AccessLog read_access_log(const std::string& text) {
  AccessLog log;
  std::istringstream lines(text);
  const std::regex upstream(R"(upstream=(\S.*?) upstream_status=(\S.*?) request_time=)");
  for (std::string line; std::getline(lines, line);) {
    if (line.find("POST /v1/reconstruct") == std::string::npos) continue;
    ++log.requests;
    std::smatch m;
    if (!std::regex_search(line, m, upstream)) continue;
    std::string statuses = m[2];
    std::string addresses = m[1];
    if (statuses.find(',') != std::string::npos) ++log.retried;
    std::istringstream s(statuses);
    for (std::string status; std::getline(s, status, ',');) log.attempts[status.substr(status.find_first_not_of(' '))]++;
    log.answered_by[addresses.substr(addresses.rfind(' ') + 1)]++;
  }
  return log;
}

TEST(ScaleOut, EveryRequestIsAnsweredCorrectlyWhileReplicasAreKilledAndRestarted) {
  ASSERT_TRUE(fs::exists(kNginx)) << kNginx << " is missing: scripts/setup.sh installs nginx";
  const std::vector<Case> work = cases();
  std::vector<std::unique_ptr<Daemon>> daemons;
  std::vector<int> ports;
  for (int i = 0; i < 3; ++i) {
    daemons.push_back(std::make_unique<Daemon>(CONNECT2D_SERVER_BINARY, std::vector<std::string>{"--threads", "2"}));
    ports.push_back(daemons.back()->port());
  }
  NginxProcess nginx(kNginx, ports);

  constexpr int kClients = 4;
  constexpr int kPerClient = 40;
  constexpr int kTotal = kClients * kPerClient;
  std::mutex mutex;
  std::condition_variable progress;
  int completed = 0;
  std::atomic<int> wrong{0};
  std::vector<std::string> failures;
  std::vector<double> latencies;  // seconds per request, as the clients saw them

  std::vector<std::thread> clients;
  for (int t = 0; t < kClients; ++t) {
    clients.emplace_back([&, t] {
      httplib::Client client("127.0.0.1", nginx.port());
      client.set_keep_alive(true);
      client.set_connection_timeout(10, 0);
      client.set_read_timeout(120, 0);
      client.set_write_timeout(120, 0);
      for (int i = 0; i < kPerClient; ++i) {
        const Case& c = work[static_cast<std::size_t>(t * 5 + i) % work.size()];
        const auto sent = std::chrono::steady_clock::now();
        const auto res = client.Post("/v1/reconstruct", c.body, "application/json");
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
        std::string failure;
        if (!res) {
          failure = "no answer: " + httplib::to_string(res.error());
        } else if (res->status != 200) {
          failure = "status " + std::to_string(res->status) + ": " + res->body.substr(0, 200);
        } else if (res->body != c.expected) {
          failure = "answer differs from the expected JSON (" + std::to_string(res->body.size()) + " bytes, expected " +
                    std::to_string(c.expected.size()) + ")";
        }
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure.empty()) {
          ++wrong;
          if (failures.size() < 10) failures.push_back(failure);
        }
        latencies.push_back(seconds);
        ++completed;
        progress.notify_all();
      }
    });
  }

  // Kill a daemon while requests are under way, keep the load on while it is down, then restart it
  // on the same port; then the same with another one.
  auto wait_until = [&](int count) {
    std::unique_lock<std::mutex> lock(mutex);
    progress.wait(lock, [&] { return completed >= count; });
    return completed;
  };
  int kills = 0;
  for (const auto& [victim, at] : std::vector<std::pair<int, int>>{{1, kTotal / 4}, {0, kTotal * 5 / 8}}) {
    const int now = wait_until(at);
    daemons[static_cast<std::size_t>(victim)]->kill();
    ++kills;
    wait_until(std::min(kTotal, now + 20));
    daemons[static_cast<std::size_t>(victim)]->restart();
    EXPECT_EQ(daemons[static_cast<std::size_t>(victim)]->port(), ports[static_cast<std::size_t>(victim)]);
  }
  for (std::thread& c : clients) c.join();

  for (const std::string& f : failures) ADD_FAILURE() << f;
  if (!failures.empty()) std::cout << "nginx error log:\n" << nginx.error_log() << std::endl;
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_EQ(completed, kTotal);
  for (const auto& d : daemons) EXPECT_TRUE(d->running()) << d->log();

  nginx.stop();  // flushes the access log
  const AccessLog log = read_access_log(nginx.access_log());
  std::ostringstream summary;
  summary << "scale-out: " << kTotal << " requests from " << kClients << " clients through nginx to "
          << daemons.size() << " daemons, " << kills << " killed and restarted mid-run; " << (kTotal - wrong.load())
          << " answered correctly\n";
  summary << "nginx access log: " << log.requests << " requests, " << log.retried
          << " retried on another replica; attempts by upstream status:";
  for (const auto& [status, count] : log.attempts) summary << " " << status << "=" << count;
  summary << "; answered by:";
  for (const auto& [address, count] : log.answered_by) summary << " " << address << "=" << count;
  std::sort(latencies.begin(), latencies.end());
  const double worst = latencies.empty() ? 0 : latencies.back();
  if (!latencies.empty()) {
    summary << "\nlatency as the clients saw it: median " << latencies[latencies.size() / 2] * 1000 << " ms, worst "
            << worst * 1000 << " ms";
  }
  std::cout << summary.str() << std::endl;
  EXPECT_EQ(log.requests, kTotal);
  // A request met by a kill is retried at once, not after a stall: these requests take
  // milliseconds, and the stalls this guards against are connect timeouts of seconds.
  EXPECT_LT(worst, 3.0);
  // A killed replica was still in the pool when the next requests came: nginx met the failure and
  // retried. Without that the kills would not have been tested at all.
  EXPECT_GE(log.retried, 1) << nginx.error_log();
}

// A dead container's address does not refuse a connection the way a closed port does: the SYN is
// dropped and the connection only times out. A listening socket whose accept queue is full does the
// same here. With nginx's connect timeout sized for a local network and the replica then left out
// (max_fails), a request sent there is retried after about 100 ms, and later ones are not sent there.
TEST(ScaleOut, AReplicaThatDropsConnectionsCostsARetriedRequestLittle) {
  ASSERT_TRUE(fs::exists(kNginx)) << kNginx << " is missing: scripts/setup.sh installs nginx";
  const int silent = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(silent, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(silent, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  socklen_t length = sizeof address;
  ASSERT_EQ(::getsockname(silent, reinterpret_cast<sockaddr*>(&address), &length), 0);
  ASSERT_EQ(::listen(silent, 0), 0);
  // Fill its accept queue: it is never accepted from, so further SYNs are dropped.
  std::vector<int> fillers;
  for (int k = 0; k < 2; ++k) {
    const int f = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK, 0);
    ASSERT_GE(f, 0);
    (void)::connect(f, reinterpret_cast<sockaddr*>(&address), sizeof address);
    fillers.push_back(f);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));

  const std::vector<Case> work = cases();
  Daemon first(CONNECT2D_SERVER_BINARY, {"--threads", "2"});
  Daemon second(CONNECT2D_SERVER_BINARY, {"--threads", "2"});
  NginxProcess nginx(kNginx, {ntohs(address.sin_port), first.port(), second.port()});
  constexpr int kRequests = 40;
  std::vector<double> latencies;
  int wrong = 0;
  httplib::Client client("127.0.0.1", nginx.port());
  client.set_keep_alive(true);
  client.set_read_timeout(60, 0);
  for (int i = 0; i < kRequests; ++i) {
    const Case& c = work[static_cast<std::size_t>(i) % work.size()];
    const auto sent = std::chrono::steady_clock::now();
    const auto res = client.Post("/v1/reconstruct", c.body, "application/json");
    latencies.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count());
    if (!res || res->status != 200 || res->body != c.expected) ++wrong;
  }
  nginx.stop();
  for (int f : fillers) ::close(f);
  ::close(silent);

  EXPECT_EQ(wrong, 0);
  const AccessLog log = read_access_log(nginx.access_log());
  const int to_silent = log.attempts.count("504") ? log.attempts.at("504") : 0;
  std::vector<double> sorted = latencies;
  std::sort(sorted.begin(), sorted.end());
  std::cout << "a replica that drops connections: " << kRequests << " requests, " << log.retried
            << " retried, " << to_silent << " attempts timed out connecting; latency median "
            << sorted[sorted.size() / 2] * 1000 << " ms, worst " << sorted.back() * 1000 << " ms" << std::endl;
  // It was tried (least_conn sends the first requests to every replica) and then left out.
  EXPECT_GE(log.retried, 1) << nginx.error_log();
  EXPECT_LE(to_silent, 2) << nginx.access_log();
  // With the former 2 s connect timeout each request sent there took over 2 s.
  EXPECT_LT(sorted.back(), 1.0);
}

TEST(ScaleOut, ProxyAnswersItsHealthCheckAndHidesMetricsWithoutReplicas) {
  ASSERT_TRUE(fs::exists(kNginx)) << kNginx << " is missing: scripts/setup.sh installs nginx";
  // An upstream nobody listens on.
  NginxProcess nginx(kNginx, {free_port()});
  httplib::Client client("127.0.0.1", nginx.port());
  const auto health = client.Get("/nginx-health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  const auto metrics = client.Get("/metrics");
  ASSERT_TRUE(metrics);
  EXPECT_EQ(metrics->status, 404);
  const auto reconstruct = client.Post("/v1/reconstruct", R"({"points": [[0, 0], [1, 0], [0, 1]]})", "application/json");
  ASSERT_TRUE(reconstruct);
  EXPECT_EQ(reconstruct->status, 502);

  // The compose file's health check of the proxy, pointed at this nginx, run as Docker and
  // podman-compose run a check given as one command line: by /bin/sh -c.
  const YAML::Node proxy = load_yaml(source_path("docker/compose.yaml")).at(0)["services"]["proxy"];
  ASSERT_TRUE(proxy["healthcheck"]["test"].IsScalar());
  std::string command = proxy["healthcheck"]["test"].as<std::string>();
  const std::string from = "/dev/tcp/127.0.0.1/80 ";
  const auto at = command.find(from);
  ASSERT_NE(at, std::string::npos) << command;
  command.replace(at, from.size(), "/dev/tcp/127.0.0.1/" + std::to_string(nginx.port()) + " ");
  const std::vector<std::string> test = {"/bin/sh", "-c", command};
  const Outcome ok = run(test);
  EXPECT_EQ(ok.status, 0) << ok.err;
  nginx.stop();
  const Outcome down = run(test);
  EXPECT_NE(down.status, 0);
}

}  // namespace
}  // namespace connect2d::deploy_test
