// A tiny HTTP server for the client tests, on a free loopback port: it answers as the test says
// (a 503 first, a slow answer, a broken document), which a real daemon cannot be made to do on cue.
#pragma once

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <httplib.h>

namespace connect2d::test_client {

class Stub {
 public:
  // `answer(n, request, response)` for the n-th request (0-based), any method and path.
  using Handler = std::function<void(int, const httplib::Request&, httplib::Response&)>;

  explicit Stub(Handler answer) : answer_(std::move(answer)) {
    std::signal(SIGPIPE, SIG_IGN);  // a client that gave up must not end the test process
    const auto handle = [this](const httplib::Request& req, httplib::Response& res) {
      const int n = count_++;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        paths_.push_back(req.path);
        authorizations_.push_back(req.get_header_value("Authorization"));
      }
      answer_(n, req, res);
    };
    server_.Post(".*", handle);
    server_.Get(".*", handle);
    port_ = server_.bind_to_any_port("127.0.0.1");
    // The socket listens from bind_to_any_port on, so requests wait in its backlog until the
    // thread accepts them.
    thread_ = std::thread([this] { server_.listen_after_bind(); });
    // stop() before the loop runs would be lost, and the destructor would wait for ever.
    while (!server_.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }

  ~Stub() {
    release();
    server_.stop();
    thread_.join();
  }

  Stub(const Stub&) = delete;
  Stub& operator=(const Stub&) = delete;

  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  int requests() const { return count_; }
  std::vector<std::string> paths() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return paths_;
  }
  std::vector<std::string> authorizations() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return authorizations_;
  }

  // For a handler: waits until release() (or, as a safety net, 10 s).
  void hold() {
    std::unique_lock<std::mutex> lock(mutex_);
    released_cv_.wait_for(lock, std::chrono::seconds(10), [this] { return released_; });
  }
  void release() {
    std::lock_guard<std::mutex> lock(mutex_);
    released_ = true;
    released_cv_.notify_all();
  }

 private:
  Handler answer_;
  httplib::Server server_;
  int port_ = 0;
  std::thread thread_;
  std::atomic<int> count_{0};
  mutable std::mutex mutex_;
  std::condition_variable released_cv_;
  bool released_ = false;
  std::vector<std::string> paths_;
  std::vector<std::string> authorizations_;
};

// A port nothing listens on: bound for a moment to get a free one, then closed.
inline std::string dead_url() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  int port = 1;
  if (fd >= 0 && ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0) {
    port = ntohs(a.sin_port);
  }
  if (fd >= 0) ::close(fd);
  return "http://127.0.0.1:" + std::to_string(port);
}

}  // namespace connect2d::test_client
