// Requests whose text is not UTF-8 get the 4xx their content deserves, not a
// 500: the error message quotes the request, and the JSON writer used to
// throw on the invalid bytes (fuzz/regressions/http_api/export-where-invalid-utf8,
// found by fuzz/http_api_fuzz.cc).
#include <gtest/gtest.h>
#include <httplib.h>

#include <fstream>

#include "touchline/server/api_server.h"
#include "touchline/testing/test_data.h"
#include "touchline/util/json.h"

namespace touchline::server {
namespace {

constexpr char kToken[] = "utf8-token-0123456789";

TEST(ApiInvalidUtf8, QueryWithInvalidBytesIsA400NamingIt) {
  const auto dir = testing::TempDir();
  std::ofstream(dir / "index.html") << "<!doctype html><title>t</title>";
  ServerOptions options;
  options.db_path = dir / "tags.db";
  options.web_dir = dir;
  options.port = 0;
  options.token = kToken;
  auto server = ApiServer::Create(options);
  ASSERT_TRUE(server) << server.error().ToString();
  ASSERT_TRUE((*server)->Start());
  httplib::Client client("127.0.0.1", (*server)->port());
  client.set_url_encode(false);
  const httplib::Headers auth = {{"Authorization", std::string("Bearer ") + kToken}};
  ASSERT_EQ(client.Post("/api/matches", auth, R"({"name": "m"})", "application/json")->status, 201);
  for (const char* route : {"query", "export"}) {
    // The input the fuzzer found: `taem = `, 72 bytes 0xFF, `A`, percent-encoded.
    std::string where = "taem%20%3D%20";
    for (int i = 0; i < 72; ++i) where += "%FF";
    where += "A";
    auto res = client.Get(std::string("/api/matches/1/") + route + "?where=" + where, auth);
    ASSERT_TRUE(res) << route;
    EXPECT_EQ(res->status, 400) << route << ": " << res->body;
    auto body = ParseJson(res->body, "answer");
    ASSERT_TRUE(body) << route << ": " << body.error().message;
    EXPECT_FALSE(body->value("error", "").empty()) << res->body;
  }
  (*server)->Stop();
}

}  // namespace
}  // namespace touchline::server
