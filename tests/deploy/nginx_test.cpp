// docker/nginx.conf: nginx accepts it (adapted to this machine's ports and paths), and its limits
// and retry policy fit the daemon's settings.
#include <set>

#include <gtest/gtest.h>

#include "dockerfile.hpp"
#include "nginx_config.hpp"

namespace connect2d::deploy_test {
namespace {

const char* const kNginx = "/usr/sbin/nginx";

std::vector<NginxDirective> config() { return parse_nginx(slurp(source_path("docker/nginx.conf"))); }

const NginxDirective& only(const std::vector<NginxDirective>& in, const std::string& name) {
  const auto all = find_all(in, name);
  if (all.size() != 1) throw std::runtime_error("expected one '" + name + "', found " + std::to_string(all.size()));
  return *all[0];
}

// The daemon's value of a setting in compose: compose's environment, else the image's, else the default.
long long compose_setting(const std::string& name) {
  const YAML::Node env = load_yaml(source_path("docker/compose.yaml")).at(0)["services"]["connect2d"]["environment"];
  if (env[name]) return std::stoll(env[name].as<std::string>());
  const Dockerfile d = load_dockerfile();
  for (const auto& [n, value] : Dockerfile::environment(d.stages.back()))
    if (n == name) return std::stoll(value);
  return leading_number(daemon_settings(CONNECT2D_SERVER_BINARY).at(name).default_value);
}

TEST(Nginx, AcceptsTheConfigurationAdaptedToThisMachine) {
  ASSERT_TRUE(fs::exists(kNginx)) << kNginx << " is missing: scripts/setup.sh installs nginx";
  ScratchDir dir("nginx-t");
  fs::permissions(dir.path(), fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                  fs::perms::others_read | fs::perms::others_exec);
  const LocalNginx local{dir.path(), free_port(), {free_port(), free_port(), free_port()}};
  const std::string adapted = adapt_nginx_config(slurp(source_path("docker/nginx.conf")), local);
  spill(dir / "nginx.conf", adapted);
  const Outcome t = run({kNginx, "-t", "-p", dir.path().string(), "-e", (dir / "error.log").string(), "-c",
                         (dir / "nginx.conf").string()});
  EXPECT_EQ(t.status, 0) << t.err << "\n" << adapted;

  // The adaptation kept every directive and only replaced addresses and paths.
  const auto original = config();
  const auto changed = parse_nginx(adapted);
  std::multiset<std::string> before, after;
  for (const char* name : {"proxy_next_upstream", "proxy_next_upstream_tries", "keepalive", "keepalive_timeout",
                           "client_max_body_size", "proxy_read_timeout", "location", "least_conn"}) {
    for (const NginxDirective* d : find_all(original, name)) before.insert(name + (d->args.empty() ? "" : " " + d->args[0]));
    for (const NginxDirective* d : find_all(changed, name)) after.insert(name + (d->args.empty() ? "" : " " + d->args[0]));
  }
  EXPECT_EQ(before, after);
  const NginxDirective* upstream = find_directive(find_directive(changed, "http")->block, "upstream");
  ASSERT_NE(upstream, nullptr);
  EXPECT_EQ(find_all(upstream->block, "server").size(), 3u);
}

TEST(Nginx, RefusesAConfigurationWithAnUnknownDirective) {
  // The check above means something only if nginx -t does fail on a broken file.
  ASSERT_TRUE(fs::exists(kNginx));
  ScratchDir dir("nginx-bad");
  const LocalNginx local{dir.path(), free_port(), {free_port()}};
  std::string adapted = adapt_nginx_config(slurp(source_path("docker/nginx.conf")), local);
  adapted.insert(adapted.rfind('}'), "    no_such_directive on;\n");
  spill(dir / "nginx.conf", adapted);
  const Outcome t = run({kNginx, "-t", "-p", dir.path().string(), "-e", (dir / "error.log").string(), "-c",
                         (dir / "nginx.conf").string()});
  EXPECT_NE(t.status, 0);
  EXPECT_NE(t.err.find("no_such_directive"), std::string::npos) << t.err;
}

TEST(Nginx, RetriesEveryFailureOnAnotherReplicaIncludingPosts) {
  const auto conf = config();
  const NginxDirective& next = only(conf, "proxy_next_upstream");
  const std::set<std::string> conditions(next.args.begin(), next.args.end());
  for (const char* c : {"error", "timeout", "http_502", "http_503", "http_504", "non_idempotent"})
    EXPECT_TRUE(conditions.count(c)) << c;
  // A 500 is the same answer everywhere (the reconstruction is deterministic): not retried.
  EXPECT_FALSE(conditions.count("http_500"));
  // Retrying needs the whole body at hand.
  for (const NginxDirective* d : find_all(conf, "proxy_request_buffering")) EXPECT_NE(d->args.at(0), "off");
  // Keep-alive to the replicas needs HTTP/1.1 without "Connection: close".
  EXPECT_EQ(only(conf, "proxy_http_version").args.at(0), "1.1");
  bool connection_cleared = false;
  for (const NginxDirective* d : find_all(conf, "proxy_set_header"))
    connection_cleared = connection_cleared || (d->args.size() == 2 && d->args[0] == "Connection" && d->args[1].empty());
  EXPECT_TRUE(connection_cleared);
}

TEST(Nginx, LimitsFitTheDaemonsSettings) {
  const auto conf = config();
  // The same body limit as the replicas.
  EXPECT_EQ(nginx_size(only(conf, "client_max_body_size").args.at(0)), compose_setting("CONNECT2D_MAX_BODY_BYTES"));
  // Idle upstream connections are closed by nginx before the daemon closes them, and nginx does
  // not plan more requests on one connection than the daemon serves.
  const NginxDirective* upstream = find_directive(find_directive(conf, "http")->block, "upstream");
  ASSERT_NE(upstream, nullptr);
  ASSERT_NE(find_directive(upstream->block, "keepalive"), nullptr);
  const NginxDirective* idle = find_directive(upstream->block, "keepalive_timeout");
  ASSERT_NE(idle, nullptr);
  EXPECT_LT(duration_seconds(idle->args.at(0)), static_cast<double>(compose_setting("CONNECT2D_KEEP_ALIVE_TIMEOUT")));
  const NginxDirective* requests = find_directive(upstream->block, "keepalive_requests");
  ASSERT_NE(requests, nullptr);
  EXPECT_LE(std::stoll(requests->args.at(0)), compose_setting("CONNECT2D_KEEP_ALIVE_MAX_COUNT"));
  // No more tries than replicas.
  const int replicas = load_yaml(source_path("docker/compose.yaml")).at(0)["services"]["connect2d"]["deploy"]["replicas"].as<int>();
  EXPECT_LE(std::stoi(only(conf, "proxy_next_upstream_tries").args.at(0)), replicas);
}

TEST(Nginx, KeepsTheReplicasMetricsInternal) {
  const auto conf = config();
  const NginxDirective* server = find_directive(find_directive(conf, "http")->block, "server");
  ASSERT_NE(server, nullptr);
  const NginxDirective* metrics = find_directive(server->block, "location", "=");
  bool found = false;
  for (const NginxDirective& d : server->block) {
    if (d.name == "location" && d.args.size() == 2 && d.args[0] == "=" && d.args[1] == "/metrics") {
      found = true;
      const NginxDirective* r = find_directive(d.block, "return");
      ASSERT_NE(r, nullptr);
      EXPECT_EQ(r->args.at(0), "404");
      EXPECT_EQ(find_directive(d.block, "proxy_pass"), nullptr);
    }
  }
  EXPECT_TRUE(found && metrics != nullptr);
}

}  // namespace
}  // namespace connect2d::deploy_test
