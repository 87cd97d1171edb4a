// Scaling benchmark: bare triangulation versus end-to-end reconstruction, per engine and workload,
// with per-stage times and peak memory per point. A plain binary rather than a Google Benchmark
// target because peak memory has to be measured in a fresh child process per configuration.
//
// The baseline is a bare CGAL triangulation of the same points (bare_cgal.hpp), timed in the same
// run: reconstruct() with the cgal engine is compared with it, and so is our own triangulation
// stage.
//
// Usage: connect2d_bench [--max N] [--repeat R] [--quick] [--workloads LIST] [--engines LIST]
//                        [--json FILE]
#include <malloc.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bare_cgal.hpp"
#include "connect2d/delaunay.hpp"
#include "connect2d/reconstruct.hpp"
#include "connect2d/testing/shapes.hpp"

namespace {

using connect2d::DelaunayEngine;
using connect2d::Point;
using connect2d::StageTimes;
namespace testing = connect2d::testing;

struct Args {
  std::size_t min_n = 0;
  std::size_t max_n = 1000000;
  std::optional<int> repeat;
  bool quick = false;
  std::string json;
  std::vector<std::string> workloads = {"curve", "uniform", "fan", "band"};
  std::vector<std::string> engines = {"subdiv2d", "cgal", "auto"};
  // --write-points WORKLOAD N FILE: only write that workload's points to FILE ("x y" lines).
  std::vector<std::string> write_points;
};

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::size_t from = 0;
  while (from <= text.size()) {
    const std::size_t comma = std::min(text.find(',', from), text.size());
    if (comma > from) out.push_back(text.substr(from, comma - from));
    from = comma + 1;
  }
  return out;
}

constexpr const char* kUsage =
    "usage: connect2d_bench [--min N] [--max N] [--repeat R] [--quick] [--workloads curve,uniform,fan,band]\n"
    "                       [--engines subdiv2d,cgal,auto] [--json FILE]\n"
    "       connect2d_bench --write-points WORKLOAD N FILE\n";

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr, "connect2d_bench: %s\n%s", why, kUsage);
  std::exit(2);
}

Args parse_args(int argc, char** argv) {
  Args args;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(("missing value for " + a).c_str());
      return argv[++i];
    };
    if (a == "--min") {
      args.min_n = static_cast<std::size_t>(std::strtod(value().c_str(), nullptr));  // accepts 1e6
    } else if (a == "--max") {
      const double v = std::strtod(value().c_str(), nullptr);  // accepts 1e6
      if (!(v >= 3)) usage("--max must be at least 3");
      args.max_n = static_cast<std::size_t>(v);
    } else if (a == "--repeat") {
      const int r = std::atoi(value().c_str());
      if (r < 1) usage("--repeat must be at least 1");
      args.repeat = r;
    } else if (a == "--quick") {
      args.quick = true;
    } else if (a == "--json") {
      args.json = value();
    } else if (a == "--write-points") {
      for (int k = 0; k < 3; ++k) args.write_points.push_back(value());
      const std::string& w = args.write_points[0];
      if (w != "curve" && w != "uniform" && w != "fan" && w != "band") usage(("unknown workload " + w).c_str());
    } else if (a == "--workloads") {
      args.workloads = split_list(value());
      for (const std::string& w : args.workloads) {
        if (w != "curve" && w != "uniform" && w != "fan" && w != "band") usage(("unknown workload " + w).c_str());
      }
    } else if (a == "--engines") {
      args.engines = split_list(value());
      for (const std::string& e : args.engines) {
        if (e != "subdiv2d" && e != "cgal" && e != "auto") usage(("unknown engine " + e).c_str());
      }
    } else if (a == "--help" || a == "-h") {
      usage("help");
    } else {
      usage(("unknown argument " + a).c_str());
    }
  }
  if (args.quick) args.max_n = std::min<std::size_t>(args.max_n, 100000);
  if (args.min_n > args.max_n) usage("--min must not exceed --max");
  return args;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// One line, no table separators: OpenCV's messages end in a newline.
std::string one_line(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
    if (c == '|') c = '/';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

struct Workload {
  std::string name;
  std::vector<Point> points;
  std::optional<testing::Sample> truth;  // for the curve workload
};

Workload make_workload(const std::string& name, std::size_t n) {
  Workload w;
  w.name = name;
  if (name == "curve") {
    w.truth = testing::dense_curve(n, 1);
    w.points = w.truth->points;
  } else if (name == "band") {
    // A wavy closed curve (radius 100 +- 12) with every point moved by up to 0.01: from about 100k
    // points the noise exceeds the spacing and the samples form a band, where many points need
    // the repair stage's insertions.
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> jitter(-0.01, 0.01);
    const double pi = std::acos(-1.0);
    for (std::size_t i = 0; i < n; ++i) {
      const double a = 2 * pi * static_cast<double>(i) / static_cast<double>(n);
      const double r = 100 + 12 * std::sin(5 * a);
      w.points.push_back({r * std::cos(a) + jitter(rng), r * std::sin(a) + jitter(rng)});
    }
    std::shuffle(w.points.begin(), w.points.end(), rng);
  } else if (name == "fan") {
    // n - 1 collinear points in shuffled order and one apex: the triangulation is a fan, and any
    // stage that walks the collinear run point by point turns quadratic.
    std::vector<connect2d::Index> order(n - 1);
    for (std::size_t i = 0; i + 1 < n; ++i) order[i] = static_cast<connect2d::Index>(i);
    std::mt19937_64 rng(3);
    std::shuffle(order.begin(), order.end(), rng);
    for (connect2d::Index i : order) w.points.push_back({static_cast<double>(i), 0.0});
    w.points.push_back({static_cast<double>(n) / 2, 1.0});
  } else {
    w.points = testing::uniform_random(n, 2);
  }
  return w;
}

struct Memory {
  bool ok = false;
  std::string error;
  double bytes_per_point = NAN;
  long long peak_bytes = 0;
};

long long resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  long long size = 0;
  long long resident = 0;
  statm >> size >> resident;
  return resident * static_cast<long long>(sysconf(_SC_PAGESIZE));
}

// Runs one reconstruct() in a forked child: its peak RSS (ru_maxrss) minus its RSS before the run
// is what the reconstruction itself needed. Also the crash canary: a child killed by a signal is
// reported, and the parent does not time a configuration that crashes.
Memory measure_memory(const std::vector<Point>& points, const connect2d::Options& options) {
  Memory m;
  malloc_trim(0);  // so the child cannot reuse the parent's freed pages without its RSS growing
  int fds[2];
  if (pipe(fds) != 0) {
    m.error = std::string("pipe: ") + std::strerror(errno);
    return m;
  }
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0) {
    m.error = std::string("fork: ") + std::strerror(errno);
    close(fds[0]);
    close(fds[1]);
    return m;
  }
  if (pid == 0) {
    close(fds[0]);
    char buf[512];
    int len = 0;
    const long long before = resident_bytes();
    try {
      const connect2d::Result r = connect2d::reconstruct(points, options);
      rusage ru{};
      getrusage(RUSAGE_SELF, &ru);
      const long long peak = static_cast<long long>(ru.ru_maxrss) * 1024 - before;
      len = std::snprintf(buf, sizeof buf, "ok %lld %zu", peak, r.curves.size());
    } catch (const std::exception& e) {
      len = std::snprintf(buf, sizeof buf, "err %s", e.what());
    }
    if (len > 0) {
      const auto w = write(fds[1], buf, static_cast<std::size_t>(std::min<int>(len, sizeof buf - 1)));
      (void)w;
    }
    close(fds[1]);
    _exit(0);
  }
  close(fds[1]);
  std::string msg;
  char buf[512];
  for (;;) {
    const ssize_t got = read(fds[0], buf, sizeof buf);
    if (got <= 0) break;
    msg.append(buf, static_cast<std::size_t>(got));
  }
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) {
    m.error =
        "crashed: signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
    return m;
  }
  if (msg.rfind("ok ", 0) == 0) {
    m.ok = true;
    m.peak_bytes = std::atoll(msg.c_str() + 3);
    m.bytes_per_point = static_cast<double>(m.peak_bytes) / static_cast<double>(points.size());
  } else if (msg.rfind("err ", 0) == 0) {
    m.error = one_line("failed: " + msg.substr(4));
  } else {
    m.error = "child exited with status " + std::to_string(WEXITSTATUS(status)) + " and no report";
  }
  return m;
}

struct Row {
  std::string workload;
  std::size_t n = 0;
  std::string engine;  // requested
  std::string used;    // stats.engine
  std::string fallback_reason;
  std::string delaunay_error;
  std::string reconstruct_error;
  std::string note;  // why a configuration was skipped
  int repeats = 0;
  double bare_cgal_ms = NAN;    // the baseline: CGAL alone on the same points, median
  double delaunay_ms = NAN;     // bare delaunay(), median
  double reconstruct_ms = NAN;  // wall time of reconstruct(), median
  StageTimes stages;            // per-stage medians from stats.times
  Memory memory;
  std::size_t curves = 0;
  std::size_t uncovered = 0;
  std::size_t duplicates = 0;
  std::optional<testing::EdgeComparison> truth;

  bool delaunay_ok() const { return delaunay_error.empty() && note.empty(); }
  bool reconstruct_ok() const {
    return reconstruct_error.empty() && note.empty() && !std::isnan(reconstruct_ms);
  }
  double after_triangulation_ms() const {
    return stages.boundary_complex_ms + stages.enclosing_boundary_ms + stages.inflate_ms +
           stages.sculpture_ms + stages.refine_ms;
  }
};

// The baseline, timed in the same run as the configurations compared with it.
double time_bare_cgal(const Workload& w, int repeats) {
  if (!connect2d::bench::bare_cgal_available()) return NAN;
  std::vector<double> times;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    const std::size_t faces = connect2d::bench::bare_cgal_triangulation(w.points);
    times.push_back(ms_since(start));
    if (faces == 0) return NAN;
  }
  return median(times);
}

Row run_config(const Workload& w, DelaunayEngine engine, int repeats) {
  Row row;
  row.workload = w.name;
  row.n = w.points.size();
  row.engine = engine == DelaunayEngine::automatic ? "auto" : connect2d::to_string(engine);
  row.repeats = repeats;
  if (!connect2d::engine_available(engine)) {
    row.note = "unavailable in this build";
    return row;
  }

  std::vector<double> dt;
  for (int r = 0; r < repeats; ++r) {
    connect2d::DelaunayOptions dopt;
    dopt.engine = engine;
    const auto start = std::chrono::steady_clock::now();
    try {
      const connect2d::DelaunayResult d = connect2d::delaunay(w.points, dopt);
      dt.push_back(ms_since(start));
    } catch (const connect2d::Error& e) {
      row.delaunay_error = one_line(std::string("failed: ") + e.what());
      break;
    }
  }
  row.delaunay_ms = median(dt);
  if (!row.delaunay_error.empty()) {
    row.reconstruct_error = "not run: triangulation failed";
    return row;
  }

  connect2d::Options opt;
  opt.delaunay = engine;
  row.memory = measure_memory(w.points, opt);
  if (!row.memory.ok) {
    row.reconstruct_error = row.memory.error;
    return row;
  }

  // One untimed run on the smaller sizes: the first run after the fork pays for page faults on
  // pages the child shared copy-on-write, which at a few milliseconds per run skews the median.
  if (w.points.size() <= 100000) {
    try {
      (void)connect2d::reconstruct(w.points, opt);
    } catch (const connect2d::Error&) {
    }
  }
  std::vector<double> wall, tri, bc, enc, infl, sculpt, repair, total;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    try {
      const connect2d::Result res = connect2d::reconstruct(w.points, opt);
      wall.push_back(ms_since(start));
      const StageTimes& t = res.stats.times;
      tri.push_back(t.delaunay_ms);
      bc.push_back(t.boundary_complex_ms);
      enc.push_back(t.enclosing_boundary_ms);
      infl.push_back(t.inflate_ms);
      sculpt.push_back(t.sculpture_ms);
      repair.push_back(t.refine_ms);
      total.push_back(t.total_ms);
      if (r == 0) {
        row.used = connect2d::to_string(res.stats.engine);
        row.fallback_reason = res.stats.fallback_reason;
        row.curves = res.curves.size();
        row.uncovered = res.uncovered.size();
        row.duplicates = res.duplicates.size();
        if (w.truth) row.truth = testing::compare_to_ground_truth(*w.truth, res);
      }
    } catch (const connect2d::Error& e) {
      row.reconstruct_error = one_line(std::string("failed: ") + e.what());
      break;
    }
  }
  row.reconstruct_ms = median(wall);
  row.stages = {median(tri), median(bc), median(enc), median(infl), median(sculpt), median(repair), median(total)};
  return row;
}

std::string fmt(double v, int digits = 1) {
  if (std::isnan(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string fmt_ms(double v) {
  if (std::isnan(v)) return "-";
  return fmt(v, v < 10 ? 2 : v < 100 ? 1 : 0);
}

std::string fmt_n(std::size_t n) {
  if (n >= 1000000 && n % 1000000 == 0) return std::to_string(n / 1000000) + "M";
  if (n >= 1000 && n % 1000 == 0) return std::to_string(n / 1000) + "k";
  return std::to_string(n);
}

std::string truth_cell(const Row& r) {
  if (!r.truth) return "-";
  if (r.truth->exact()) return "exact";
  return "recall " + fmt(100 * r.truth->recall(), 2) + "%, +" + std::to_string(r.truth->extra);
}

void print_table(const std::vector<Row>& rows) {
  std::printf(
      "| workload | n | engine | used | bare CGAL ms | delaunay() ms | reconstruct ms | DT | BC0 | B_e | "
      "inflate | sculpture | repair | peak B/pt | curves | uncovered | ground truth |\n");
  std::printf("|---|---:|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n");
  for (const Row& r : rows) {
    std::printf("| %s | %s | %s | ", r.workload.c_str(), fmt_n(r.n).c_str(), r.engine.c_str());
    if (!r.note.empty()) {
      std::printf("skipped: %s | | | | | | | | | | | | | |\n", r.note.c_str());
      continue;
    }
    const std::string dcell = r.delaunay_error.empty() ? fmt_ms(r.delaunay_ms) : r.delaunay_error;
    if (!r.reconstruct_ok()) {
      std::printf("- | %s | %s | %s | | | | | | | | | | |\n", fmt_ms(r.bare_cgal_ms).c_str(), dcell.c_str(),
                  r.reconstruct_error.c_str());
      continue;
    }
    std::printf("%s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %zu | %zu | %s |\n", r.used.c_str(),
                fmt_ms(r.bare_cgal_ms).c_str(), dcell.c_str(), fmt_ms(r.reconstruct_ms).c_str(), fmt_ms(r.stages.delaunay_ms).c_str(),
                fmt_ms(r.stages.boundary_complex_ms).c_str(), fmt_ms(r.stages.enclosing_boundary_ms).c_str(),
                fmt_ms(r.stages.inflate_ms).c_str(), fmt_ms(r.stages.sculpture_ms).c_str(),
                fmt_ms(r.stages.refine_ms).c_str(),
                fmt(r.memory.bytes_per_point, 0).c_str(), r.curves, r.uncovered, truth_cell(r).c_str());
  }
}

const Row* find_row(const std::vector<Row>& rows, const std::string& workload, std::size_t n,
                    const std::string& engine) {
  for (const Row& r : rows) {
    if (r.workload == workload && r.n == n && r.engine == engine) return &r;
  }
  return nullptr;
}

double ratio(double num, double den) {
  return std::isnan(num) || std::isnan(den) || den <= 0 ? NAN : num / den;
}

std::string ratio_cell(double v) {
  return fmt(v, 2);
}

struct StageRatios {
  std::string workload;
  std::size_t n = 0;
  double reconstruct_over_bare_cgal = NAN;      // end-to-end reconstruct() (cgal) over the bare CGAL baseline
  double delaunay_over_bare_cgal = NAN;         // our triangulation stage, delaunay() (cgal), over the baseline
  double after_over_bare_cgal = NAN;            // the stages after the triangulation (cgal) over the baseline
  double reconstruct_over_delaunay_cgal = NAN;  // end-to-end reconstruct() over bare delaunay(), cgal
  double after_over_dt_subdiv2d = NAN;          // stages after triangulation over triangulation, subdiv2d
  double after_over_dt_cgal = NAN;
};

struct Scaling {
  std::string workload;
  std::string engine;
  double delaunay = NAN;  // time(1M) / time(100k)
  double reconstruct = NAN;
};

std::vector<StageRatios> stage_ratios(const std::vector<Row>& rows, const std::vector<std::string>& workloads,
                                      const std::vector<std::size_t>& sizes) {
  std::vector<StageRatios> out;
  for (const std::string& w : workloads) {
    for (std::size_t n : sizes) {
      StageRatios r;
      r.workload = w;
      r.n = n;
      if (const Row* c = find_row(rows, w, n, "cgal"); c && c->reconstruct_ok()) {
        if (c->delaunay_ok()) r.reconstruct_over_delaunay_cgal = ratio(c->reconstruct_ms, c->delaunay_ms);
        r.reconstruct_over_bare_cgal = ratio(c->reconstruct_ms, c->bare_cgal_ms);
        if (c->delaunay_ok()) r.delaunay_over_bare_cgal = ratio(c->delaunay_ms, c->bare_cgal_ms);
        r.after_over_bare_cgal = ratio(c->after_triangulation_ms(), c->bare_cgal_ms);
        r.after_over_dt_cgal = ratio(c->after_triangulation_ms(), c->stages.delaunay_ms);
      }
      if (const Row* s = find_row(rows, w, n, "subdiv2d"); s && s->reconstruct_ok()) {
        r.after_over_dt_subdiv2d = ratio(s->after_triangulation_ms(), s->stages.delaunay_ms);
      }
      out.push_back(r);
    }
  }
  return out;
}

std::vector<Scaling> scaling(const std::vector<Row>& rows, const std::vector<std::string>& workloads) {
  std::vector<Scaling> out;
  for (const std::string& w : workloads) {
    for (const std::string e : {"subdiv2d", "cgal", "auto"}) {
      const Row* big = find_row(rows, w, 1000000, e);
      const Row* small = find_row(rows, w, 100000, e);
      if (!big || !small) continue;
      Scaling s;
      s.workload = w;
      s.engine = e;
      if (big->delaunay_ok() && small->delaunay_ok())
        s.delaunay = ratio(big->delaunay_ms, small->delaunay_ms);
      if (big->reconstruct_ok() && small->reconstruct_ok()) {
        s.reconstruct = ratio(big->reconstruct_ms, small->reconstruct_ms);
      }
      out.push_back(s);
    }
  }
  return out;
}

void print_ratios(const std::vector<StageRatios>& stages, const std::vector<Scaling>& scale) {
  std::printf(
      "\nRatios, cgal engine, against the bare CGAL triangulation of the same points timed in the same run:\n"
      "end-to-end reconstruct(), our triangulation stage delaunay() (duplicates, copy, checks, canonical\n"
      "flips) and the stages after it (BC0 + B_e + inflate + sculpture + repair, from stats.times); then\n"
      "end-to-end over delaunay(), and the stages after the triangulation over the triangulation stage\n\n");
  std::printf(
      "| workload | n | reconstruct/bare CGAL | delaunay()/bare CGAL | after-DT/bare CGAL | "
      "reconstruct/delaunay() | after-DT/DT (subdiv2d) | after-DT/DT (cgal) |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const StageRatios& r : stages) {
    std::printf("| %s | %s | %s | %s | %s | %s | %s | %s |\n", r.workload.c_str(), fmt_n(r.n).c_str(),
                ratio_cell(r.reconstruct_over_bare_cgal).c_str(), ratio_cell(r.delaunay_over_bare_cgal).c_str(),
                ratio_cell(r.after_over_bare_cgal).c_str(), ratio_cell(r.reconstruct_over_delaunay_cgal).c_str(),
                ratio_cell(r.after_over_dt_subdiv2d).c_str(), ratio_cell(r.after_over_dt_cgal).c_str());
  }
  if (scale.empty()) return;
  std::printf(
      "\ntime(1M) / time(100k): 10x the points (n log n predicts ~12); `auto` compares whatever engine it\n"
      "used at each size\n\n");
  std::printf("| workload | engine | delaunay() | reconstruct |\n|---|---|---:|---:|\n");
  for (const Scaling& s : scale) {
    std::printf("| %s | %s | %s | %s |\n", s.workload.c_str(), s.engine.c_str(),
                ratio_cell(s.delaunay).c_str(), ratio_cell(s.reconstruct).c_str());
  }
}

nlohmann::json to_json(const Row& r) {
  auto num = [](double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); };
  nlohmann::json j = {{"workload", r.workload}, {"n", r.n}, {"engine", r.engine}, {"repeats", r.repeats}};
  if (!r.note.empty()) {
    j["skipped"] = r.note;
    return j;
  }
  j["engine_used"] = r.used.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.used);
  j["fallback_reason"] = r.fallback_reason;
  j["bare_cgal_ms"] = num(r.bare_cgal_ms);
  j["delaunay_ms"] = num(r.delaunay_ms);
  if (!r.delaunay_error.empty()) j["delaunay_error"] = r.delaunay_error;
  if (!r.reconstruct_error.empty()) j["reconstruct_error"] = r.reconstruct_error;
  j["reconstruct_ms"] = num(r.reconstruct_ms);
  j["stages_ms"] = {{"delaunay", num(r.stages.delaunay_ms)},
                    {"boundary_complex", num(r.stages.boundary_complex_ms)},
                    {"enclosing_boundary", num(r.stages.enclosing_boundary_ms)},
                    {"inflate", num(r.stages.inflate_ms)},
                    {"sculpture", num(r.stages.sculpture_ms)},
                    {"repair", num(r.stages.refine_ms)},
                    {"total", num(r.stages.total_ms)}};
  j["peak_bytes"] = r.memory.ok ? nlohmann::json(r.memory.peak_bytes) : nlohmann::json(nullptr);
  j["peak_bytes_per_point"] = r.memory.ok ? num(r.memory.bytes_per_point) : nlohmann::json(nullptr);
  j["curves"] = r.curves;
  j["uncovered"] = r.uncovered;
  j["duplicates"] = r.duplicates;
  if (r.truth) {
    j["ground_truth"] = {
        {"exact", r.truth->exact()}, {"recall", r.truth->recall()}, {"extra_edges", r.truth->extra}};
  }
  return j;
}

}  // namespace

// The points of a workload as a text file, for whole-process comparisons (scripts/bench-whole.sh).
int write_points(const std::vector<std::string>& what) {
  const double n = std::strtod(what[1].c_str(), nullptr);
  if (!(n >= 3)) usage("--write-points: N must be at least 3");
  const Workload w = make_workload(what[0], static_cast<std::size_t>(n));
  std::FILE* f = std::fopen(what[2].c_str(), "w");
  if (f == nullptr) {
    std::fprintf(stderr, "connect2d_bench: cannot write %s\n", what[2].c_str());
    return 1;
  }
  for (const Point& p : w.points) std::fprintf(f, "%.17g %.17g\n", p.x, p.y);
  return std::fclose(f) == 0 ? 0 : 1;
}

int main(int argc, char** argv) {
  const Args args = parse_args(argc, argv);
  if (!args.write_points.empty()) return write_points(args.write_points);
  // As connect2d and connect2d-video run (keep_freed_memory in client/entry.hpp): buffers freed
  // by one stage are reused by the next instead of being faulted in afresh.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  const std::vector<std::size_t> all_sizes = {1000, 10000, 100000, 300000, 1000000};
  std::vector<std::size_t> sizes;
  for (std::size_t n : all_sizes) {
    if (n >= args.min_n && n <= args.max_n) sizes.push_back(n);
  }
  if (sizes.empty() || sizes.back() < args.max_n) {
    if (std::find(all_sizes.begin(), all_sizes.end(), args.max_n) == all_sizes.end())
      sizes.push_back(args.max_n);
  }
  const std::vector<std::string>& workloads = args.workloads;
  std::vector<DelaunayEngine> engines;
  for (const std::string& e : args.engines) {
    engines.push_back(e == "subdiv2d" ? DelaunayEngine::subdiv2d
                      : e == "cgal"   ? DelaunayEngine::cgal
                                      : DelaunayEngine::automatic);
  }

  std::printf("# connect2d_bench\n\n");
  std::printf(
      "workloads: curve = testing::dense_curve(n, 1) (jittered samples of a smooth blob, shuffled); "
      "uniform = testing::uniform_random(n, 2) in the unit square; fan = n - 1 shuffled collinear points and one "
      "apex; band = a wavy curve of radius 100 with every point moved by up to 0.01 (a band from about 100k)\n");
  std::printf(
      "times: median over repeats (5 for n <= 10k, 3 above, unless --repeat); bare CGAL = "
      "CGAL::Delaunay_triangulation_2<Epick> built by one range insert of the points as Point_2 (the baseline, "
      "timed in the same run); stage columns from Result::stats.times; peak B/pt from one reconstruct() in a "
      "forked child; glibc's allocator set as the command-line programs set it (blocks up to 32 MiB from the heap, "
      "256 MiB kept after free)\n\n");

  const auto start = std::chrono::steady_clock::now();
  std::vector<Row> rows;
  for (const std::string& wname : workloads) {
    for (std::size_t n : sizes) {
      const Workload w = make_workload(wname, n);
      const int repeats = args.repeat ? *args.repeat : (n <= 10000 ? 5 : 3);
      const double bare_cgal_ms = time_bare_cgal(w, repeats);
      for (DelaunayEngine e : engines) {
        const bool subdiv2d_skipped =
            (wname == "uniform" && n >= 1000000) || (wname == "fan" && n > 10000) || (wname == "band" && n > 10000);
        if (e == DelaunayEngine::subdiv2d && subdiv2d_skipped) {
          Row skipped;
          skipped.workload = wname;
          skipped.n = n;
          skipped.engine = "subdiv2d";
          skipped.note = wname == "uniform" ? "subdiv2d not run on uniform 1M" : "subdiv2d not run on " + wname + " above 10k";
          rows.push_back(skipped);
          continue;
        }
        const auto t0 = std::chrono::steady_clock::now();
        rows.push_back(run_config(w, e, repeats));
        rows.back().bare_cgal_ms = bare_cgal_ms;
        std::fprintf(stderr, "  %s n=%zu %s: %.1f s\n", wname.c_str(), n, rows.back().engine.c_str(),
                     ms_since(t0) / 1000);
      }
    }
  }
  print_table(rows);
  std::printf("\nEngine notes (stats.fallback_reason):\n\n");
  for (const Row& r : rows) {
    if (!r.fallback_reason.empty()) {
      std::printf("- %s %s %s (used %s): %s\n", r.workload.c_str(), fmt_n(r.n).c_str(), r.engine.c_str(),
                  r.used.c_str(), r.fallback_reason.c_str());
    }
  }
  const std::vector<StageRatios> ratios = stage_ratios(rows, workloads, sizes);
  const std::vector<Scaling> scale = scaling(rows, workloads);
  print_ratios(ratios, scale);
  const double total_s = ms_since(start) / 1000;
  std::printf("\ntotal benchmark time: %.1f s\n", total_s);

  if (!args.json.empty()) {
    nlohmann::json out = {{"sizes", sizes}, {"total_seconds", total_s}, {"rows", nlohmann::json::array()}};
    auto num = [](double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); };
    for (const Row& r : rows) out["rows"].push_back(to_json(r));
    out["ratios"] = nlohmann::json::array();
    for (const StageRatios& r : ratios) {
      out["ratios"].push_back(
          {{"workload", r.workload},
           {"n", r.n},
           {"reconstruct_over_bare_cgal", num(r.reconstruct_over_bare_cgal)},
           {"delaunay_over_bare_cgal", num(r.delaunay_over_bare_cgal)},
           {"after_triangulation_over_bare_cgal", num(r.after_over_bare_cgal)},
           {"reconstruct_over_delaunay_cgal", num(r.reconstruct_over_delaunay_cgal)},
           {"after_triangulation_over_triangulation_subdiv2d", num(r.after_over_dt_subdiv2d)},
           {"after_triangulation_over_triangulation_cgal", num(r.after_over_dt_cgal)}});
    }
    out["scaling_1m_over_100k"] = nlohmann::json::array();
    for (const Scaling& sc : scale) {
      out["scaling_1m_over_100k"].push_back({{"workload", sc.workload},
                                             {"engine", sc.engine},
                                             {"delaunay", num(sc.delaunay)},
                                             {"reconstruct", num(sc.reconstruct)}});
    }
    std::ofstream f(args.json);
    if (!f) {
      std::fprintf(stderr, "connect2d_bench: cannot write %s\n", args.json.c_str());
      return 1;
    }
    f << out.dump(2) << "\n";
  }
  return 0;
}
