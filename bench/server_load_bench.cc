// Load test of `touchline serve` on loopback (bench/RESULTS.md, "Server
// under load"): N simulated analysts tag one match at once for a fixed time
// (POST a tag, PATCH every fourth one with its revision, as the web UI
// does), each with a second connection polling /changes every second as the
// UI's lanes do, while reader threads fetch random byte ranges of a real
// match video and compare them with the file. Afterwards every acknowledged
// tag (201) and edit (200) is looked up in the store through the API.
// Prints per-request-kind counts, errors and latency percentiles; exits 1
// when any request failed or an acknowledged write is missing.
//
// usage: server_load_bench [--analysts 20] [--seconds 30] [--readers 4]
//                          [--think-ms 0] [--range-kib 256] [--video PATH]
// The video defaults to the shared DFL clip (TOUCHLINE_DATA_DIR).
#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "touchline/server/api_server.h"
#include "touchline/util/file.h"
#include "touchline/util/json.h"
#include "touchline/util/paths.h"

namespace touchline {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr char kToken[] = "load-test-token-0123456789";

struct Options {
  int analysts = 20;
  double seconds = 30;
  int readers = 4;
  int think_ms = 0;
  int range_kib = 256;
  fs::path video;
};

// Latencies and errors of one kind of request, merged from all threads.
struct Stats {
  std::mutex mutex;
  std::map<std::string, std::vector<double>> latency_ms;
  std::map<std::string, int> errors;
  std::vector<std::string> first_errors;

  void Add(const std::string& kind, double ms) {
    std::lock_guard lock(mutex);
    latency_ms[kind].push_back(ms);
  }
  void Error(const std::string& kind, const std::string& what) {
    std::lock_guard lock(mutex);
    ++errors[kind];
    latency_ms[kind];
    if (first_errors.size() < 10) first_errors.push_back(kind + ": " + what);
  }
};

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(p / 100.0 * (v.size() - 1) + 0.5));
  return v[i];
}

httplib::Headers Auth() { return {{"Authorization", std::string("Bearer ") + kToken}}; }

std::unique_ptr<httplib::Client> MakeClient(int port) {
  auto client = std::make_unique<httplib::Client>("127.0.0.1", port);
  client->set_keep_alive(true);
  client->set_tcp_nodelay(true);
  client->set_read_timeout(30, 0);
  return client;
}

// What one analyst got acknowledged.
struct Acknowledged {
  std::string analyst;
  std::map<std::int64_t, std::string> notes_by_id;  // 201 answers.
  std::vector<std::int64_t> patched;                // 200 answers to the PATCH.
};

void Analyst(int port, int index, Clock::time_point deadline, const Options& options, Stats& stats,
             Acknowledged& ack) {
  auto client = MakeClient(port);
  ack.analyst = "analyst" + std::to_string(index);
  const auto timed = [&](const std::string& kind, auto&& request) {
    const auto t0 = Clock::now();
    httplib::Result res = request();
    stats.Add(kind, std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    return res;
  };
  auto signin = timed("POST analysts", [&] {
    return client->Post("/api/analysts", Auth(), Json{{"analyst", ack.analyst}}.dump(),
                        "application/json");
  });
  if (!signin || signin->status != 200) {
    stats.Error("POST analysts", signin ? std::to_string(signin->status)
                                        : "no answer: " + httplib::to_string(signin.error()));
    return;
  }
  static const char* kCodes[] = {"attacking.pass", "attacking.shot", "defending.tackle",
                                 "set_piece.corner"};
  std::mt19937 rng(index);
  for (int i = 0; Clock::now() < deadline; ++i) {
    const std::string notes = ack.analyst + "-" + std::to_string(i);
    Json body{{"analyst", ack.analyst},
              {"code", kCodes[rng() % 4]},
              {"start_ms", 1000.0 * i + index},
              {"players", Json::array({"A" + std::to_string(index % 11 + 1)})},
              {"team", "A"},
              {"notes", notes}};
    auto res = timed("POST tag", [&] {
      return client->Post("/api/matches/1/tags", Auth(), body.dump(), "application/json");
    });
    if (!res || res->status != 201) {
      stats.Error("POST tag", res ? std::to_string(res->status) + " " + res->body
                                  : "no answer: " + httplib::to_string(res.error()));
      continue;
    }
    auto tag = ParseJson(res->body, "POST answer");
    if (!tag) {
      stats.Error("POST tag", tag.error().message);
      continue;
    }
    const std::int64_t id = tag->at("id").get<std::int64_t>();
    ack.notes_by_id[id] = notes;
    if (i % 4 == 3) {
      Json patch{{"analyst", ack.analyst},
                 {"revision", tag->at("revision")},
                 {"qualifiers", {{"outcome", "complete"}}}};
      auto patched = timed("PATCH tag", [&] {
        return client->Patch("/api/tags/" + std::to_string(id), Auth(), patch.dump(),
                             "application/json");
      });
      if (!patched || patched->status != 200) {
        stats.Error("PATCH tag", patched ? std::to_string(patched->status) + " " + patched->body
                                         : "no answer: " + httplib::to_string(patched.error()));
      } else {
        ack.patched.push_back(id);
      }
    }
    if (options.think_ms > 0)
      std::this_thread::sleep_for(std::chrono::milliseconds(options.think_ms));
  }
}

// The UI's lane refresh: /changes since the last revision, once a second.
void Poller(int port, Clock::time_point deadline, Stats& stats) {
  auto client = MakeClient(port);
  long long revision = 0;
  while (Clock::now() < deadline) {
    const auto t0 = Clock::now();
    auto res = client->Get("/api/matches/1/changes?since=" + std::to_string(revision), Auth());
    stats.Add("GET changes", std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    if (!res || res->status != 200) {
      stats.Error("GET changes", res ? std::to_string(res->status)
                                     : "no answer: " + httplib::to_string(res.error()));
    } else if (auto j = ParseJson(res->body, "changes"); j) {
      revision = j->at("revision").get<long long>();
    }
    std::this_thread::sleep_until(t0 + std::chrono::seconds(1));
  }
}

void Reader(int port, int index, const std::string& video, const std::string& url,
            Clock::time_point deadline, const Options& options, Stats& stats) {
  auto client = MakeClient(port);
  std::mt19937_64 rng(1000 + index);
  const std::uint64_t chunk = static_cast<std::uint64_t>(options.range_kib) * 1024;
  while (Clock::now() < deadline) {
    const std::uint64_t first = rng() % video.size();
    const std::uint64_t last = std::min<std::uint64_t>(first + chunk, video.size()) - 1;
    httplib::Headers headers = Auth();
    headers.emplace("Range", "bytes=" + std::to_string(first) + "-" + std::to_string(last));
    const auto t0 = Clock::now();
    auto res = client->Get(url, headers);
    stats.Add("GET video range",
              std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    if (!res || res->status != 206) {
      stats.Error("GET video range", res ? std::to_string(res->status)
                                         : "no answer: " + httplib::to_string(res.error()));
    } else if (res->body != video.substr(first, last - first + 1)) {
      stats.Error("GET video range", "bytes differ from the file at " + std::to_string(first));
    }
  }
}

int Run(const Options& options) {
  auto video = ReadFileToString(options.video);
  if (!video) {
    std::fprintf(stderr, "server_load_bench: %s\n", video.error().ToString().c_str());
    return 2;
  }
  const fs::path dir = fs::temp_directory_path() / ("touchline_load_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "index.html") << "<!doctype html><title>load</title>";
  server::ServerOptions server_options;
  server_options.db_path = dir / "tags.db";
  server_options.media_dir = options.video.parent_path();
  server_options.web_dir = dir;
  server_options.port = 0;
  server_options.token = kToken;
  auto created = server::ApiServer::Create(server_options);
  if (!created) {
    std::fprintf(stderr, "server_load_bench: %s\n", created.error().ToString().c_str());
    return 2;
  }
  auto& srv = *created;
  if (auto started = srv->Start(); !started) {
    std::fprintf(stderr, "server_load_bench: %s\n", started.error().ToString().c_str());
    return 2;
  }
  {
    auto client = MakeClient(srv->port());
    auto res = client->Post(
        "/api/matches", Auth(),
        Json{{"name", "load"}, {"video_path", options.video.filename().string()}, {"fps_hint", 25}}
            .dump(),
        "application/json");
    if (!res || res->status / 100 != 2) {
      std::fprintf(stderr, "server_load_bench: cannot add the match\n");
      return 2;
    }
  }
  Stats stats;
  std::vector<Acknowledged> acks(options.analysts);
  std::vector<std::thread> threads;
  const auto start = Clock::now();
  const auto deadline =
      start + std::chrono::milliseconds(static_cast<long long>(options.seconds * 1000));
  const std::string url = "/media/" + options.video.filename().string();
  for (int i = 0; i < options.analysts; ++i) {
    threads.emplace_back(Analyst, srv->port(), i, deadline, std::cref(options), std::ref(stats),
                         std::ref(acks[i]));
    threads.emplace_back(Poller, srv->port(), deadline, std::ref(stats));
  }
  for (int i = 0; i < options.readers; ++i) {
    threads.emplace_back(Reader, srv->port(), i, std::cref(*video), url, deadline,
                         std::cref(options), std::ref(stats));
  }
  for (auto& t : threads) t.join();
  const double elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();

  // Every acknowledged write must be in the store.
  size_t acknowledged = 0, lost = 0, patches = 0, lost_patches = 0;
  auto client = MakeClient(srv->port());
  for (const Acknowledged& a : acks) {
    auto res = client->Get("/api/matches/1/tags?analyst=" + a.analyst, Auth());
    if (!res || res->status != 200) {
      stats.Error("GET tags (check)", res ? std::to_string(res->status)
                                          : "no answer: " + httplib::to_string(res.error()));
      continue;
    }
    auto body = ParseJson(res->body, "tags");
    std::map<std::int64_t, Json> stored;
    for (const Json& t : body->at("tags")) stored[t.at("id").get<std::int64_t>()] = t;
    for (const auto& [id, notes] : a.notes_by_id) {
      ++acknowledged;
      auto it = stored.find(id);
      if (it == stored.end() || it->second.value("notes", "") != notes) ++lost;
    }
    for (std::int64_t id : a.patched) {
      ++patches;
      auto it = stored.find(id);
      if (it == stored.end() || it->second["qualifiers"].value("outcome", "") != "complete") {
        ++lost_patches;
      }
    }
  }
  srv->Stop();
  std::error_code ignored;
  fs::remove_all(dir, ignored);

  std::printf(
      "server_load_bench: %d analysts (+%d pollers), %d range readers (%d KiB), think %d ms, "
      "%.1f s, video %s (%zu bytes)\n",
      options.analysts, options.analysts, options.readers, options.range_kib, options.think_ms,
      elapsed_s, options.video.filename().c_str(), video->size());
  std::printf("%-18s %8s %7s %8s %8s %8s %8s\n", "request", "count", "errors", "per s", "p50 ms",
              "p99 ms", "max ms");
  int errors = 0;
  for (const auto& [kind, v] : stats.latency_ms) {
    const int e = stats.errors.count(kind) ? stats.errors.at(kind) : 0;
    errors += e;
    std::printf("%-18s %8zu %7d %8.1f %8.2f %8.2f %8.2f\n", kind.c_str(), v.size(), e,
                v.size() / elapsed_s, Percentile(v, 50), Percentile(v, 99),
                v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()));
  }
  std::printf(
      "tags acknowledged %zu, missing or changed in the store %zu; edits acknowledged %zu, "
      "missing %zu\n",
      acknowledged, lost, patches, lost_patches);
  for (const std::string& e : stats.first_errors) std::printf("error: %s\n", e.c_str());
  return errors == 0 && lost == 0 && lost_patches == 0 ? 0 : 1;
}

}  // namespace
}  // namespace touchline

int main(int argc, char** argv) {
  touchline::Options options;
  options.video = touchline::DataPath("videos/dfl-bundesliga-08fd33_4/08fd33_4.mp4");
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const std::string value = argv[i + 1];
    if (flag == "--analysts")
      options.analysts = std::stoi(value);
    else if (flag == "--seconds")
      options.seconds = std::stod(value);
    else if (flag == "--readers")
      options.readers = std::stoi(value);
    else if (flag == "--think-ms")
      options.think_ms = std::stoi(value);
    else if (flag == "--range-kib")
      options.range_kib = std::stoi(value);
    else if (flag == "--video")
      options.video = value;
    else {
      std::fprintf(stderr, "server_load_bench: unknown flag %s\n", flag.c_str());
      return 2;
    }
  }
  return touchline::Run(options);
}
