// The server with many analysts at once (the correctness part of
// bench/server_load_bench.cc, bounded by request counts, not time): 20
// analysts each POST tags and PATCH every third one over their own
// keep-alive connection while two readers fetch byte ranges of a media file.
// No request may fail, every acknowledged tag and edit must be in the store,
// and every range must hold the file's bytes.
#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <fstream>
#include <map>
#include <mutex>
#include <random>
#include <thread>

#include "touchline/server/api_server.h"
#include "touchline/testing/test_data.h"
#include "touchline/util/json.h"

namespace touchline::server {
namespace {

namespace fs = std::filesystem;
constexpr char kToken[] = "concurrency-token-0123456789";

httplib::Headers Auth() { return {{"Authorization", std::string("Bearer ") + kToken}}; }

std::unique_ptr<httplib::Client> Client(int port) {
  auto client = std::make_unique<httplib::Client>("127.0.0.1", port);
  client->set_keep_alive(true);
  client->set_read_timeout(60, 0);
  client->set_connection_timeout(30, 0);
  return client;
}

// Sends a request, again when the connection could not be made (the
// request never reached the server, so a retry cannot duplicate it): the
// packaged cpp-httplib listens with a backlog of 5, and 22 clients connecting
// at once on a loaded 2-core machine can find it full, as a browser would
// and then retry. Any other failure is returned as it is.
template <typename Send>
httplib::Result WithConnectRetry(Send send) {
  for (int attempt = 0;; ++attempt) {
    httplib::Result res = send();
    if (res || res.error() != httplib::Error::Connection || attempt >= 20) return res;
    std::this_thread::sleep_for(std::chrono::milliseconds(50 * (attempt + 1)));
  }
}

std::string NoAnswer(const httplib::Result& res) {
  return "no answer (" + httplib::to_string(res.error()) + ")";
}

TEST(ConcurrentTagging, TwentyAnalystsLoseNothing) {
  const fs::path dir = testing::TempDir();
  fs::create_directories(dir / "media");
  std::string video;
  std::mt19937 bytes(7);
  for (int i = 0; i < 300'000; ++i) video.push_back(static_cast<char>(bytes() & 0xff));
  std::ofstream(dir / "media" / "match.mp4", std::ios::binary) << video;
  std::ofstream(dir / "index.html") << "<!doctype html><title>t</title>";
  ServerOptions options;
  options.db_path = dir / "tags.db";
  options.media_dir = dir / "media";
  options.web_dir = dir;
  options.port = 0;
  options.token = kToken;
  auto created = ApiServer::Create(options);
  ASSERT_TRUE(created) << created.error().ToString();
  auto& server = *created;
  ASSERT_TRUE(server->Start());
  {
    auto res = Client(server->port())
                   ->Post("/api/matches", Auth(),
                          R"({"name": "m", "video_path": "match.mp4", "fps_hint": 25})",
                          "application/json");
    ASSERT_TRUE(res && res->status == 201) << (res ? res->body : "no answer");
  }

  constexpr int kAnalysts = 20;
  constexpr int kTagsEach = 12;
  constexpr int kRangesEach = 40;
  std::mutex mutex;
  std::vector<std::string> failures;
  const auto fail = [&](std::string what) {
    std::lock_guard lock(mutex);
    failures.push_back(std::move(what));
  };
  // Acknowledged per analyst: tag id -> notes; ids whose PATCH got 200.
  std::vector<std::map<std::int64_t, std::string>> acked(kAnalysts);
  std::vector<std::vector<std::int64_t>> patched(kAnalysts);
  std::vector<std::thread> threads;
  for (int a = 0; a < kAnalysts; ++a) {
    threads.emplace_back([&, a] {
      auto client = Client(server->port());
      const std::string name = "analyst" + std::to_string(a);
      for (int i = 0; i < kTagsEach; ++i) {
        const std::string notes = name + "-" + std::to_string(i);
        Json body{{"analyst", name},
                  {"code", "attacking.pass"},
                  {"start_ms", 100 * i},
                  {"players", Json::array({"A" + std::to_string(a)})},
                  {"notes", notes}};
        auto res = WithConnectRetry([&] {
          return client->Post("/api/matches/1/tags", Auth(), body.dump(), "application/json");
        });
        if (!res || res->status != 201) {
          fail("POST " + notes + ": " +
               (res ? std::to_string(res->status) + res->body : NoAnswer(res)));
          continue;
        }
        const Json tag = Json::parse(res->body);
        const std::int64_t id = tag.at("id").get<std::int64_t>();
        acked[a][id] = notes;
        if (i % 3 == 2) {
          Json patch{{"analyst", name},
                     {"revision", tag.at("revision")},
                     {"qualifiers", {{"outcome", "complete"}}}};
          auto p = WithConnectRetry([&] {
            return client->Patch("/api/tags/" + std::to_string(id), Auth(), patch.dump(),
                                 "application/json");
          });
          if (!p || p->status != 200) {
            fail("PATCH " + notes + ": " + (p ? std::to_string(p->status) + p->body : NoAnswer(p)));
          } else {
            patched[a].push_back(id);
          }
        }
      }
    });
  }
  for (int r = 0; r < 2; ++r) {
    threads.emplace_back([&, r] {
      auto client = Client(server->port());
      std::mt19937 rng(100 + r);
      for (int i = 0; i < kRangesEach; ++i) {
        const size_t first = rng() % video.size();
        const size_t last = std::min(first + 65'535, video.size() - 1);
        httplib::Headers headers = Auth();
        headers.emplace("Range", "bytes=" + std::to_string(first) + "-" + std::to_string(last));
        auto res = WithConnectRetry([&] { return client->Get("/media/match.mp4", headers); });
        if (!res || res->status != 206) {
          fail("range " + std::to_string(first) + ": " +
               (res ? std::to_string(res->status) : NoAnswer(res)));
        } else if (res->body != video.substr(first, last - first + 1)) {
          fail("range " + std::to_string(first) + ": bytes differ from the file");
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_TRUE(failures.empty()) << failures.size() << " failed requests, first: " << failures[0];

  auto client = Client(server->port());
  size_t stored_total = 0;
  for (int a = 0; a < kAnalysts; ++a) {
    auto res = client->Get("/api/matches/1/tags?analyst=analyst" + std::to_string(a), Auth());
    ASSERT_TRUE(res && res->status == 200);
    const Json body = Json::parse(res->body);
    std::map<std::int64_t, Json> stored;
    for (const Json& t : body.at("tags")) stored[t.at("id").get<std::int64_t>()] = t;
    stored_total += stored.size();
    EXPECT_EQ(acked[a].size(), static_cast<size_t>(kTagsEach)) << "analyst " << a;
    EXPECT_EQ(stored.size(), acked[a].size()) << "analyst " << a;
    for (const auto& [id, notes] : acked[a]) {
      ASSERT_TRUE(stored.contains(id)) << "acknowledged tag " << notes << " is lost";
      EXPECT_EQ(stored[id].at("notes"), notes);
      EXPECT_EQ(stored[id].at("players"), Json::array({"A" + std::to_string(a)}));
    }
    for (std::int64_t id : patched[a]) {
      EXPECT_EQ(stored[id]["qualifiers"].value("outcome", ""), "complete")
          << "edit of " << id << " lost";
    }
    EXPECT_EQ(patched[a].size(), static_cast<size_t>(kTagsEach / 3));
  }
  EXPECT_EQ(stored_total, static_cast<size_t>(kAnalysts * kTagsEach));
  // Every write got its own revision: the store's revision counts them all.
  auto status = client->Get("/api/status", Auth());
  ASSERT_TRUE(status && status->status == 200);
  EXPECT_EQ(Json::parse(status->body).at("revision").get<long long>(),
            kAnalysts * kTagsEach + kAnalysts * (kTagsEach / 3));
  server->Stop();
}

}  // namespace
}  // namespace touchline::server
