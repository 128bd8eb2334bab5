// Shared plumbing of the server's route files: the state every handler sees,
// JSON replies and errors, and parameter parsing that names the bad field.
#pragma once

#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

#include <httplib.h>

#include "touchline/server/api_server.h"
#include "touchline/tagging/schema.h"
#include "touchline/tagging/tag_store.h"
#include "touchline/util/json.h"
#include "touchline/util/status.h"

namespace touchline::server::internal {

// What the handlers share. The tag store is used by one thread at a time
// (tag_store.h), so every use holds store_mutex.
struct ServerState {
  ServerOptions options;  // Validated; folders canonical.
  std::string token;
  std::unique_ptr<tagging::TagStore> store;
  std::mutex store_mutex;
  // The code book the UI tags with (--schema, or the built-in one).
  tagging::TagSchema schema;
};

// HTTP status for an error code: bad input 400, missing 404, conflicts 409,
// unsupported 501, everything else 500.
int HttpStatusFor(ErrorCode code);

void ReplyJson(httplib::Response& res, int status, const Json& body);
// {"error": message} with the given status.
void ReplyError(httplib::Response& res, int status, std::string_view message);
void ReplyError(httplib::Response& res, const Error& error);

// Parses the request body as a JSON object; errors name "request body".
Result<Json> ParseJsonBody(const httplib::Request& req);

// Query parameters: absent gives nullopt; present but malformed is an error
// naming the parameter.
Result<std::optional<long long>> IntParam(const httplib::Request& req, const std::string& name);
Result<std::optional<double>> DoubleParam(const httplib::Request& req, const std::string& name);
std::optional<std::string> StringParam(const httplib::Request& req, const std::string& name);

// The numeric id captured by the route's first group.
Result<std::int64_t> PathId(const httplib::Request& req, size_t group = 1);

// Percent-encodes each segment of a relative path for use in a URL.
std::string UrlEncodePath(std::string_view path);

// Registers the route groups (each defined in its own file).
void RegisterTagRoutes(httplib::Server& http, ServerState& state);
void RegisterAnalysisRoutes(httplib::Server& http, ServerState& state);
void RegisterSchemaRoutes(httplib::Server& http, ServerState& state);
void RegisterReviewRoutes(httplib::Server& http, ServerState& state);
// Called by RegisterAnalysisRoutes: pose.csv rows in a time window.
void RegisterPoseRoutes(httplib::Server& http, ServerState& state);

// Whether the analyze folder holds a pose.csv.
bool HasPoseCsv(const std::filesystem::path& analysis_dir);

// The match's video relative to the media folder, when it lies inside it and
// exists; nullopt otherwise (then the UI has no video to show).
std::optional<std::filesystem::path> MatchVideoRelative(const ServerState& state,
                                                        const tagging::Match& match);

// The folder with `touchline analyze` outputs for the match's video: for
// media/dir/clip.mp4 the first of media/dir/clip/ and media/dir/clip.analyze/
// that holds tracks.csv or summary.json (doc/web.md). nullopt when none.
std::optional<std::filesystem::path> FindAnalysisDir(const ServerState& state,
                                                     const tagging::Match& match);

// A match as the UI sees it: the stored fields plus video_url (null when the
// video is not inside the media folder) and has_analysis.
Json MatchToApiJson(const ServerState& state, const tagging::Match& match);

}  // namespace touchline::server::internal
