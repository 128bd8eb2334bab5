// Two `touchline serve` processes on one PostgreSQL tag store (a real
// PostgreSQL 15 cluster started by the test, testing/services.h), as a club
// runs them behind a load balancer: a tag made through one server is listed
// and polled through the other, an edit through the other is seen by the
// first, and a stale edit gets 409 whichever server it reaches.
#include <gtest/gtest.h>
#include <httplib.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <regex>
#include <thread>

#include "touchline/testing/services.h"
#include "touchline/testing/test_data.h"
#include "touchline/util/file.h"
#include "touchline/util/json.h"

namespace touchline::server {
namespace {

namespace fs = std::filesystem;
constexpr char kToken[] = "two-servers-token-0123456789";

struct ServeProcess {
  pid_t pid = -1;
  int port = 0;
  fs::path log;
  ~ServeProcess() {
    if (pid > 0) {
      kill(pid, SIGTERM);
      int status = 0;
      waitpid(pid, &status, 0);
    }
  }
};

// Starts `touchline serve --port 0` and reads its port from the
// "listening on http://127.0.0.1:PORT/" line.
void StartServe(const std::string& db, const fs::path& web, const fs::path& log, ServeProcess* p) {
  const std::string bin = testing::TouchlineBinary().string();
  p->log = log;
  p->pid = fork();
  if (p->pid == 0) {
    FILE* f = std::fopen(log.c_str(), "w");
    if (f) {
      dup2(fileno(f), STDOUT_FILENO);
      dup2(fileno(f), STDERR_FILENO);
    }
    execl(bin.c_str(), bin.c_str(), "serve", "--db", db.c_str(), "--web", web.c_str(), "--port",
          "0", "--token", kToken, static_cast<char*>(nullptr));
    _exit(127);
  }
  const std::regex listening(R"(listening on http://127\.0\.0\.1:(\d+)/)");
  for (int i = 0; i < 600 && p->port == 0; ++i) {
    std::smatch m;
    std::string text = ReadFileToString(log).value_or("");
    if (std::regex_search(text, m, listening)) p->port = std::stoi(m[1]);
    if (p->port == 0) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_GT(p->port, 0) << "serve did not start: " << ReadFileToString(log).value_or("");
}

httplib::Headers Auth() { return {{"Authorization", std::string("Bearer ") + kToken}}; }

TEST(MultiServe, TwoServeProcessesOnOnePostgresDatabaseSeeEachOthersTags) {
  const std::string db = testing::NewPostgresDatabase();
  ASSERT_FALSE(db.empty());
  const fs::path dir = testing::TempDir();
  fs::create_directories(dir / "web");
  std::ofstream(dir / "web" / "index.html") << "<!doctype html><title>t</title>";
  ServeProcess a, b;
  StartServe(db, dir / "web", dir / "a.log", &a);
  StartServe(db, dir / "web", dir / "b.log", &b);
  ASSERT_TRUE(a.port > 0 && b.port > 0);
  httplib::Client ca("127.0.0.1", a.port), cb("127.0.0.1", b.port);

  auto match = ca.Post("/api/matches", Auth(), R"({"name": "derby"})", "application/json");
  ASSERT_TRUE(match && match->status == 201) << (match ? match->body : "no answer");
  const auto match_id = Json::parse(match->body)["id"].get<long long>();
  const std::string tags = "/api/matches/" + std::to_string(match_id) + "/tags";
  auto made =
      ca.Post(tags, Auth(), R"({"analyst": "alice", "code": "attacking.pass", "start_ms": 1500})",
              "application/json");
  ASSERT_TRUE(made && made->status == 201) << (made ? made->body : "no answer");
  const Json tag = Json::parse(made->body);

  // Server B lists and polls the tag server A stored.
  auto listed = cb.Get(tags, Auth());
  ASSERT_TRUE(listed && listed->status == 200) << (listed ? listed->body : "no answer");
  EXPECT_NE(listed->body.find("\"attacking.pass\""), std::string::npos) << listed->body;
  auto changes = cb.Get("/api/matches/" + std::to_string(match_id) + "/changes?since=0", Auth());
  ASSERT_TRUE(changes && changes->status == 200);
  EXPECT_NE(changes->body.find("\"id\":" + std::to_string(tag["id"].get<long long>())),
            std::string::npos)
      << changes->body;

  // An edit through B is seen by A; the same stale edit through A is a conflict.
  const std::string one = "/api/tags/" + std::to_string(tag["id"].get<long long>());
  Json patch = {{"analyst", "bob"}, {"revision", tag["revision"]}, {"notes", "from b"}};
  auto edited = cb.Patch(one, Auth(), patch.dump(), "application/json");
  ASSERT_TRUE(edited && edited->status == 200) << (edited ? edited->body : "no answer");
  auto seen = ca.Get(tags, Auth());
  ASSERT_TRUE(seen && seen->status == 200);
  EXPECT_NE(seen->body.find("from b"), std::string::npos) << seen->body;
  patch["notes"] = "stale from a";
  auto stale = ca.Patch(one, Auth(), patch.dump(), "application/json");
  ASSERT_TRUE(stale);
  EXPECT_EQ(stale->status, 409) << stale->body;
}

}  // namespace
}  // namespace touchline::server
