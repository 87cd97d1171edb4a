// HTTP/1.1 over plain sockets, as the reliability tests need it: requests are raw bytes (so that
// they can be malformed on purpose), answers are parsed strictly enough to tell a complete answer
// from one that was cut off.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace connect2d::reliability {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

inline std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

struct Answer {
  int status = 0;  // 0: no status line arrived
  std::vector<std::pair<std::string, std::string>> headers;  // names in lower case
  std::string body;
  bool complete = false;  // the status line, the headers and every byte of the declared body arrived

  std::string header(const std::string& name) const {
    const std::string key = lower(name);
    for (const auto& [k, v] : headers)
      if (k == key) return v;
    return "";
  }
  bool has_header(const std::string& name) const {
    const std::string key = lower(name);
    return std::any_of(headers.begin(), headers.end(), [&](const auto& h) { return h.first == key; });
  }
  // The code of a JSON error answer {"error": {"code", "message", "details"}}; "" otherwise.
  std::string error_code() const {
    const auto doc = nlohmann::json::parse(body, nullptr, false);
    if (!doc.is_object() || !doc.contains("error") || !doc["error"].is_object()) return "";
    const auto& e = doc["error"];
    if (!e.contains("code") || !e["code"].is_string() || !e.contains("message") || !e["message"].is_string() ||
        !e.contains("details") || !e["details"].is_object())
      return "";
    return e["code"].get<std::string>();
  }
};

// One client connection. Reads are buffered, so pipelined answers are split correctly.
class Connection {
 public:
  Connection() = default;
  explicit Connection(int port) { open(port); }
  ~Connection() { close(); }
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;
  Connection(Connection&& other) noexcept { *this = std::move(other); }
  Connection& operator=(Connection&& other) noexcept {
    if (this != &other) {
      close();
      fd_ = std::exchange(other.fd_, -1);
      buffer_ = std::move(other.buffer_);
      eof_ = other.eof_;
    }
    return *this;
  }

  bool open(int port) {
    close();
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) return false;
    const int one = 1;
    ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      close();
      return false;
    }
    buffer_.clear();
    eof_ = false;
    return true;
  }
  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  void shutdown_write() {
    if (fd_ >= 0) ::shutdown(fd_, SHUT_WR);
  }

  // False when the peer stopped taking bytes (closed or reset).
  bool send(const std::string& data) {
    std::size_t done = 0;
    while (done < data.size()) {
      if (fd_ < 0) return false;
      const ssize_t n = ::send(fd_, data.data() + done, data.size() - done, MSG_NOSIGNAL);
      if (n <= 0) return false;
      done += static_cast<std::size_t>(n);
    }
    return true;
  }

  // The next answer (skipping 1xx interim answers unless `keep_interim`), or what arrived of it
  // before the peer closed or `timeout` passed (complete == false).
  Answer read_answer(milliseconds timeout = milliseconds(30000), bool keep_interim = false) {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
      Answer a;
      std::size_t head_end;
      while ((head_end = buffer_.find("\r\n\r\n")) == std::string::npos) {
        if (!fill(deadline)) {
          parse_head(buffer_, a);
          return a;
        }
      }
      parse_head(buffer_.substr(0, head_end), a);
      buffer_.erase(0, head_end + 4);
      if (a.status >= 100 && a.status < 200) {
        if (keep_interim) {
          a.complete = true;
          return a;
        }
        continue;
      }
      const std::string length = a.header("content-length");
      if (!length.empty()) {
        const auto n = static_cast<std::size_t>(std::stoull(length));
        while (buffer_.size() < n && fill(deadline)) {
        }
        a.body = buffer_.substr(0, std::min(n, buffer_.size()));
        buffer_.erase(0, a.body.size());
        a.complete = a.body.size() == n;
      } else {
        // No framing: the body ends with the connection.
        while (fill(deadline)) {
        }
        a.body = std::move(buffer_);
        buffer_.clear();
        a.complete = eof_;
      }
      return a;
    }
  }

  // True when the peer closed (or reset) the connection within `timeout`; what it still sent is
  // discarded.
  bool closed_by_peer(milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (fill(deadline)) buffer_.clear();
    return eof_;
  }

  // Bytes received and not yet taken by read_answer.
  const std::string& pending() const { return buffer_; }

 private:
  static void parse_head(const std::string& head, Answer& a) {
    const auto line_end = head.find("\r\n");
    const std::string line = head.substr(0, line_end);
    if (line.rfind("HTTP/1.", 0) == 0 && line.size() >= 12) {
      try {
        a.status = std::stoi(line.substr(9, 3));
      } catch (...) {
        a.status = 0;
      }
    }
    if (line_end == std::string::npos) return;
    std::size_t at = line_end + 2;
    while (at < head.size()) {
      auto end = head.find("\r\n", at);
      if (end == std::string::npos) end = head.size();
      const std::string h = head.substr(at, end - at);
      const auto colon = h.find(':');
      if (colon != std::string::npos) {
        std::string value = h.substr(colon + 1);
        value.erase(0, value.find_first_not_of(' '));
        a.headers.emplace_back(lower(h.substr(0, colon)), value);
      }
      at = end + 2;
    }
  }

  // Reads what arrives before `deadline`; false at EOF, error or timeout.
  bool fill(Clock::time_point deadline) {
    if (fd_ < 0 || eof_) return false;
    char chunk[65536];
    for (;;) {
      const auto left = std::chrono::duration_cast<milliseconds>(deadline - Clock::now()).count();
      if (left <= 0) return false;
      pollfd p{fd_, POLLIN, 0};
      const int r = ::poll(&p, 1, static_cast<int>(std::min<long long>(left, 1000000)));
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) return false;
      const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        eof_ = true;
        return false;
      }
      buffer_.append(chunk, static_cast<std::size_t>(n));
      return true;
    }
  }

  int fd_ = -1;
  std::string buffer_;
  bool eof_ = false;
};

// A request's raw bytes.
inline std::string request(const std::string& method, const std::string& target, const std::string& body = "",
                           const std::vector<std::string>& headers = {}, bool close = true) {
  std::string r = method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n";
  for (const std::string& h : headers) r += h + "\r\n";
  if (!body.empty() || method == "POST") r += "Content-Length: " + std::to_string(body.size()) + "\r\n";
  if (close) r += "Connection: close\r\n";
  return r + "\r\n" + body;
}

inline std::string post_json(const std::string& target, const std::string& body,
                             const std::vector<std::string>& headers = {}, bool close = true) {
  std::vector<std::string> h = {"Content-Type: application/json"};
  h.insert(h.end(), headers.begin(), headers.end());
  return request("POST", target, body, h, close);
}

// The head of a points request whose body of `length` bytes the client sends only after the
// server's "100 Continue".
inline std::string head_only_post(const std::string& target, std::size_t length) {
  return "POST " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nContent-Length: " +
         std::to_string(length) + "\r\nExpect: 100-continue\r\nConnection: close\r\n\r\n";
}

// Sends `bytes` on a new connection and reads one answer.
inline Answer round_trip(int port, const std::string& bytes, milliseconds timeout = milliseconds(30000)) {
  Connection c(port);
  if (!c.is_open()) return {};
  c.send(bytes);
  return c.read_answer(timeout);
}

}  // namespace connect2d::reliability
