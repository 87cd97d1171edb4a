// The web page and the JavaScript client that the server embeds at build time: each file is served
// at its path with the bytes of the source tree, the right headers and revalidation, open without
// the token, and nothing else is reachable, however the path is spelled.
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "test_support.hpp"

namespace connect2d::server::test {
namespace {

namespace fs = std::filesystem;

const fs::path source_dir = CONNECT2D_SOURCE_DIR;

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

struct SourceFile {
  std::string url;
  fs::path path;
  std::string content_type;
};

std::string content_type_for(const fs::path& path) {
  const std::string name = path.filename().string();
  const std::string ext = path.extension().string();
  if (name.size() > 5 && name.substr(name.size() - 5) == ".d.ts") return "text/plain; charset=utf-8";
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".json") return "application/json";
  return "?";
}

// What the server must serve: every file of client/web, and the client module with its types.
std::vector<SourceFile> expected_files() {
  std::vector<SourceFile> files;
  for (const auto& entry : fs::recursive_directory_iterator(source_dir / "client/web")) {
    // Editor and system files are left out, as static_files.cmake does.
    const std::string name = entry.path().filename().string();
    if (!entry.is_regular_file() || name.front() == '.' || name.front() == '#' || name.back() == '~' || name.back() == '#')
      continue;
    const std::string rel = fs::relative(entry.path(), source_dir / "client/web").generic_string();
    files.push_back({"/" + rel, entry.path(), content_type_for(entry.path())});
  }
  for (const char* name : {"connect2d.js", "connect2d.d.ts"}) {
    const fs::path p = source_dir / "client/js" / name;
    if (fs::exists(p)) files.push_back({std::string("/js/") + name, p, content_type_for(p)});
  }
  return files;
}

void expect_page_headers(const httplib::Response& r) {
  EXPECT_EQ(r.get_header_value("X-Content-Type-Options"), "nosniff");
  EXPECT_EQ(r.get_header_value("Cache-Control"), "no-cache");
  const std::string csp = r.get_header_value("Content-Security-Policy");
  EXPECT_NE(csp.find("default-src 'self'"), std::string::npos) << csp;
  EXPECT_NE(csp.find("img-src 'self' data: blob:"), std::string::npos) << csp;
  // Nothing but the page's own origin: no host, scheme or wildcard source.
  EXPECT_EQ(csp.find("http"), std::string::npos) << csp;
  EXPECT_EQ(csp.find('*'), std::string::npos) << csp;
  EXPECT_EQ(csp.find("unsafe"), std::string::npos) << csp;
  const std::string etag = r.get_header_value("ETag");
  EXPECT_TRUE(std::regex_match(etag, std::regex("W/\"[0-9a-f]{20}\""))) << etag;
}

TEST(Page, OffMeansNotFound) {
  Config cfg;
  cfg.page = false;
  Running s(cfg);
  auto c = s.client();
  for (const char* path : {"/", "/index.html", "/js/connect2d.js"}) {
    auto r = c.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 404) << path;
    EXPECT_EQ(json::parse(r->body)["error"]["code"], "not_found") << path;
  }
  auto api = c.Get("/healthz");
  ASSERT_TRUE(api);
  EXPECT_EQ(api->status, 200);
}

TEST(Page, IndexIsServedAtTheRoot) {
  Running s;
  auto c = s.client();
  const std::string index = read_file(source_dir / "client/web/index.html");
  ASSERT_FALSE(index.empty());
  for (const char* path : {"/", "/index.html", "/?from=bookmark"}) {
    auto r = c.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 200) << path;
    EXPECT_EQ(r->body, index) << path;
    EXPECT_EQ(r->get_header_value("Content-Type"), "text/html; charset=utf-8");
    expect_page_headers(*r);
  }
}

// Fails when the embedded copy is stale: the build must regenerate it whenever a file changes.
TEST(Page, EveryFileIsServedWithTheBytesOfTheSourceTree) {
  Running s;
  auto c = s.client();
  const auto files = expected_files();
  ASSERT_GE(files.size(), 4u);  // index.html, app.js, style.css, the client at least
  std::set<std::string> etags;
  for (const SourceFile& f : files) {
    auto r = c.Get(f.url);
    ASSERT_TRUE(r) << f.url;
    EXPECT_EQ(r->status, 200) << f.url;
    EXPECT_EQ(r->body, read_file(f.path)) << f.url << " differs from " << f.path;
    EXPECT_EQ(r->get_header_value("Content-Type"), f.content_type) << f.url;
    expect_page_headers(*r);
    if (f.url != "/index.html") etags.insert(r->get_header_value("ETag"));
  }
  EXPECT_EQ(etags.size(), files.size() - 1) << "two different files share an ETag";
  for (const char* url : {"/app.js", "/style.css", "/js/connect2d.js"}) {
    EXPECT_TRUE(std::any_of(files.begin(), files.end(), [&](const SourceFile& f) { return f.url == url; })) << url;
  }
}

// Every module the page imports and every file index.html names must be one the server has, and
// on the same origin (the page has no internet and a strict Content-Security-Policy).
TEST(Page, ReferencesResolveToServedFiles) {
  Running s;
  auto c = s.client();
  const auto files = expected_files();
  std::set<std::string> served;
  for (const SourceFile& f : files) served.insert(f.url);

  const std::string index = read_file(source_dir / "client/web/index.html");
  const std::regex attribute(R"re((?:src|href)="([^"]*)")re");
  std::size_t references = 0;
  for (std::sregex_iterator it(index.begin(), index.end(), attribute), end; it != end; ++it) {
    const std::string url = (*it)[1];
    if (url.rfind("data:", 0) == 0) continue;
    if (url.rfind("#", 0) == 0) continue;  // a place in the page itself (the skip link)
    ++references;
    EXPECT_EQ(url.rfind("//", 0), std::string::npos) << url;
    EXPECT_EQ(url.find(':'), std::string::npos) << "index.html names another origin: " << url;
    if (url == "/openapi.json") continue;  // an API route, not a file
    EXPECT_TRUE(served.count(url)) << "index.html names " << url << ", which the server does not serve";
  }
  EXPECT_GE(references, 2u);  // the script and the style sheet

  const std::regex import_from(R"re(\b(?:import|export)\s[^'";]*?from\s*'([^']+)')re");
  for (const SourceFile& f : files) {
    if (f.content_type.rfind("text/javascript", 0) != 0) continue;
    const std::string text = read_file(f.path);
    for (std::sregex_iterator it(text.begin(), text.end(), import_from), end; it != end; ++it) {
      std::string target = (*it)[1];
      if (target.rfind("./", 0) == 0) target = f.url.substr(0, f.url.rfind('/') + 1) + target.substr(2);
      EXPECT_TRUE(served.count(target)) << f.url << " imports " << (*it)[1] << ", which the server does not serve";
      auto r = c.Get(target);
      ASSERT_TRUE(r);
      EXPECT_EQ(r->status, 200) << target;
    }
  }
}

TEST(Page, HeadHasTheHeadersWithoutTheBody) {
  Running s;
  auto c = s.client();
  auto get = c.Get("/app.js");
  auto head = c.Head("/app.js");
  ASSERT_TRUE(get && head);
  EXPECT_EQ(head->status, 200);
  EXPECT_TRUE(head->body.empty());
  EXPECT_EQ(head->get_header_value("Content-Length"), std::to_string(get->body.size()));
  EXPECT_EQ(head->get_header_value("ETag"), get->get_header_value("ETag"));
  EXPECT_EQ(head->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
  expect_page_headers(*head);
}

TEST(Page, IfNoneMatchWithTheETagGives304) {
  Running s;
  auto c = s.client();
  auto first = c.Get("/style.css");
  ASSERT_TRUE(first);
  const std::string etag = first->get_header_value("ETag");
  const std::string bare = etag.substr(2);  // a strong spelling of the same tag matches weakly too
  for (const std::string& header : {etag, bare, "\"other\", " + etag, std::string("*")}) {
    auto r = c.Get("/style.css", {{"If-None-Match", header}});
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 304) << header;
    EXPECT_TRUE(r->body.empty()) << header;
    EXPECT_EQ(r->get_header_value("ETag"), etag);
    EXPECT_EQ(r->get_header_value("Cache-Control"), "no-cache");
  }
  for (const std::string& header : {std::string("W/\"0000\""), std::string("\"\""), c.Get("/app.js")->get_header_value("ETag")}) {
    auto r = c.Get("/style.css", {{"If-None-Match", header}});
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << header;
    EXPECT_EQ(r->body, first->body);
  }
}

// The lookup is by exact name in the embedded table: no spelling of a path reaches anything else.
TEST(Page, TraversalAndOddSpellingsAre404) {
  Running s;
  const std::vector<std::string> paths = {
      "/../etc/passwd",          "/%2e%2e/etc/passwd",      "/%2E%2E/%2E%2E/etc/passwd", "/js/../../etc/passwd",
      "/js/..%2f..%2fetc/passwd", "/js/../app.js",           "/./app.js",                 "//app.js",
      "/app.js%00",              "/app.js%00.png",          "/%00",                      "/app.js/",
      "/APP.JS",                 "/js/",                    "/js",                       "/web/index.html",
      "/client/web/index.html",  "/static_files.cmake",     "/app.js.map",               "/%2fapp.js",
      "/\\app.js",               "/js/connect2d.js%2e",     "/index.html/.",             "/.git/config",
  };
  for (const std::string& path : paths) {
    const std::string raw = raw_exchange(s.port(), "GET " + path + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
    EXPECT_EQ(status_of(raw), 404) << path << "\n" << raw.substr(0, 200);
    const json body = body_of(raw);
    ASSERT_TRUE(body.is_object()) << path;
    EXPECT_EQ(body["error"]["code"], "not_found") << path;
    EXPECT_TRUE(body["error"]["message"].is_string()) << path;
    EXPECT_EQ(raw.find("root:"), std::string::npos) << path;
  }
}

TEST(Page, IsOpenWhenTheApiNeedsAToken) {
  Config cfg;
  cfg.token = "page-token";
  Running s(cfg);
  auto c = s.client();
  for (const char* path : {"/", "/app.js", "/js/connect2d.js"}) {
    auto r = c.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 200) << path;
  }
  expect_error(c.Post("/v1/reconstruct", points_body(circle(10)), "application/json"), 401, "unauthorized");
}

TEST(Page, OnlyGetAndHead) {
  Running s;
  auto c = s.client();
  auto post = c.Post("/", "x", "text/plain");
  expect_error(post, 405, "method_not_allowed");
  EXPECT_EQ(post->get_header_value("Allow"), "GET, HEAD, OPTIONS");
  expect_error(c.Delete("/app.js"), 405, "method_not_allowed");
  auto options = c.Options("/");
  ASSERT_TRUE(options);
  EXPECT_EQ(options->status, 204);
  EXPECT_EQ(options->get_header_value("Allow"), "GET, HEAD, OPTIONS");
}

// The page is not part of the API: the route list (and so /openapi.json, which a test holds to
// it) leaves it out, and its requests have their own label in the metrics.
TEST(Page, StaysOutOfTheApiAndIsCountedInTheMetrics) {
  Running s;
  for (const RouteInfo& route : s.server().routes()) {
    EXPECT_NE(route.path, "/");
    EXPECT_NE(route.path, "/app.js");
  }
  auto c = s.client();
  c.set_keep_alive(true);
  ASSERT_EQ(c.Get("/")->status, 200);
  ASSERT_EQ(c.Get("/app.js")->status, 200);
  ASSERT_EQ(c.Get("/nothing.js")->status, 404);
  auto m = c.Get("/metrics");
  ASSERT_TRUE(m);
  EXPECT_EQ(metric(m->body, "connect2d_http_requests_total{route=\"page\",status=\"200\"}"), 2);
  EXPECT_EQ(metric(m->body, "connect2d_http_requests_total{route=\"other\",status=\"404\"}"), 1);
}

}  // namespace
}  // namespace connect2d::server::test
