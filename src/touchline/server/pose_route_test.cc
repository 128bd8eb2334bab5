// GET /api/matches/{id}/pose and the analysis answer's has_pose, over a real
// ApiServer on an ephemeral localhost port with a pose.csv written by the
// test (FormatPoseCsvRow, the writer `touchline analyze --pose` uses).
#include <gtest/gtest.h>
#include <httplib.h>

#include <algorithm>
#include <fstream>

#include "touchline/pose/pose_table.h"
#include "touchline/server/api_server.h"
#include "touchline/testing/test_data.h"
#include "touchline/util/json.h"

namespace touchline::server {
namespace {

namespace fs = std::filesystem;

constexpr char kToken[] = "pose-test-token-0123456789";

// A media folder with clips/match.mp4 (its bytes do not matter here) and its
// analyze folder clips/match/ holding a tracks.csv; the test adds pose.csv.
struct PoseServer {
  fs::path dir = testing::TempDir();
  fs::path media = dir / "media";
  fs::path analysis = media / "clips" / "match";
  std::unique_ptr<ApiServer> server;
  std::unique_ptr<httplib::Client> client;
  std::int64_t match_id = 0;

  PoseServer() {
    fs::create_directories(analysis);
    fs::create_directories(dir / "web");
    std::ofstream(dir / "web" / "index.html") << "<!doctype html>";
    std::ofstream(media / "clips" / "match.mp4", std::ios::binary) << "not really a video";
    std::ofstream(analysis / "tracks.csv")
        << "frame,time_ms,track_id,role,team,bbox_x_px,bbox_y_px,bbox_w_px,bbox_h_px,foot_x_px,"
           "foot_y_px,x_m,y_m,speed_mps,visible,interpolated,confidence\n"
           "0,0,7,player,A,10,20,30,60,25,80,1,2,0,1,0,0.9\n"
           "1,40,7,player,A,13,20,30,60,28,80,1,2,0,1,0,0.9\n";
    ServerOptions options;
    options.db_path = dir / "tags.db";
    options.media_dir = media;
    options.web_dir = dir / "web";
    options.port = 0;
    options.token = kToken;
    auto created = ApiServer::Create(options);
    EXPECT_TRUE(created.has_value()) << created.error().ToString();
    if (!created) return;
    server = std::move(*created);
    auto started = server->Start();
    EXPECT_TRUE(started.has_value()) << started.error().ToString();
    client = std::make_unique<httplib::Client>("127.0.0.1", server->port());
    client->set_url_encode(false);
    client->set_keep_alive(false);
    auto match = client->Post(
        "/api/matches", Auth(),
        Json{{"name", "pose match"}, {"video_path", "clips/match.mp4"}}.dump(), "application/json");
    EXPECT_TRUE(match && match->status == 201) << (match ? match->body : "no answer");
    if (match && match->status == 201)
      match_id = ParseJson(match->body, "match")->at("id").get<std::int64_t>();
  }

  httplib::Headers Auth() const { return {{"Authorization", std::string("Bearer ") + kToken}}; }

  httplib::Result Get(const std::string& path) { return client->Get(path.c_str(), Auth()); }
  std::string PoseUrl(const std::string& query) const {
    return "/api/matches/" + std::to_string(match_id) + "/pose" + query;
  }
};

Json BodyJson(const httplib::Result& res) {
  auto parsed = ParseJson(res->body, "response");
  EXPECT_TRUE(parsed.has_value()) << res->body;
  return parsed ? *parsed : Json();
}

std::string ErrorOf(const httplib::Result& res) {
  const Json body = BodyJson(res);
  return body.contains("error") ? body["error"].get<std::string>()
                                : "(no error field: " + res->body + ")";
}

// Keypoint k of a pose at (x0, y0): values exact at pose.csv's 2 (position)
// and 4 (score) decimals, so they come back unchanged.
PoseKeypoints MakePose(frame_index_t frame, time_ms_t time_ms, track_id_t track, double x0,
                       double y0, bool reliable) {
  PoseKeypoints p;
  p.frame = frame;
  p.time_ms = time_ms;
  p.track_id = track;
  p.box = Box{x0 - 5, y0 - 5, 40, 90};
  p.reliable = reliable;
  p.score = 0.75;
  for (int k = 0; k < kNumCocoKeypoints; ++k) {
    p.keypoints[static_cast<size_t>(k)] = Keypoint{x0 + k, y0 + 4.5 * k, 0.05 * k};
  }
  return p;
}

void WritePoseCsv(const fs::path& path, const std::vector<PoseKeypoints>& poses) {
  std::ofstream out(path);
  out << FormatPoseCsvHeader();
  for (const auto& p : poses) out << FormatPoseCsvRow(p);
}

TEST(PoseRoute, Nominal) {
  PoseServer t;
  ASSERT_TRUE(t.client);
  WritePoseCsv(t.analysis / "pose.csv",
               {MakePose(0, 0, 7, 10, 20, true), MakePose(1, 40, 7, 13, 20, true),
                MakePose(1, 40, 9, 200, 30, false), MakePose(2, 80, 7, 16, 20, true),
                MakePose(3, 120, kInvalidTrackId, 300, 40, true)});

  auto analysis = t.Get("/api/matches/" + std::to_string(t.match_id) + "/analysis");
  ASSERT_EQ(analysis->status, 200) << analysis->body;
  EXPECT_EQ(BodyJson(analysis)["has_pose"], true);
  EXPECT_EQ(BodyJson(analysis)["files"]["pose.csv"], "/media/clips/match/pose.csv");

  // [30, 80] holds frames 1 and 2; both ends are inclusive, as for tracks.
  auto res = t.Get(t.PoseUrl("?from_ms=30&to_ms=80"));
  ASSERT_EQ(res->status, 200) << res->body;
  const Json body = BodyJson(res);
  ASSERT_EQ(body["frames"].size(), 2u) << res->body;
  const Json& f1 = body["frames"][0];
  EXPECT_EQ(f1["frame"], 1);
  EXPECT_EQ(f1["time_ms"], 40.0);
  ASSERT_EQ(f1["poses"].size(), 2u);
  const Json& p7 = f1["poses"][0];
  EXPECT_EQ(p7["track_id"], 7);
  EXPECT_EQ(p7["reliable"], true);
  EXPECT_DOUBLE_EQ(p7["score"].get<double>(), 0.75);
  EXPECT_EQ(p7["box"], Json::array({8.0, 15.0, 40.0, 90.0}));
  ASSERT_EQ(p7["keypoints"].size(), static_cast<size_t>(kNumCocoKeypoints));
  for (int k = 0; k < kNumCocoKeypoints; ++k) {
    const Json& kp = p7["keypoints"][static_cast<size_t>(k)];
    ASSERT_EQ(kp.size(), 3u);
    EXPECT_NEAR(kp[0].get<double>(), 13 + k, 1e-9) << k;
    EXPECT_NEAR(kp[1].get<double>(), 20 + 4.5 * k, 1e-9) << k;
    EXPECT_NEAR(kp[2].get<double>(), 0.05 * k, 1e-9) << k;
  }
  EXPECT_EQ(f1["poses"][1]["track_id"], 9);
  EXPECT_EQ(f1["poses"][1]["reliable"], false);
  EXPECT_EQ(body["frames"][1]["frame"], 2);
  // The limbs and names come from keypoints.h, so the UI draws what C++ defines.
  ASSERT_EQ(body["skeleton"].size(), CocoSkeleton().size());
  for (size_t i = 0; i < CocoSkeleton().size(); ++i) {
    EXPECT_EQ(body["skeleton"][i],
              Json::array({CocoSkeleton()[i].first, CocoSkeleton()[i].second}));
  }
  ASSERT_EQ(body["keypoint_names"].size(), static_cast<size_t>(kNumCocoKeypoints));
  EXPECT_EQ(body["keypoint_names"][0], "nose");
  EXPECT_EQ(body["keypoint_names"][16], "right_ankle");

  // A still's pose (no track) has track_id null; an empty window is no error.
  auto still = t.Get(t.PoseUrl("?from_ms=120&to_ms=120"));
  ASSERT_EQ(still->status, 200) << still->body;
  EXPECT_TRUE(BodyJson(still)["frames"][0]["poses"][0]["track_id"].is_null());
  auto empty = t.Get(t.PoseUrl("?from_ms=500&to_ms=900"));
  ASSERT_EQ(empty->status, 200) << empty->body;
  EXPECT_TRUE(BodyJson(empty)["frames"].empty());

  // A rewritten pose.csv is read again (the cache is per file version).
  WritePoseCsv(t.analysis / "pose.csv", {MakePose(1, 40, 11, 50, 60, true)});
  auto again = t.Get(t.PoseUrl("?from_ms=30&to_ms=80"));
  ASSERT_EQ(again->status, 200) << again->body;
  ASSERT_EQ(BodyJson(again)["frames"].size(), 1u) << again->body;
  EXPECT_EQ(BodyJson(again)["frames"][0]["poses"][0]["track_id"], 11);
}

TEST(PoseRoute, MissingFile) {
  PoseServer t;
  ASSERT_TRUE(t.client);
  auto analysis = t.Get("/api/matches/" + std::to_string(t.match_id) + "/analysis");
  ASSERT_EQ(analysis->status, 200) << analysis->body;
  EXPECT_EQ(BodyJson(analysis)["available"], true);
  EXPECT_EQ(BodyJson(analysis)["has_pose"], false);
  EXPECT_FALSE(BodyJson(analysis)["files"].contains("pose.csv"));

  auto res = t.Get(t.PoseUrl("?from_ms=0&to_ms=1000"));
  ASSERT_EQ(res->status, 404) << res->body;
  EXPECT_EQ(res->get_header_value("Content-Type"), "application/json");
  EXPECT_NE(ErrorOf(res).find("pose.csv"), std::string::npos) << res->body;

  // A match whose video has no analyze folder, and a match that does not exist.
  auto other = t.client->Post("/api/matches", t.Auth(), Json{{"name", "no analysis"}}.dump(),
                              "application/json");
  ASSERT_EQ(other->status, 201) << other->body;
  const auto other_id = BodyJson(other)["id"].get<std::int64_t>();
  EXPECT_EQ(BodyJson(t.Get("/api/matches/" + std::to_string(other_id) + "/analysis"))["has_pose"],
            false);
  auto none = t.Get("/api/matches/" + std::to_string(other_id) + "/pose?from_ms=0&to_ms=10");
  EXPECT_EQ(none->status, 404) << none->body;
  EXPECT_NE(ErrorOf(none).find("pose.csv"), std::string::npos) << none->body;
  auto unknown = t.Get("/api/matches/999/pose?from_ms=0&to_ms=10");
  EXPECT_EQ(unknown->status, 404) << unknown->body;
  EXPECT_TRUE(BodyJson(unknown).contains("error"));
  // Without the token, as every API route.
  EXPECT_EQ(t.client->Get(t.PoseUrl("?from_ms=0&to_ms=10").c_str())->status, 401);
}

TEST(PoseRoute, MalformedFile) {
  PoseServer t;
  ASSERT_TRUE(t.client);
  // The second row has a keypoint score outside [0, 1].
  std::string row = FormatPoseCsvRow(MakePose(1, 40, 7, 13, 20, true));
  const std::string last_score = ",0.8000\n";
  ASSERT_TRUE(row.ends_with(last_score)) << row;
  row.replace(row.size() - last_score.size(), last_score.size(), ",1.5000\n");
  const std::string before =
      FormatPoseCsvHeader() + FormatPoseCsvRow(MakePose(0, 0, 7, 10, 20, true));
  std::ofstream(t.analysis / "pose.csv") << before << row;
  const auto bad_line = std::count(before.begin(), before.end(), '\n') + 1;
  auto res = t.Get(t.PoseUrl("?from_ms=0&to_ms=1000"));
  ASSERT_EQ(res->status, 500) << res->body;
  const std::string error = ErrorOf(res);
  EXPECT_NE(error.find("clips/match/pose.csv:" + std::to_string(bad_line) + ":"), std::string::npos)
      << error;
  EXPECT_NE(error.find("right_ankle_score"), std::string::npos) << error;
  // The file is named by its place in the media folder, not the server's disk.
  EXPECT_EQ(error.find(t.media.string()), std::string::npos) << error;

  // Rows of one frame that disagree on its time.
  WritePoseCsv(t.analysis / "pose.csv",
               {MakePose(1, 40, 7, 13, 20, true), MakePose(1, 41, 9, 200, 30, true)});
  auto times = t.Get(t.PoseUrl("?from_ms=0&to_ms=1000"));
  ASSERT_EQ(times->status, 500) << times->body;
  EXPECT_NE(ErrorOf(times).find("clips/match/pose.csv: frame 1"), std::string::npos) << times->body;

  // A header without the keypoint columns.
  std::ofstream(t.analysis / "pose.csv") << "frame,time_ms,track_id\n0,0,7\n";
  auto header = t.Get(t.PoseUrl("?from_ms=0&to_ms=1000"));
  ASSERT_EQ(header->status, 500) << header->body;
  EXPECT_NE(ErrorOf(header).find("clips/match/pose.csv"), std::string::npos) << header->body;
}

TEST(PoseRoute, InvalidInput) {
  PoseServer t;
  ASSERT_TRUE(t.client);
  WritePoseCsv(t.analysis / "pose.csv", {MakePose(0, 0, 7, 10, 20, true)});
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "from_ms"},                       // No window.
      {"?from_ms=0", "to_ms"},               // Half a window.
      {"?from_ms=abc&to_ms=10", "from_ms"},  // Not a number.
      {"?from_ms=0&to_ms=nan", "to_ms"},     // Not finite.
      {"?from_ms=0&to_ms=inf", "to_ms"},
      {"?from_ms=500&to_ms=100", "before"},         // Reversed.
      {"?from_ms=0&to_ms=60001", "at most 60000"},  // Longer than a request may ask.
  };
  for (const auto& [query, expected] : cases) {
    auto res = t.Get(t.PoseUrl(query));
    ASSERT_TRUE(res) << query;
    EXPECT_EQ(res->status, 400) << query << ": " << res->body;
    EXPECT_NE(ErrorOf(res).find(expected), std::string::npos) << query << ": " << res->body;
  }
  EXPECT_EQ(t.Get(t.PoseUrl("?from_ms=0&to_ms=60000"))->status, 200);
}

}  // namespace
}  // namespace touchline::server
