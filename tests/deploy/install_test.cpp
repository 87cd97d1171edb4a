// The programs as the image gets them, installed by scripts/install.sh (as the Dockerfile does)
// into a scratch prefix: what is installed, that docker/runtime-packages.txt and
// docker/video-packages.txt cover every library they load (the picture decoders opened at run time
// included) and that the stand-in for Mesa's GLX driver replaces nothing they load, that the daemon runs with the environment the Dockerfile, compose and Kubernetes give
// it, that the image's health check command tells a live daemon from a dead one, and that the
// video Job's parts cover a video's frames exactly once.
#include <algorithm>
#include <cstdlib>
#include <deque>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <httplib.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "connect2d/testing/daemon.hpp"
#include "dockerfile.hpp"

namespace connect2d::deploy_test {
namespace {

using connect2d::testing::Daemon;

class Installed : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    prefix_ = std::make_unique<ScratchDir>("prefix");
    const Outcome install = run({source_path("scripts/install.sh").string(), prefix_->path().string(), CONNECT2D_BUILD_DIR});
    install_log_ = install.out + install.err;
    installed_ = install.status == 0;
  }
  static void TearDownTestSuite() { prefix_.reset(); }
  void SetUp() override { ASSERT_TRUE(installed_) << "scripts/install.sh failed:\n" << install_log_; }

  static fs::path prefix() { return prefix_->path(); }
  static std::string bin(const std::string& program) { return (prefix() / "bin" / program).string(); }

  static std::unique_ptr<ScratchDir> prefix_;
  static bool installed_;
  static std::string install_log_;
};

std::unique_ptr<ScratchDir> Installed::prefix_;
bool Installed::installed_ = false;
std::string Installed::install_log_;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

std::map<std::string, std::string> image_environment() {
  std::map<std::string, std::string> env;
  for (const auto& [name, value] : Dockerfile::environment(load_dockerfile().stages.back())) env[name] = value;
  return env;
}

std::vector<std::string> assignments(const std::map<std::string, std::string>& env) {
  std::vector<std::string> out;
  for (const auto& [name, value] : env) out.push_back(name + "=" + value);
  return out;
}

TEST_F(Installed, ProgramsAndDocumentationOnlyWithoutBuildTreePaths) {
  for (const char* program : {"connect2d-server", "connect2d", "connect2d-video"}) {
    ASSERT_TRUE(fs::exists(bin(program))) << program;
    const Outcome version = run({bin(program), "--version"});
    EXPECT_EQ(version.status, 0) << program;
    EXPECT_NE(version.out.find(CONNECT2D_VERSION), std::string::npos) << version.out;
    // Nothing may point into the build tree: the image has none.
    const Outcome dynamic = run({"readelf", "-d", bin(program)});
    ASSERT_EQ(dynamic.status, 0) << dynamic.err;
    EXPECT_EQ(dynamic.out.find("RPATH"), std::string::npos) << dynamic.out;
    EXPECT_EQ(dynamic.out.find("RUNPATH"), std::string::npos) << dynamic.out;
  }
  EXPECT_TRUE(fs::exists(prefix() / "share/doc/connect2d/README.md"));
  EXPECT_TRUE(fs::exists(prefix() / "share/doc/connect2d/algorithm.md"));
  for (const auto& entry : fs::recursive_directory_iterator(prefix())) {
    if (!entry.is_regular_file()) continue;
    const std::string relative = fs::relative(entry.path(), prefix()).string();
    EXPECT_TRUE(relative.rfind("bin/", 0) == 0 || relative.rfind("share/doc/connect2d/", 0) == 0) << relative;
  }
}

// ---- runtime packages

// The paths under which dpkg may know a library: Debian 12 merges /lib into /usr/lib, so a file
// the loader finds in /lib may be registered under /usr/lib, and a symlink under its own name.
std::vector<std::string> dpkg_candidates(const std::string& path) {
  std::vector<std::string> out;
  auto add = [&](const std::string& p) {
    out.push_back(p);
    if (p.rfind("/usr/", 0) == 0) out.push_back(p.substr(4));
    else out.push_back("/usr" + p);
  };
  add(path);
  std::error_code ec;
  const fs::path real = fs::canonical(path, ec);
  if (!ec && real.string() != path) add(real.string());
  return out;
}

// Library name -> resolved path, for every library `binary` loads (directly or not).
std::map<std::string, std::string> loaded_libraries(const std::string& binary) {
  const Outcome ldd = run({"ldd", binary});
  EXPECT_EQ(ldd.status, 0) << ldd.err;
  EXPECT_EQ(ldd.out.find("not found"), std::string::npos) << ldd.out;
  std::map<std::string, std::string> libraries;
  const std::regex arrow(R"(^\s*(\S+) => (/\S+))");
  const std::regex loader(R"(^\s*(/\S+) \()");
  for (const std::string& line : lines_of(ldd.out)) {
    std::smatch m;
    if (std::regex_search(line, m, arrow)) libraries[m[1]] = m[2];
    else if (std::regex_search(line, m, loader)) libraries[fs::path(m[1].str()).filename().string()] = m[1];
  }
  return libraries;
}

std::set<std::string> needed_libraries(const std::string& binary) {
  const Outcome dynamic = run({"readelf", "-d", binary});
  EXPECT_EQ(dynamic.status, 0) << dynamic.err;
  std::set<std::string> needed;
  const std::regex entry(R"(\(NEEDED\).*\[(.+)\])");
  for (const std::string& line : lines_of(dynamic.out)) {
    std::smatch m;
    if (std::regex_search(line, m, entry)) needed.insert(m[1]);
  }
  return needed;
}

// Path -> package, for all the paths at once (one dpkg call).
std::map<std::string, std::string> owners(const std::vector<std::string>& paths) {
  std::vector<std::string> argv = {"dpkg", "-S"};
  argv.insert(argv.end(), paths.begin(), paths.end());
  const Outcome s = run(argv);  // non-zero as soon as one candidate is unknown, which is expected
  std::map<std::string, std::string> owner;
  for (const std::string& line : lines_of(s.out)) {
    const auto sep = line.find(": /");
    if (sep == std::string::npos) continue;
    std::string package = line.substr(0, sep);
    package = package.substr(0, package.find(':'));  // "libc6:amd64" -> "libc6"
    if (package.find(',') != std::string::npos) continue;  // a directory shared by packages
    owner[line.substr(sep + 2)] = package;
  }
  return owner;
}

// Every installed package the given ones depend on, recursively (Depends and Pre-Depends, every
// alternative that is installed, virtual packages through their installed providers).
std::set<std::string> dependency_closure(const std::set<std::string>& roots) {
  const Outcome q = run({"dpkg-query", "-W", "-f", "${Package}\t${Depends}, ${Pre-Depends}\t${Provides}\n"});
  EXPECT_EQ(q.status, 0) << q.err;
  std::map<std::string, std::vector<std::string>> depends;
  std::map<std::string, std::vector<std::string>> providers;
  const std::regex name(R"(^\s*([a-z0-9][a-z0-9+.-]*))");
  auto names = [&](const std::string& field, char separator) {
    std::vector<std::string> out;
    std::istringstream parts(field);
    for (std::string part; std::getline(parts, part, separator);) {
      std::istringstream alternatives(part);
      for (std::string alternative; std::getline(alternatives, alternative, '|');) {
        std::smatch m;
        if (std::regex_search(alternative, m, name)) out.push_back(m[1]);
      }
    }
    return out;
  };
  for (const std::string& line : lines_of(q.out)) {
    const auto tab1 = line.find('\t');
    const auto tab2 = line.find('\t', tab1 + 1);
    const std::string package = line.substr(0, tab1);
    depends[package] = names(line.substr(tab1 + 1, tab2 - tab1 - 1), ',');
    for (const std::string& virtual_name : names(line.substr(tab2 + 1), ',')) providers[virtual_name].push_back(package);
  }
  std::set<std::string> closure;
  std::deque<std::string> queue(roots.begin(), roots.end());
  while (!queue.empty()) {
    const std::string p = queue.front();
    queue.pop_front();
    if (!closure.insert(p).second) continue;
    for (const std::string& d : depends[p]) {
      if (depends.count(d)) queue.push_back(d);
      for (const std::string& provider : providers[d]) queue.push_back(provider);
    }
  }
  return closure;
}

// The packages of a list file (one a line, # comments), checked for form.
std::set<std::string> package_list(const std::string& file) {
  std::set<std::string> listed;
  for (const std::string& line : lines_of(slurp(source_path(file)))) {
    if (line[0] == '#') continue;
    EXPECT_EQ(line.find_first_of(" \t"), std::string::npos) << file << ": one package a line: '" << line << "'";
    EXPECT_FALSE(line.size() > 4 && line.compare(line.size() - 4, 4, "-dev") == 0) << line << " is a -dev package";
    EXPECT_TRUE(listed.insert(line).second) << line << " is listed twice in " << file;
  }
  EXPECT_FALSE(listed.empty()) << file;
  return listed;
}

// The files mapped into a running process (/proc/PID/maps) that are shared libraries.
std::map<std::string, std::string> mapped_libraries(pid_t pid) {
  std::map<std::string, std::string> libraries;
  for (const std::string& line : lines_of(slurp("/proc/" + std::to_string(pid) + "/maps"))) {
    const auto slash = line.find('/');
    if (slash == std::string::npos) continue;
    const std::string path = line.substr(slash);
    if (path.find(".so") != std::string::npos) libraries[fs::path(path).filename().string()] = path;
  }
  return libraries;
}

// One picture of every accepted format.
std::vector<std::pair<std::string, std::string>> pictures_of_every_format() {
  cv::Mat picture(64, 80, CV_8UC3, cv::Scalar(20, 20, 20));
  cv::circle(picture, {40, 32}, 20, cv::Scalar(230, 230, 230), cv::FILLED);
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [extension, type] : std::vector<std::pair<std::string, std::string>>{
           {".png", "image/png"}, {".jpg", "image/jpeg"}, {".bmp", "image/bmp"},
           {".tiff", "image/tiff"}, {".webp", "image/webp"}}) {
    std::vector<unsigned char> bytes;
    EXPECT_TRUE(cv::imencode(extension, picture, bytes)) << extension;
    out.emplace_back(type, std::string(bytes.begin(), bytes.end()));
  }
  return out;
}

// What the installed daemon has loaded once it has decoded a picture of every format: the
// decoders are opened with dlopen(), so ldd does not see them.
std::map<std::string, std::string> daemon_libraries_after_decoding(const std::string& server) {
  Daemon d(server, {}, assignments(image_environment()));
  httplib::Client client("127.0.0.1", d.port());
  for (const auto& [type, bytes] : pictures_of_every_format()) {
    const auto r = client.Post("/v1/reconstruct/image", bytes, type);
    EXPECT_TRUE(r && r->status == 200) << type << ": " << (r ? r->body : "no answer");
  }
  auto libraries = mapped_libraries(d.pid());
  EXPECT_EQ(d.terminate(), 0) << d.log();
  return libraries;
}

// Whether docker/<list> (with the lists it builds on) covers the libraries `programs` load: the
// package of every library they need directly is listed, every listed package provides one of
// them, and every library loaded indirectly comes with the listed packages' dependencies.
void expect_list_covers(const std::set<std::string>& base, const std::string& list,
                        const std::map<std::string, std::string>& library_paths,
                        const std::set<std::string>& direct) {
  SCOPED_TRACE(list);
  const std::set<std::string> own = package_list(list);
  std::set<std::string> listed = base;
  listed.insert(own.begin(), own.end());
  std::vector<std::string> candidates;
  for (const auto& [library, path] : library_paths)
    for (const std::string& c : dpkg_candidates(path)) candidates.push_back(c);
  const auto owner = owners(candidates);
  auto package_of = [&](const std::string& library) -> std::string {
    const auto it = library_paths.find(library);
    if (it == library_paths.end()) return {};
    for (const std::string& c : dpkg_candidates(it->second))
      if (owner.count(c)) return owner.at(c);
    return {};
  };
  std::set<std::string> used;
  for (const std::string& library : direct) {
    const std::string package = package_of(library);
    ASSERT_FALSE(package.empty()) << library << " belongs to no Debian package";
    EXPECT_TRUE(listed.count(package)) << library << " comes from " << package << ", which " << list
                                       << " does not list";
    used.insert(package);
  }
  // Nothing listed that the programs do not load themselves (apt brings the rest).
  for (const std::string& p : own) EXPECT_TRUE(used.count(p)) << p << " provides none of the libraries the programs need";
  const std::set<std::string> closure = dependency_closure(listed);
  for (const auto& [library, path] : library_paths) {
    const std::string package = package_of(library);
    ASSERT_FALSE(package.empty()) << library << " (" << path << ") belongs to no Debian package";
    EXPECT_TRUE(closure.count(package)) << library << " comes from " << package << ", which no listed package depends on";
  }
  std::cout << list << ": " << own.size() << " listed, covering " << direct.size() << " direct and "
            << library_paths.size() << " loaded libraries (" << closure.size() << " packages with their dependencies)"
            << std::endl;
}

TEST_F(Installed, RuntimePackageListsCoverEveryLibraryTheProgramsLoad) {
  if (!CONNECT2D_BUILT_AS_IMAGE) {
    GTEST_SKIP() << "the image is built with the release preset; this build (other type or sanitizers) "
                    "links other libraries";
  }
  // The runtime image: the daemon and connect2d, with the decoders the daemon opens.
  std::map<std::string, std::string> runtime;
  std::set<std::string> runtime_direct;
  for (const char* program : {"connect2d-server", "connect2d"}) {
    const auto loaded = loaded_libraries(bin(program));
    runtime.insert(loaded.begin(), loaded.end());
    for (const std::string& n : needed_libraries(bin(program))) runtime_direct.insert(n);
  }
  // The decoders are opened by soname (CONNECT2D_CODEC_SONAMES): the libraries themselves count as
  // direct dependencies, what they bring with them as indirect ones.
  const auto mapped = daemon_libraries_after_decoding(bin("connect2d-server"));
  std::istringstream sonames(CONNECT2D_CODEC_SONAMES);
  for (std::string soname; sonames >> soname;) {
    bool opened = false;
    for (const auto& [file, path] : mapped) {
      if (file.rfind(soname, 0) != 0) continue;
      opened = true;
      runtime[soname] = path;
      runtime_direct.insert(soname);
    }
    EXPECT_TRUE(opened) << soname << " was not opened by decoding a picture of every format";
  }
  for (const auto& [file, path] : mapped) runtime.insert({file, path});
  expect_list_covers({}, "docker/runtime-packages.txt", runtime, runtime_direct);

  // The video image: the runtime list and the video list, for connect2d-video.
  expect_list_covers(package_list("docker/runtime-packages.txt"), "docker/video-packages.txt",
                     loaded_libraries(bin("connect2d-video")), needed_libraries(bin("connect2d-video")));
}

// docker/no-gl-driver stands in for packages (Provides:) so that apt does not install them: none of
// their files may be a library the daemon or connect2d loads, at start or once it has decoded.
TEST_F(Installed, TheStandInPackageReplacesOnlyPackagesNoProgramLoads) {
  if (!CONNECT2D_BUILT_AS_IMAGE) GTEST_SKIP() << "other builds link other libraries";
  std::vector<std::string> provided;
  for (const std::string& line : lines_of(slurp(source_path("docker/no-gl-driver/DEBIAN/control")))) {
    if (line.rfind("Provides:", 0) != 0) continue;
    std::istringstream names(line.substr(9));
    for (std::string name; std::getline(names, name, ',');) {
      name.erase(0, name.find_first_not_of(' '));
      provided.push_back(name);
    }
  }
  ASSERT_FALSE(provided.empty());
  std::set<std::string> loaded;
  for (const char* program : {"connect2d-server", "connect2d"})
    for (const auto& [library, path] : loaded_libraries(bin(program)))
      for (const std::string& c : dpkg_candidates(path)) loaded.insert(c);
  for (const auto& [library, path] : daemon_libraries_after_decoding(bin("connect2d-server")))
    for (const std::string& c : dpkg_candidates(path)) loaded.insert(c);
  for (const std::string& package : provided) {
    const Outcome files = run({"dpkg", "-L", package});
    ASSERT_EQ(files.status, 0) << package << " is not installed here, so the check cannot be made: " << files.err;
    std::size_t libraries = 0;
    for (const std::string& file : lines_of(files.out)) {
      if (file.find(".so") == std::string::npos) continue;
      ++libraries;
      EXPECT_FALSE(loaded.count(file)) << package << "'s " << file << " is loaded, so it cannot be left out";
    }
    EXPECT_GT(libraries, 0u) << package << " has no library: the check would prove nothing";
  }
}

// Start-up: OpenCV's video I/O loads about 250 libraries (GStreamer, FFmpeg, GDAL) and its image
// codecs about 140 (GDAL); linked, they made every command, the health check included, take
// 0.3-0.6 s and 75 MB. Only connect2d-video, which `connect2d video` runs, may load them at start;
// the others open the image codecs when they first decode a picture (scripts/bench-startup.sh
// measures the times).
TEST_F(Installed, OnlyTheVideoProgramLoadsCodecsAtStartUp) {
  for (const char* program : {"connect2d-server", "connect2d"}) {
    const auto loaded = loaded_libraries(bin(program));
    EXPECT_LT(loaded.size(), 40u) << program;
    for (const auto& [library, path] : loaded) {
      for (const char* heavy : {"libopencv_videoio", "libopencv_imgcodecs", "libgdal", "libgst", "libavcodec"})
        EXPECT_NE(library.rfind(heavy, 0), 0u) << program << " loads " << path;
    }
  }
  const auto video = loaded_libraries(bin("connect2d-video"));
  EXPECT_TRUE(std::any_of(video.begin(), video.end(),
                          [](const auto& entry) { return entry.first.find("libopencv_videoio") == 0; }));
  // The installed connect2d finds the video program next to itself.
  const Outcome help = run({bin("connect2d"), "video", "--help"});
  EXPECT_EQ(help.status, 0) << help.err;
  EXPECT_NE(help.out.find("usage: connect2d video"), std::string::npos) << help.out;
}

// ---- environment and health check

TEST_F(Installed, DaemonRunsWithTheEnvironmentOfTheImageComposeAndKubernetes) {
  // The image's environment (the Daemon helper's --host/--port flags win over HOST and PORT).
  auto env = image_environment();
  ASSERT_EQ(env["CONNECT2D_LOG_FORMAT"], "json");
  {
    Daemon d(bin("connect2d-server"), {}, assignments(env));
    const auto lines = lines_of(d.log());
    ASSERT_FALSE(lines.empty());
    for (const std::string& line : lines) EXPECT_TRUE(nlohmann::json::accept(line)) << "not a JSON log line: " << line;
    EXPECT_EQ(d.terminate(), 0) << d.log();
  }
  // compose.yaml's additions, then the Deployment's literal values (valueFrom entries resolve to
  // numbers in a cluster; CONNECT2D_THREADS comes from the CPU limit).
  for (const auto& kv : load_yaml(source_path("docker/compose.yaml")).at(0)["services"]["connect2d"]["environment"])
    env[kv.first.as<std::string>()] = kv.second.as<std::string>();
  {
    Daemon d(bin("connect2d-server"), {}, assignments(env));
    EXPECT_EQ(d.terminate(), 0) << d.log();
  }
  auto k8s_env = image_environment();
  for (const YAML::Node& doc : load_yaml(source_path("docker/k8s/deployment.yaml")))
    for (const YAML::Node& e : doc["spec"]["template"]["spec"]["containers"][0]["env"])
      if (e["value"]) k8s_env[e["name"].as<std::string>()] = e["value"].as<std::string>();
  k8s_env["CONNECT2D_THREADS"] = "2";
  {
    Daemon d(bin("connect2d-server"), {}, assignments(k8s_env));
    EXPECT_EQ(d.terminate(), 0) << d.log();
  }
  // The daemon does check what it reads: a value it cannot use stops it (exit status 2).
  auto bad = env;
  bad["CONNECT2D_DRAIN_TIMEOUT"] = "soon";
  EXPECT_THROW(Daemon(bin("connect2d-server"), {}, assignments(bad)), std::runtime_error);
}

TEST_F(Installed, HealthCheckCommandPassesOnlyWhileTheDaemonServes) {
  const Healthcheck h = parse_healthcheck(load_dockerfile().stages.back().last("HEALTHCHECK"));
  ASSERT_FALSE(h.command.empty());
  Daemon d(bin("connect2d-server"), {}, assignments(image_environment()));
  // The image's command, on this daemon's port; the program from the prefix (on PATH in the image).
  std::vector<std::string> command = h.command;
  command[0] = bin(command[0]);
  const std::string from = ":" + image_environment()["CONNECT2D_PORT"];
  bool replaced = false;
  for (std::string& word : command) {
    const auto at = word.find("http://127.0.0.1" + from);
    if (at != std::string::npos) {
      word = "http://127.0.0.1:" + std::to_string(d.port());
      replaced = true;
    }
  }
  ASSERT_TRUE(replaced);
  const Outcome live = run(command);
  EXPECT_EQ(live.status, 0) << live.out << live.err;
  d.kill();
  const Outcome dead = run(command);
  EXPECT_NE(dead.status, 0) << dead.out << dead.err;
  EXPECT_NE(dead.status, 2) << "usage error: " << dead.err;
}

// ---- the video Job

// A short video: a bright disc moving over a dark, slightly textured background.
void write_video(const std::string& path, int frames) {
  cv::VideoWriter writer(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25, {96, 72}, true);
  ASSERT_TRUE(writer.isOpened()) << "OpenCV cannot write " << path;
  for (int i = 0; i < frames; ++i) {
    cv::Mat frame(72, 96, CV_8UC3, cv::Scalar(30, 35, 40));
    for (int y = 0; y < 72; y += 8) cv::line(frame, {0, y}, {95, y}, cv::Scalar(38, 42, 48));
    cv::circle(frame, {20 + 2 * i, 36}, 12, cv::Scalar(220, 230, 240), cv::FILLED, cv::LINE_AA);
    writer.write(frame);
  }
}

std::vector<long long> frames_of(const std::string& ndjson) {
  std::vector<long long> frames;
  for (const std::string& line : lines_of(ndjson)) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_TRUE(j.contains("curves")) << line;
    frames.push_back(j.at("frame").get<long long>());
  }
  return frames;
}

TEST_F(Installed, VideoJobPartsCoverEveryFrameOnceInOrder) {
  YAML::Node container;
  int completions = 0;
  for (const YAML::Node& doc : load_yaml(source_path("docker/k8s/video-job.yaml"))) {
    container = doc["spec"]["template"]["spec"]["containers"][0];
    completions = doc["spec"]["completions"].as<int>();
  }
  const auto command = container["command"].as<std::vector<std::string>>();
  ASSERT_EQ(command.size(), 2u);
  const std::string script = container["args"][0].as<std::string>();

  ScratchDir dir("video-job");
  const int frames = 23;
  const std::string video = (dir / "video.avi").string();
  write_video(video, frames);
  // A video with fewer frames than parts too: some pods then have nothing to do.
  for (const int total : {frames, 3}) {
    SCOPED_TRACE("TOTAL_FRAMES=" + std::to_string(total));
    const fs::path out = dir / ("parts-" + std::to_string(total));
    fs::create_directories(out);
    for (int index = 0; index < completions; ++index) {
      const char* path = std::getenv("PATH");
      const Outcome pod = run({command[0], command[1], script},
                              {"JOB_COMPLETION_INDEX=" + std::to_string(index), "VIDEO=" + video,
                               "TOTAL_FRAMES=" + std::to_string(total), "PARTS=" + std::to_string(completions),
                               "OUT_DIR=" + out.string(), "THREADS=1",
                               "PATH=" + (prefix() / "bin").string() + ":" + (path ? path : "/usr/bin:/bin")});
      ASSERT_EQ(pod.status, 0) << "index " << index << ": " << pod.err;
    }
    // The parts and the background estimate they share; no .partial left behind.
    std::vector<fs::path> parts;
    for (const auto& entry : fs::directory_iterator(out)) {
      if (entry.path().filename() != "background.png") parts.push_back(entry.path());
    }
    std::sort(parts.begin(), parts.end());
    ASSERT_EQ(parts.size(), static_cast<std::size_t>(completions));
    EXPECT_TRUE(fs::exists(out / "background.png"));
    std::vector<long long> got;
    std::string joined;
    for (const fs::path& p : parts) {
      EXPECT_EQ(p.extension(), ".ndjson") << p;
      const std::string text = slurp(p);
      joined += text;
      for (long long f : frames_of(text)) got.push_back(f);
    }
    std::vector<long long> want(static_cast<std::size_t>(total));
    for (int f = 0; f < total; ++f) want[static_cast<std::size_t>(f)] = f;
    EXPECT_EQ(got, want);
    // The parts, started from the shared estimate, are the lines of one run that estimates it.
    const fs::path whole = dir / ("whole-" + std::to_string(total) + ".ndjson");
    const Outcome single = run({(prefix() / "bin" / "connect2d").string(), "video", video, "--out", whole.string(),
                                "--end", std::to_string(total), "--threads", "1", "--quiet"});
    ASSERT_EQ(single.status, 0) << single.err;
    EXPECT_EQ(joined, slurp(whole));
  }
}

}  // namespace
}  // namespace connect2d::deploy_test
