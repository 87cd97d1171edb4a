// docker/Dockerfile, checked as a file (no Docker engine is needed): its stages and base images,
// that it builds with the scripts continuous integration runs, its runtime user, port, health
// check and stop signal, and that every variable it sets is one the daemon reads.
#include <sys/stat.h>

#include <algorithm>
#include <regex>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dockerfile.hpp"

namespace connect2d::deploy_test {
namespace {

bool executable(const fs::path& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && (st.st_mode & S_IXUSR) != 0;
}

// The programs that were built in the stage `stage` copies from the build stage (COPY --from).
int copies_from_build(const Dockerfile& d, const Stage& stage) {
  int from_build = 0;
  for (const Instruction* c : stage.all("COPY")) {
    if (c->arguments.rfind("--from=", 0) == 0) {
      ++from_build;
      EXPECT_EQ(c->arguments.rfind("--from=" + d.stages[0].name + " ", 0), 0u) << c->arguments;
    }
  }
  return from_build;
}

TEST(Dockerfile, BuildsOnDebian12AndRunsOnDebian12Slim) {
  const Dockerfile d = load_dockerfile();
  ASSERT_EQ(d.stages.size(), 3u);
  EXPECT_EQ(d.stages[0].base, "debian:12");
  ASSERT_FALSE(d.stages[0].name.empty());
  // The daemon's image is the last stage, what `docker build` makes without --target; the video
  // image is the stage "video".
  EXPECT_EQ(d.stages[1].name, "video");
  EXPECT_EQ(d.stages[2].name, "runtime");
  for (std::size_t i = 1; i < d.stages.size(); ++i) EXPECT_EQ(d.stages[i].base, "debian:12-slim") << d.stages[i].name;
  // The runtime stage takes only the installed prefix from the build stage; the video stage that
  // and the video program.
  EXPECT_EQ(copies_from_build(d, d.stages[2]), 1);
  EXPECT_EQ(copies_from_build(d, d.stages[1]), 2);
}

TEST(Dockerfile, VideoImageAddsTheVideoListAndRunsAsTheSameUser) {
  const Dockerfile d = load_dockerfile();
  ASSERT_EQ(d.stages.size(), 3u);
  const Stage& video = d.stages[1];
  std::string runs;
  for (const Instruction* r : video.all("RUN")) runs += r->arguments + "\n";
  for (const char* list : {"runtime-packages.txt", "video-packages.txt", "no-gl-driver", "--no-install-recommends",
                           "rm -rf /var/lib/apt/lists"})
    EXPECT_NE(runs.find(list), std::string::npos) << list;
  EXPECT_EQ(video.last("USER"), d.stages.back().last("USER"));
  int user_line = 0;
  for (const Instruction* u : video.all("USER")) user_line = std::max(user_line, u->line);
  for (const Instruction* r : video.all("RUN")) EXPECT_LT(r->line, user_line);
  EXPECT_EQ(exec_form(video.last("ENTRYPOINT")), (std::vector<std::string>{"connect2d", "video"}));
  // The Job runs this image.
  EXPECT_NE(slurp(source_path("docker/k8s/video-job.yaml")).find("image: connect2d-video:"), std::string::npos);
}

TEST(Dockerfile, BuildStageRunsTheScriptsContinuousIntegrationRuns) {
  const Dockerfile d = load_dockerfile();
  ASSERT_GE(d.stages.size(), 1u);
  std::string commands;
  for (const Instruction* r : d.stages[0].all("RUN")) commands += r->arguments + "\n";
  // Every script named must exist and be executable.
  const std::regex script(R"((scripts/[A-Za-z0-9_.-]+\.sh))");
  std::set<std::string> named;
  for (auto it = std::sregex_iterator(commands.begin(), commands.end(), script); it != std::sregex_iterator(); ++it)
    named.insert((*it)[1]);
  for (const std::string& s : named) EXPECT_TRUE(executable(source_path(s))) << s << " is not an executable script";
  EXPECT_TRUE(named.count("scripts/setup.sh"));
  EXPECT_NE(commands.find("scripts/build.sh release"), std::string::npos) << commands;
  EXPECT_NE(commands.find("scripts/install.sh"), std::string::npos) << commands;
  // build.sh takes a preset name: "release" must be one.
  const auto presets = nlohmann::json::parse(slurp(source_path("CMakePresets.json")));
  bool release = false;
  for (const auto& p : presets.at("configurePresets")) release = release || p.at("name") == "release";
  EXPECT_TRUE(release);
  // install.sh's prefix is what the runtime stage copies.
  const std::regex install(R"(scripts/install\.sh\s+(\S+))");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(commands, m, install));
  const std::string prefix = m[1];
  ASSERT_EQ(d.stages.size(), 3u);
  bool copied = false;
  for (const Instruction* c : d.stages.back().all("COPY"))
    copied = copied || c->arguments.find(" " + prefix) != std::string::npos;
  EXPECT_TRUE(copied) << "the runtime stage does not copy " << prefix;
}

TEST(Dockerfile, RuntimeInstallsThePackageListAndRunsAsAnUnprivilegedUser) {
  const Dockerfile d = load_dockerfile();
  ASSERT_EQ(d.stages.size(), 3u);
  const Stage& runtime = d.stages.back();
  // The list is copied in and installed from; it exists and has no development packages.
  bool list_copied = false;
  for (const Instruction* c : runtime.all("COPY"))
    list_copied = list_copied || c->arguments.rfind("docker/runtime-packages.txt ", 0) == 0;
  EXPECT_TRUE(list_copied);
  std::string runs;
  for (const Instruction* r : runtime.all("RUN")) runs += r->arguments + "\n";
  EXPECT_NE(runs.find("runtime-packages.txt"), std::string::npos);
  EXPECT_NE(runs.find("--no-install-recommends"), std::string::npos);
  EXPECT_NE(runs.find("rm -rf /var/lib/apt/lists"), std::string::npos);

  // USER uid:gid, numeric (Kubernetes can then check runAsNonRoot), not root, and created here.
  const std::string user = runtime.last("USER");
  std::smatch m;
  ASSERT_TRUE(std::regex_match(user, m, std::regex(R"((\d+):(\d+))"))) << "USER " << user;
  EXPECT_NE(m[1], "0");
  EXPECT_NE(m[2], "0");
  EXPECT_NE(runs.find("--uid " + m[1].str()), std::string::npos);
  EXPECT_NE(runs.find("--gid " + m[2].str()), std::string::npos);
  // USER comes after every RUN: nothing runs as root once it is set.
  int user_line = 0;
  for (const Instruction* u : runtime.all("USER")) user_line = std::max(user_line, u->line);
  for (const Instruction* r : runtime.all("RUN")) EXPECT_LT(r->line, user_line);
}

TEST(Dockerfile, ExposesTheDaemonsPortWithHealthCheckAndStopSignal) {
  const Dockerfile d = load_dockerfile();
  ASSERT_EQ(d.stages.size(), 3u);
  const Stage& runtime = d.stages.back();
  std::map<std::string, std::string> env;
  for (const auto& [name, value] : Dockerfile::environment(runtime)) env[name] = value;
  ASSERT_TRUE(env.count("CONNECT2D_PORT"));
  EXPECT_EQ(env["CONNECT2D_HOST"], "0.0.0.0");
  EXPECT_EQ(runtime.last("EXPOSE"), env["CONNECT2D_PORT"]);

  const Healthcheck h = parse_healthcheck(runtime.last("HEALTHCHECK"));
  const std::vector<std::string> expected = {
      "connect2d", "health", "--server", "http://127.0.0.1:" + env["CONNECT2D_PORT"], "--timeout", "2"};
  EXPECT_EQ(h.command, expected);
  // Docker's own limit on the check is above the command's.
  ASSERT_TRUE(h.options.count("timeout"));
  EXPECT_GT(duration_seconds(h.options.at("timeout")), 2.0);

  EXPECT_EQ(runtime.last("STOPSIGNAL"), "SIGTERM");
  EXPECT_EQ(exec_form(runtime.last("ENTRYPOINT")), std::vector<std::string>{"connect2d-server"});
}

TEST(Dockerfile, SetsOnlyVariablesTheDaemonReads) {
  const auto settings = daemon_settings(CONNECT2D_SERVER_BINARY);
  ASSERT_GT(settings.size(), 10u) << "could not read the daemon's --help";
  const Dockerfile d = load_dockerfile();
  ASSERT_EQ(d.stages.size(), 3u);
  const auto env = Dockerfile::environment(d.stages.back());
  ASSERT_FALSE(env.empty());
  for (const auto& [name, value] : env) EXPECT_TRUE(settings.count(name)) << name << " is not a daemon setting";
  std::set<std::string> names;
  for (const auto& e : env) names.insert(e.first);
  for (const char* needed : {"CONNECT2D_HOST", "CONNECT2D_PORT", "CONNECT2D_LOG_FORMAT", "CONNECT2D_DRAIN_TIMEOUT"})
    EXPECT_TRUE(names.count(needed)) << needed;
}

TEST(Dockerfile, IgnoreFileKeepsBuildTreesOutButNotTheSources) {
  std::istringstream lines(slurp(source_path(".dockerignore")));
  std::set<std::string> patterns;
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line[0] != '#') patterns.insert(line);
  EXPECT_TRUE(patterns.count("build"));
  EXPECT_TRUE(patterns.count(".git"));
  // What the build stage needs stays in the context.
  for (const char* needed : {"scripts", "docker", "core", "server", "client", "tests", "cmake", "CMakeLists.txt",
                             "CMakePresets.json", "docs", "README.md", "*", "**"}) {
    EXPECT_FALSE(patterns.count(needed)) << needed << " is ignored";
  }
}

}  // namespace
}  // namespace connect2d::deploy_test
