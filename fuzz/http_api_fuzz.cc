// The HTTP API end to end: a real `touchline serve` (ApiServer) on a loopback
// port, started once per process, gets each input as a request. The first
// byte picks the route, the rest is the body, the query string, the Range
// header or the path. Oracles: no 5xx answer (bad input is a 4xx naming what
// is wrong; 500 means an uncaught exception or a store error), and no answer
// ever contains the file outside the media folder that a symlink points to.
#include <fmt/format.h>
#include <httplib.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>

#include "fuzz_target.h"
#include "touchline/server/api_server.h"
#include "touchline/util/json.h"

namespace {

namespace fs = std::filesystem;
constexpr char kToken[] = "fuzz-token-0123456789";
constexpr char kSecret[] = "TOP-SECRET-OUTSIDE-MEDIA";

struct Server {
  std::unique_ptr<touchline::server::ApiServer> server;
  std::unique_ptr<httplib::Client> client;
  httplib::Headers auth{{"Authorization", std::string("Bearer ") + kToken}};
};

[[noreturn]] void Fail(const std::string& what) {
  std::fprintf(stderr, "http_api: %s\n", what.c_str());
  std::abort();
}

Server& TheServer() {
  static Server* s = [] {
    auto* s = new Server();
    const fs::path dir = touchline::fuzz::ScratchDir();
    fs::create_directories(dir / "media" / "clips");
    fs::create_directories(dir / "web");
    std::string video;
    for (int i = 0; i < 4096; ++i) video.push_back(static_cast<char>(i * 7 % 251));
    std::ofstream(dir / "media" / "clips" / "match.mp4", std::ios::binary) << video;
    std::ofstream(dir / "secret.txt") << kSecret;
    fs::create_symlink(dir / "secret.txt", dir / "media" / "escape.txt");
    std::ofstream(dir / "web" / "index.html") << "<!doctype html><title>t</title>";
    touchline::server::ServerOptions options;
    options.db_path = dir / "tags.db";
    options.media_dir = dir / "media";
    options.web_dir = dir / "web";
    options.port = 0;
    options.token = kToken;
    options.max_body_bytes = 1 << 16;
    auto created = touchline::server::ApiServer::Create(options);
    if (!created) Fail(created.error().ToString());
    s->server = std::move(*created);
    if (auto started = s->server->Start(); !started) Fail(started.error().ToString());
    s->client = std::make_unique<httplib::Client>("127.0.0.1", s->server->port());
    s->client->set_url_encode(false);
    s->client->set_keep_alive(true);
    // One analyst, one match with a video, one tag: ids 1.
    const auto setup = [&](const char* path, const char* body) {
      auto res = s->client->Post(path, s->auth, body, "application/json");
      if (!res || res->status / 100 != 2) Fail(std::string("setup ") + path);
    };
    setup("/api/analysts", R"({"analyst": "ana"})");
    setup("/api/matches", R"({"name": "m", "video_path": "clips/match.mp4", "fps_hint": 25})");
    setup("/api/matches/1/tags",
          R"({"analyst": "ana", "code": "attacking.pass", "start_ms": 1000, "players": ["A10"]})");
    return s;
  }();
  return *s;
}

std::string Encode(std::string_view text) {
  std::string out;
  for (unsigned char c : text) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
      out.push_back(static_cast<char>(c));
    } else {
      out += fmt::format("%{:02X}", c);
    }
  }
  return out;
}

// A raw query string: '&' and '=' kept so the input chooses the
// parameters; bytes a request line cannot carry percent-encoded.
std::string QueryString(std::string_view text) {
  std::string out;
  for (unsigned char c : text) {
    if (c > 0x20 && c < 0x7f && c != '#' && c != '%') {
      out.push_back(static_cast<char>(c));
    } else {
      out += fmt::format("%{:02X}", c);
    }
  }
  return out;
}

// A header value without the bytes HTTP forbids in one.
std::string HeaderValue(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c != '\r' && c != '\n' && c != '\0') out.push_back(c);
  }
  return out;
}

void Run(std::string_view data) {
  if (data.empty()) return;
  Server& s = TheServer();
  const unsigned route = static_cast<unsigned char>(data[0]) % 14;
  const std::string rest(data.substr(1));
  std::string what;
  const auto post = [&](const std::string& path) {
    what = "POST " + path;
    return s.client->Post(path, s.auth, rest, "application/json");
  };
  const auto get = [&](const std::string& path, httplib::Headers headers = {}) {
    what = "GET " + path;
    headers.insert(s.auth.begin(), s.auth.end());
    return s.client->Get(path, headers);
  };
  httplib::Result res = [&] {
    switch (route) {
      case 0:
        return post("/api/matches");
      case 1:
        return post("/api/analysts");
      case 2:
        return post("/api/matches/1/tags");
      case 3:
        what = "PATCH /api/tags/1";
        return s.client->Patch("/api/tags/1", s.auth, rest, "application/json");
      case 4:
        what = "PUT /api/tags/1";
        return s.client->Put("/api/tags/1", s.auth, rest, "application/json");
      case 5:
        return get("/api/matches/1/tags?" + QueryString(rest));
      case 6:
        return get("/api/matches/1/query?where=" + Encode(rest));
      case 7:
        return get("/api/matches/1/export?format=sportscode&where=" + Encode(rest));
      case 8:
        return get("/api/matches/1/agreement?raters=ana," + QueryString(rest));
      case 9:
        return get("/api/matches/1/changes?since=" + Encode(rest));
      case 10:
        return get("/media/clips/match.mp4", {{"Range", HeaderValue(rest)}});
      case 11:
        return get("/media/" + Encode(rest));
      case 12:
        return get("/api/matches/1/tags?code=" + Encode(rest) + "&from_ms=0&to_ms=" + Encode(rest));
      default:
        what = "DELETE /api/tags/2";  // Tags after the first come from route 2.
        return s.client->Delete("/api/tags/2?analyst=" + Encode(rest), s.auth);
    }
  }();
  if (!res) Fail(what + ": no answer (" + httplib::to_string(res.error()) + ")");
  if (res->status >= 500) Fail(what + ": HTTP " + std::to_string(res->status) + " " + res->body);
  if (res->body.find(kSecret) != std::string::npos)
    Fail(what + ": served a file outside the media folder");
}

}  // namespace
TOUCHLINE_FUZZ_TARGET(http_api, Run);
