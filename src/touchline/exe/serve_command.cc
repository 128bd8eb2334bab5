// `touchline serve`: the web UI and its JSON API (doc/cli.md, doc/api.md).
#include <csignal>
#include <iostream>
#include <thread>

#include "touchline/exe/command.h"
#ifdef TOUCHLINE_HAS_SERVER
#include "touchline/server/api_server.h"
#endif

namespace touchline::exe {
namespace {

#ifdef TOUCHLINE_HAS_SERVER

int RunServe(const std::vector<std::string>& args) {
  server::ServerOptions options;
  std::string db;
  std::string media;
  std::string web;
  std::string schema;
  int max_body_kib = static_cast<int>(options.max_body_bytes / 1024);
  FlagParser parser(
      "touchline serve --db DB [--media DIR] [--web DIR] [--port 8080] [--bind 127.0.0.1] "
      "[--token T] [--schema FILE]",
      "Serves the web UI (tagging, agreement, overlays, queries) and its JSON API over a tag "
      "store. Prints the URL with the access token to stderr; stops on Ctrl-C/SIGTERM.");
  parser.AddString("db", &db, "tag store: SQLite file (created when missing) or postgresql:// URI", true);
  parser.AddString("media", &media, "folder of match videos and analyze outputs that may be served");
  parser.AddString("web", &web, "front-end folder (default: web/ of the source tree)");
  parser.AddString("schema", &schema, "tagging schema JSON (doc/formats.md); default: the built-in one");
  parser.AddInt("port", &options.port, "TCP port (0: any free port) [8080]");
  parser.AddString("bind", &options.bind_address,
                   "address to listen on [127.0.0.1]; 0.0.0.0 exposes the server to the network");
  parser.AddString("token", &options.token,
                   "access token (16-256 of A-Z a-z 0-9 . _ ~ -); default: a random one");
  parser.AddInt("max-body-kib", &max_body_kib, "largest request body accepted, KiB [1024]");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  if (max_body_kib <= 0) {
    std::cerr << "error: --max-body-kib: must be > 0\n";
    return kExitUsage;
  }
  options.db_path = db;
  options.media_dir = media;
  options.web_dir = web;
  options.schema_path = schema;
  options.max_body_bytes = static_cast<std::size_t>(max_body_kib) * 1024;

  // SIGINT/SIGTERM are taken synchronously by a waiting thread (sigwait), so
  // the server is stopped from normal code, not from a signal handler. The
  // mask is set before any server thread starts, so they all inherit it.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  auto server = server::ApiServer::Create(options);
  if (!server) return ReportError(server.error());
  std::cerr << "touchline serve: listening on " << (*server)->Url() << "\n"
            << "touchline serve: open " << (*server)->Url() << "?token=" << (*server)->token()
            << "\n"
            << "touchline serve: access token " << (*server)->token() << std::endl;
  std::thread waiter([&] {
    int signal_number = 0;
    sigwait(&signals, &signal_number);
    std::cerr << "touchline serve: stopping (signal " << signal_number << ")" << std::endl;
    (*server)->Stop();
  });
  auto status = (*server)->Run();
  if (!status) {
    // Wake the waiter so it can be joined.
    pthread_kill(waiter.native_handle(), SIGTERM);
  }
  waiter.join();
  if (!status) return ReportError(status.error());
  return kExitOk;
}

#else
int RunServe(const std::vector<std::string>&) {
  std::cerr << "error: this touchline was built with TOUCHLINE_SERVER_ENABLED=OFF\n";
  return kExitError;
}
#endif

TL_REGISTER_COMMAND("serve", "web UI and JSON API over a tag store", RunServe);

}  // namespace
}  // namespace touchline::exe
