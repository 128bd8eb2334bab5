// Whole-server tests: a real ApiServer on an ephemeral localhost port, driven
// by httplib's client (raw paths, no client-side normalisation).
#include "touchline/server/api_server.h"

#include <gtest/gtest.h>
#include <httplib.h>

#include <fstream>

#include "touchline/tagging/match_schema.h"
#include "touchline/tagging/tag_agreement.h"
#include "touchline/testing/test_data.h"
#include "touchline/util/json.h"
#include "touchline/util/strings.h"

namespace touchline::server {
namespace {

namespace fs = std::filesystem;

constexpr char kToken[] = "test-token-0123456789";

struct TestServer {
  fs::path dir = testing::TempDir();
  fs::path media = dir / "media";
  fs::path web = dir / "web";
  std::string video_bytes;
  std::unique_ptr<ApiServer> server;
  std::unique_ptr<httplib::Client> client;

  explicit TestServer(std::size_t max_body_bytes = 1 << 20) {
    fs::create_directories(media / "clips");
    fs::create_directories(web);
    for (int i = 0; i < 5000; ++i) video_bytes.push_back(static_cast<char>(i * 7 % 251));
    std::ofstream(media / "clips" / "match one.mp4", std::ios::binary) << video_bytes;
    std::ofstream(dir / "secret.txt") << "TOP-SECRET";
    fs::create_symlink(dir / "secret.txt", media / "escape.txt");
    std::ofstream(web / "index.html") << "<!doctype html><title>t</title>";
    std::ofstream(web / "app.js") << "export {};";
    ServerOptions options;
    options.db_path = dir / "tags.db";
    options.media_dir = media;
    options.web_dir = web;
    options.port = 0;
    options.token = kToken;
    options.max_body_bytes = max_body_bytes;
    auto created = ApiServer::Create(options);
    EXPECT_TRUE(created.has_value()) << created.error().ToString();
    if (!created) return;
    server = std::move(*created);
    auto started = server->Start();
    EXPECT_TRUE(started.has_value()) << started.error().ToString();
    client = std::make_unique<httplib::Client>("127.0.0.1", server->port());
    client->set_url_encode(false);
    client->set_keep_alive(false);
  }

  httplib::Headers Auth() const { return {{"Authorization", std::string("Bearer ") + kToken}}; }

  httplib::Result Post(const std::string& path, const Json& body) {
    return client->Post(path.c_str(), Auth(), body.dump(), "application/json");
  }
};

Json BodyJson(const httplib::Result& res) {
  auto parsed = ParseJson(res->body, "response");
  EXPECT_TRUE(parsed.has_value()) << res->body;
  return parsed ? *parsed : Json();
}

TEST(ServerOptions, InvalidInput) {
  ServerOptions options;
  EXPECT_FALSE(options.Validate().has_value());  // No --db.
  options.db_path = "x.db";
  EXPECT_TRUE(options.Validate().has_value());
  EXPECT_EQ(options.bind_address, "127.0.0.1");
  options.port = 70000;
  EXPECT_NE(options.Validate().error().message.find("--port"), std::string::npos);
  options.port = 0;
  options.token = "short";
  EXPECT_NE(options.Validate().error().message.find("--token"), std::string::npos);
  options.token.clear();
  options.media_dir = "/nonexistent/media/folder";
  EXPECT_NE(options.Validate().error().message.find("--media"), std::string::npos);
}

TEST(ApiServer, GeneratesTokenWhenNoneGiven) {
  const fs::path dir = testing::TempDir();
  fs::create_directories(dir / "web");
  std::ofstream(dir / "web" / "index.html") << "<!doctype html>";
  ServerOptions options;
  options.db_path = dir / "t.db";
  options.web_dir = dir / "web";
  options.port = 0;
  auto server = ApiServer::Create(options);
  ASSERT_TRUE(server.has_value()) << server.error().ToString();
  EXPECT_EQ((*server)->token().size(), 32u);
  EXPECT_TRUE(StartsWith((*server)->Url(), "http://127.0.0.1:"));
}

TEST(ApiServer, RequestsWithoutTokenAreRefused) {
  TestServer t;
  ASSERT_TRUE(t.client);
  for (const char* path :
       {"/api/status", "/api/matches", "/media/clips/match%20one.mp4", "/api/does-not-exist"}) {
    auto res = t.client->Get(path);
    ASSERT_TRUE(res) << path;
    EXPECT_EQ(res->status, 401) << path;
    EXPECT_EQ(res->get_header_value("Content-Type"), "application/json");
    EXPECT_NE(BodyJson(res)["error"].get<std::string>().find("token"), std::string::npos);
    EXPECT_EQ(res->body.find(t.video_bytes.substr(0, 20)), std::string::npos);
  }
  auto wrong = t.client->Get("/api/status", {{"Authorization", "Bearer wrong-token-000000"}});
  EXPECT_EQ(wrong->status, 401);
  // The query parameter is accepted for media only (a <video src> cannot send headers).
  EXPECT_EQ(t.client->Get((std::string("/api/status?token=") + kToken).c_str())->status, 401);
  EXPECT_EQ(
      t.client->Get((std::string("/media/clips/match%20one.mp4?token=") + kToken).c_str())->status,
      200);
  // Both header forms work.
  EXPECT_EQ(t.client->Get("/api/status", t.Auth())->status, 200);
  EXPECT_EQ(t.client->Get("/api/status", {{"X-Touchline-Token", kToken}})->status, 200);
  // The front end itself needs no token.
  auto page = t.client->Get("/");
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("<!doctype html>"), std::string::npos);
  EXPECT_NE(page->get_header_value("Content-Security-Policy").find("default-src 'self'"),
            std::string::npos);
  EXPECT_EQ(t.client->Get("/app.js")->get_header_value("Content-Type"),
            "text/javascript; charset=utf-8");
}

TEST(ApiServer, PathTraversalIsRefused) {
  TestServer t;
  ASSERT_TRUE(t.client);
  for (const char* path :
       {"/media/../secret.txt", "/media/clips/../../secret.txt", "/media/%2e%2e/secret.txt",
        "/media/%2E%2E%2Fsecret.txt", "/media/clips%2f..%2f..%2fsecret.txt",
        "/media/%2Fetc%2Fpasswd", "/media//etc/passwd", "/media/escape.txt",
        "/media/..%5csecret.txt", "/media/%2e%2e%2f%2e%2e%2f%2e%2e%2fetc%2fpasswd"}) {
    auto res = t.client->Get(path, t.Auth());
    ASSERT_TRUE(res) << path;
    EXPECT_TRUE(res->status == 403 || res->status == 400) << path << " -> " << res->status;
    EXPECT_EQ(res->body.find("TOP-SECRET"), std::string::npos) << path;
    EXPECT_EQ(res->body.find("root:"), std::string::npos) << path;
    EXPECT_TRUE(BodyJson(res).contains("error")) << path;
  }
  for (const char* path : {"/../secret.txt", "/%2e%2e/secret.txt", "/%2e%2e%2fsecret.txt"}) {
    auto res = t.client->Get(path);
    ASSERT_TRUE(res) << path;
    EXPECT_TRUE(res->status == 403 || res->status == 400) << path << " -> " << res->status;
    EXPECT_EQ(res->body.find("TOP-SECRET"), std::string::npos) << path;
  }
  EXPECT_EQ(t.client->Get("/media/missing.mp4", t.Auth())->status, 404);
}

TEST(ApiServer, ServesByteRanges) {
  TestServer t;
  ASSERT_TRUE(t.client);
  const std::string url = "/media/clips/match%20one.mp4";
  auto whole = t.client->Get(url.c_str(), t.Auth());
  ASSERT_TRUE(whole);
  EXPECT_EQ(whole->status, 200);
  EXPECT_EQ(whole->body, t.video_bytes);
  EXPECT_EQ(whole->get_header_value("Accept-Ranges"), "bytes");
  EXPECT_EQ(whole->get_header_value("Content-Type"), "video/mp4");

  auto headers = t.Auth();
  headers.emplace("Range", "bytes=1000-1999");
  auto part = t.client->Get(url.c_str(), headers);
  EXPECT_EQ(part->status, 206);
  EXPECT_EQ(part->get_header_value("Content-Range"), "bytes 1000-1999/5000");
  EXPECT_EQ(part->body, t.video_bytes.substr(1000, 1000));

  headers = t.Auth();
  headers.emplace("Range", "bytes=-10");
  auto tail = t.client->Get(url.c_str(), headers);
  EXPECT_EQ(tail->status, 206);
  EXPECT_EQ(tail->get_header_value("Content-Range"), "bytes 4990-4999/5000");
  EXPECT_EQ(tail->body, t.video_bytes.substr(4990));

  headers = t.Auth();
  headers.emplace("Range", "bytes=4000-");
  auto open = t.client->Get(url.c_str(), headers);
  EXPECT_EQ(open->status, 206);
  EXPECT_EQ(open->body, t.video_bytes.substr(4000));

  headers = t.Auth();
  headers.emplace("Range", "bytes=5000-6000");
  auto beyond = t.client->Get(url.c_str(), headers);
  EXPECT_EQ(beyond->status, 416);
  EXPECT_EQ(beyond->get_header_value("Content-Range"), "bytes */5000");
  EXPECT_TRUE(BodyJson(beyond).contains("error"));

  for (const char* bad : {"bytes=9-3", "bytes=abc", "bytes=0-1,4-5"}) {
    headers = t.Auth();
    headers.emplace("Range", bad);
    auto res = t.client->Get(url.c_str(), headers);
    ASSERT_TRUE(res) << bad;
    EXPECT_EQ(res->status, 416) << bad;
    EXPECT_TRUE(BodyJson(res).contains("error")) << bad << ": " << res->body;
  }
  // A Range header never cuts a JSON error into pieces.
  headers = t.Auth();
  headers.emplace("Range", "bytes=0-1");
  auto missing = t.client->Get("/media/missing.mp4", headers);
  EXPECT_EQ(missing->status, 404);
  EXPECT_TRUE(BodyJson(missing).contains("error"));
}

TEST(ApiServer, AnswersAreNeverBrotliCompressed) {
  TestServer t;
  ASSERT_TRUE(t.client);
  t.client->set_decompress(false);
  auto headers = t.Auth();
  headers.emplace("Accept-Encoding", "br, gzip");
  auto res = t.client->Get("/api/schema", headers);
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->get_header_value("Content-Encoding"), "gzip");
  headers = t.Auth();
  headers.emplace("Accept-Encoding", "br");
  auto plain = t.client->Get("/api/schema", headers);
  EXPECT_EQ(plain->get_header_value("Content-Encoding"), "");
  EXPECT_TRUE(BodyJson(plain).contains("codes"));
}

TEST(ApiServer, RequestBodySizeIsLimited) {
  TestServer t(4096);
  ASSERT_TRUE(t.client);
  Json big{{"name", std::string(8000, 'x')}};
  auto res = t.Post("/api/matches", big);
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 413);
  EXPECT_TRUE(BodyJson(res).contains("error")) << res->body;
  auto small = t.Post("/api/matches", Json{{"name", "small"}});
  EXPECT_EQ(small->status, 201) << small->body;
}

TEST(ApiServer, BadRequestsGetClearErrors) {
  TestServer t;
  ASSERT_TRUE(t.client);
  auto not_json = t.client->Post("/api/matches", t.Auth(), "{not json", "application/json");
  EXPECT_EQ(not_json->status, 400);
  EXPECT_NE(BodyJson(not_json)["error"].get<std::string>().find("request body"), std::string::npos);
  auto no_name = t.Post("/api/matches", Json{{"video_path", "x.mp4"}});
  EXPECT_EQ(no_name->status, 400);
  EXPECT_NE(BodyJson(no_name)["error"].get<std::string>().find("name"), std::string::npos);
  auto unknown = t.client->Get("/api/nothing-here", t.Auth());
  EXPECT_EQ(unknown->status, 404);
  EXPECT_TRUE(BodyJson(unknown).contains("error"));
  auto missing_match = t.client->Get("/api/matches/999/tags", t.Auth());
  EXPECT_EQ(missing_match->status, 404);
  auto bad_since = t.client->Get("/api/matches/1/changes?since=abc", t.Auth());
  EXPECT_EQ(bad_since->status, 400);
}

TEST(ApiServer, TagLifecycleKeepsHistory) {
  TestServer t;
  ASSERT_TRUE(t.client);
  auto match =
      t.Post("/api/matches",
             Json{{"name", "m1"}, {"video_path", "clips/match one.mp4"}, {"fps_hint", 25}});
  ASSERT_EQ(match->status, 201) << match->body;
  const Json m = BodyJson(match);
  EXPECT_EQ(m["video_url"], "/media/clips/match%20one.mp4");
  const std::string base = "/api/matches/" + std::to_string(m["id"].get<long long>());

  auto created = t.Post(base + "/tags", Json{{"analyst", "alice"},
                                             {"code", "attacking.pass"},
                                             {"start_ms", 1200.0},
                                             {"end_ms", 1500.0},
                                             {"qualifiers", {{"outcome", "complete"}}},
                                             {"x_m", 52.5},
                                             {"y_m", 34.0}});
  ASSERT_EQ(created->status, 201) << created->body;
  const Json tag = BodyJson(created);
  EXPECT_EQ(tag["analyst"], "alice");
  EXPECT_DOUBLE_EQ(tag["start_ms"].get<double>(), 1200.0);
  const std::string tag_url = "/api/tags/" + std::to_string(tag["id"].get<long long>());

  auto listed = t.client->Get((base + "/tags").c_str(), t.Auth());
  ASSERT_EQ(listed->status, 200);
  ASSERT_EQ(BodyJson(listed)["tags"].size(), 1u);
  const long long revision_after_create = BodyJson(listed)["revision"].get<long long>();

  Json edited = tag;
  edited["analyst"] = "bob";
  edited["start_ms"] = 1100.0;
  // A whole-tag replacement must say which revision it replaces.
  Json no_revision = edited;
  no_revision.erase("revision");
  auto refused = t.client->Put(tag_url.c_str(), t.Auth(), no_revision.dump(), "application/json");
  ASSERT_EQ(refused->status, 428) << refused->body;
  EXPECT_NE(refused->body.find("PATCH"), std::string::npos) << refused->body;
  Json stale = edited;
  stale["revision"] = tag["revision"].get<long long>() - 1;
  auto conflict = t.client->Put(tag_url.c_str(), t.Auth(), stale.dump(), "application/json");
  ASSERT_EQ(conflict->status, 409) << conflict->body;
  EXPECT_DOUBLE_EQ(BodyJson(conflict)["tag"]["start_ms"].get<double>(), 1200.0);  // Unchanged.
  auto put = t.client->Put(tag_url.c_str(), t.Auth(), edited.dump(), "application/json");
  ASSERT_EQ(put->status, 200) << put->body;
  EXPECT_EQ(BodyJson(put)["analyst"], "alice");  // The author stays; bob is the editor.
  EXPECT_DOUBLE_EQ(BodyJson(put)["start_ms"].get<double>(), 1100.0);

  auto changes = t.client->Get(
      (base + "/changes?since=" + std::to_string(revision_after_create)).c_str(), t.Auth());
  ASSERT_EQ(changes->status, 200);
  ASSERT_EQ(BodyJson(changes)["changed"].size(), 1u);
  EXPECT_DOUBLE_EQ(BodyJson(changes)["changed"][0]["start_ms"].get<double>(), 1100.0);

  EXPECT_EQ(t.client->Delete(tag_url.c_str(), t.Auth())->status, 400);  // No editor named.
  auto deleted = t.client->Delete((tag_url + "?analyst=bob").c_str(), t.Auth());
  ASSERT_EQ(deleted->status, 200) << deleted->body;
  auto after = t.client->Get(
      (base + "/changes?since=" + std::to_string(revision_after_create)).c_str(), t.Auth());
  EXPECT_EQ(BodyJson(after)["changed"].size(), 0u);
  EXPECT_EQ(BodyJson(after)["deleted"].size(), 1u);

  auto history = t.client->Get((tag_url + "/history").c_str(), t.Auth());
  ASSERT_EQ(history->status, 200);
  const Json h = BodyJson(history)["history"];
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h[0]["kind"], "create");
  EXPECT_EQ(h[1]["kind"], "update");
  EXPECT_EQ(h[1]["editor"], "bob");
  EXPECT_EQ(h[2]["kind"], "delete");
  EXPECT_EQ(t.client->Get(tag_url.c_str(), t.Auth())->status, 404);
}

// PATCH is an RFC 7396 merge patch: each qualifier edit keeps the others,
// null removes, and a stale revision is 409 with the current tag.
TEST(ApiServer, PatchMergesFieldsAndRefusesStaleRevisions) {
  TestServer t;
  ASSERT_TRUE(t.client);
  auto match = t.Post("/api/matches", Json{{"name", "m1"}});
  ASSERT_EQ(match->status, 201) << match->body;
  const std::string base = "/api/matches/" + std::to_string(BodyJson(match)["id"].get<long long>());
  auto created = t.Post(
      base + "/tags",
      Json{{"analyst", "alice"}, {"code", "attacking.pass"}, {"start_ms", 1000.0}, {"notes", "n"}});
  ASSERT_EQ(created->status, 201) << created->body;
  const Json tag = BodyJson(created);
  const std::string url = "/api/tags/" + std::to_string(tag["id"].get<long long>());
  const auto patch = [&](const Json& body) {
    return t.client->Patch(url.c_str(), t.Auth(), body.dump(), "application/json");
  };
  auto a = patch(Json{{"analyst", "alice"}, {"qualifiers", {{"outcome", "success"}}}});
  ASSERT_EQ(a->status, 200) << a->body;
  auto b = patch(Json{{"analyst", "bob"}, {"qualifiers", {{"body_part", "right_foot"}}}});
  ASSERT_EQ(b->status, 200) << b->body;
  auto c = patch(
      Json{{"analyst", "bob"}, {"qualifiers", {{"player", "A7"}}}, {"x_m", 10.0}, {"y_m", 20.0}});
  ASSERT_EQ(c->status, 200) << c->body;
  Json now = BodyJson(c);
  EXPECT_EQ(now["qualifiers"],
            (Json{{"outcome", "success"}, {"body_part", "right_foot"}, {"player", "A7"}}));
  EXPECT_EQ(now["notes"], "n");
  EXPECT_EQ(now["analyst"], "alice");  // The author stays.
  EXPECT_DOUBLE_EQ(now["x_m"].get<double>(), 10.0);

  auto removed = patch(Json{{"analyst", "bob"},
                            {"qualifiers", {{"outcome", nullptr}}},
                            {"x_m", nullptr},
                            {"y_m", nullptr},
                            {"revision", now["revision"]}});
  ASSERT_EQ(removed->status, 200) << removed->body;
  EXPECT_EQ(BodyJson(removed)["qualifiers"], (Json{{"body_part", "right_foot"}, {"player", "A7"}}));
  EXPECT_TRUE(BodyJson(removed)["x_m"].is_null());

  // A second editor still holding the old revision is refused and told the current tag.
  auto stale = patch(Json{{"analyst", "carol"}, {"notes", "mine"}, {"revision", now["revision"]}});
  ASSERT_EQ(stale->status, 409) << stale->body;
  EXPECT_EQ(BodyJson(stale)["tag"]["revision"], BodyJson(removed)["revision"]);
  EXPECT_EQ(BodyJson(stale)["tag"]["notes"], "n");
  EXPECT_EQ(patch(Json{{"notes", "x"}})->status, 400);                        // No editor.
  EXPECT_EQ(patch(Json{{"analyst", "bob"}, {"start_ms", -5}})->status, 400);  // Invalid result.
  EXPECT_EQ(patch(Json{{"analyst", "bob"}, {"revision", "old"}})->status, 400);
  EXPECT_EQ(
      t.client
          ->Patch("/api/tags/999", t.Auth(), Json{{"analyst", "bob"}}.dump(), "application/json")
          ->status,
      404);
  auto history = t.client->Get((url + "/history").c_str(), t.Auth());
  const Json h = BodyJson(history)["history"];
  ASSERT_EQ(h.size(), 5u);
  EXPECT_EQ(h[2]["before"]["qualifiers"], (Json{{"outcome", "success"}}));
  EXPECT_EQ(h[2]["after"]["qualifiers"],
            (Json{{"outcome", "success"}, {"body_part", "right_foot"}}));
}

// Review fixture: alice and bob tag three events (doc: hand-made case).
//   ~1 s: both attacking.pass.short (matched, same code)
//   ~5 s: alice attacking.shot.open_play, bob nothing ("no event")
//   ~9 s: alice attacking.pass.short, bob attacking.pass.long (differ at full
//         codes, agree at level 2 "attacking.pass")
struct ReviewFixture : TestServer {
  std::string base;
  ReviewFixture() {
    if (!client) return;
    auto match = Post("/api/matches", Json{{"name", "review"}});
    base = "/api/matches/" + std::to_string(BodyJson(match)["id"].get<long long>());
    const std::vector<std::tuple<std::string, std::string, double>> tags = {
        {"alice", "attacking.pass.short", 1000},
        {"bob", "attacking.pass.short", 1200},
        {"alice", "attacking.shot.open_play", 5000},
        {"alice", "attacking.pass.short", 9000},
        {"bob", "attacking.pass.long", 9100}};
    for (const auto& [analyst, code, start] : tags) {
      auto r =
          Post(base + "/tags", Json{{"analyst", analyst}, {"code", code}, {"start_ms", start}});
      EXPECT_EQ(r->status, 201) << r->body;
    }
  }
};

TEST(ApiServer, AgreementMatchesTheLibraryAndListsDisagreements) {
  ReviewFixture t;
  ASSERT_TRUE(t.client);
  auto res =
      t.client->Get((t.base + "/agreement?raters=alice,bob&tolerance_s=1").c_str(), t.Auth());
  ASSERT_EQ(res->status, 200) << res->body;
  const Json report = BodyJson(res);
  EXPECT_EQ(report["events"], 3);
  EXPECT_EQ(report["events_all_raters"], 2);
  // sigma_t over the two matched events (starts 1000/1200 and 9000/9100).
  ASSERT_TRUE(report["sigma_t_s"].is_number());

  // The same library call on the same tags gives the same numbers.
  auto list = [&](const std::string& who) {
    auto r = t.client->Get((t.base + "/tags?analyst=" + who).c_str(), t.Auth());
    std::vector<tagging::Tag> tags;
    const Json body = BodyJson(r);
    for (const Json& j : body["tags"]) tags.push_back(tagging::TagFromJson(j, "test").value());
    return tags;
  };
  tagging::TagAgreementOptions options;
  auto expected =
      tagging::ComputeTagAgreement({list("alice"), list("bob")}, {"alice", "bob"}, options);
  ASSERT_TRUE(expected.has_value()) << expected.error().ToString();
  Json expected_json = tagging::ToJson(*expected);
  Json without_list = report;
  without_list.erase("disagreements");
  EXPECT_EQ(without_list, expected_json);

  const Json d = report["disagreements"];
  ASSERT_EQ(d.size(), 2u) << d.dump();
  EXPECT_DOUBLE_EQ(d[0]["time_ms"].get<double>(), 5000);
  EXPECT_EQ(d[0]["codes"]["alice"], "attacking.shot.open_play");
  EXPECT_TRUE(d[0]["codes"]["bob"].is_null());
  EXPECT_DOUBLE_EQ(d[1]["time_ms"].get<double>(), 9050);
  EXPECT_EQ(d[1]["codes"]["bob"], "attacking.pass.long");

  // At level 2 the 9 s event agrees ("attacking.pass" for both).
  auto level2 = t.client->Get((t.base + "/agreement?raters=alice,bob&level=2").c_str(), t.Auth());
  ASSERT_EQ(level2->status, 200) << level2->body;
  EXPECT_EQ(BodyJson(level2)["disagreements"].size(), 1u);

  EXPECT_EQ(t.client->Get((t.base + "/agreement?raters=alice").c_str(), t.Auth())->status, 400);
  EXPECT_EQ(t.client->Get((t.base + "/agreement?raters=alice,nobody").c_str(), t.Auth())->status,
            404);
  EXPECT_EQ(t.client->Get((t.base + "/agreement").c_str(), t.Auth())->status, 400);
  EXPECT_EQ(t.client->Get((t.base + "/agreement?raters=alice,bob&tolerance_s=-1").c_str(), t.Auth())
                ->status,
            400);
}

TEST(ApiServer, QueryReturnsClipWindowsWithLeadAndLag) {
  ReviewFixture t;
  ASSERT_TRUE(t.client);
  auto res =
      t.client->Get((t.base + "/query?where=code%20%5E%3D%20attacking.pass").c_str(), t.Auth());
  ASSERT_EQ(res->status, 200) << res->body;
  const Json hits = BodyJson(res)["hits"];
  ASSERT_EQ(hits.size(), 4u) << hits.dump();
  // Built-in schema: passes have lead 3 s and lag 3 s.
  EXPECT_EQ(hits[0]["tag"]["analyst"], "alice");
  EXPECT_DOUBLE_EQ(hits[0]["clip_start_ms"].get<double>(), 0);  // max(0, 1000 - 3000)
  EXPECT_DOUBLE_EQ(hits[0]["clip_end_ms"].get<double>(), 4000);
  EXPECT_DOUBLE_EQ(hits[2]["clip_start_ms"].get<double>(), 6000);
  EXPECT_DOUBLE_EQ(hits[2]["clip_end_ms"].get<double>(), 12000);

  auto shots =
      t.client->Get((t.base + "/query?where=code%20%5E%3D%20attacking.shot").c_str(), t.Auth());
  const Json shot_hits = BodyJson(shots)["hits"];
  ASSERT_EQ(shot_hits.size(), 1u);
  // Shots: lead 8 s, lag 4 s.
  EXPECT_DOUBLE_EQ(shot_hits[0]["clip_start_ms"].get<double>(), 0);
  EXPECT_DOUBLE_EQ(shot_hits[0]["clip_end_ms"].get<double>(), 9000);

  auto bad = t.client->Get((t.base + "/query?where=code%20%3D%3D%3D").c_str(), t.Auth());
  EXPECT_EQ(bad->status, 400);
  EXPECT_NE(BodyJson(bad)["error"].get<std::string>().find("column"), std::string::npos);
}

TEST(ApiServer, AMatchWithItsOwnSchemaGetsItsButtonsAndClipWindows) {
  ReviewFixture t;
  ASSERT_TRUE(t.client);
  auto other = t.Post("/api/matches", Json{{"name", "other"}});
  const long long other_id = BodyJson(other)["id"].get<long long>();
  // Set the review match's schema through the store, as `tags schema --set`
  // does, while the server runs.
  {
    tagging::TagStoreOptions o;
    o.path = t.dir / "tags.db";
    auto store = tagging::TagStore::Create(o);
    ASSERT_TRUE(store) << store.error().ToString();
    auto m = (*store)->FindMatch("review");
    ASSERT_TRUE(m);
    auto schema = ParseJson(R"({"name": "review-codes", "codes": [
        {"code": "attacking", "children": [{"code": "pass", "children": [{"code": "short", "hotkey": "z"}],
                                            "lead_s": 1, "lag_s": 2},
                                           {"code": "shot", "children": [{"code": "open_play"}]}]}]})");
    ASSERT_TRUE(schema);
    ASSERT_TRUE(tagging::SetMatchSchema(**store, m->id, *schema, "review.json"));
  }
  auto own = t.client->Get((t.base + "/schema").c_str(), t.Auth());
  ASSERT_EQ(own->status, 200) << own->body;
  EXPECT_EQ(BodyJson(own)["source"], "match");
  EXPECT_EQ(BodyJson(own)["name"], "review-codes");
  bool has_z = false;
  const Json own_body = BodyJson(own);  // Kept alive: the loop ranges over a part of it.
  for (const auto& c : own_body["codes"]) has_z = has_z || c["hotkey"].get<std::string>() == "z";
  EXPECT_TRUE(has_z) << own->body;
  auto fallback =
      t.client->Get(("/api/matches/" + std::to_string(other_id) + "/schema").c_str(), t.Auth());
  EXPECT_EQ(BodyJson(fallback)["source"], "server");
  EXPECT_EQ(BodyJson(fallback)["name"], "touchline-builtin");
  // Query clip windows follow the match's lead/lag: 1 s / 2 s for passes.
  auto res =
      t.client->Get((t.base + "/query?where=code%20%5E%3D%20attacking.pass").c_str(), t.Auth());
  ASSERT_EQ(res->status, 200) << res->body;
  const Json hits = BodyJson(res)["hits"];
  ASSERT_EQ(hits.size(), 4u);
  EXPECT_DOUBLE_EQ(hits[0]["clip_start_ms"].get<double>(), 0);     // 1000 - 1000
  EXPECT_DOUBLE_EQ(hits[0]["clip_end_ms"].get<double>(), 3000);    // 1000 + 2000
  EXPECT_DOUBLE_EQ(hits[2]["clip_start_ms"].get<double>(), 8000);  // 9000 - 1000
}

TEST(ApiServer, ExportsCsvAndSportscodeXml) {
  ReviewFixture t;
  ASSERT_TRUE(t.client);
  auto csv = t.client->Get((t.base + "/export?format=csv").c_str(), t.Auth());
  ASSERT_EQ(csv->status, 200) << csv->body;
  EXPECT_EQ(csv->get_header_value("Content-Disposition"), "attachment; filename=\"review.csv\"");
  EXPECT_NE(csv->body.find("attacking.shot.open_play"), std::string::npos);
  EXPECT_NE(csv->body.find("bob"), std::string::npos);

  auto xml = t.client->Get(
      (t.base + "/export?format=sportscode&where=code%20%5E%3D%20attacking.shot").c_str(),
      t.Auth());
  ASSERT_EQ(xml->status, 200) << xml->body;
  EXPECT_EQ(xml->get_header_value("Content-Type"), "application/xml");
  EXPECT_NE(xml->body.find("attacking.shot.open_play"), std::string::npos);
  EXPECT_EQ(xml->body.find("attacking.pass"), std::string::npos);

  EXPECT_EQ(t.client->Get((t.base + "/export?format=pdf").c_str(), t.Auth())->status, 400);
}

}  // namespace
}  // namespace touchline::server
