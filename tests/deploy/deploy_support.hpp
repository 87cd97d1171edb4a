// Shared by the deployment tests: files of the source tree, scratch directories, running programs,
// and what the daemon says about its own configuration (its --help).
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace connect2d::deploy_test {

namespace fs = std::filesystem;

// The repository's root, and a path in it.
fs::path source_path(const std::string& relative);
std::string slurp(const fs::path& path);
void spill(const fs::path& path, const std::string& text);

// All documents of a YAML file; fails the calling test (and returns none) when it does not parse.
std::vector<YAML::Node> load_yaml(const fs::path& path);

// "connect2d:0.1.0": the one image name of compose.yaml and docker/k8s.
std::string image_name();

// A fresh directory under the system's temporary directory, removed with everything in it.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

struct Outcome {
  int status = -1;  // exit status, or -1 when the program did not exit normally (or did not start)
  std::string out;
  std::string err;
};

// Runs argv[0] (looked up on PATH when it has no slash) with standard input from /dev/null and waits.
// `env` entries ("NAME=value") replace this process's variables of the same names.
Outcome run(const std::vector<std::string>& argv, const std::vector<std::string>& env = {});

// A free TCP port on 127.0.0.1 (bound and released: free at the time of the call).
int free_port();

// Blocks until something accepts TCP connections on 127.0.0.1:port, or `process` exits; false then,
// or after about a minute.
bool wait_for_port(int port, pid_t process);

// A setting of the daemon as its --help describes it.
struct DaemonSetting {
  std::string flag;           // "--drain-timeout"
  std::string default_value;  // "10"; "16777216 (16 MiB)" as printed
};

// CONNECT2D_* variable -> setting, from `binary --help` (read once per binary; not thread-safe).
std::map<std::string, DaemonSetting> daemon_settings(const std::string& binary);

// The leading number of a default ("16777216 (16 MiB)" -> 16777216); -1 when there is none.
long long leading_number(const std::string& text);

// Splits "NAME=value" at the first '='.
std::pair<std::string, std::string> split_assignment(const std::string& assignment);

}  // namespace connect2d::deploy_test
