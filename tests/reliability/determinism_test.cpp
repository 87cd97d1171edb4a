// Determinism: with the timings left out, the same input gives the same bytes from repeated
// requests, from two daemon processes, from 1 and 4 worker threads under many concurrent requests,
// and from the command line, for points in both modes, with stages, as GeoJSON, and for pictures.
#include <atomic>
#include <thread>

#include <gtest/gtest.h>

#include "connect2d/testing/daemon.hpp"
#include "inputs.hpp"
#include "wire.hpp"

namespace connect2d::reliability {
namespace {

using testing::Daemon;

struct Input {
  std::string name;
  std::string target;        // path and query
  std::string content_type;
  std::string body;
  std::vector<std::string> cli;  // `connect2d` arguments before the file
  std::string suffix;            // of the file given to the command line
  bool compare_with_cli = true;  // one of the inputs the command line is run on (it starts slowly)
};

std::vector<std::vector<double>> two_clusters() {
  auto pts = flower(300, 3);
  for (const auto& p : flower(200, 4, 0.01, 1000)) pts.push_back(p);
  return pts;
}

std::vector<std::vector<double>> uniform(std::size_t n, std::uint64_t seed) {
  testing::Rng rng(seed);
  std::vector<std::vector<double>> pts;
  for (std::size_t i = 0; i < n; ++i) pts.push_back({rng.uniform(-50, 50), rng.uniform(-50, 50)});
  return pts;
}

const std::vector<Input>& inputs() {
  static const std::vector<Input> list = [] {
    std::vector<Input> v;
    auto points = [&](std::string name, std::string body, std::vector<std::string> flags, std::string query = "") {
      std::vector<std::string> cli = {"reconstruct", "--no-times"};
      cli.insert(cli.end(), flags.begin(), flags.end());
      v.push_back({std::move(name), "/v1/reconstruct" + query, "application/json", std::move(body), cli, ".json"});
    };
    points("flower", points_body(flower(400, 1)), {});
    points("flower_cgal_engine_size", points_body(flower(8000, 2)), {});
    v.back().compare_with_cli = false;
    points("subdiv2d_engine", points_body(flower(2000, 5), {{"delaunay", "subdiv2d"}}), {"--delaunay", "subdiv2d"});
    v.back().compare_with_cli = false;
    points("components", points_body(two_clusters(), {{"mode", "components"}}), {"--mode", "components"});
    points("stages", points_body(flower(500, 6), {{"stages", true}}), {"--stages"});
    points("uniform_random", points_body(uniform(3000, 7)), {});
    v.back().compare_with_cli = false;
    points("geojson", points_body(two_clusters(), {{"mode", "components"}}),
           {"--mode", "components", "--format", "geojson"}, "?format=geojson");
    {
      json xy = {{"x", json::array()}, {"y", json::array()}, {"options", {{"times", false}}}};
      for (const auto& p : flower(300, 8)) {
        xy["x"].push_back(p[0]);
        xy["y"].push_back(p[1]);
      }
      points("x_and_y_arrays", xy.dump(), {});
      v.back().compare_with_cli = false;
    }
    auto image = [&](std::string name, std::string bytes, std::string type, std::string suffix,
                     std::vector<std::string> flags, std::string query) {
      std::vector<std::string> cli = {"image", "--no-times"};
      cli.insert(cli.end(), flags.begin(), flags.end());
      v.push_back({std::move(name), "/v1/reconstruct/image?times=false" + query, std::move(type), std::move(bytes),
                   cli, std::move(suffix)});
    };
    const std::string png = encode(picture(320, 240), ".png");
    image("image_png", png, "image/png", ".png", {}, "");
    image("image_edges", png, "image/png", ".png", {"--method", "edges"}, "&method=edges");
    image("image_spacing_seed", png, "image/png", ".png", {"--spacing", "3", "--seed", "7"}, "&spacing=3&seed=7");
    image("image_jpeg", encode(picture(300, 200), ".jpg"), "image/jpeg", ".jpg", {}, "");
    v.back().compare_with_cli = false;
    return v;
  }();
  return list;
}

Answer ask(int port, const Input& in) {
  return round_trip(port, request("POST", in.target, in.body, {"Content-Type: " + in.content_type}));
}

// Every input's answer from one daemon, each checked to be a 200.
std::vector<std::string> answers(const Daemon& d) {
  std::vector<std::string> out;
  for (const Input& in : inputs()) {
    const Answer a = ask(d.port(), in);
    EXPECT_EQ(a.status, 200) << in.name << ": " << a.body.substr(0, 300);
    EXPECT_EQ(a.body.find("times_ms"), std::string::npos) << in.name;
    out.push_back(a.body);
  }
  return out;
}

TEST(Determinism, RepeatedRequestsGetTheSameBytes) {
  Daemon d(CONNECT2D_SERVER_BINARY, {"--threads", "2"});
  const auto first = answers(d);
  for (int round = 0; round < 2; ++round) {
    const auto again = answers(d);
    for (std::size_t i = 0; i < inputs().size(); ++i) EXPECT_EQ(again[i], first[i]) << inputs()[i].name;
  }
  // With times, the answers differ only in them; without, they are stable: the test above would
  // pass vacuously if the daemon ignored the option, so check that it does not.
  const Answer timed = round_trip(d.port(), post_json("/v1/reconstruct", points_body(flower(400, 1), {{"times", true}})));
  EXPECT_NE(timed.body.find("times_ms"), std::string::npos);
}

TEST(Determinism, TwoDaemonProcessesGiveTheSameBytes) {
  Daemon a(CONNECT2D_SERVER_BINARY, {"--threads", "2"});
  Daemon b(CONNECT2D_SERVER_BINARY, {"--threads", "2"});
  ASSERT_NE(a.pid(), b.pid());
  const auto from_a = answers(a);
  const auto from_b = answers(b);
  for (std::size_t i = 0; i < inputs().size(); ++i) EXPECT_EQ(from_a[i], from_b[i]) << inputs()[i].name;
}

TEST(Determinism, WorkerThreadsAndConcurrencyDoNotChangeTheBytes) {
  Daemon one(CONNECT2D_SERVER_BINARY, {"--threads", "1"});
  const auto expected = answers(one);
  Daemon four(CONNECT2D_SERVER_BINARY, {"--threads", "4", "--queue", "256"});
  // 12 clients at once, each going through every input from its own starting point, so that
  // different inputs are computed side by side on the four workers.
  constexpr int clients = 12;
  std::atomic<int> same{0};
  std::atomic<int> different{0};
  std::vector<std::string> first_mismatch(clients);
  std::vector<std::thread> threads;
  for (int id = 0; id < clients; ++id) {
    threads.emplace_back([&, id] {
      const std::size_t n = inputs().size();
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = (static_cast<std::size_t>(id) + k) % n;
        const Answer a = ask(four.port(), inputs()[i]);
        if (a.status == 200 && a.body == expected[i]) {
          ++same;
        } else {
          ++different;
          if (first_mismatch[static_cast<std::size_t>(id)].empty())
            first_mismatch[static_cast<std::size_t>(id)] = inputs()[i].name + ": " + std::to_string(a.status);
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(different.load(), 0);
  for (const auto& m : first_mismatch) EXPECT_EQ(m, "");
  EXPECT_EQ(same.load(), clients * static_cast<int>(inputs().size()));
}

TEST(Determinism, CommandLineAndDaemonGiveTheSameBytes) {
  Daemon d(CONNECT2D_SERVER_BINARY, {"--threads", "2"});
  // The command line runs for several inputs at once (its start-up is mostly loading libraries).
  const std::size_t n = inputs().size();
  std::vector<std::string> printed(n);
  std::vector<int> status(n, -1);
  std::vector<std::thread> runs;
  for (std::size_t i = 0; i < n; ++i) {
    runs.emplace_back([&, i] {
      const Input& in = inputs()[i];
      if (!in.compare_with_cli) return;
      const std::string path = temp_file(in.body, in.suffix);
      if (path.empty()) return;
      std::vector<std::string> argv = {CONNECT2D_CLI_BINARY};
      argv.insert(argv.end(), in.cli.begin(), in.cli.end());
      argv.push_back(path);
      printed[i] = run_program(argv, status[i]);
      std::remove(path.c_str());
    });
  }
  for (auto& t : runs) t.join();
  std::size_t compared = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Input& in = inputs()[i];
    if (!in.compare_with_cli) continue;
    ++compared;
    EXPECT_EQ(status[i], 0) << in.name;
    const Answer a = ask(d.port(), in);
    ASSERT_EQ(a.status, 200) << in.name << ": " << a.body.substr(0, 300);
    // The command line ends its output with a newline; otherwise the bytes are the same.
    EXPECT_EQ(printed[i], a.body + "\n") << in.name;
  }
  EXPECT_GE(compared, 6u);
}

}  // namespace
}  // namespace connect2d::reliability
