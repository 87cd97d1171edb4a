// Endpoints, answers, authentication, CORS, concurrency, draining, metrics and logs of the server.
#include <atomic>
#include <cmath>
#include <future>
#include <set>

#include "connect2d/io/json.hpp"
#include "connect2d/io/points.hpp"
#include "connect2d/delaunay.hpp"
#include "connect2d/reconstruct.hpp"
#include "test_support.hpp"

namespace connect2d::server::test {
namespace {


TEST(Endpoints, HealthAndReadiness) {
  Running s;
  auto c = s.client();
  auto h = c.Get("/healthz");
  ASSERT_TRUE(h);
  EXPECT_EQ(h->status, 200);
  const json health = json::parse(h->body);
  EXPECT_EQ(health["status"], "ok");
  EXPECT_FALSE(health["version"].get<std::string>().empty());
  // The engines this build has: subdiv2d always, cgal unless built without it.
  std::vector<std::string> engines;
  for (DelaunayEngine e : {DelaunayEngine::subdiv2d, DelaunayEngine::cgal})
    if (engine_available(e)) engines.push_back(to_string(e));
  EXPECT_EQ(health["engines"], json(engines));
  EXPECT_EQ(health["engines"][0], "subdiv2d");
  auto r = c.Get("/readyz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(json::parse(r->body)["status"], "ready");
  auto head = c.Head("/healthz");
  ASSERT_TRUE(head);
  EXPECT_EQ(head->status, 200);
  EXPECT_TRUE(head->body.empty());
}

TEST(Endpoints, ReconstructAnswersWhatTheCommandLinePrints) {
  Running s;
  auto c = s.client();
  const auto pts = flower(200);
  const std::string body = points_body(pts);
  auto r = post_json(c, "/v1/reconstruct", body);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  json got = json::parse(r->body);

  // The same document io::to_json gives for the same points, times aside.
  const std::vector<Point> parsed = io::parse_points_json(body, "x");
  const Result direct = reconstruct(parsed);
  json want = io::to_json(parsed, direct, false);
  got["stats"].erase("times_ms");
  want["stats"].erase("times_ms");
  EXPECT_EQ(got, want);
  ASSERT_EQ(got["curves"].size(), 1u);
  EXPECT_EQ(got["curves"][0]["indices"].size(), 200u);
}

TEST(Endpoints, ReconstructTakesXYArraysAndOptions) {
  Running s;
  auto c = s.client();
  json xy = {{"x", json::array()}, {"y", json::array()}};
  for (const auto& p : circle(40)) {
    xy["x"].push_back(p[0]);
    xy["y"].push_back(p[1]);
  }
  auto r = post_json(c, "/v1/reconstruct", xy.dump());
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(json::parse(r->body)["curves"][0]["indices"].size(), 40u);

  // Two clusters: one curve in single mode, two in components mode; stages on request.
  auto two = circle(30, 10, 0, 0);
  for (const auto& p : circle(30, 10, 1000, 0)) two.push_back(p);
  auto single = post_json(c, "/v1/reconstruct", points_body(two, {{"mode", "single"}}));
  auto comps = post_json(c, "/v1/reconstruct", points_body(two, {{"mode", "components"}, {"stages", true},
                                                                  {"delaunay", "subdiv2d"}}));
  ASSERT_TRUE(single && comps);
  ASSERT_EQ(single->status, 200) << single->body;
  ASSERT_EQ(comps->status, 200) << comps->body;
  EXPECT_EQ(json::parse(single->body)["curves"].size(), 1u);
  const json cj = json::parse(comps->body);
  EXPECT_EQ(cj["curves"].size(), 2u);
  EXPECT_TRUE(cj.contains("stages"));
  EXPECT_FALSE(json::parse(single->body).contains("stages"));
}

TEST(Endpoints, CurvesModeIsAccepted) {
  Running s;
  auto c = s.client();
  for (const char* path : {"/v1/reconstruct", "/v1/reconstruct?format=geojson"}) {
    auto r = post_json(c, path, points_body(circle(40), {{"mode", "curves"}, {"stages", true}}));
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << path << ": " << r->body;
  }
  auto r = post_json(c, "/v1/reconstruct", points_body(circle(40), {{"mode", "curves"}}));
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const json doc = json::parse(r->body);
  std::size_t covered = 0;
  for (const json& curve : doc["curves"]) {
    EXPECT_TRUE(curve["closed"].is_boolean());
    covered += curve["indices"].size();
  }
  EXPECT_EQ(covered + doc["uncovered"].size(), 40u);
}

// Depends on the curves mode of the core: 79 points every 2 units along a quarter circle of radius
// 100 are one open curve, in JSON and in GeoJSON.
TEST(Endpoints, CurvesModeArcIsAnOpenCurve) {
  std::vector<std::vector<double>> arc;
  for (int k = 0; k < 79; ++k) arc.push_back({100 * std::cos(k * 0.02), 100 * std::sin(k * 0.02)});
  const std::string body = points_body(arc, {{"mode", "curves"}});
  Running s;
  auto c = s.client();
  auto r = post_json(c, "/v1/reconstruct", body);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const json doc = json::parse(r->body);
  ASSERT_EQ(doc["curves"].size(), 1u) << r->body;
  EXPECT_EQ(doc["curves"][0]["closed"], false);
  EXPECT_EQ(doc["curves"][0]["indices"].size(), 79u);
  auto g = post_json(c, "/v1/reconstruct?format=geojson", body);
  ASSERT_TRUE(g);
  ASSERT_EQ(g->status, 200) << g->body;
  const json feature = json::parse(g->body)["features"][0];
  EXPECT_EQ(feature["geometry"]["type"], "LineString");
  EXPECT_EQ(feature["properties"]["closed"], false);
}

TEST(Endpoints, WithoutTimesEqualRequestsGetEqualBytes) {
  Running s;
  auto c = s.client();
  const std::string body = points_body(circle(50), {{"times", false}});
  auto a = post_json(c, "/v1/reconstruct", body);
  auto b = post_json(c, "/v1/reconstruct", body);
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->status, 200) << a->body;
  EXPECT_FALSE(json::parse(a->body)["stats"].contains("times_ms"));
  EXPECT_EQ(a->body, b->body);
  auto timed = post_json(c, "/v1/reconstruct", points_body(circle(50), {{"times", true}}));
  ASSERT_TRUE(timed);
  EXPECT_TRUE(json::parse(timed->body)["stats"].contains("times_ms"));
  auto bad = post_json(c, "/v1/reconstruct", points_body(circle(50), {{"times", 1}}));
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  EXPECT_EQ(json::parse(bad->body)["error"]["details"]["field"], "options.times");
}

TEST(Endpoints, GeoJsonByQueryOrAccept) {
  Running s;
  auto c = s.client();
  const std::string body = points_body(circle(20));
  auto q = post_json(c, "/v1/reconstruct?format=geojson", body);
  auto a = post_json(c, "/v1/reconstruct", body, {{"Accept", "application/geo+json"}});
  auto j = post_json(c, "/v1/reconstruct?format=json", body, {{"Accept", "application/geo+json"}});
  for (const auto* r : {&q, &a}) {
    ASSERT_TRUE(*r);
    ASSERT_EQ((*r)->status, 200) << (*r)->body;
    EXPECT_EQ((*r)->get_header_value("Content-Type"), "application/geo+json");
    const json doc = json::parse((*r)->body);
    EXPECT_EQ(doc["type"], "FeatureCollection");
    EXPECT_EQ(doc["features"][0]["geometry"]["type"], "Polygon");
  }
  ASSERT_TRUE(j);
  EXPECT_EQ(j->get_header_value("Content-Type"), "application/json");
  expect_error(post_json(c, "/v1/reconstruct?format=xml", body), 400, "invalid_parameter");
  // Only format goes in the query; a misspelt parameter, or an option put there, is refused rather
  // than ignored.
  for (const char* query : {"?formatt=geojson", "?mode=components", "?format="}) {
    auto refused = post_json(c, std::string("/v1/reconstruct") + query, body);
    expect_error(refused, 400, "invalid_parameter");
    EXPECT_EQ(json::parse(refused->body)["error"]["details"]["accepted"], json({"format"})) << query;
  }
}

TEST(Endpoints, OpenApiDescribesExactlyTheRegisteredRoutes) {
  Running s;
  auto c = s.client();
  auto r = c.Get("/openapi.json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  const json doc = json::parse(r->body);
  EXPECT_EQ(doc["openapi"].get<std::string>().substr(0, 2), "3.");
  std::set<std::pair<std::string, std::string>> documented, registered;
  for (const auto& [path, item] : doc["paths"].items()) {
    for (const auto& [method, op] : item.items()) {
      std::string m = method;
      for (char& ch : m) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      documented.insert({m, path});
      EXPECT_TRUE(op.contains("responses")) << path;
      // Answers that any request can get, from the connection layer.
      for (const char* code : {"404", "408", "431"}) EXPECT_TRUE(op["responses"].contains(code)) << path << " lacks " << code;
      for (const auto& [code, response] : op["responses"].items()) {
        if (!response.contains("$ref")) continue;
        const std::string ref = response["$ref"];
        const std::string prefix = "#/components/responses/";
        ASSERT_EQ(ref.rfind(prefix, 0), 0u) << ref;
        EXPECT_TRUE(doc["components"]["responses"].contains(ref.substr(prefix.size()))) << path << " " << code << " " << ref;
      }
      if (method == "post") {
        for (const char* code : {"400", "411", "413", "415", "422", "503"})
          EXPECT_TRUE(op["responses"].contains(code)) << path << " lacks " << code;
      }
    }
  }
  for (const RouteInfo& route : s.server().routes()) registered.insert({route.method, route.path});
  EXPECT_EQ(documented, registered);
  EXPECT_TRUE(doc["components"]["schemas"].contains("Error"));
}

TEST(Endpoints, OpenApiDescribesTheCurvesMode) {
  Running s;
  auto c = s.client();
  const json doc = get_json(c, "/openapi.json");
  ASSERT_TRUE(doc.is_object());
  const json& schemas = doc["components"]["schemas"];
  EXPECT_EQ(schemas["ReconstructRequest"]["properties"]["options"]["properties"]["mode"]["enum"],
            json({"single", "components", "curves"}));
  for (const json& p : doc["paths"]["/v1/reconstruct/image"]["post"]["parameters"]) {
    if (p["name"] != "mode") continue;
    EXPECT_EQ(p["schema"]["enum"], json({"components", "single", "curves"}));
    EXPECT_NE(p["description"].get<std::string>().find("curves for method=edges"), std::string::npos);
  }
  const json& curve = schemas["Curve"]["properties"];
  EXPECT_NE(curve["closed"]["description"].get<std::string>().find("open curve"), std::string::npos);
  EXPECT_EQ(curve["indices"]["minItems"], 1);
  const std::string geojson = schemas["FeatureCollection"]["description"];
  for (const char* word : {"Polygon", "LineString", "Point", "closed: false"})
    EXPECT_NE(geojson.find(word), std::string::npos) << word;
  EXPECT_EQ(schemas["ImageResult"]["allOf"][1]["properties"]["mode"]["enum"], json({"single", "components", "curves"}));
}

TEST(Errors, MalformedJsonAndWrongTypesName400TheField) {
  Running s;
  auto c = s.client();
  auto syntax = post_json(c, "/v1/reconstruct", "{\"points\": [[0, 0], [1, 1]\n, oops]}");
  expect_error(syntax, 400, "parse_error");
  EXPECT_EQ(json::parse(syntax->body)["error"]["details"]["line"], 2);

  auto type = post_json(c, "/v1/reconstruct", R"({"points": [[0, 0], [1, "a"], [2, 2]]})");
  expect_error(type, 400, "parse_error");
  EXPECT_EQ(json::parse(type->body)["error"]["details"]["field"], "points[1][1]");

  auto pair = post_json(c, "/v1/reconstruct", R"({"points": [[0, 0], [1, 2, 3]]})");
  expect_error(pair, 400, "parse_error");
  EXPECT_EQ(json::parse(pair->body)["error"]["details"]["field"], "points[1]");

  expect_error(post_json(c, "/v1/reconstruct", ""), 400, "parse_error");
  expect_error(post_json(c, "/v1/reconstruct", R"({"pts": []})"), 400, "parse_error");
  auto mode = post_json(c, "/v1/reconstruct", points_body(circle(5), {{"mode", "triangle"}}));
  expect_error(mode, 400, "invalid_option");
  const json mode_error = json::parse(mode->body)["error"];
  EXPECT_EQ(mode_error["details"]["field"], "options.mode");
  EXPECT_EQ(mode_error["details"]["allowed"], json({"single", "components", "curves"}));
  EXPECT_EQ(mode_error["message"], R"(options.mode must be "single", "components" or "curves")");
  auto unknown = post_json(c, "/v1/reconstruct", points_body(circle(5), {{"colour", "red"}}));
  expect_error(unknown, 400, "invalid_option");
  auto stages = post_json(c, "/v1/reconstruct", points_body(circle(5), {{"stages", "yes"}}));
  expect_error(stages, 400, "invalid_option");
  auto denoise = post_json(c, "/v1/reconstruct", points_body(circle(5), {{"denoise", 1}}));
  expect_error(denoise, 400, "invalid_option");
  EXPECT_EQ(json::parse(denoise->body)["error"]["details"]["field"], "options.denoise");
  expect_error(post_json(c, "/v1/reconstruct", R"({"points": [[0,0],[1,0],[0,1]], "options": 3})"), 400,
               "invalid_option");
}

// Stray points: listed in "outliers" by default, on the curve with "noise": "off", kept within four
// noise scales of the curve with a number; anything else is refused, naming the field.
TEST(Endpoints, NoiseOptionAndOutliers) {
  Running s;
  auto c = s.client();
  std::vector<std::vector<double>> pts = circle(200);
  pts.push_back({0, 0});
  pts.push_back({0, 260});
  auto by_default = post_json(c, "/v1/reconstruct", points_body(pts));
  ASSERT_TRUE(by_default);
  ASSERT_EQ(by_default->status, 200) << by_default->body;
  const json listed = json::parse(by_default->body);
  EXPECT_EQ(listed["outliers"], json({200, 201}));
  EXPECT_EQ(listed["stats"]["outliers"], 2);
  EXPECT_EQ(listed["curves"][0]["indices"].size(), 200u);
  for (const json& noise : {json("off"), json(100)}) {
    auto kept = post_json(c, "/v1/reconstruct", points_body(pts, {{"noise", noise}}));
    ASSERT_EQ(kept->status, 200) << kept->body;
    EXPECT_EQ(json::parse(kept->body)["outliers"], json::array()) << noise;
    EXPECT_EQ(json::parse(kept->body)["curves"][0]["indices"].size(), 202u) << noise;
  }
  auto same = post_json(c, "/v1/reconstruct", points_body(pts, {{"noise", "auto"}}));
  EXPECT_EQ(json::parse(same->body)["outliers"], listed["outliers"]);
  for (const json& bad : {json("loud"), json(0), json(-2), json(true), json::array()}) {
    auto refused = post_json(c, "/v1/reconstruct", points_body(pts, {{"noise", bad}}));
    expect_error(refused, 400, "invalid_option");
    EXPECT_EQ(json::parse(refused->body)["error"]["details"]["field"], "options.noise") << bad;
  }
}

TEST(Errors, DegenerateGeometryIs422) {
  Running s;
  auto c = s.client();
  auto few = post_json(c, "/v1/reconstruct", R"({"points": [[0, 0], [1, 1]]})");
  expect_error(few, 422, "too_few_points");
  auto line = post_json(c, "/v1/reconstruct", R"({"points": [[0, 0], [1, 1], [2, 2], [3, 3]]})");
  expect_error(line, 422, "collinear");
  auto dup = post_json(c, "/v1/reconstruct", R"({"points": [[0, 0], [0, 0], [0, 0]]})");
  expect_error(dup, 422, "too_few_points");
}

TEST(Errors, NotFoundAndMethodNotAllowed) {
  Running s;
  auto c = s.client();
  expect_error(c.Get("/nowhere"), 404, "not_found");
  expect_error(c.Get("/v1/reconstruct/"), 404, "not_found");
  expect_error(post_json(c, "/v2/reconstruct", "{}"), 404, "not_found");
  auto get = c.Get("/v1/reconstruct");
  expect_error(get, 405, "method_not_allowed");
  EXPECT_EQ(get->get_header_value("Allow"), "POST, OPTIONS");
  auto post = post_json(c, "/healthz", "{}");
  expect_error(post, 405, "method_not_allowed");
  EXPECT_EQ(post->get_header_value("Allow"), "GET, HEAD, OPTIONS");
  auto del = c.Delete("/metrics");
  expect_error(del, 405, "method_not_allowed");
  // The server still answers on the same client.
  auto ok = c.Get("/healthz");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
}

TEST(Errors, LimitsAndMediaTypes) {
  Config cfg;
  cfg.max_body_bytes = 4096;
  cfg.max_points = 50;
  Running s(cfg);
  auto c = s.client();
  auto big = post_json(c, "/v1/reconstruct", points_body(circle(300)));
  expect_error(big, 413, "body_too_large");
  EXPECT_EQ(json::parse(big->body)["error"]["details"]["max_body_bytes"], 4096);
  auto many = post_json(c, "/v1/reconstruct", json({{"x", std::vector<int>(60, 1)}, {"y", std::vector<int>(60, 2)}}).dump());
  expect_error(many, 413, "too_many_points");
  expect_error(c.Post("/v1/reconstruct", "0 0\n1 0\n0 1\n", "text/plain"), 415, "unsupported_media_type");
  expect_error(c.Post("/v1/reconstruct", "points=1", "application/x-www-form-urlencoded"), 415,
               "unsupported_media_type");
  expect_error(c.Post("/v1/reconstruct/image", "GIF89a", "image/gif"), 415, "unsupported_media_type");
  expect_error(c.Post("/v1/reconstruct", {{"Content-Encoding", "br"}}, "{}", "application/json"), 415,
               "unsupported_encoding");
  // Content-Encoding identity is the same as none.
  auto identity = c.Post("/v1/reconstruct", {{"Content-Encoding", "identity"}}, points_body(circle(8)), "application/json");
  ASSERT_TRUE(identity);
  EXPECT_EQ(identity->status, 200) << identity->body;
}

// Clients that accept br (every browser) get gzip: cpp-httplib's brotli runs at its slowest
// quality, several times the time of the reconstruction for large answers.
TEST(Compression, ClientsThatAcceptBrotliGetGzip) {
  Running s;
  const std::string body = points_body(circle(2000));
  auto exchange = [&](const std::string& accept) {
    return raw_exchange(s.port(), "POST /v1/reconstruct HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                                  "Accept-Encoding: " + accept + "\r\nContent-Length: " + std::to_string(body.size()) +
                                  "\r\nConnection: close\r\n\r\n" + body);
  };
  auto head_of = [](const std::string& raw) { return raw.substr(0, raw.find("\r\n\r\n")); };
  for (const std::string accept : {"gzip, deflate, br", "br;q=1.0, gzip;q=0.8", "BR, gzip"}) {
    const std::string raw = exchange(accept);
    EXPECT_EQ(status_of(raw), 200) << accept;
    EXPECT_NE(head_of(raw).find("Content-Encoding: gzip"), std::string::npos) << accept << "\n" << head_of(raw);
  }
  const std::string only_br = exchange("br");
  EXPECT_EQ(status_of(only_br), 200);
  EXPECT_EQ(head_of(only_br).find("Content-Encoding"), std::string::npos) << head_of(only_br);
  EXPECT_EQ(body_of(only_br)["curves"].size(), 1u);
}

TEST(Errors, PostWithoutLengthIs411) {
  Running s;
  const std::string raw = raw_exchange(s.port(),
                                       "POST /v1/reconstruct HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n\r\n");
  EXPECT_EQ(status_of(raw), 411) << raw;
  EXPECT_EQ(body_of(raw)["error"]["code"], "length_required");
  EXPECT_NE(raw.find("Connection: close"), std::string::npos) << raw;
}

TEST(Auth, TokenGuardsTheApiButNotProbes) {
  Config cfg;
  cfg.token = "s3cret-token";
  Running s(cfg);
  auto c = s.client();
  const std::string body = points_body(circle(10));
  auto none = post_json(c, "/v1/reconstruct", body);
  expect_error(none, 401, "unauthorized");
  EXPECT_EQ(none->get_header_value("WWW-Authenticate").rfind("Bearer", 0), 0u);
  expect_error(post_json(c, "/v1/reconstruct", body, {{"Authorization", "Bearer wrong"}}), 401, "unauthorized");
  expect_error(post_json(c, "/v1/reconstruct", body, {{"Authorization", "Bearer s3cret-token-and-more"}}), 401,
               "unauthorized");
  expect_error(post_json(c, "/v1/reconstruct", body, {{"Authorization", "Basic czNjcmV0LXRva2Vu"}}), 401,
               "unauthorized");
  expect_error(c.Get("/openapi.json"), 401, "unauthorized");
  auto ok = post_json(c, "/v1/reconstruct", body, {{"Authorization", "Bearer s3cret-token"}});
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200) << ok->body;
  c.set_bearer_token_auth("s3cret-token");
  auto doc = c.Get("/openapi.json");
  ASSERT_TRUE(doc);
  EXPECT_EQ(doc->status, 200);
  httplib::Client open = s.client();
  for (const char* path : {"/healthz", "/readyz", "/metrics"}) {
    auto r = open.Get(path);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << path;
  }
  // The token is checked before the body is looked at.
  expect_error(post_json(open, "/v1/reconstruct", "not json"), 401, "unauthorized");
}

TEST(Auth, OffByDefault) {
  Running s;
  auto c = s.client();
  auto r = post_json(c, "/v1/reconstruct", points_body(circle(10)), {{"Authorization", "Bearer anything"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
}

TEST(Cors, PreflightAndHeadersForAllowedOrigins) {
  Config cfg;
  cfg.cors_origins = {"https://app.example"};
  Running s(cfg);
  auto c = s.client();
  auto pre = c.Options("/v1/reconstruct", {{"Origin", "https://app.example"},
                                            {"Access-Control-Request-Method", "POST"},
                                            {"Access-Control-Request-Headers", "content-type, authorization"}});
  ASSERT_TRUE(pre);
  EXPECT_EQ(pre->status, 204);
  EXPECT_EQ(pre->get_header_value("Access-Control-Allow-Origin"), "https://app.example");
  EXPECT_NE(pre->get_header_value("Access-Control-Allow-Methods").find("POST"), std::string::npos);
  EXPECT_NE(pre->get_header_value("Access-Control-Allow-Headers").find("Authorization"), std::string::npos);
  EXPECT_EQ(pre->get_header_value("Vary"), "Origin");
  EXPECT_EQ(pre->get_header_value("Allow"), "POST, OPTIONS");

  auto other = c.Options("/v1/reconstruct", {{"Origin", "https://evil.example"},
                                              {"Access-Control-Request-Method", "POST"}});
  ASSERT_TRUE(other);
  EXPECT_EQ(other->status, 204);
  EXPECT_FALSE(other->has_header("Access-Control-Allow-Origin"));
  EXPECT_FALSE(other->has_header("Access-Control-Allow-Methods"));

  auto actual = post_json(c, "/v1/reconstruct", points_body(circle(10)), {{"Origin", "https://app.example"}});
  ASSERT_TRUE(actual);
  EXPECT_EQ(actual->status, 200);
  EXPECT_EQ(actual->get_header_value("Access-Control-Allow-Origin"), "https://app.example");
  // Errors carry the header too, so that a browser can read them.
  auto error = post_json(c, "/v1/reconstruct", "[]", {{"Origin", "https://app.example"}});
  ASSERT_TRUE(error);
  EXPECT_EQ(error->status, 422);
  EXPECT_EQ(error->get_header_value("Access-Control-Allow-Origin"), "https://app.example");
  expect_error(c.Options("/nowhere"), 404, "not_found");
}

TEST(Cors, WildcardAndOff) {
  Config cfg;
  cfg.cors_origins = {"*"};
  Running any(cfg);
  auto c = any.client();
  auto r = c.Get("/healthz", {{"Origin", "https://whoever.example"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->get_header_value("Access-Control-Allow-Origin"), "*");

  Running off;
  auto d = off.client();
  auto pre = d.Options("/v1/reconstruct", {{"Origin", "https://app.example"}, {"Access-Control-Request-Method", "POST"}});
  ASSERT_TRUE(pre);
  EXPECT_EQ(pre->status, 204);
  EXPECT_FALSE(pre->has_header("Access-Control-Allow-Origin"));
}

TEST(Concurrency, SixtyFourClientsGetTheirOwnAnswers) {
  Running s;
  std::atomic<int> good{0};
  std::vector<std::thread> clients;
  for (int id = 0; id < 64; ++id) {
    clients.emplace_back([&, id] {
      auto c = s.client();
      for (int k = 0; k < 5; ++k) {
        const std::size_t n = 10 + static_cast<std::size_t>(id) * 3 + static_cast<std::size_t>(k);
        auto r = post_json(c, "/v1/reconstruct", points_body(circle(n, 50 + id)));
        if (!r || r->status != 200) continue;
        const json doc = json::parse(r->body);
        if (doc["curves"].size() == 1 && doc["curves"][0]["indices"].size() == n && doc["stats"]["points"] == n)
          ++good;
      }
    });
  }
  for (auto& t : clients) t.join();
  EXPECT_EQ(good.load(), 64 * 5);
}

TEST(Drain, RequestsInFlightFinishAndNewOnesAreRefused) {
  Config cfg;
  cfg.threads = 1;
  cfg.queue = 8;
  Running s(cfg);
  // Large enough to keep the one worker busy while the probes arrive; ThreadSanitizer makes the
  // reconstruction ten times slower, so a smaller one does there.
#if defined(__SANITIZE_THREAD__)
  const std::string slow_body = points_body(flower(30000));
#else
  const std::string slow_body = points_body(flower(150000));
#endif
  auto slow = std::async(std::launch::async, [&] {
    auto c = s.client();
    return post_json(c, "/v1/reconstruct", slow_body);
  });
  for (int i = 0; i < 2000 && s.server().in_flight() < 1; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_GE(s.server().in_flight(), 1);
  // This one waits in the queue behind the slow request, and is still answered once draining
  // started.
  auto queued = std::async(std::launch::async, [&] {
    auto c = s.client();
    return c.Get("/metrics");
  });
  // A connection accepted before the drain whose probe arrives during it.
  const int late = connect_raw(s.port());
  ASSERT_GE(late, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));

  const auto t0 = std::chrono::steady_clock::now();
  auto drained = std::async(std::launch::async, [&] { return s.server().drain(std::chrono::seconds(120)); });
  for (int i = 0; i < 2000 && s.server().ready(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_FALSE(s.server().ready());
  send_all(late, "GET /readyz HTTP/1.1\r\nHost: x\r\n\r\n");
  const std::string late_answer = read_until_close(late);
  ::close(late);
  EXPECT_EQ(status_of(late_answer), 503) << late_answer;
  EXPECT_EQ(body_of(late_answer)["error"]["code"], "draining") << late_answer;
  EXPECT_NE(late_answer.find("Retry-After: 1"), std::string::npos) << late_answer;
  EXPECT_NE(late_answer.find("Connection: close"), std::string::npos) << late_answer;
  EXPECT_TRUE(drained.get());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(120));

  auto done = slow.get();
  ASSERT_TRUE(done) << httplib::to_string(done.error());
  EXPECT_EQ(done->status, 200);
  EXPECT_EQ(json::parse(done->body)["curves"].size(), 1u);
  auto metrics = queued.get();
  ASSERT_TRUE(metrics) << httplib::to_string(metrics.error());
  EXPECT_EQ(metrics->status, 200);
  // Nothing listens any more.
  EXPECT_LT(connect_raw(s.port()), 0);
  EXPECT_EQ(s.server().in_flight(), 0);
}

TEST(Overload, FullQueueIsAnswered503AtOnce) {
  Config cfg;
  cfg.threads = 1;
  cfg.queue = 1;
  Running s(cfg);
  // Large enough to keep the one worker busy while the probes arrive; ThreadSanitizer makes the
  // reconstruction ten times slower, so a smaller one does there.
#if defined(__SANITIZE_THREAD__)
  const std::string slow_body = points_body(flower(30000));
#else
  const std::string slow_body = points_body(flower(150000));
#endif
  auto slow = std::async(std::launch::async, [&] {
    auto c = s.client();
    return post_json(c, "/v1/reconstruct", slow_body);
  });
  for (int i = 0; i < 2000 && s.server().in_flight() < 1; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_GE(s.server().in_flight(), 1);
  std::vector<std::future<std::pair<int, std::string>>> probes;
  for (int i = 0; i < 6; ++i) {
    probes.push_back(std::async(std::launch::async, [&] {
      // The queued request is answered only after the slow one: a generous bound, not a timing.
      const std::string raw = raw_exchange(s.port(), "GET /metrics HTTP/1.1\r\nHost: x\r\n\r\n", std::chrono::seconds(240));
      return std::make_pair(status_of(raw), raw);
    }));
  }
  // The probes do not queue: liveness is answered, and readiness says busy, not unready.
  for (int i = 0; i < 2000 && s.server().in_flight() < 1; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const std::string alive = raw_exchange(s.port(), "GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(status_of(alive), 200) << alive;
  EXPECT_EQ(body_of(alive)["status"], "ok");
  std::string readiness;
  for (int i = 0; i < 400; ++i) {
    readiness = raw_exchange(s.port(), "GET /readyz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
    if (body_of(readiness) == json({{"status", "busy"}})) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(status_of(readiness), 200) << readiness;
  EXPECT_EQ(body_of(readiness), json({{"status", "busy"}})) << readiness;
  int rejected = 0, served = 0;
  for (auto& p : probes) {
    const auto [status, raw] = p.get();
    if (status == 503) {
      ++rejected;
      EXPECT_EQ(body_of(raw)["error"]["code"], "queue_full") << raw;
      EXPECT_NE(raw.find("Retry-After: 1"), std::string::npos) << raw;
    } else if (status == 200) {
      ++served;
    }
  }
  EXPECT_GE(rejected, 4);  // one connection fits in the queue
  EXPECT_EQ(rejected + served, 6);
  auto done = slow.get();
  ASSERT_TRUE(done);
  EXPECT_EQ(done->status, 200);
  auto c = s.client();
  auto m = c.Get("/metrics");
  ASSERT_TRUE(m);
  EXPECT_GE(metric(m->body, "connect2d_http_rejections_total{reason=\"queue_full\"}"), 4);
}

TEST(Metrics, CountWhatHappened) {
  Running s;
  auto c = s.client();
  // One connection: each request is accounted for before the next one is read.
  c.set_keep_alive(true);
  for (int i = 0; i < 3; ++i) ASSERT_EQ(post_json(c, "/v1/reconstruct", points_body(circle(25)))->status, 200);
  ASSERT_EQ(post_json(c, "/v1/reconstruct", "[[0,0],[1,1],[2,2]]")->status, 422);
  ASSERT_EQ(post_json(c, "/v1/reconstruct", "{")->status, 400);
  ASSERT_EQ(c.Get("/nowhere")->status, 404);
  auto m = c.Get("/metrics");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->status, 200);
  EXPECT_EQ(m->get_header_value("Content-Type").rfind("text/plain", 0), 0u);
  const std::string& t = m->body;
  EXPECT_EQ(metric(t, "connect2d_http_requests_total{route=\"/v1/reconstruct\",status=\"200\"}"), 3);
  EXPECT_EQ(metric(t, "connect2d_http_requests_total{route=\"/v1/reconstruct\",status=\"422\"}"), 1);
  EXPECT_EQ(metric(t, "connect2d_http_requests_total{route=\"/v1/reconstruct\",status=\"400\"}"), 1);
  EXPECT_EQ(metric(t, "connect2d_http_requests_total{route=\"other\",status=\"404\"}"), 1);
  EXPECT_EQ(metric(t, "connect2d_http_rejections_total{reason=\"collinear\"}"), 1);
  EXPECT_EQ(metric(t, "connect2d_http_rejections_total{reason=\"parse_error\"}"), 1);
  EXPECT_EQ(metric(t, "connect2d_http_rejections_total{reason=\"not_found\"}"), 1);
  EXPECT_EQ(metric(t, "connect2d_points_processed_total"), 75);
  EXPECT_EQ(metric(t, "connect2d_http_request_duration_seconds_count{route=\"/v1/reconstruct\"}"), 5);
  EXPECT_EQ(metric(t, "connect2d_http_request_duration_seconds_bucket{route=\"/v1/reconstruct\",le=\"+Inf\"}"), 5);
  // The /metrics request itself is in flight while it renders.
  EXPECT_EQ(metric(t, "connect2d_http_requests_in_flight"), 1);
  EXPECT_EQ(metric(t, "connect2d_ready"), 1);
}

TEST(Logs, OneLinePerRequestInTextAndJson) {
  {
    Running s;
    auto c = s.client();
    ASSERT_EQ(c.Get("/healthz")->status, 200);
    ASSERT_EQ(c.Get("/nowhere")->status, 404);
    // A line is written just after its answer: give the last one a moment.
    std::size_t requests = 0;
    for (int attempt = 0; attempt < 200 && requests != 2; ++attempt) {
      if (attempt > 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
      requests = 0;
      for (const auto& l : s.log_lines()) {
        if (l.find(" GET /healthz 200 ") != std::string::npos) ++requests;
        if (l.find(" GET /nowhere 404 ") != std::string::npos) ++requests;
      }
    }
    EXPECT_EQ(requests, 2u);
  }
  Config cfg;
  cfg.log_format = LogFormat::json;
  Running s(cfg);
  auto c = s.client();
  ASSERT_EQ(post_json(c, "/v1/reconstruct", points_body(circle(10)))->status, 200);
  ASSERT_EQ(c.Get("/healthz")->status, 200);
  c.stop();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  bool found = false;
  for (const auto& l : s.log_lines()) {
    const json j = json::parse(l, nullptr, false);
    ASSERT_TRUE(j.is_object()) << l;
    if (j.value("path", "") == "/v1/reconstruct") {
      found = true;
      EXPECT_EQ(j["method"], "POST");
      EXPECT_EQ(j["status"], 200);
      EXPECT_TRUE(j["duration_ms"].is_number());
      EXPECT_GT(j["bytes_in"].get<int>(), 0);
      EXPECT_GT(j["bytes_out"].get<int>(), 0);
    }
  }
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace connect2d::server::test
