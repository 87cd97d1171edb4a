// Memory admission: requests reserve their estimated peak from the daemon's budget; what does not
// fit now gets 503, what could never fit gets 413, and the reservations are given back.
#include <future>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "test_support.hpp"

namespace connect2d::server::test {
namespace {

using namespace std::chrono_literals;

double reserved_bytes(const Running& s) {
  auto c = s.client();
  auto m = c.Get("/metrics");
  return m ? metric(m->body, "connect2d_memory_reserved_bytes") : -1;
}

TEST(Memory, ARequestOverTheWholeBudgetIs413) {
  Config cfg;
  cfg.max_memory = 1u << 20;  // 1 MiB: 4,096 points at 256 bytes each
  Running s(cfg);
  auto c = s.client();
  auto small = post_json(c, "/v1/reconstruct", points_body(circle(1000)));
  ASSERT_TRUE(small);
  EXPECT_EQ(small->status, 200);
  auto big = post_json(c, "/v1/reconstruct", points_body(circle(8000)));
  ASSERT_TRUE(big);
  expect_error(big, 413, "over_memory_budget");
  const json details = json::parse(big->body)["error"]["details"];
  EXPECT_EQ(details["estimated_bytes"], 8000 * 256);
  EXPECT_EQ(details["max_memory"], 1u << 20);
  // A picture is estimated from its header, before it is decoded.
  cv::Mat picture(600, 800, CV_8UC1, cv::Scalar(0));
  cv::circle(picture, {400, 300}, 200, cv::Scalar(255), cv::FILLED);
  std::vector<std::uint8_t> png;
  cv::imencode(".png", picture, png);
  auto image = c.Post("/v1/reconstruct/image", std::string(png.begin(), png.end()), "image/png");
  ASSERT_TRUE(image);
  expect_error(image, 413, "over_memory_budget");
  EXPECT_EQ(reserved_bytes(s), 0);
}

TEST(Memory, RequestsThatDoNotFitTogetherGet503UntilTheMemoryIsBack) {
  Config cfg;
  cfg.threads = 2;
  cfg.max_memory = 40u << 20;  // the slow request below reserves 36.6 MiB of it
  Running s(cfg);
  const std::size_t slow_points = 150000;
  const std::string slow_body = points_body(flower(slow_points));
  auto slow = std::async(std::launch::async, [&] {
    auto c = s.client();
    return post_json(c, "/v1/reconstruct", slow_body);
  });
  double held = 0;
  for (int i = 0; i < 4000 && held == 0; ++i) {
    held = reserved_bytes(s);
    if (held == 0) std::this_thread::sleep_for(2ms);
  }
  ASSERT_EQ(held, static_cast<double>(256 * slow_points));
  // 20,000 points more would go over the budget: refused at once, with a hint to retry.
  auto c = s.client();
  auto second = post_json(c, "/v1/reconstruct", points_body(circle(20000)));
  ASSERT_TRUE(second);
  expect_error(second, 503, "memory_busy");
  EXPECT_EQ(second->get_header_value("Retry-After"), "1");
  auto done = slow.get();
  ASSERT_TRUE(done);
  EXPECT_EQ(done->status, 200);
  EXPECT_EQ(reserved_bytes(s), 0);
  auto again = post_json(c, "/v1/reconstruct", points_body(circle(20000)));
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 200);
}

TEST(Memory, BudgetFlagAndDefault) {
  const auto parse = [](std::vector<std::string> args) { return parse_command_line(args, [](const char*) -> const char* { return nullptr; }).config; };
  EXPECT_FALSE(parse({}).max_memory.has_value());
  EXPECT_FALSE(parse({"--max-memory", "auto"}).max_memory.has_value());
  EXPECT_EQ(parse({"--max-memory", "0"}).max_memory, std::optional<std::uint64_t>(0));
  EXPECT_EQ(parse({"--max-memory=805306368"}).max_memory, std::optional<std::uint64_t>(805306368));
  EXPECT_THROW(parse({"--max-memory", "lots"}), ConfigError);
  EXPECT_THROW(parse({"--max-memory", "-1"}), ConfigError);
  // The budget the daemon runs with is on /metrics; "auto" outside a memory-limited cgroup is none
  // or 3/4 of the limit.
  Config cfg;
  cfg.max_memory = 123456789;
  Running s(cfg);
  auto c = s.client();
  auto m = c.Get("/metrics");
  ASSERT_TRUE(m);
  EXPECT_EQ(metric(m->body, "connect2d_memory_budget_bytes"), 123456789);
}

}  // namespace
}  // namespace connect2d::server::test
