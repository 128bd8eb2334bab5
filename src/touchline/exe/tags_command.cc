// `touchline tags ...` (doc/cli.md, section "tags, stats"): the tag store,
// schema, import/export, analyst agreement, merge with tracking and queries.
#include <fmt/format.h>

#include <iostream>

#include "touchline/exe/command.h"
#include "touchline/tagging/seek_proxy.h"
#include "touchline/tagging/tag_commands.h"
#include "touchline/util/file.h"
#include "touchline/util/json.h"
#include "touchline/util/log.h"
#include "touchline/util/strings.h"

namespace touchline::exe {
namespace {

using namespace touchline::tagging;

int UsageError(const std::string& message) {
  std::cerr << "error: " << message << "\n";
  return kExitUsage;
}

int RunTagsInit(const std::vector<std::string>& args) {
  std::string db;
  FlagParser parser("touchline tags init --db DB",
                    "Creates a tag database (or migrates an existing one to the latest schema).");
  parser.AddString("db", &db, "tag store: SQLite file or postgresql:// URI", true);
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  auto version = InitTagDatabase(db);
  if (!version) return ReportError(version.error());
  std::cout << Json{{"db", db}, {"schema_version", *version}}.dump() << "\n";
  return kExitOk;
}

int RunTagsSchema(const std::vector<std::string>& args) {
  bool builtin = false, json = false, show = false;
  std::string check, db, match, set;
  FlagParser parser(
      "touchline tags schema --builtin | --check FILE [--db DB [--match M]] [--json] | "
      "--set FILE|builtin --db DB --match M | --show --db DB --match M",
      "Prints the built-in tagging schema, validates a schema file (duplicate codes, "
      "overlapping or gapped categories, empty branches, hotkey clashes) and the codes used in a "
      "database, or sets / shows the schema a match is tagged with.");
  parser.AddBool("builtin", &builtin, "print the built-in schema (JSON) to stdout");
  parser.AddString("check", &check, "schema file to validate ('builtin' for the built-in one)");
  parser.AddString(
      "set", &set,
      "store this schema file ('builtin' for the built-in one) as the schema of --match in --db "
      "(validated first; the web UI and clips then use it)");
  parser.AddBool("show", &show,
                 "print the schema --match in --db is tagged with (its own, or the built-in one)");
  parser.AddString("db", &db, "also check the tags in this database against the schema");
  parser.AddString("match", &match, "with --db: only this match");
  parser.AddBool("json", &json, "print issues as JSON");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  if (!set.empty() || show) {
    if (db.empty() || match.empty())
      return UsageError("--set and --show need --db DB and --match M");
    if (!set.empty() && show) return UsageError("give --set or --show, not both");
    MatchSchemaCommand c;
    c.db = db;
    c.match = match;
    if (show) {
      auto j = RunShowMatchSchema(c);
      if (!j) return ReportError(j.error());
      std::cout << j->dump(2) << "\n";
      return kExitOk;
    }
    if (set != "builtin") c.schema = set;
    if (auto s = RunSetMatchSchema(c); !s) return ReportError(s.error());
    std::cout << Json{{"db", db}, {"match", match}, {"schema", set}}.dump() << "\n";
    return kExitOk;
  }
  if (builtin && check.empty()) {
    std::cout << BuiltinSchemaJson();
    return kExitOk;
  }
  if (check.empty()) return UsageError("give --builtin or --check FILE");
  SchemaCheckCommand c;
  if (check != "builtin") c.schema = check;
  if (!db.empty()) c.db = db;
  c.match = match;
  auto issues = RunSchemaCheck(c);
  if (!issues) return ReportError(issues.error());
  if (json) {
    Json list = Json::array();
    for (const auto& i : *issues) list.push_back(ToJson(i));
    std::cout << Json{{"issues", list}, {"ok", issues->empty()}}.dump(2) << "\n";
  } else {
    for (const auto& i : *issues) std::cout << ToString(i.kind) << ": " << i.message << "\n";
    if (issues->empty()) std::cout << "ok: no issues\n";
  }
  return issues->empty() ? kExitOk : kExitError;
}

int RunTagsAdd(const std::vector<std::string>& args) {
  AddTagCommand c;
  std::string db, schema;
  bool check_builtin = false;
  FlagParser parser(
      "touchline tags add --db DB --match M --analyst A --code C --start-s S [flags]",
      "Adds one tag (creates the match and analyst when missing) and prints it as JSON.");
  parser.AddString("db", &db, "tag store: SQLite file or postgresql:// URI", true);
  parser.AddString("match", &c.match, "match name", true);
  parser.AddString("analyst", &c.analyst, "analyst name", true);
  parser.AddString("code", &c.code, "hierarchical code, e.g. attacking.pass.through_ball", true);
  parser.AddDouble("start-s", &c.start_s, "start in seconds of video time", true);
  parser.AddOptionalDouble("end-s", &c.end_s, "end in seconds (default: start)");
  parser.AddStringList("player", &c.players,
                       "player label (repeatable; first = the acting player)");
  parser.AddStringList("qualifier", &c.qualifiers, "NAME=VALUE (repeatable)");
  parser.AddString("team", &c.team, "team the tag is about (A/B as in tracks.csv)");
  parser.AddOptionalDouble("x-m", &c.x_m, "pitch x in metres (doc/concepts.md)");
  parser.AddOptionalDouble("y-m", &c.y_m, "pitch y in metres");
  parser.AddString("notes", &c.notes, "free text");
  parser.AddString("schema", &schema, "reject the tag unless it fits this schema file");
  parser.AddBool("check-builtin", &check_builtin,
                 "reject the tag unless it fits the built-in schema");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  c.db = db;
  if (!schema.empty()) c.schema = schema;
  c.builtin_schema = check_builtin;
  auto tag = RunAddTag(c);
  if (!tag) return ReportError(tag.error());
  std::cout << ToJson(*tag).dump() << "\n";
  return kExitOk;
}

int RunTagsList(const std::vector<std::string>& args) {
  ListTagsCommand c;
  std::string db;
  bool json = false;
  FlagParser parser(
      "touchline tags list --db DB [--match M] [--analyst A] [--code-prefix P] [--from-s S] "
      "[--to-s S] [--json]",
      "Lists tags (tag CSV on stdout, or a JSON array with --json), ordered by start time.");
  parser.AddString("db", &db, "tag store: SQLite file or postgresql:// URI", true);
  parser.AddString("match", &c.match, "only this match");
  parser.AddString("analyst", &c.analyst, "only this analyst");
  parser.AddString("code-prefix", &c.code_prefix, "only codes under this prefix (whole segments)");
  parser.AddOptionalDouble("from-s", &c.from_s, "only tags ending at or after this time (s)");
  parser.AddOptionalDouble("to-s", &c.to_s, "only tags starting at or before this time (s)");
  parser.AddBool("json", &json, "JSON array instead of CSV");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  c.db = db;
  auto tags = RunListTags(c);
  if (!tags) return ReportError(tags.error());
  if (json) {
    Json list = Json::array();
    for (const auto& t : *tags) list.push_back(ToJson(t));
    std::cout << list.dump(2) << "\n";
    return kExitOk;
  }
  auto store = OpenExistingStore(db);
  if (!store) return ReportError(store.error());
  auto analysts = (*store)->ListAnalysts();
  if (!analysts) return ReportError(analysts.error());
  std::cout << FormatTagCsv(*tags, *analysts);
  return kExitOk;
}

int RunTagsImport(const std::vector<std::string>& args) {
  ImportTagsCommand c;
  std::string db, file, format = "csv";
  bool raw = false;
  FlagParser parser(
      "touchline tags import --db DB --match M --format "
      "csv|xml|metrica-csv|metrica-json|touchline-events --file "
      "FILE [--analyst A]",
      "Imports a tag file in one transaction: either every tag is stored or none.");
  parser.AddString("db", &db, "tag store: SQLite file or postgresql:// URI", true);
  parser.AddString("match", &c.match, "match name (created when missing)", true);
  parser.AddString("file", &file, "file to import", true);
  parser.AddString(
      "format", &format,
      "csv, xml (Sportscode), metrica-csv, metrica-json or touchline-events (events.json) [csv]");
  parser.AddString(
      "analyst", &c.analyst,
      "analyst for tags whose file names none [metrica for Metrica files, auto for events]");
  parser.AddString("video", &c.video_path, "video path stored with a newly created match");
  parser.AddBool(
      "raw-codes", &raw,
      "Metrica: keep provider codes (metrica.<type>.<subtype>) instead of built-in codes");
  parser.AddDouble("pitch-length-m", &c.metrica.pitch_length_m,
                   "Metrica: pitch length for 0..1 coordinates [105]");
  parser.AddDouble("pitch-width-m", &c.metrica.pitch_width_m, "Metrica: pitch width [68]");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  auto f = TagFileFormatFromString(format);
  if (!f)
    return UsageError("--format: '" + format +
                      "' is not one of csv, xml, metrica-csv, metrica-json, touchline-events");
  c.db = db;
  c.file = file;
  c.format = *f;
  c.metrica.map_to_builtin = !raw;
  double t0 = MonotonicSeconds();
  auto summary = RunImportTags(c);
  if (!summary) return ReportError(summary.error());
  LogInfo("imported {} tags from {} in {:.3f} s", summary->ids.size(), file,
          MonotonicSeconds() - t0);
  std::cout << Json{{"imported", summary->ids.size()},
                    {"analysts_created", summary->analysts_created}}
                   .dump()
            << "\n";
  return kExitOk;
}

int RunTagsExport(const std::vector<std::string>& args) {
  ExportTagsCommand c;
  std::string db, format = "csv", out;
  FlagParser parser("touchline tags export --db DB --match M [--format csv|xml] [--out FILE]",
                    "Exports a match's tags as tag CSV or Sportscode XML (stdout unless --out).");
  parser.AddString("db", &db, "tag store: SQLite file or postgresql:// URI", true);
  parser.AddString("match", &c.match, "match name", true);
  parser.AddString("format", &format, "csv or xml [csv]");
  parser.AddString("out", &out, "output file (written atomically)");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  auto f = TagFileFormatFromString(format);
  if (!f || (*f != TagFileFormat::kCsv && *f != TagFileFormat::kSportscodeXml)) {
    return UsageError("--format: '" + format + "' is not one of csv, xml");
  }
  c.db = db;
  c.format = *f;
  auto text = RunExportTags(c);
  if (!text) return ReportError(text.error());
  if (out.empty()) {
    std::cout << *text;
  } else {
    auto status = WriteFileAtomic(out, *text);
    if (!status) return ReportError(status.error());
  }
  return kExitOk;
}

int RunTagsRoster(const std::vector<std::string>& args) {
  RosterCommand c;
  std::string db, file;
  FlagParser parser(
      "touchline tags roster --db DB --match M --file roster.csv",
      "Replaces a match's roster (player label -> track id, team, position) from a CSV file.");
  parser.AddString("db", &db, "tag store: SQLite file or postgresql:// URI", true);
  parser.AddString("match", &c.match, "match name (created when missing)", true);
  parser.AddString("file", &file, "roster CSV (doc/formats.md)", true);
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  c.db = db;
  c.file = file;
  auto n = RunImportRoster(c);
  if (!n) return ReportError(n.error());
  std::cout << Json{{"players", *n}}.dump() << "\n";
  return kExitOk;
}

int RunTagsAgreement(const std::vector<std::string>& args) {
  TagAgreementCommand c;
  std::string db, raters;
  bool json = false;
  FlagParser parser(
      "touchline tags agreement --db DB --match M --raters A,B[,C] [--tolerance-s 1.0] [--level N] "
      "[--json]",
      "Matches the analysts' tags in time (one-to-one within the tolerance; unmatched = 'no "
      "event'), "
      "then reports kappa and Krippendorff's alpha per hierarchy level and per code, the worst "
      "codes, "
      "and the start-time spread sigma_t.");
  parser.AddString("db", &db, "tag store: SQLite file or postgresql:// URI", true);
  parser.AddString("match", &c.match, "match name", true);
  parser.AddString("raters", &raters, "comma-separated analyst names (2: Cohen, 3+: Fleiss)", true);
  parser.AddDouble("tolerance-s", &c.options.tolerance_s,
                   "largest start-time difference of one event, s [1.0]");
  parser.AddInt("level", &c.options.level,
                "hierarchy level of the per-code table (1, 2, 3; 0 = full codes) [0]");
  parser.AddString("code-prefix", &c.options.code_prefix, "only codes under this prefix");
  parser.AddInt("worst", &c.options.worst_codes, "how many worst-agreeing codes to list [5]");
  parser.AddBool("json", &json, "JSON report on stdout instead of text");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  c.db = db;
  for (const auto& r : Split(raters, ',')) {
    if (!Trim(r).empty()) c.raters.emplace_back(Trim(r));
  }
  auto report = RunTagAgreement(c);
  if (!report) return ReportError(report.error());
  if (json) {
    Json j = ToJson(*report);
    j["match"] = c.match;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << FormatTagAgreementText(*report);
  }
  return kExitOk;
}

int RunTagsMergeTracking(const std::vector<std::string>& args) {
  MergeTrackingCommand c;
  std::string db, tracking, direction = "nearest", goal = "auto";
  FlagParser parser(
      "touchline tags merge-tracking --db DB --match M --tracking tracks.csv [--tolerance-ms 500] "
      "[--direction nearest|backward|forward]",
      "Attaches to each tag the tracking frame pandas.merge_asof would pick and stores the context "
      "there: positions, and per team defensive line, width, depth and centroid.");
  parser.AddString("db", &db, "tag store: SQLite file or postgresql:// URI", true);
  parser.AddString("match", &c.match, "match name", true);
  parser.AddString("tracking", &tracking, "tracks.csv (doc/formats.md)", true);
  parser.AddDouble("tolerance-ms", &c.options.tolerance_ms,
                   "largest |tag - frame| time, ms, inclusive [500]");
  parser.AddString("direction", &direction, "nearest, backward or forward [nearest]");
  parser.AddBool("allow-exact-matches", &c.options.allow_exact_matches,
                 "frames exactly at the tag time may match (--no-allow-exact-matches: not) [on]");
  parser.AddString("team-a-goal", &goal,
                   "goal team A defends: left (x=0), right (x=length) or auto [auto]");
  parser.AddDouble("pitch-length-m", &c.options.pitch_length_m, "pitch length [105]");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  auto d = AsofDirectionFromString(direction);
  if (!d)
    return UsageError("--direction: '" + direction + "' is not one of nearest, backward, forward");
  c.options.direction = *d;
  if (goal == "left") {
    c.options.team_a_own_goal_x_m = 0.0;
  } else if (goal == "right") {
    c.options.team_a_own_goal_x_m = c.options.pitch_length_m;
  } else if (goal != "auto") {
    return UsageError("--team-a-goal: '" + goal + "' is not one of left, right, auto");
  }
  c.db = db;
  c.tracking = tracking;
  auto summary = RunMergeTracking(c);
  if (!summary) return ReportError(summary.error());
  std::cout << Json{{"tags", summary->tags},
                    {"merged", summary->merged},
                    {"unmatched", summary->unmatched},
                    {"player_found", summary->player_found}}
                   .dump()
            << "\n";
  return kExitOk;
}

int RunTagsQuery(const std::vector<std::string>& args) {
  QueryTagsCommand c;
  std::string db, clips, video, schema;
  bool json = false;
  FlagParser parser(
      "touchline tags query --db DB --where EXPR [--match M] [--clips DIR [--video V]] [--json]",
      "Finds tags matching a filter expression (doc/query.md) and optionally cuts a clip of each "
      "with its lead/lag (FFmpeg, stream copy unless --reencode).");
  parser.AddString("db", &db, "tag store: SQLite file or postgresql:// URI", true);
  parser.AddString("where", &c.where,
                   "filter expression, e.g. \"code ^= attacking.pass and player.role = CM\"", true);
  parser.AddString("match", &c.match, "only this match");
  parser.AddString("clips", &clips, "cut one clip per hit into this directory");
  parser.AddString("video", &video, "video to cut from (default: the match's video path)");
  parser.AddString("schema", &schema,
                   "schema file for lead/lag (default: the match's own schema, else built-in)");
  parser.AddBool("reencode", &c.clip_options.reencode,
                 "re-encode clips for frame-exact cuts (slower)");
  parser.AddString("ffmpeg", &c.clip_options.ffmpeg, "ffmpeg program [ffmpeg]");
  parser.AddBool("json", &json, "JSON hits (tag + merged context) instead of tag CSV");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  c.db = db;
  if (!clips.empty()) c.clips_dir = clips;
  if (!video.empty()) c.video = video;
  if (!schema.empty()) c.schema = schema;
  if (!video.empty() && clips.empty()) return UsageError("--video needs --clips DIR");
  auto result = RunQueryTags(c);
  if (!result) return ReportError(result.error());
  if (json) {
    Json hits = Json::array();
    for (size_t i = 0; i < result->hits.size(); ++i) {
      const auto& h = result->hits[i];
      Json j = {{"tag", ToJson(h.tag)},
                {"context", h.context ? ToJson(*h.context) : Json(nullptr)}};
      if (i < result->clips.size()) j["clip"] = result->clips[i].path.string();
      hits.push_back(std::move(j));
    }
    std::cout << Json{{"hits", hits}, {"count", result->hits.size()}}.dump(2) << "\n";
  } else {
    std::vector<Tag> tags;
    for (const auto& h : result->hits) tags.push_back(h.tag);
    auto store = OpenExistingStore(db);
    if (!store) return ReportError(store.error());
    auto analysts = (*store)->ListAnalysts();
    if (!analysts) return ReportError(analysts.error());
    std::cout << FormatTagCsv(tags, *analysts);
  }
  LogInfo(
      "{} hits{}", result->hits.size(),
      result->clips.empty() ? "" : fmt::format(", {} clips in {}", result->clips.size(), clips));
  return kExitOk;
}

int RunTagsMatch(const std::vector<std::string>& args) {
  const std::string usage =
      "touchline tags match add|list|set-video --db DB [--id M] [--video PATH] [--fps F] "
      "[--home NAME --away NAME] [--json]";
  if (args.empty() || (args[0] != "add" && args[0] != "list" && args[0] != "set-video")) {
    return UsageError("give add, list or set-video: " + usage);
  }
  const std::string action = args[0];
  MatchCommand c;
  std::string db, video, home, away;
  std::optional<double> fps;
  bool json = false;
  FlagParser parser(usage,
                    "Registers a match with its video and teams (add), lists the matches (list), "
                    "or points a match at another video (set-video). The video path is what "
                    "`touchline serve --media DIR` finds below DIR.");
  parser.AddString("db", &db, "tag store: SQLite file or postgresql:// URI (add creates it when missing)", true);
  parser.AddString("id", &c.id, "match name (set-video: name or numeric id)");
  parser.AddString("video", &video, "video path, relative to serve's --media folder");
  parser.AddOptionalDouble("fps", &fps, "frame-rate hint for the UI's frame stepping");
  parser.AddString("home", &home, "home team name (team A in tracks.csv)");
  parser.AddString("away", &away, "away team name (team B)");
  parser.AddBool("json", &json, "list: JSON instead of a table");
  bool proxy = false;
  std::string media;
  parser.AddBool(
      "proxy", &proxy,
      "add/set-video: also make the seek-friendly proxy (VIDEO.proxy.mp4 + .proxy.json beside the "
      "video: keyframe every 5 frames, for fast frame stepping in the web UI)");
  parser.AddString("media", &media,
                   "with --proxy: the folder `serve --media` uses (the video is relative to it)");
  int exit_code = kExitOk;
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (!ParseFlagsOrExit(parser, rest, &exit_code)) return exit_code;
  c.db = db;
  c.video = video;
  c.fps = fps;
  if (!home.empty()) c.home = home;
  if (!away.empty()) c.away = away;
  if (action == "list") {
    auto matches = RunMatchList(c.db);
    if (!matches) return ReportError(matches.error());
    if (json) {
      Json list = Json::array();
      for (const auto& m : *matches) list.push_back(ToJson(m));
      std::cout << Json{{"matches", list}}.dump(2) << "\n";
    } else {
      for (const auto& m : *matches) {
        std::cout << fmt::format("{}\t{}\t{}\t{}\t{} v {}\n", m.id, m.name, m.video_path,
                                 m.fps_hint ? fmt::format("{}", *m.fps_hint) : "-", m.home_team,
                                 m.away_team);
      }
    }
    return kExitOk;
  }
  if (c.id.empty()) return UsageError("--id M is required for " + action);
  if (proxy && c.video.empty()) return UsageError("--proxy needs --video PATH");
  auto match = action == "add" ? RunMatchAdd(c) : RunMatchSetVideo(c);
  if (!match) return ReportError(match.error());
  Json out = ToJson(*match);
  if (proxy) {
    const std::filesystem::path file =
        media.empty() ? std::filesystem::path(c.video) : std::filesystem::path(media) / c.video;
    const double t0 = MonotonicSeconds();
    auto made = MakeSeekProxy(file, SeekProxyOptions{});
    if (!made) return ReportError(made.error());
    LogInfo("proxy {}: {} frames{}, {:.1f} s", made->proxy.string(), made->frames,
            made->reused ? " (up to date, kept)" : "", MonotonicSeconds() - t0);
    out["proxy"] = made->proxy.string();
    out["proxy_frames"] = made->frames;
  }
  std::cout << out.dump() << "\n";
  return kExitOk;
}

int RunTagsMigrate(const std::vector<std::string>& args) {
  std::string from, to;
  FlagParser parser("touchline tags migrate --from DB --to DB",
                    "Copies a whole tag store (matches, analysts, sessions, tags with their ids "
                    "and revisions, the edit history, rosters, schemas, merged context) into an "
                    "empty store, SQLite or PostgreSQL either way, then checks the copy row for "
                    "row. Prints the counts as JSON.");
  parser.AddString("from", &from, "source tag store: SQLite file or postgresql:// URI", true);
  parser.AddString("to", &to,
                   "target tag store, empty or new (a new SQLite file, or an empty PostgreSQL "
                   "database)",
                   true);
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  auto result = RunMigrate(from, to);
  if (!result) return ReportError(result.error());
  std::cout << result->dump() << "\n";
  return kExitOk;
}

TL_REGISTER_SUBCOMMAND("tags", "init", "create or migrate a tag database", RunTagsInit);
TL_REGISTER_SUBCOMMAND("tags", "schema", "print the built-in schema or validate one",
                       RunTagsSchema);
TL_REGISTER_SUBCOMMAND("tags", "add", "add one tag", RunTagsAdd);
TL_REGISTER_SUBCOMMAND("tags", "list", "list tags (CSV or JSON)", RunTagsList);
TL_REGISTER_SUBCOMMAND("tags", "import", "import CSV, Sportscode XML or Metrica events",
                       RunTagsImport);
TL_REGISTER_SUBCOMMAND("tags", "export", "export tags as CSV or Sportscode XML", RunTagsExport);
TL_REGISTER_SUBCOMMAND("tags", "roster", "set a match's roster from CSV", RunTagsRoster);
TL_REGISTER_SUBCOMMAND("tags", "agreement", "inter-analyst agreement of a match", RunTagsAgreement);
TL_REGISTER_SUBCOMMAND("tags", "merge-tracking", "attach tracking context to tags",
                       RunTagsMergeTracking);
TL_REGISTER_SUBCOMMAND("tags", "query", "filter tags and cut clips", RunTagsQuery);
TL_REGISTER_SUBCOMMAND("tags", "migrate", "copy a tag store between SQLite and PostgreSQL",
                       RunTagsMigrate);
TL_REGISTER_SUBCOMMAND("tags", "match", "add, list or re-point matches (video, fps, teams)",
                       RunTagsMatch);

}  // namespace
}  // namespace touchline::exe
