// docker/compose.yaml and docker/k8s/*.yaml: they parse, and agree with each other, with the image
// (port, user, health check, image name) and with the daemon (variable names, drain timeout
// below every grace period, probe paths).
#include <algorithm>
#include <regex>
#include <set>

#include <sstream>

#include <gtest/gtest.h>

#include "dockerfile.hpp"
#include "nginx_config.hpp"

namespace connect2d::deploy_test {
namespace {

std::map<std::string, std::string> image_environment() {
  const Dockerfile d = load_dockerfile();
  std::map<std::string, std::string> env;
  if (d.stages.empty()) return env;
  for (const auto& [name, value] : Dockerfile::environment(d.stages.back())) env[name] = value;
  return env;
}

std::string image_user_id() {
  const Dockerfile d = load_dockerfile();
  const std::string user = d.stages.empty() ? "" : d.stages.back().last("USER");
  return user.substr(0, user.find(':'));
}

// The one document of `file` in docker/k8s of this kind.
YAML::Node k8s(const std::string& file, const std::string& kind) {
  for (const YAML::Node& doc : load_yaml(source_path("docker/k8s/" + file)))
    if (doc["kind"] && doc["kind"].as<std::string>() == kind) return doc;
  ADD_FAILURE() << "no " << kind << " in docker/k8s/" << file;
  return YAML::Node();
}

bool labels_match(const YAML::Node& selector, const YAML::Node& labels) {
  if (!selector.IsMap() || selector.size() == 0) return false;
  for (const auto& kv : selector) {
    const std::string key = kv.first.as<std::string>();
    if (!labels[key] || labels[key].as<std::string>() != kv.second.as<std::string>()) return false;
  }
  return true;
}

// name -> value of a container's env list; entries with valueFrom map to "".
std::map<std::string, std::string> container_env(const YAML::Node& container) {
  std::map<std::string, std::string> env;
  for (const YAML::Node& e : container["env"])
    env[e["name"].as<std::string>()] = e["value"] ? e["value"].as<std::string>() : "";
  return env;
}

void expect_locked_down(const YAML::Node& pod, const std::string& what, const std::string& image = image_name()) {
  SCOPED_TRACE(what);
  const YAML::Node pod_security = pod["securityContext"];
  ASSERT_TRUE(pod_security.IsMap());
  EXPECT_TRUE(pod_security["runAsNonRoot"].as<bool>());
  EXPECT_EQ(pod_security["runAsUser"].as<std::string>(), image_user_id());
  EXPECT_FALSE(pod["automountServiceAccountToken"].as<bool>(true));
  for (const YAML::Node& c : pod["containers"]) {
    const YAML::Node s = c["securityContext"];
    ASSERT_TRUE(s.IsMap());
    EXPECT_FALSE(s["allowPrivilegeEscalation"].as<bool>(true));
    EXPECT_TRUE(s["readOnlyRootFilesystem"].as<bool>(false));
    EXPECT_FALSE(s["privileged"].as<bool>(false));
    std::vector<std::string> dropped;
    for (const YAML::Node& cap : s["capabilities"]["drop"]) dropped.push_back(cap.as<std::string>());
    EXPECT_EQ(dropped, std::vector<std::string>{"ALL"});
    EXPECT_FALSE(s["capabilities"]["add"]);
    EXPECT_EQ(c["image"].as<std::string>(), image);
    // Requests and limits for CPU and memory (the autoscaler needs the CPU request).
    for (const char* kind : {"requests", "limits"})
      for (const char* resource : {"cpu", "memory"})
        EXPECT_TRUE(c["resources"][kind][resource]) << kind << "." << resource;
  }
}

// ---- docker/compose.yaml

TEST(Compose, ReplicatesTheDaemonBehindNginx) {
  const auto docs = load_yaml(source_path("docker/compose.yaml"));
  ASSERT_EQ(docs.size(), 1u);
  const YAML::Node services = docs[0]["services"];
  ASSERT_TRUE(services.IsMap());
  const YAML::Node daemon = services["connect2d"];
  const YAML::Node proxy = services["proxy"];
  ASSERT_TRUE(daemon.IsMap());
  ASSERT_TRUE(proxy.IsMap());

  EXPECT_EQ(daemon["image"].as<std::string>(), image_name());
  EXPECT_GE(daemon["deploy"]["replicas"].as<int>(), 2);
  const fs::path context = source_path("docker") / daemon["build"]["context"].as<std::string>();
  EXPECT_TRUE(fs::exists(context / daemon["build"]["dockerfile"].as<std::string>()));
  // Only nginx is published; the replicas are reachable on the compose network only.
  EXPECT_FALSE(daemon["ports"]);
  const auto image_env = image_environment();
  ASSERT_TRUE(image_env.count("CONNECT2D_PORT"));
  const std::string port = image_env.at("CONNECT2D_PORT");
  EXPECT_EQ(daemon["expose"][0].as<std::string>(), port);

  // The daemons' health check is the image's, as one command line: podman-compose 1.0.3 cannot
  // start replicas whose check is a ["CMD", ...] list (it edits the list in place).
  const Dockerfile d = load_dockerfile();
  ASSERT_TRUE(daemon["healthcheck"]["test"].IsScalar());
  std::istringstream line(daemon["healthcheck"]["test"].as<std::string>());
  std::vector<std::string> test;
  for (std::string word; line >> word;) test.push_back(word);
  EXPECT_EQ(test, parse_healthcheck(d.stages.back().last("HEALTHCHECK")).command);
  EXPECT_TRUE(proxy["healthcheck"]["test"].IsScalar());

  // nginx: the mounted configuration is docker/nginx.conf, its listen port the published one,
  // its upstream the replicas' service name and port, and it starts once they are healthy.
  bool mounted = false;
  for (const YAML::Node& v : proxy["volumes"]) {
    const std::string volume = v.as<std::string>();
    if (volume.rfind("./nginx.conf:/etc/nginx/nginx.conf", 0) == 0) mounted = true;
  }
  EXPECT_TRUE(mounted);
  EXPECT_EQ(proxy["depends_on"]["connect2d"]["condition"].as<std::string>(), "service_healthy");
  const auto conf = parse_nginx(slurp(source_path("docker/nginx.conf")));
  const NginxDirective* http = find_directive(conf, "http");
  ASSERT_NE(http, nullptr);
  const NginxDirective* listen = find_all(http->block, "listen").at(0);
  const std::string published = proxy["ports"][0].as<std::string>();
  EXPECT_EQ(published.substr(published.rfind(':') + 1), listen->args.at(0));
  const NginxDirective* upstream = find_directive(http->block, "upstream");
  ASSERT_NE(upstream, nullptr);
  const NginxDirective* server = find_directive(upstream->block, "server");
  ASSERT_NE(server, nullptr);
  EXPECT_EQ(server->args.at(0), "connect2d:" + port);
  EXPECT_TRUE(proxy["healthcheck"]["test"]);
}

TEST(Compose, DaemonSettingsAreKnownAndDrainEndsBeforeTheGracePeriod) {
  const auto settings = daemon_settings(CONNECT2D_SERVER_BINARY);
  ASSERT_FALSE(settings.empty());
  const YAML::Node daemon = load_yaml(source_path("docker/compose.yaml")).at(0)["services"]["connect2d"];
  auto env = image_environment();
  for (const auto& kv : daemon["environment"]) {
    const std::string name = kv.first.as<std::string>();
    EXPECT_TRUE(settings.count(name)) << name << " is not a daemon setting";
    env[name] = kv.second.as<std::string>();
  }
  ASSERT_TRUE(env.count("CONNECT2D_DRAIN_TIMEOUT"));
  const double drain = std::stod(env["CONNECT2D_DRAIN_TIMEOUT"]);
  EXPECT_GT(duration_seconds(daemon["stop_grace_period"].as<std::string>()), drain);
}

// ---- docker/k8s

TEST(Kubernetes, EveryManifestHasAKindAndAName) {
  std::set<std::string> kinds;
  for (const auto& entry : fs::directory_iterator(source_path("docker/k8s"))) {
    for (const YAML::Node& doc : load_yaml(entry.path())) {
      ASSERT_TRUE(doc.IsMap()) << entry.path();
      ASSERT_TRUE(doc["apiVersion"]) << entry.path();
      ASSERT_TRUE(doc["kind"]) << entry.path();
      kinds.insert(doc["apiVersion"].as<std::string>() + " " + doc["kind"].as<std::string>());
      if (doc["kind"].as<std::string>() != "Kustomization") {
        EXPECT_TRUE(doc["metadata"]["name"]) << entry.path();
      }
    }
  }
  for (const char* needed : {"apps/v1 Deployment", "v1 Service", "autoscaling/v2 HorizontalPodAutoscaler",
                             "policy/v1 PodDisruptionBudget", "batch/v1 Job"})
    EXPECT_TRUE(kinds.count(needed)) << needed;
  // kubectl apply -k: every resource listed exists.
  for (const YAML::Node& r : load_yaml(source_path("docker/k8s/kustomization.yaml")).at(0)["resources"])
    EXPECT_TRUE(fs::exists(source_path("docker/k8s/" + r.as<std::string>()))) << r.as<std::string>();
}

TEST(Kubernetes, DeploymentProbesPortsAndSecurity) {
  const YAML::Node deployment = k8s("deployment.yaml", "Deployment");
  const YAML::Node pod = deployment["spec"]["template"]["spec"];
  const YAML::Node labels = deployment["spec"]["template"]["metadata"]["labels"];
  EXPECT_TRUE(labels_match(deployment["spec"]["selector"]["matchLabels"], labels));
  ASSERT_EQ(pod["containers"].size(), 1u);
  const YAML::Node c = pod["containers"][0];
  expect_locked_down(pod, "deployment");

  const auto env = container_env(c);
  const auto image_env = image_environment();
  ASSERT_TRUE(env.count("CONNECT2D_PORT"));
  EXPECT_EQ(env.at("CONNECT2D_PORT"), image_env.at("CONNECT2D_PORT"));
  EXPECT_EQ(env.at("CONNECT2D_HOST"), "0.0.0.0");
  ASSERT_EQ(c["ports"].size(), 1u);
  EXPECT_EQ(c["ports"][0]["containerPort"].as<std::string>(), env.at("CONNECT2D_PORT"));
  const std::string port_name = c["ports"][0]["name"].as<std::string>();

  EXPECT_EQ(c["readinessProbe"]["httpGet"]["path"].as<std::string>(), "/readyz");
  EXPECT_EQ(c["livenessProbe"]["httpGet"]["path"].as<std::string>(), "/healthz");
  EXPECT_EQ(c["readinessProbe"]["httpGet"]["port"].as<std::string>(), port_name);
  EXPECT_EQ(c["livenessProbe"]["httpGet"]["port"].as<std::string>(), port_name);

  // Grace period > preStop pause + drain timeout: the drain completes before SIGKILL.
  double pause = 0;
  if (c["lifecycle"]["preStop"]) {
    const auto command = c["lifecycle"]["preStop"]["exec"]["command"].as<std::vector<std::string>>();
    ASSERT_EQ(command.size(), 2u);
    EXPECT_EQ(command[0], "sleep");
    pause = std::stod(command[1]);
  }
  const std::string drain = env.count("CONNECT2D_DRAIN_TIMEOUT") ? env.at("CONNECT2D_DRAIN_TIMEOUT")
                                                                  : image_env.at("CONNECT2D_DRAIN_TIMEOUT");
  EXPECT_GT(pod["terminationGracePeriodSeconds"].as<double>(), pause + std::stod(drain));

  // The Service selects these pods and targets the named port.
  const YAML::Node service = k8s("service.yaml", "Service");
  EXPECT_TRUE(labels_match(service["spec"]["selector"], labels));
  EXPECT_EQ(service["spec"]["ports"][0]["targetPort"].as<std::string>(), port_name);
}

TEST(Kubernetes, EnvironmentNamesAreTheDaemons) {
  const auto settings = daemon_settings(CONNECT2D_SERVER_BINARY);
  ASSERT_FALSE(settings.empty());
  const YAML::Node c = k8s("deployment.yaml", "Deployment")["spec"]["template"]["spec"]["containers"][0];
  ASSERT_TRUE(c["env"].IsSequence());
  for (const auto& [name, value] : container_env(c)) EXPECT_TRUE(settings.count(name)) << name;
  // Nothing from a ConfigMap whose names this test could not see.
  EXPECT_FALSE(c["envFrom"]);
  // The body limit nginx enforces in compose is the one the pods get.
  const auto env = container_env(c);
  if (env.count("CONNECT2D_MAX_BODY_BYTES")) {
    const auto conf = parse_nginx(slurp(source_path("docker/nginx.conf")));
    const auto sizes = find_all(conf, "client_max_body_size");
    ASSERT_EQ(sizes.size(), 1u);
    EXPECT_EQ(nginx_size(sizes[0]->args.at(0)), std::stoll(env.at("CONNECT2D_MAX_BODY_BYTES")));
  }
}

TEST(Kubernetes, AutoscalerAndDisruptionBudgetTargetTheDeployment) {
  const YAML::Node deployment = k8s("deployment.yaml", "Deployment");
  const YAML::Node labels = deployment["spec"]["template"]["metadata"]["labels"];
  const YAML::Node hpa = k8s("hpa.yaml", "HorizontalPodAutoscaler");
  EXPECT_EQ(hpa["spec"]["scaleTargetRef"]["kind"].as<std::string>(), "Deployment");
  EXPECT_EQ(hpa["spec"]["scaleTargetRef"]["name"].as<std::string>(), deployment["metadata"]["name"].as<std::string>());
  EXPECT_GE(hpa["spec"]["minReplicas"].as<int>(), 2);
  EXPECT_GT(hpa["spec"]["maxReplicas"].as<int>(), hpa["spec"]["minReplicas"].as<int>());
  ASSERT_EQ(hpa["spec"]["metrics"].size(), 1u);
  const YAML::Node metric = hpa["spec"]["metrics"][0];
  EXPECT_EQ(metric["type"].as<std::string>(), "Resource");
  EXPECT_EQ(metric["resource"]["name"].as<std::string>(), "cpu");
  EXPECT_EQ(metric["resource"]["target"]["type"].as<std::string>(), "Utilization");

  const YAML::Node pdb = k8s("pdb.yaml", "PodDisruptionBudget");
  EXPECT_TRUE(labels_match(pdb["spec"]["selector"]["matchLabels"], labels));
  // With at least two pods, one may go at a time and one always serves.
  EXPECT_TRUE(pdb["spec"]["maxUnavailable"] || pdb["spec"]["minAvailable"]);
}

TEST(Kubernetes, VideoJobSplitsTheVideoByFrameRange) {
  const YAML::Node job = k8s("video-job.yaml", "Job");
  const YAML::Node spec = job["spec"];
  EXPECT_EQ(spec["completionMode"].as<std::string>(), "Indexed");
  const int completions = spec["completions"].as<int>();
  EXPECT_GE(completions, 2);
  EXPECT_LE(spec["parallelism"].as<int>(), completions);
  const YAML::Node pod = spec["template"]["spec"];
  EXPECT_EQ(pod["restartPolicy"].as<std::string>(), "Never");
  // The video image (the Dockerfile's stage "video"), with the video program and its libraries.
  expect_locked_down(pod, "video job", "connect2d-video:" + std::string(CONNECT2D_VERSION));
  ASSERT_EQ(pod["containers"].size(), 1u);
  const YAML::Node c = pod["containers"][0];
  const auto env = container_env(c);
  ASSERT_TRUE(env.count("PARTS"));
  EXPECT_EQ(std::stoi(env.at("PARTS")), completions);
  for (const char* name : {"VIDEO", "TOTAL_FRAMES", "OUT_DIR", "THREADS"}) EXPECT_TRUE(env.count(name)) << name;
  const std::string script = c["args"][0].as<std::string>();
  for (const char* word : {"JOB_COMPLETION_INDEX", "connect2d video", "--start", "--end", "--out"})
    EXPECT_NE(script.find(word), std::string::npos) << word;
  // Output and input on volumes (the root file system is read-only), each mount backed by a volume.
  std::set<std::string> volumes;
  for (const YAML::Node& v : pod["volumes"]) volumes.insert(v["name"].as<std::string>());
  std::set<std::string> mounts;
  for (const YAML::Node& m : c["volumeMounts"]) {
    EXPECT_TRUE(volumes.count(m["name"].as<std::string>())) << m["name"].as<std::string>();
    mounts.insert(m["mountPath"].as<std::string>());
  }
  EXPECT_TRUE(mounts.count(env.at("OUT_DIR")));
  EXPECT_TRUE(mounts.count(fs::path(env.at("VIDEO")).parent_path().string()));
}

}  // namespace
}  // namespace connect2d::deploy_test
