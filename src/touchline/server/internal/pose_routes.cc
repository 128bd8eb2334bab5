// GET /api/matches/{id}/pose: the rows of pose.csv (`touchline analyze
// --pose`: the 17 COCO keypoints of each tracked person in each frame) for
// the frames in a time window, for the web UI's skeleton overlay. Unlike the
// tracks route the window is required and bounded: a full match of keypoints
// is hundreds of megabytes of JSON, so clients ask in pieces.
#include <fmt/format.h>

#include <cmath>
#include <map>

#include "touchline/pose/pose_table.h"
#include "touchline/server/internal/file_cache.h"
#include "touchline/server/internal/http_util.h"
#include "touchline/util/log.h"

namespace touchline::server::internal {
namespace {

// Longest window one request may ask for: three of the UI's 20 s chunks.
constexpr double kMaxPoseWindowMs = 60000;

struct PoseWindow {
  double from_ms = 0;
  double to_ms = 0;
};

Result<PoseWindow> ParsePoseWindow(const httplib::Request& req) {
  TL_ASSIGN_OR_RETURN(auto from_ms, DoubleParam(req, "from_ms"));
  TL_ASSIGN_OR_RETURN(auto to_ms, DoubleParam(req, "to_ms"));
  for (const auto& [name, value] : {std::pair{"from_ms", from_ms}, std::pair{"to_ms", to_ms}}) {
    if (!value) {
      return InvalidArgument(fmt::format(
          "parameter '{}' is required (the pose route answers a window of at most {} ms)", name,
          kMaxPoseWindowMs));
    }
    if (!std::isfinite(*value)) {
      return InvalidArgument(fmt::format("parameter '{}': expected a finite number, got '{}'", name,
                                         req.get_param_value(name)));
    }
  }
  if (*to_ms < *from_ms) {
    return InvalidArgument(
        fmt::format("parameter 'to_ms' ({}) is before 'from_ms' ({})", *to_ms, *from_ms));
  }
  if (*to_ms - *from_ms > kMaxPoseWindowMs) {
    return InvalidArgument(
        fmt::format("window from_ms {} to to_ms {} is {} ms long; at most {} ms per request",
                    *from_ms, *to_ms, *to_ms - *from_ms, kMaxPoseWindowMs));
  }
  return PoseWindow{*from_ms, *to_ms};
}

// Error messages of the readers name the server's absolute path; the client
// knows the file by its place in the media folder.
std::string WithMediaRelativePath(std::string message, const std::string& absolute,
                                  const std::string& relative) {
  for (size_t at = message.find(absolute); at != std::string::npos;
       at = message.find(absolute, at + relative.size())) {
    message.replace(at, absolute.size(), relative);
  }
  return message;
}

// pose.csv grouped by frame, in frame order; parsed once per file version.
struct PoseCache {
  std::vector<time_ms_t> frame_times_ms;  // Strictly increasing.
  std::vector<frame_index_t> frame_indices;
  std::vector<std::vector<PoseKeypoints>> poses_by_frame;
};

// The time window is found by binary search over frame times, so a file
// whose frames disagree on their time, or go back in time, is refused rather
// than answered with frames from the wrong window.
Result<PoseCache> ParsePose(const std::filesystem::path& path) {
  TL_ASSIGN_OR_RETURN(auto poses, ReadPoseCsv(path));
  std::map<frame_index_t, std::vector<PoseKeypoints>> by_frame;
  for (auto& pose : poses) by_frame[pose.frame].push_back(pose);
  PoseCache cache;
  for (auto& [frame, frame_poses] : by_frame) {
    const time_ms_t time_ms = frame_poses.front().time_ms;
    for (const PoseKeypoints& pose : frame_poses) {
      if (pose.time_ms != time_ms) {
        return ParseError(fmt::format("{}: frame {} has rows with time_ms {} and {}", path.string(),
                                      frame, time_ms, pose.time_ms));
      }
    }
    if (!cache.frame_times_ms.empty() && time_ms <= cache.frame_times_ms.back()) {
      return ParseError(fmt::format("{}: frame {} has time_ms {}, not after frame {} at {}",
                                    path.string(), frame, time_ms, cache.frame_indices.back(),
                                    cache.frame_times_ms.back()));
    }
    cache.frame_indices.push_back(frame);
    cache.frame_times_ms.push_back(time_ms);
    cache.poses_by_frame.push_back(std::move(frame_poses));
  }
  return cache;
}

Result<std::shared_ptr<const PoseCache>> LoadPose(const std::filesystem::path& path) {
  static FileVersionCache<PoseCache> cache;
  return cache.Get(path, ParsePose);
}

Json PoseToJson(const PoseKeypoints& pose) {
  Json keypoints = Json::array();
  for (const Keypoint& k : pose.keypoints)
    keypoints.push_back(Json::array({k.x_px, k.y_px, k.score}));
  return Json{{"track_id", pose.track_id == kInvalidTrackId ? Json(nullptr) : Json(pose.track_id)},
              {"reliable", pose.reliable},
              {"score", pose.score},
              {"box", {pose.box.x_px, pose.box.y_px, pose.box.w_px, pose.box.h_px}},
              {"keypoints", keypoints}};
}

// Keypoint names and limbs, so that the UI draws what keypoints.h defines
// instead of keeping its own copy.
Json SkeletonJson() {
  Json names = Json::array();
  for (int k = 0; k < kNumCocoKeypoints; ++k)
    names.push_back(std::string(ToString(static_cast<CocoKeypoint>(k))));
  Json limbs = Json::array();
  for (const auto& [a, b] : CocoSkeleton()) limbs.push_back(Json::array({a, b}));
  return Json{{"keypoint_names", names}, {"skeleton", limbs}};
}

}  // namespace

bool HasPoseCsv(const std::filesystem::path& analysis_dir) {
  std::error_code ec;
  return std::filesystem::is_regular_file(analysis_dir / "pose.csv", ec);
}

void RegisterPoseRoutes(httplib::Server& http, ServerState& state) {
  http.Get(R"(/api/matches/(\d+)/pose)", [&state](const httplib::Request& req,
                                                  httplib::Response& res) {
    auto id = PathId(req);
    if (!id) return ReplyError(res, id.error());
    auto match = [&]() -> Result<tagging::Match> {
      std::lock_guard lock(state.store_mutex);
      return state.store->GetMatch(*id);
    }();
    if (!match) return ReplyError(res, match.error());
    auto window = ParsePoseWindow(req);
    if (!window) return ReplyError(res, window.error());
    const auto dir = FindAnalysisDir(state, *match);
    if (!dir || !HasPoseCsv(*dir)) {
      return ReplyError(
          res, 404,
          fmt::format("match {} has no pose.csv (run `touchline analyze --pose`)", match->id));
    }
    const std::filesystem::path path = *dir / "pose.csv";
    auto pose = LoadPose(path);
    if (!pose) {
      // A malformed pose.csv is the server's data, not the request: 500, with
      // the file and line so that whoever runs the server can fix it.
      const std::string message =
          WithMediaRelativePath(pose.error().message, path.string(),
                                path.lexically_relative(state.options.media_dir).generic_string());
      if (pose.error().code == ErrorCode::kNotFound) return ReplyError(res, 404, message);
      LogError("serve: {} {}: {}", req.method, req.path, message);
      return ReplyError(res, 500, message);
    }
    const PoseCache& cache = **pose;
    const auto begin =
        std::lower_bound(cache.frame_times_ms.begin(), cache.frame_times_ms.end(), window->from_ms);
    const auto end =
        std::upper_bound(cache.frame_times_ms.begin(), cache.frame_times_ms.end(), window->to_ms);
    Json frames = Json::array();
    for (auto it = begin; it < end; ++it) {
      const size_t i = static_cast<size_t>(it - cache.frame_times_ms.begin());
      Json poses = Json::array();
      for (const PoseKeypoints& p : cache.poses_by_frame[i]) poses.push_back(PoseToJson(p));
      frames.push_back(Json{{"frame", cache.frame_indices[i]},
                            {"time_ms", cache.frame_times_ms[i]},
                            {"poses", poses}});
    }
    Json out = SkeletonJson();
    out["match_id"] = match->id;
    out["frames"] = frames;
    ReplyJson(res, 200, out);
  });
}

}  // namespace touchline::server::internal
