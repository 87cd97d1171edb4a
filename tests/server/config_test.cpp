// Flags and environment variables of connect2d-server, and the daemon binary itself.
#include <signal.h>
#include <sys/wait.h>

#include <cstdio>
#include <map>

#include "connect2d/server/config.hpp"
#include "test_support.hpp"

namespace connect2d::server::test {
namespace {

ParsedCommandLine parse(const std::vector<std::string>& args, const std::map<std::string, std::string>& env = {}) {
  return parse_command_line(args, [&](const char* name) -> const char* {
    const auto it = env.find(name);
    return it == env.end() ? nullptr : it->second.c_str();
  });
}

TEST(Config, DefaultsFlagsAndEnvironment) {
  const Config d = parse({}).config;
  EXPECT_EQ(d.host, "127.0.0.1");
  EXPECT_EQ(d.port, 8080);
  EXPECT_EQ(d.max_body_bytes, 16u << 20);
  EXPECT_EQ(d.max_points, 2000000u);
  EXPECT_EQ(d.max_image_pixels, 40000000u);
  EXPECT_GE(d.worker_threads(), 1u);
  EXPECT_TRUE(d.token.empty());
  EXPECT_TRUE(d.cors_origins.empty());

  const Config c = parse({"--port", "9000", "--threads=3", "--read-timeout", "2.5", "--cors-origin",
                          "https://a.example, https://b.example/", "--log-format", "json", "--queue", "7"},
                         {{"CONNECT2D_PORT", "1234"}, {"CONNECT2D_TOKEN", "t"}, {"CONNECT2D_MAX_POINTS", "99"}})
                       .config;
  EXPECT_EQ(c.port, 9000);  // the flag wins
  EXPECT_EQ(c.threads, 3u);
  EXPECT_EQ(c.read_timeout.count(), 2500);
  EXPECT_EQ(c.cors_origins, (std::vector<std::string>{"https://a.example", "https://b.example"}));
  EXPECT_EQ(c.log_format, LogFormat::json);
  EXPECT_EQ(c.queue, 7u);
  EXPECT_EQ(c.token, "t");
  EXPECT_EQ(c.max_points, 99u);
  EXPECT_TRUE(parse({"--help"}).help);
}

TEST(Config, BadValuesNameTheSetting) {
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{{"--port", "http"}, {"--port", "70000"}, {"--threads", "0"},
                                             {"--max-body-bytes", "-5"}, {"--read-timeout", "soon"},
                                             {"--log-format", "xml"}, {"--cors-origin", "example.org"},
                                             {"--bogus", "1"}, {"--port"}, {"positional"}}) {
    EXPECT_THROW(parse(args), ConfigError) << args[0];
  }
  try {
    parse({}, {{"CONNECT2D_QUEUE", "lots"}});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("CONNECT2D_QUEUE"), std::string::npos);
  }
}

TEST(Config, PageOnOrOff) {
  EXPECT_TRUE(parse({}).config.page);
  EXPECT_FALSE(parse({"--page", "off"}).config.page);
  EXPECT_FALSE(parse({}, {{"CONNECT2D_PAGE", "off"}}).config.page);
  EXPECT_TRUE(parse({"--page=on"}, {{"CONNECT2D_PAGE", "off"}}).config.page);
  EXPECT_THROW(parse({"--page", "no"}), ConfigError);
}

TEST(Config, HelpListsEveryFlagWithItsVariable) {
  const std::string help = help_text();
  for (const char* flag : {"host", "port", "threads", "max-body-bytes", "max-points", "max-image-pixels", "read-timeout",
                           "write-timeout", "keep-alive-max-count", "keep-alive-timeout", "queue", "token",
                           "cors-origin", "log-format", "drain-timeout", "page"}) {
    EXPECT_NE(help.find(std::string("--") + flag + " "), std::string::npos) << flag;
    std::string env = std::string("CONNECT2D_") + flag;
    for (char& ch : env) ch = ch == '-' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    EXPECT_NE(help.find(env), std::string::npos) << env;
  }
}

int run_binary(const std::string& args, std::string* output = nullptr) {
  const std::string cmd = std::string(CONNECT2D_SERVER_BIN) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  std::string out;
  while (const std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = ::pclose(p);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(Binary, BadFlagsExitWithTwo) {
  std::string out;
  EXPECT_EQ(run_binary("--port notaport", &out), 2);
  EXPECT_NE(out.find("--port"), std::string::npos) << out;
  EXPECT_EQ(run_binary("--frobnicate", &out), 2);
  EXPECT_EQ(run_binary("--help", &out), 0);
  EXPECT_NE(out.find("CONNECT2D_DRAIN_TIMEOUT"), std::string::npos);
}

TEST(Binary, SigtermDrainsAndExitsZero) {
  // Start the daemon on a free port, ask it something, send SIGTERM, expect exit status 0.
  const std::string cmd = std::string(CONNECT2D_SERVER_BIN) + " --port 0 --log-format json 2>&1";
  FILE* p = ::popen(("exec " + cmd).c_str(), "r");
  ASSERT_NE(p, nullptr);
  char line[4096];
  int port = 0;
  int pid = -1;
  while (std::fgets(line, sizeof line, p)) {
    const json j = json::parse(line, nullptr, false);
    if (j.is_object() && j.value("event", "") == "listening") {
      const std::string address = j["address"];
      port = std::stoi(address.substr(address.rfind(':') + 1));
      pid = j["pid"];
      break;
    }
  }
  ASSERT_GT(port, 0);
  ASSERT_GT(pid, 0);
  httplib::Client c("127.0.0.1", port);
  auto r = c.Get("/healthz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  ::kill(pid, SIGTERM);
  std::string rest;
  while (std::fgets(line, sizeof line, p)) rest += line;
  const int status = ::pclose(p);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << rest;
  EXPECT_NE(rest.find("draining"), std::string::npos) << rest;
}

}  // namespace
}  // namespace connect2d::server::test
