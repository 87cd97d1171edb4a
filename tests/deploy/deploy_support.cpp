#include "deploy_support.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

extern char** environ;

namespace connect2d::deploy_test {

fs::path source_path(const std::string& relative) { return fs::path(CONNECT2D_SOURCE_DIR) / relative; }

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void spill(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

std::vector<YAML::Node> load_yaml(const fs::path& path) {
  try {
    return YAML::LoadAllFromFile(path.string());
  } catch (const YAML::Exception& e) {
    ADD_FAILURE() << path << " does not parse: " << e.what();
    return {};
  }
}

std::string image_name() { return std::string("connect2d:") + CONNECT2D_VERSION; }

ScratchDir::ScratchDir(const std::string& name) {
  std::string pattern = (fs::temp_directory_path() / ("connect2d-" + name + "-XXXXXX")).string();
  if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("cannot create " + pattern);
  path_ = pattern;
}

ScratchDir::~ScratchDir() {
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

Outcome run(const std::vector<std::string>& argv, const std::vector<std::string>& env) {
  static std::atomic<int> counter{0};
  const fs::path base = fs::temp_directory_path() /
                        ("connect2d-run-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  const std::string out_path = base.string() + ".out";
  const std::string err_path = base.string() + ".err";

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> args = argv;
  std::vector<char*> arg_pointers;
  for (std::string& a : args) arg_pointers.push_back(a.data());
  arg_pointers.push_back(nullptr);
  // The given entries replace this process's variables of the same names (shells differ in which
  // of two duplicates they take).
  std::vector<std::string> environment = env;
  std::set<std::string> given;
  for (const std::string& e : env) given.insert(split_assignment(e).first);
  for (char** e = environ; *e != nullptr; ++e)
    if (!given.count(split_assignment(*e).first)) environment.emplace_back(*e);
  std::vector<char*> env_pointers;
  for (std::string& e : environment) env_pointers.push_back(e.data());
  env_pointers.push_back(nullptr);

  Outcome outcome;
  pid_t pid = 0;
  const int spawned = ::posix_spawnp(&pid, args.at(0).c_str(), &actions, nullptr, arg_pointers.data(),
                                     env_pointers.data());
  posix_spawn_file_actions_destroy(&actions);
  if (spawned == 0) {
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    outcome.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    outcome.out = slurp(out_path);
    outcome.err = slurp(err_path);
  } else {
    outcome.err = "cannot start " + argv.at(0);
  }
  std::error_code ignored;
  fs::remove(out_path, ignored);
  fs::remove(err_path, ignored);
  return outcome;
}

int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw std::runtime_error("socket() failed");
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  socklen_t length = sizeof address;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
    ::close(fd);
    throw std::runtime_error("cannot bind a free port");
  }
  ::close(fd);
  return ntohs(address.sin_port);
}

bool wait_for_port(int port, pid_t process) {
  for (int attempt = 0; attempt < 6000; ++attempt) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    address.sin_port = htons(static_cast<std::uint16_t>(port));
    const bool connected = ::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0;
    ::close(fd);
    if (connected) return true;
    int status = 0;
    if (::waitpid(process, &status, WNOHANG) == process) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

std::map<std::string, DaemonSetting> daemon_settings(const std::string& binary) {
  static std::map<std::string, std::map<std::string, DaemonSetting>> cache;
  if (const auto it = cache.find(binary); it != cache.end()) return it->second;
  const Outcome help = run({binary, "--help"});
  if (help.status != 0) throw std::runtime_error(binary + " --help failed: " + help.err);
  // Each option is two lines: "  --drain-timeout SECONDS   text" then "   [CONNECT2D_DRAIN_TIMEOUT; default 10]".
  static const std::regex flag_line(R"(^\s+(--[a-z0-9-]+))");
  static const std::regex env_line(R"(\[(CONNECT2D_[A-Z0-9_]+); default ([^\]]*)\])");
  std::map<std::string, DaemonSetting> settings;
  std::istringstream lines(help.out);
  std::string line;
  std::string flag;
  while (std::getline(lines, line)) {
    std::smatch m;
    if (std::regex_search(line, m, flag_line)) flag = m[1];
    if (std::regex_search(line, m, env_line)) settings[m[1]] = DaemonSetting{flag, m[2]};
  }
  cache[binary] = settings;
  return settings;
}

long long leading_number(const std::string& text) {
  std::size_t end = 0;
  while (end < text.size() && text[end] >= '0' && text[end] <= '9') ++end;
  return end == 0 ? -1 : std::stoll(text.substr(0, end));
}

std::pair<std::string, std::string> split_assignment(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos) return {assignment, ""};
  return {assignment.substr(0, eq), assignment.substr(eq + 1)};
}

}  // namespace connect2d::deploy_test
