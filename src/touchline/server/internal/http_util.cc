#include "touchline/server/internal/http_util.h"

#include <fmt/format.h>

#include "touchline/server/safe_path.h"
#include "touchline/util/strings.h"

namespace touchline::server::internal {

int HttpStatusFor(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument:
    case ErrorCode::kParse:
    case ErrorCode::kDegenerate:
      return 400;
    case ErrorCode::kNotFound:
      return 404;
    case ErrorCode::kFailedPrecondition:
      return 409;
    case ErrorCode::kUnsupported:
      return 501;
    case ErrorCode::kIo:
    case ErrorCode::kInternal:
      return 500;
  }
  return 500;
}

void ReplyJson(httplib::Response& res, int status, const Json& body) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  // Error messages quote the request (a query's text, a field's value) and
  // stored text may come from imported files, so a string may hold bytes
  // that are not UTF-8; they are written as U+FFFD instead of making dump()
  // throw, which turned a 400 into a 500 (found by fuzz/http_api_fuzz.cc).
  res.set_content(body.dump(-1, ' ', false, Json::error_handler_t::replace), "application/json");
}

void ReplyError(httplib::Response& res, int status, std::string_view message) {
  ReplyJson(res, status, Json{{"error", std::string(message)}});
}

void ReplyError(httplib::Response& res, const Error& error) {
  ReplyError(res, HttpStatusFor(error.code), error.message);
}

Result<Json> ParseJsonBody(const httplib::Request& req) {
  if (req.body.empty()) return InvalidArgument("request body: expected a JSON object, got nothing");
  TL_ASSIGN_OR_RETURN(Json body, ParseJson(req.body, "request body"));
  if (!body.is_object()) return InvalidArgument("request body: expected a JSON object");
  return body;
}

Result<std::optional<long long>> IntParam(const httplib::Request& req, const std::string& name) {
  if (!req.has_param(name)) return std::optional<long long>();
  const auto value = ParseInt(req.get_param_value(name));
  if (!value) {
    return InvalidArgument(fmt::format("parameter '{}': expected an integer, got '{}'", name,
                                       req.get_param_value(name)));
  }
  return std::optional<long long>(*value);
}

Result<std::optional<double>> DoubleParam(const httplib::Request& req, const std::string& name) {
  if (!req.has_param(name)) return std::optional<double>();
  const auto value = ParseDouble(req.get_param_value(name));
  if (!value) {
    return InvalidArgument(fmt::format("parameter '{}': expected a number, got '{}'", name,
                                       req.get_param_value(name)));
  }
  return std::optional<double>(*value);
}

std::optional<std::string> StringParam(const httplib::Request& req, const std::string& name) {
  if (!req.has_param(name)) return std::nullopt;
  return req.get_param_value(name);
}

Result<std::int64_t> PathId(const httplib::Request& req, size_t group) {
  if (req.matches.size() <= group) return InvalidArgument("missing id in path");
  const auto value = ParseInt(req.matches[group].str());
  if (!value) return InvalidArgument(fmt::format("bad id '{}' in path", req.matches[group].str()));
  return *value;
}

std::string UrlEncodePath(std::string_view path) {
  std::string out;
  for (unsigned char c : path) {
    const bool unreserved = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                            (c >= '0' && c <= '9') || c == '-' || c == '.' || c == '_' ||
                            c == '~' || c == '/';
    if (unreserved) {
      out.push_back(static_cast<char>(c));
    } else {
      out += fmt::format("%{:02X}", c);
    }
  }
  return out;
}

std::optional<std::filesystem::path> MatchVideoRelative(const ServerState& state,
                                                        const tagging::Match& match) {
  if (state.options.media_dir.empty() || match.video_path.empty()) return std::nullopt;
  std::error_code ec;
  std::filesystem::path video(match.video_path);
  if (video.is_relative()) video = state.options.media_dir / video;
  const auto canonical = std::filesystem::canonical(video, ec);
  if (ec || !std::filesystem::is_regular_file(canonical, ec)) return std::nullopt;
  if (!IsPathInside(state.options.media_dir, canonical)) return std::nullopt;
  return canonical.lexically_relative(state.options.media_dir);
}

}  // namespace touchline::server::internal
