// Load, overload and shutdown under load, against the real daemon:
//  - Soak: CONNECT2D_SOAK_SECONDS (default 60) at 64 keep-alive connections; every answer must be
//    a 200 with exactly the expected bytes, and the daemon's resident memory after warm-up must
//    stay within a bound. Prints requests/s, latency percentiles and the memory samples.
//  - Overload: --threads 1 --queue 2; while the worker is held, the excess gets 503 queue_full with
//    Retry-After, and afterwards every request gets 200.
//  - SIGTERM under load: every request the daemon took gets its complete, correct answer (or 503
//    draining), none is cut off, a request in flight when the signal comes still finishes, and the
//    process exits 0.
//
// Nothing here asserts on a duration: orderings are forced (a worker is held by a request whose
// body is sent only later) and speeds are printed, not checked.
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

#include "connect2d/testing/daemon.hpp"
#include "inputs.hpp"
#include "wire.hpp"

namespace connect2d::reliability {
namespace {

using testing::Daemon;

#ifdef CONNECT2D_SANITIZED
constexpr bool sanitized = true;
#else
constexpr bool sanitized = false;
#endif

double soak_seconds() {
  const char* v = std::getenv("CONNECT2D_SOAK_SECONDS");
  if (v == nullptr || *v == '\0') return 60;
  const double s = std::atof(v);
  return s > 0 ? s : 60;
}

struct Work {
  std::string request;  // keep-alive request bytes
  std::string answer;   // the body it must get
};

// A few requests of different sizes, with the answers a first pass gets (times are off, so every
// later answer must be the same bytes).
std::vector<Work> workload(int port, const std::vector<std::size_t>& sizes) {
  std::vector<Work> out;
  std::uint64_t seed = 11;
  for (std::size_t n : sizes) {
    Work w;
    w.request = post_json("/v1/reconstruct", points_body(flower(n, seed++)), {}, false);
    Connection c(port);
    c.send(w.request);
    const Answer a = c.read_answer();
    EXPECT_EQ(a.status, 200) << a.body.substr(0, 300);
    w.answer = a.body;
    out.push_back(std::move(w));
  }
  return out;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

// What the clients of a load run saw.
struct Tally {
  std::atomic<long> ok{0};
  std::atomic<long> wrong_status{0};
  std::atomic<long> wrong_body{0};
  std::atomic<long> cut_off{0};        // some bytes of an answer, not all
  std::atomic<long> socket_errors{0};  // connect failed, or closed before any byte of an answer
  std::mutex mutex;
  std::vector<double> latencies_ms;
  std::string first_problem;

  void problem(const std::string& what) {
    std::lock_guard<std::mutex> lock(mutex);
    if (first_problem.empty()) first_problem = what;
  }
};

// One client: requests on a keep-alive connection, reconnecting when the server closes it (after
// --keep-alive-max-count requests), until `stop`.
void client_loop(int port, const std::vector<Work>& work, std::size_t first, const std::atomic<bool>& stop,
                 Tally& tally) {
  Connection c;
  std::vector<double> latencies;
  for (std::size_t k = first; !stop.load(); ++k) {
    if (!c.is_open() && !c.open(port)) {
      ++tally.socket_errors;
      tally.problem("connect failed");
      std::this_thread::sleep_for(milliseconds(10));
      continue;
    }
    const Work& w = work[k % work.size()];
    const auto t0 = Clock::now();
    c.send(w.request);
    const Answer a = c.read_answer(milliseconds(60000));
    latencies.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    if (a.status == 0 && a.body.empty()) {
      ++tally.socket_errors;
      tally.problem("connection closed without an answer");
      c.close();
      continue;
    }
    if (!a.complete) {
      ++tally.cut_off;
      tally.problem("answer cut off");
    } else if (a.status != 200) {
      ++tally.wrong_status;
      tally.problem("status " + std::to_string(a.status) + ": " + a.body.substr(0, 200));
    } else if (a.body != w.answer) {
      ++tally.wrong_body;
      tally.problem("different bytes");
    } else {
      ++tally.ok;
    }
    if (!a.complete || lower(a.header("Connection")) == "close") c.close();
  }
  std::lock_guard<std::mutex> lock(tally.mutex);
  tally.latencies_ms.insert(tally.latencies_ms.end(), latencies.begin(), latencies.end());
}

// The environment of a soaked daemon: a sanitized one gets a small quarantine (freed memory that
// AddressSanitizer holds back, 256 MiB by default), so that its resident set levels off early.
std::vector<std::string> soak_environment() {
  if (!sanitized) return {};
  const char* given = std::getenv("ASAN_OPTIONS");
  return {std::string("ASAN_OPTIONS=") + (given != nullptr && *given != '\0' ? std::string(given) + ":" : "") +
          "quarantine_size_mb=16"};
}

TEST(Soak, SixtyFourConnectionsEveryAnswerCorrectMemoryBounded) {
  const double seconds = soak_seconds();
  const double warmup = std::max(2.0, std::min(10.0, seconds / 6));
  Daemon d(CONNECT2D_SERVER_BINARY, {"--queue", "256"}, soak_environment());
  const long rss_start = rss_kib(d.pid());
  const std::vector<Work> work = workload(d.port(), {40, 100, 300, 1000, 3000});

  constexpr int connections = 64;
  std::atomic<bool> stop{false};
  Tally tally;
  std::vector<std::thread> clients;
  for (int i = 0; i < connections; ++i)
    clients.emplace_back([&, i] { client_loop(d.port(), work, static_cast<std::size_t>(i), stop, tally); });

  // Memory once a second: the warm-up lets every worker's allocator arena reach its working size.
  const auto t0 = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  long rss_warm = 0;
  long rss_max = 0;
  long requests_at_warm = 0;
  std::vector<long> samples;
  while (elapsed() < seconds) {
    std::this_thread::sleep_for(milliseconds(1000));
    const long rss = rss_kib(d.pid());
    samples.push_back(rss);
    if (rss_warm == 0 && elapsed() >= warmup) {
      rss_warm = rss;
      requests_at_warm = tally.ok.load();
    }
    if (rss_warm != 0) rss_max = std::max(rss_max, rss);
  }
  stop = true;
  for (auto& t : clients) t.join();
  const long rss_end = rss_kib(d.pid());
  const double total_s = elapsed();

  std::printf("soak: %.0f s at %d connections, %ld answers (%.0f requests/s); latency ms p50 %.2f p90 %.2f p99 %.2f "
              "max %.2f\n",
              total_s, connections, tally.ok.load(), static_cast<double>(tally.ok.load()) / total_s,
              percentile(tally.latencies_ms, 0.5), percentile(tally.latencies_ms, 0.9),
              percentile(tally.latencies_ms, 0.99), percentile(tally.latencies_ms, 1.0));
  std::printf("soak: RSS KiB at start %ld, after %.0f s warm-up %ld (after %ld answers), highest later %ld, at end %ld\n",
              rss_start, warmup, rss_warm, requests_at_warm, rss_max, rss_end);
  std::printf("soak: RSS samples KiB:");
  for (long s : samples) std::printf(" %ld", s);
  std::printf("\n");

  EXPECT_GT(tally.ok.load(), 0);
  EXPECT_EQ(tally.wrong_status.load(), 0) << tally.first_problem;
  EXPECT_EQ(tally.wrong_body.load(), 0) << tally.first_problem;
  EXPECT_EQ(tally.cut_off.load(), 0) << tally.first_problem;
  EXPECT_EQ(tally.socket_errors.load(), 0) << tally.first_problem;
  // Fixed workers, a bounded queue and nothing kept between requests: once warm, the resident set
  // does not grow with the number of requests. The slack covers allocator noise (arenas trimming
  // and regrowing); a leak of even 100 bytes per request would exceed it within a minute. Sanitized
  // daemons keep freed memory in quarantine, so they get more.
  const long slack_kib = sanitized ? 64 * 1024 : 8 * 1024;
  ASSERT_GT(rss_warm, 0);
  EXPECT_LE(rss_max - rss_warm, slack_kib) << "RSS grew from " << rss_warm << " to " << rss_max << " KiB";
  EXPECT_LE(rss_end - rss_warm, slack_kib) << "RSS grew from " << rss_warm << " to " << rss_end << " KiB";
  EXPECT_TRUE(d.running());
  EXPECT_EQ(d.terminate(), 0) << d.log().substr(0, 2000);
}

// Starts a request whose body is held back: once its "100 Continue" arrives, a worker is serving it
// and stays busy until the body is sent.
Connection hold_worker(int port, const std::string& body) {
  Connection c(port);
  c.send(head_only_post("/v1/reconstruct", body.size()));
  const Answer go = c.read_answer(milliseconds(30000), true);
  EXPECT_EQ(go.status, 100) << "the held request got no 100 Continue";
  return c;
}

// A large request's memory goes back to the system once it is answered, instead of staying
// resident for the life of the daemon. (The sanitizers' allocators keep freed memory on purpose.)
TEST(Memory, ALargeRequestGivesItsMemoryBack) {
  if (sanitized) GTEST_SKIP() << "the sanitizer allocators keep freed memory in quarantine";
  Daemon d(CONNECT2D_SERVER_BINARY, {"--threads", "1", "--max-body-bytes", "33554432"});
  const std::string body = points_body(flower(600000, 1, 0.0001));
  const Answer warm = round_trip(d.port(), post_json("/v1/reconstruct", points_body(flower(1000))));
  ASSERT_EQ(warm.status, 200);
  const long before = rss_kib(d.pid());
  for (int i = 0; i < 2; ++i) {
    const Answer a = round_trip(d.port(), post_json("/v1/reconstruct", body), std::chrono::seconds(120));
    ASSERT_EQ(a.status, 200) << a.body.substr(0, 200);
  }
  // The answer arrives before the worker has freed the request: look for a moment.
  constexpr long bound_kib = 40 * 1024;
  long after = rss_kib(d.pid());
  for (int i = 0; i < 100 && after - before >= bound_kib; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    after = rss_kib(d.pid());
  }
  std::cout << "resident before " << before / 1024 << " MiB, after two 600,000-point requests (24 MB each) "
            << after / 1024 << " MiB" << std::endl;
  // Each request peaks about 160 MiB above the idle daemon; without giving memory back the daemon
  // kept 75 to 190 MiB of it resident.
  EXPECT_LT(after - before, bound_kib) << "before " << before << " KiB, after " << after << " KiB";
}

TEST(Overload, ExcessGets503WhileTheWorkerIsBusyThenEveryRequestSucceeds) {
  Daemon d(CONNECT2D_SERVER_BINARY, {"--threads", "1", "--queue", "2", "--read-timeout", "60"});
  const std::string slow_body = points_body(flower(20000, 21));
  const std::vector<Work> work = workload(d.port(), {2000});
  const Answer expected = round_trip(d.port(), post_json("/v1/reconstruct", slow_body));
  ASSERT_EQ(expected.status, 200);

  std::atomic<int> sequence{0};
  // The only worker: held by a slow request whose body has not been sent.
  Connection held = hold_worker(d.port(), slow_body);
  // Two more slow requests fill the queue (connections are accepted in order).
  std::vector<Connection> queued;
  for (int i = 0; i < 2; ++i) {
    queued.emplace_back(d.port());
    queued.back().send(post_json("/v1/reconstruct", slow_body));
  }
  // The flood: each gets 503 at once, while the worker is still held.
  constexpr int flood = 12;
  std::vector<std::thread> senders;
  std::vector<Answer> rejected(flood);
  std::vector<int> rejected_at(flood);
  std::vector<double> latency_ms(flood);
  for (int i = 0; i < flood; ++i) {
    senders.emplace_back([&, i] {
      const auto t0 = Clock::now();
      rejected[static_cast<std::size_t>(i)] = round_trip(d.port(), post_json("/v1/reconstruct", slow_body));
      latency_ms[static_cast<std::size_t>(i)] = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      rejected_at[static_cast<std::size_t>(i)] = sequence++;
    });
  }
  for (auto& t : senders) t.join();
  // Nothing of the queued requests has arrived yet: they wait behind the held one.
  for (auto& q : queued) EXPECT_TRUE(q.pending().empty());

  held.send(slow_body);
  const Answer held_answer = held.read_answer(milliseconds(120000));
  const int held_at = sequence++;
  EXPECT_EQ(held_answer.status, 200);
  EXPECT_EQ(held_answer.body, expected.body);
  for (auto& q : queued) {
    const Answer a = q.read_answer(milliseconds(120000));
    EXPECT_EQ(a.status, 200) << a.body.substr(0, 200);
    EXPECT_EQ(a.body, expected.body);
  }
  for (int i = 0; i < flood; ++i) {
    const Answer& a = rejected[static_cast<std::size_t>(i)];
    EXPECT_EQ(a.status, 503) << a.body.substr(0, 200);
    EXPECT_TRUE(a.complete);
    EXPECT_EQ(a.error_code(), "queue_full");
    EXPECT_EQ(a.header("Retry-After"), "1");
    EXPECT_LT(rejected_at[static_cast<std::size_t>(i)], held_at);
  }
  std::printf("overload: %d requests over capacity got 503 in %.1f ms median, %.1f ms at most\n", flood,
              percentile(latency_ms, 0.5), percentile(latency_ms, 1.0));

  // Recovered: one client after another, then two at a time (one served and one queued at most),
  // every request gets its 200.
  int ok = 0;
  for (int i = 0; i < 20; ++i) {
    const Answer a = round_trip(d.port(), work[0].request);
    if (a.status == 200 && a.body == work[0].answer) ++ok;
  }
  EXPECT_EQ(ok, 20);
  std::atomic<int> pair_ok{0};
  std::vector<std::thread> pair;
  for (int i = 0; i < 2; ++i) {
    pair.emplace_back([&] {
      Connection c(d.port());
      for (int k = 0; k < 20; ++k) {
        c.send(work[0].request);
        const Answer a = c.read_answer();
        if (a.status == 200 && a.body == work[0].answer) ++pair_ok;
        if (lower(a.header("Connection")) == "close") c.open(d.port());
      }
    });
  }
  for (auto& t : pair) t.join();
  EXPECT_EQ(pair_ok.load(), 40);
  const Answer m = round_trip(d.port(), request("GET", "/metrics"));
  EXPECT_NE(m.body.find("connect2d_http_rejections_total{reason=\"queue_full\"} " + std::to_string(flood)),
            std::string::npos)
      << m.body;
  EXPECT_EQ(d.terminate(), 0);
}

std::size_t count_of(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// A client still sending its body when the drain starts must not hold the daemon past the drain
// timeout (which would end it with status 1): it is answered 408 before then.
TEST(Drain, ARequestStillArrivingEndsBeforeTheDrainTimesOut) {
  Daemon d(CONNECT2D_SERVER_BINARY, {"--threads", "1", "--drain-timeout", "3", "--read-timeout", "1"});
  Connection c(d.port());
  ASSERT_TRUE(c.send("POST /v1/reconstruct HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                     "Content-Length: 100000\r\n\r\n{"));
  // One byte every 200 ms: each read is within the read timeout, the whole body would take 5 hours.
  std::atomic<bool> stop{false};
  std::thread trickle([&] {
    while (!stop && c.send(" ")) std::this_thread::sleep_for(std::chrono::milliseconds(200));
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto t0 = std::chrono::steady_clock::now();
  const int status = d.terminate(std::chrono::seconds(20));
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  stop = true;
  trickle.join();
  const Answer a = c.read_answer(std::chrono::milliseconds(2000));
  EXPECT_EQ(status, 0) << d.log();
  EXPECT_EQ(a.status, 408) << a.body;
  EXPECT_EQ(a.error_code(), "request_timeout") << a.body;
  std::cout << "drain with a trickling client took " << took << " s (drain timeout 3 s)" << std::endl;
}

TEST(Drain, SigtermUnderLoadLosesNoAcceptedRequestAndExitsZero) {
  Daemon d(CONNECT2D_SERVER_BINARY, {"--threads", "2", "--queue", "256", "--read-timeout", "60",
                                     "--drain-timeout", "60"});
  const std::vector<Work> work = workload(d.port(), {200, 1000, 3000});
  const std::string slow_body = points_body(flower(20000, 31));
  const Answer slow_expected = round_trip(d.port(), post_json("/v1/reconstruct", slow_body));
  ASSERT_EQ(slow_expected.status, 200);
  // The daemon logs a request just after answering it: wait for the lines of the four above.
  std::string before = d.log();
  while (count_of(before, " POST /v1/reconstruct 200 ") < work.size() + 1) {
    std::this_thread::sleep_for(milliseconds(5));
    before = d.log();
  }

  // Clients that keep sending until the daemon stops taking requests.
  constexpr int clients = 16;
  std::atomic<long> ok{0}, draining{0}, unanswered{0}, bad{0};
  std::atomic<int> clients_running{clients};
  std::mutex mutex;
  std::string first_problem;
  std::vector<std::thread> threads;
  for (int id = 0; id < clients; ++id) {
    threads.emplace_back([&, id] {
      Connection c;
      for (std::size_t k = static_cast<std::size_t>(id);; ++k) {
        if (!c.is_open() && !c.open(d.port())) break;  // not listening any more: done
        const Work& w = work[k % work.size()];
        c.send(w.request);
        const Answer a = c.read_answer(milliseconds(60000));
        if (a.status == 0 && a.body.empty() && a.headers.empty()) {
          ++unanswered;  // closed before it was read: never accepted
        } else if (a.complete && a.status == 200 && a.body == w.answer) {
          ++ok;
        } else if (a.complete && a.status == 503 && a.error_code() == "draining") {
          ++draining;
        } else {
          ++bad;
          std::lock_guard<std::mutex> lock(mutex);
          if (first_problem.empty())
            first_problem = std::to_string(a.status) + (a.complete ? " complete: " : " cut off: ") + a.body.substr(0, 200);
        }
        if (!a.complete || a.status != 200 || lower(a.header("Connection")) == "close") c.close();
      }
      --clients_running;
    });
  }
  // A request in flight across the signal: its worker is held until its body is sent, which is
  // only once the drain has begun.
  Connection in_flight = hold_worker(d.port(), slow_body);
  while (ok.load() < 100 && bad.load() == 0 && clients_running.load() == clients)
    std::this_thread::sleep_for(milliseconds(5));
  ::kill(d.pid(), SIGTERM);
  while (d.log().find(" draining ") == std::string::npos && d.running()) std::this_thread::sleep_for(milliseconds(5));
  in_flight.send(slow_body);
  const Answer slow = in_flight.read_answer(milliseconds(120000));
  EXPECT_EQ(slow.status, 200);
  EXPECT_TRUE(slow.complete);
  EXPECT_EQ(slow.body, slow_expected.body);
  EXPECT_EQ(lower(slow.header("Connection")), "close");

  for (auto& t : threads) t.join();
  while (d.running()) std::this_thread::sleep_for(milliseconds(5));
  EXPECT_EQ(d.exit_status(), 0);
  const std::string log = d.log().substr(before.size());
  std::printf("drain: %ld answered 200, %ld answered 503 draining, %ld closed unread, %ld bad\n", ok.load(),
              draining.load(), unanswered.load(), bad.load());
  EXPECT_EQ(bad.load(), 0) << first_problem;
  EXPECT_GE(ok.load(), 100);
  // The daemon logs each answer once it is written: every answer it gave reached its client whole.
  // The held request is one more 200.
  EXPECT_EQ(static_cast<long>(count_of(log, " POST /v1/reconstruct 200 ")), ok.load() + 1) << log.substr(0, 3000);
  EXPECT_EQ(static_cast<long>(count_of(log, " POST /v1/reconstruct 503 ")), draining.load());
  EXPECT_EQ(count_of(log, " POST /v1/reconstruct "), count_of(log, " POST /v1/reconstruct 200 ") +
                                                          count_of(log, " POST /v1/reconstruct 503 "));
  EXPECT_NE(log.find("stopped"), std::string::npos);
}

}  // namespace
}  // namespace connect2d::reliability
