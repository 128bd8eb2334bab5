// Routes over `touchline analyze` outputs for a match's video: the summary,
// the frame clock (for frame-accurate stepping) and tracks.csv rows in a time
// window (for the overlay and radar views). pose.csv: pose_routes.cc.
#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "touchline/server/internal/file_cache.h"
#include "touchline/server/internal/http_util.h"
#include "touchline/tagging/seek_proxy.h"
#include "touchline/track/tracking_table.h"
#include "touchline/util/file.h"

namespace touchline::server::internal {
namespace {

// tracks.csv grouped by frame, sorted by time; parsed once per file version.
struct TrackingCache {
  std::vector<time_ms_t> frame_times_ms;
  std::vector<frame_index_t> frame_indices;
  std::vector<std::vector<TrackingRow>> rows_by_frame;
};

Result<TrackingCache> ParseTracking(const std::filesystem::path& path) {
  TL_ASSIGN_OR_RETURN(auto rows, ReadTrackingCsv(path));
  std::map<frame_index_t, std::vector<TrackingRow>> by_frame;
  for (auto& row : rows) by_frame[row.frame].push_back(std::move(row));
  TrackingCache cache;
  for (auto& [frame, frame_rows] : by_frame) {
    cache.frame_indices.push_back(frame);
    cache.frame_times_ms.push_back(frame_rows.front().time_ms);
    cache.rows_by_frame.push_back(std::move(frame_rows));
  }
  return cache;
}

Result<std::shared_ptr<const TrackingCache>> LoadTracking(const std::filesystem::path& path) {
  static FileVersionCache<TrackingCache> cache;
  return cache.Get(path, ParseTracking);
}

// Median frame interval: robust to the odd dropped frame, and exact for a
// constant-rate video.
std::optional<double> FpsFromFrameTimes(const std::vector<time_ms_t>& times_ms) {
  std::vector<double> deltas;
  for (size_t i = 1; i < times_ms.size(); ++i) {
    if (times_ms[i] > times_ms[i - 1]) deltas.push_back(times_ms[i] - times_ms[i - 1]);
  }
  if (deltas.empty()) return std::nullopt;
  std::nth_element(deltas.begin(), deltas.begin() + deltas.size() / 2, deltas.end());
  return 1000.0 / deltas[deltas.size() / 2];
}

Json RowToJson(const TrackingRow& row) {
  Json j{{"id", row.track_id},
         {"role", std::string(ToString(row.role))},
         {"team", row.team},
         {"box", {row.box.x_px, row.box.y_px, row.box.w_px, row.box.h_px}},
         {"visible", row.visible},
         {"interpolated", row.interpolated},
         {"confidence", row.confidence}};
  j["x_m"] = row.x_m ? Json(*row.x_m) : Json(nullptr);
  j["y_m"] = row.y_m ? Json(*row.y_m) : Json(nullptr);
  return j;
}

Result<tagging::Match> GetMatchLocked(ServerState& state, const httplib::Request& req) {
  TL_ASSIGN_OR_RETURN(auto id, PathId(req));
  std::lock_guard lock(state.store_mutex);
  return state.store->GetMatch(id);
}

}  // namespace

std::optional<std::filesystem::path> FindAnalysisDir(const ServerState& state,
                                                     const tagging::Match& match) {
  const auto video = MatchVideoRelative(state, match);
  if (!video) return std::nullopt;
  const std::filesystem::path base = state.options.media_dir / video->parent_path();
  const std::string stem = video->stem().string();
  std::error_code ec;
  for (const std::filesystem::path& dir : {base / stem, base / (stem + ".analyze")}) {
    if (std::filesystem::is_regular_file(dir / "tracks.csv", ec) ||
        std::filesystem::is_regular_file(dir / "summary.json", ec)) {
      return dir;
    }
  }
  return std::nullopt;
}

Json MatchToApiJson(const ServerState& state, const tagging::Match& match) {
  Json j = tagging::ToJson(match);
  const auto video = MatchVideoRelative(state, match);
  j["video_url"] = video ? Json("/media/" + UrlEncodePath(video->generic_string())) : Json(nullptr);
  j["has_analysis"] = FindAnalysisDir(state, match).has_value();
  // The seek-friendly proxy (`tags match add --proxy`) when it is up to date
  // with the video; the index maps its frames to the original's PTS.
  j["proxy_url"] = nullptr;
  j["proxy_index_url"] = nullptr;
  if (video && tagging::SeekProxyIsCurrent(state.options.media_dir / *video)) {
    const std::string base = "/media/" + UrlEncodePath(video->generic_string());
    j["proxy_url"] = base + ".proxy.mp4";
    j["proxy_index_url"] = base + ".proxy.json";
  }
  return j;
}

void RegisterAnalysisRoutes(httplib::Server& http, ServerState& state) {
  http.Get(R"(/api/matches/(\d+)/analysis)", [&state](const httplib::Request& req,
                                                       httplib::Response& res) {
    auto match = GetMatchLocked(state, req);
    if (!match) return ReplyError(res, match.error());
    Json out{{"match_id", match->id}, {"available", false}, {"summary", nullptr},
             {"fps", match->fps_hint ? Json(*match->fps_hint) : Json(nullptr)},
             {"fps_source", match->fps_hint ? "match" : "none"},
             {"frame_times_ms", Json::array()}, {"frame_indices", Json::array()},
             {"files", Json::object()}, {"has_pose", false}};
    const auto dir = FindAnalysisDir(state, *match);
    if (!dir) return ReplyJson(res, 200, out);
    out["available"] = true;
    out["has_pose"] = HasPoseCsv(*dir);
    const std::string rel = dir->lexically_relative(state.options.media_dir).generic_string();
    out["dir"] = rel;
    std::error_code ec;
    for (const char* name : {"tracks.csv", "summary.json", "annotated.mp4", "radar.mp4", "pose.csv"}) {
      if (std::filesystem::is_regular_file(*dir / name, ec)) {
        out["files"][name] = "/media/" + UrlEncodePath(rel + "/" + name);
      }
    }
    if (std::filesystem::is_regular_file(*dir / "summary.json", ec)) {
      auto summary = ReadJsonFile(*dir / "summary.json");
      if (!summary) return ReplyError(res, summary.error());
      out["summary"] = *summary;
    }
    if (std::filesystem::is_regular_file(*dir / "tracks.csv", ec)) {
      auto tracking = LoadTracking(*dir / "tracks.csv");
      if (!tracking) return ReplyError(res, tracking.error());
      out["frame_times_ms"] = (*tracking)->frame_times_ms;
      out["frame_indices"] = (*tracking)->frame_indices;
      if (const auto fps = FpsFromFrameTimes((*tracking)->frame_times_ms); fps && !match->fps_hint) {
        out["fps"] = *fps;
        out["fps_source"] = "tracks.csv";
      }
    }
    ReplyJson(res, 200, out);
  });

  // Rows of frames whose time lies in [from_ms, to_ms] (default: all).
  http.Get(R"(/api/matches/(\d+)/tracks)", [&state](const httplib::Request& req,
                                                     httplib::Response& res) {
    auto match = GetMatchLocked(state, req);
    if (!match) return ReplyError(res, match.error());
    const auto dir = FindAnalysisDir(state, *match);
    std::error_code ec;
    if (!dir || !std::filesystem::is_regular_file(*dir / "tracks.csv", ec)) {
      return ReplyError(res, 404, fmt::format("match {} has no tracks.csv", match->id));
    }
    auto from_ms = DoubleParam(req, "from_ms");
    if (!from_ms) return ReplyError(res, from_ms.error());
    auto to_ms = DoubleParam(req, "to_ms");
    if (!to_ms) return ReplyError(res, to_ms.error());
    auto tracking = LoadTracking(*dir / "tracks.csv");
    if (!tracking) return ReplyError(res, tracking.error());
    const TrackingCache& cache = **tracking;
    const auto begin = std::lower_bound(cache.frame_times_ms.begin(), cache.frame_times_ms.end(),
                                        from_ms->value_or(-1e300));
    const auto end = std::upper_bound(cache.frame_times_ms.begin(), cache.frame_times_ms.end(),
                                      to_ms->value_or(1e300));
    Json frames = Json::array();
    for (auto it = begin; it < end; ++it) {
      const size_t i = static_cast<size_t>(it - cache.frame_times_ms.begin());
      Json objects = Json::array();
      for (const TrackingRow& row : cache.rows_by_frame[i]) objects.push_back(RowToJson(row));
      frames.push_back(Json{{"frame", cache.frame_indices[i]},
                            {"time_ms", cache.frame_times_ms[i]},
                            {"objects", objects}});
    }
    ReplyJson(res, 200, Json{{"match_id", match->id}, {"frames", frames}});
  });

  RegisterPoseRoutes(http, state);
}

}  // namespace touchline::server::internal
