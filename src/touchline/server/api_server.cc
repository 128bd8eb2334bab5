#include "touchline/server/api_server.h"

#include <sys/socket.h>

#include <memory>

#include <cstdio>
#include <fstream>
#include <map>
#include <thread>

#include <fmt/format.h>

#include "touchline/server/access_token.h"
#include "touchline/server/byte_range.h"
#include "touchline/server/internal/http_util.h"
#include "touchline/server/safe_path.h"
#include "touchline/util/log.h"
#include "touchline/util/strings.h"
#include "touchline/util/version.h"

#ifndef TOUCHLINE_DEFAULT_WEB_DIR
#define TOUCHLINE_DEFAULT_WEB_DIR "web"
#endif

namespace touchline::server {

using internal::ReplyError;
using internal::ReplyJson;
using internal::ServerState;

namespace {

constexpr std::size_t kMediaChunkBytes = 256 * 1024;
// httplib serves each connection on one pool thread for as long as the
// browser keeps it alive. A page opens up to 6 connections per tab (module
// scripts, video ranges, polling), and two or three analysts' tabs would
// exhaust httplib's default of 8 threads, stalling requests until a
// keep-alive times out. Idle threads cost only their stacks.
constexpr std::size_t kWorkerThreads = 64;
constexpr int kListenBacklog = 256;

std::string ContentTypeFor(const std::filesystem::path& path) {
  static const std::map<std::string, std::string> kTypes = {
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".jpg", "image/jpeg"},
      {".jpeg", "image/jpeg"},
      {".ico", "image/x-icon"},
      {".mp4", "video/mp4"},
      {".m4v", "video/mp4"},
      {".mov", "video/quicktime"},
      {".webm", "video/webm"},
      {".mkv", "video/x-matroska"},
      {".csv", "text/csv; charset=utf-8"},
      {".xml", "application/xml"},
      {".txt", "text/plain; charset=utf-8"},
  };
  const auto it = kTypes.find(ToLower(path.extension().string()));
  return it == kTypes.end() ? "application/octet-stream" : it->second;
}

// httplib applies the request's Range header to whatever body a handler
// produces (it would cut JSON errors into pieces). This server answers ranges
// itself (ServeFile), so the parsed ranges are dropped before any handler
// runs. The Request object is not const where httplib owns it; only the
// handler signature is.
void DropLibraryRanges(const httplib::Request& req) {
  const_cast<httplib::Request&>(req).ranges.clear();
}

// httplib compresses JSON and text answers with the best encoding the client
// accepts, and for brotli that is quality 11: about 30 s for 1 MB of tracks
// on one core. gzip costs milliseconds and shrinks JSON almost as well, so
// brotli is taken off the request's Accept-Encoding before any handler runs.
void PreferGzip(const httplib::Request& req) {
  auto& headers = const_cast<httplib::Request&>(req).headers;
  auto it = headers.find("Accept-Encoding");
  if (it == headers.end()) return;
  std::string kept;
  for (const std::string& part : Split(it->second, ',')) {
    const std::string_view coding = Trim(part);
    if (coding.empty() || StartsWith(ToLower(coding), "br")) continue;
    kept += (kept.empty() ? "" : ", ") + std::string(coding);
  }
  it->second = kept;
}

// The part of the raw request target after `prefix`, without the query.
std::string RawPathAfter(const httplib::Request& req, std::string_view prefix) {
  std::string_view target = req.target;
  const size_t query = target.find('?');
  if (query != std::string_view::npos) target = target.substr(0, query);
  if (!StartsWith(target, prefix)) return "";
  return std::string(target.substr(prefix.size()));
}

// Serves one file with byte-range support: 200 with the whole file, 206 with
// Content-Range for a satisfiable range, 416 with "bytes */size" otherwise.
void ServeFile(const httplib::Request& req, httplib::Response& res,
               const std::filesystem::path& path) {
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) {
    ReplyError(res, 500, fmt::format("cannot read {}", path.filename().string()));
    return;
  }
  ByteRange range{0, size == 0 ? 0 : size - 1};
  res.status = 200;
  if (req.has_header("Range")) {
    auto parsed = ParseByteRange(req.get_header_value("Range"), size);
    if (!parsed) {
      res.set_header("Content-Range", UnsatisfiedContentRangeHeader(size));
      ReplyError(res, 416, parsed.error().message);
      return;
    }
    range = *parsed;
    res.status = 206;
    res.set_header("Content-Range", ContentRangeHeader(range, size));
  }
  res.set_header("Accept-Ranges", "bytes");
  const std::uint64_t length = size == 0 ? 0 : range.Length();
  if (length == 0) {
    res.set_content("", ContentTypeFor(path));
    return;
  }
  auto file = std::make_shared<std::ifstream>(path, std::ios::binary);
  if (!*file) {
    ReplyError(res, 500, fmt::format("cannot open {}", path.filename().string()));
    return;
  }
  const std::uint64_t first = range.first;
  res.set_content_provider(
      length, ContentTypeFor(path),
      [file, first](size_t offset, size_t want, httplib::DataSink& sink) {
        std::vector<char> buffer(std::min(want, kMediaChunkBytes));
        file->seekg(static_cast<std::streamoff>(first + offset));
        file->read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
        const std::streamsize got = file->gcount();
        if (got <= 0) return false;
        return sink.write(buffer.data(), static_cast<size_t>(got));
      });
}

bool IsProtected(std::string_view path) {
  return path == "/api" || StartsWith(path, "/api/") || StartsWith(path, "/media/");
}

}  // namespace

Status ServerOptions::Validate() const {
  if (db_path.empty()) return InvalidArgument("--db: a tag store database path is required");
  if (port < 0 || port > 65535) {
    return InvalidArgument(fmt::format("--port: must be 0..65535, got {}", port));
  }
  if (bind_address.empty()) return InvalidArgument("--bind: must not be empty");
  if (!token.empty()) TL_RETURN_IF_ERROR(ValidateAccessToken(token));
  if (max_body_bytes < 1024) {
    return InvalidArgument(
        fmt::format("max_body_bytes: must be at least 1024, got {}", max_body_bytes));
  }
  std::error_code ec;
  if (!schema_path.empty() && !std::filesystem::is_regular_file(schema_path, ec)) {
    return NotFound(fmt::format("--schema: '{}' does not exist", schema_path.string()));
  }
  if (!media_dir.empty() && !std::filesystem::is_directory(media_dir, ec)) {
    return NotFound(fmt::format("--media: '{}' is not a folder", media_dir.string()));
  }
  if (!web_dir.empty() && !std::filesystem::is_regular_file(web_dir / "index.html", ec)) {
    return NotFound(fmt::format("--web: '{}' has no index.html", web_dir.string()));
  }
  return OkStatus();
}

struct ApiServer::Impl {
  ServerState state;
  httplib::Server http;
  int port = 0;
  std::thread thread;
};

ApiServer::ApiServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

ApiServer::~ApiServer() { Stop(); }

int ApiServer::port() const { return impl_->port; }
const std::string& ApiServer::token() const { return impl_->state.token; }
std::string ApiServer::Url() const {
  const std::string& host = impl_->state.options.bind_address;
  const bool ipv6 = host.find(':') != std::string::npos;
  return fmt::format("http://{}{}{}:{}/", ipv6 ? "[" : "", host, ipv6 ? "]" : "", impl_->port);
}

Result<std::unique_ptr<ApiServer>> ApiServer::Create(const ServerOptions& options) {
  TL_RETURN_IF_ERROR(options.Validate());
  auto impl = std::make_unique<Impl>();
  ServerState& state = impl->state;
  state.options = options;
  std::error_code ec;
  if (!options.media_dir.empty()) {
    state.options.media_dir = std::filesystem::canonical(options.media_dir, ec);
  }
  if (state.options.web_dir.empty()) {
    state.options.web_dir = TOUCHLINE_DEFAULT_WEB_DIR;
    if (!std::filesystem::is_regular_file(state.options.web_dir / "index.html", ec)) {
      return NotFound(fmt::format(
          "the front end was not found at '{}' (built-in default); pass --web DIR",
          state.options.web_dir.string()));
    }
  }
  state.options.web_dir = std::filesystem::canonical(state.options.web_dir, ec);
  state.token = options.token.empty() ? GenerateAccessToken() : options.token;
  if (options.schema_path.empty()) {
    state.schema = tagging::BuiltinSchema();
  } else {
    TL_ASSIGN_OR_RETURN(state.schema, tagging::ReadTagSchemaFile(options.schema_path));
  }
  tagging::TagStoreOptions store_options;
  store_options.path = options.db_path;
  TL_ASSIGN_OR_RETURN(state.store, tagging::TagStore::Create(store_options));

  httplib::Server& http = impl->http;
  http.set_payload_max_length(options.max_body_bytes);
  // httplib writes an answer's headers and body separately; with Nagle's
  // algorithm on, the body then waits for the client's delayed ACK (40 ms
  // on Linux), which was the floor of every API call (bench/RESULTS.md,
  // "Full match in the web UI").
  http.set_tcp_nodelay(true);
  http.new_task_queue = [] { return new httplib::ThreadPool(kWorkerThreads); };
  http.set_default_headers({
      {"X-Content-Type-Options", "nosniff"},
      {"Referrer-Policy", "no-referrer"},
      {"X-Frame-Options", "DENY"},
  });

  http.set_pre_routing_handler([&state](const httplib::Request& req, httplib::Response& res) {
    DropLibraryRanges(req);
    PreferGzip(req);
    if (!IsProtected(req.path)) return httplib::Server::HandlerResponse::Unhandled;
    PresentedCredentials credentials{req.get_header_value("Authorization"),
                                     req.get_header_value("X-Touchline-Token"),
                                     req.get_param_value("token")};
    // Only media URLs may carry the token in the query: a <video src> cannot
    // send headers. API calls must use a header, which a cross-site form or
    // link cannot set.
    const auto presented = PresentedToken(credentials, StartsWith(req.path, "/media/"));
    if (!presented) {
      res.set_header("WWW-Authenticate", "Bearer");
      ReplyError(res, 401,
                 "missing access token: send 'Authorization: Bearer TOKEN' (printed by "
                 "`touchline serve` at start)");
      return httplib::Server::HandlerResponse::Handled;
    }
    if (!TokensEqual(state.token, *presented)) {
      res.set_header("WWW-Authenticate", "Bearer error=\"invalid_token\"");
      ReplyError(res, 401, "wrong access token");
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });

  http.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    DropLibraryRanges(req);
    if (!res.body.empty() || res.content_length_ > 0) return;
    std::string message;
    switch (res.status) {
      case 404:
        message = fmt::format("not found: {} {}", req.method, req.path);
        break;
      case 413:
        message = "request body too large";
        break;
      case 416:
        message = "malformed Range header";
        break;
      case 400:
        message = "bad request";
        break;
      default:
        message = fmt::format("HTTP {}", res.status);
    }
    ReplyJson(res, res.status, Json{{"error", message}});
  });

  http.set_exception_handler(
      [](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
        std::string what = "internal error";
        try {
          std::rethrow_exception(ep);
        } catch (const std::exception& e) {
          what = fmt::format("internal error: {}", e.what());
        } catch (...) {
        }
        LogError("serve: {} {}: {}", req.method, req.path, what);
        ReplyError(res, 500, what);
      });

  http.Get("/api/status", [&state](const httplib::Request&, httplib::Response& res) {
    std::lock_guard lock(state.store_mutex);
    auto revision = state.store->CurrentRevision();
    if (!revision) return ReplyError(res, revision.error());
    ReplyJson(res, 200,
              Json{{"version", std::string(Version())},
                   {"revision", *revision},
                   {"media", !state.options.media_dir.empty()},
                   {"max_body_bytes", state.options.max_body_bytes}});
  });

  internal::RegisterTagRoutes(http, state);
  internal::RegisterAnalysisRoutes(http, state);
  internal::RegisterSchemaRoutes(http, state);
  internal::RegisterReviewRoutes(http, state);

  http.Get("/media/(.*)", [&state](const httplib::Request& req, httplib::Response& res) {
    if (state.options.media_dir.empty()) {
      return ReplyError(res, 404, "no media folder: start the server with --media DIR");
    }
    auto path = ResolvePathUnderRoot(state.options.media_dir, RawPathAfter(req, "/media/"));
    if (!path) {
      return ReplyError(res, path.error().code == ErrorCode::kNotFound ? 404 : 403,
                        path.error().message);
    }
    ServeFile(req, res, *path);
  });

  // Anything else under /api is an unknown route: JSON 404, never the page.
  const auto unknown_api = [](const httplib::Request& req, httplib::Response& res) {
    ReplyError(res, 404, fmt::format("no such API route: {} {}", req.method, req.path));
  };
  http.Get("/api/.*", unknown_api);
  http.Post("/api/.*", unknown_api);
  http.Put("/api/.*", unknown_api);
  http.Patch("/api/.*", unknown_api);
  http.Delete("/api/.*", unknown_api);

  http.Get("/(.*)", [&state](const httplib::Request& req, httplib::Response& res) {
    std::string raw = RawPathAfter(req, "/");
    if (raw.empty()) raw = "index.html";
    auto path = ResolvePathUnderRoot(state.options.web_dir, raw);
    if (!path) {
      return ReplyError(res, path.error().code == ErrorCode::kNotFound ? 404 : 403,
                        path.error().message);
    }
    if (path->extension() == ".html") {
      // The page loads only its own scripts and styles and talks only to this server.
      res.set_header("Content-Security-Policy",
                     "default-src 'self'; img-src 'self' data: blob:; media-src 'self' blob:; "
                     "style-src 'self' 'unsafe-inline'; object-src 'none'; base-uri 'none'; "
                     "frame-ancestors 'none'");
    }
    res.set_header("Cache-Control", "no-cache");
    ServeFile(req, res, *path);
  });

  // The packaged cpp-httplib listens with a backlog of 5 (compiled into
  // libcpp-httplib.so): a room of analysts connecting at once on a loaded
  // machine found the queue full and lost requests (concurrent_tagging_test).
  // The socket options hook gives us the listening socket; listen() is
  // called again after the bind with a backlog the kernel caps at somaxconn.
  auto listen_fd = std::make_shared<int>(-1);
  http.set_socket_options([listen_fd](socket_t sock) {
    httplib::default_socket_options(sock);
    *listen_fd = sock;
  });
  const int port = options.port == 0 ? http.bind_to_any_port(options.bind_address)
                                     : (http.bind_to_port(options.bind_address, options.port)
                                            ? options.port
                                            : -1);
  if (port <= 0) {
    return IoError(fmt::format("cannot listen on {}:{} (address in use or not local?)",
                               options.bind_address, options.port));
  }
  if (*listen_fd >= 0) ::listen(*listen_fd, kListenBacklog);
  impl->port = port;
  return std::unique_ptr<ApiServer>(new ApiServer(std::move(impl)));
}

Status ApiServer::Run() {
  if (!impl_->http.listen_after_bind()) return IoError("the HTTP server stopped with an error");
  return OkStatus();
}

Status ApiServer::Start() {
  if (impl_->thread.joinable()) return FailedPrecondition("server already started");
  impl_->thread = std::thread([this] { impl_->http.listen_after_bind(); });
  // Wait until the accept loop runs so a client connecting right away succeeds.
  for (int i = 0; i < 2000 && !impl_->http.is_running(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (!impl_->http.is_running()) return IoError("the HTTP server did not start");
  return OkStatus();
}

void ApiServer::Stop() {
  if (!impl_) return;
  impl_->http.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

}  // namespace touchline::server
