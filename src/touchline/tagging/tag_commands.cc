#include "touchline/tagging/tag_commands.h"

#include "touchline/tagging/match_schema.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>

#include "touchline/track/tracking_table.h"
#include "touchline/util/csv.h"
#include "touchline/util/file.h"
#include "touchline/util/log.h"
#include "touchline/util/strings.h"

namespace touchline::tagging {

Result<std::unique_ptr<TagStore>> OpenExistingStore(const std::filesystem::path& db) {
  TagStoreOptions o;
  o.path = db;
  o.create_if_missing = false;
  return TagStore::Create(o);
}

Result<Match> FindOrCreateMatch(TagStore& store, const std::string& name,
                                const std::string& video_path, bool create) {
  if (name.empty()) return InvalidArgument("--match: empty match name");
  auto m = store.FindMatch(name);
  if (m || m.error().code != ErrorCode::kNotFound || !create) return m;
  LogInfo("creating match '{}'", name);
  Match nm;
  nm.name = name;
  nm.video_path = video_path;
  return store.AddMatch(nm);
}

namespace {

// A match by name, or by numeric id when no match has that name.
Result<Match> FindMatchByNameOrId(TagStore& store, const std::string& id) {
  if (id.empty()) return InvalidArgument("--id: empty match name");
  auto m = store.FindMatch(id);
  if (m || m.error().code != ErrorCode::kNotFound) return m;
  const bool numeric = id.find_first_not_of("0123456789") == std::string::npos;
  if (numeric) {
    auto by_id = store.GetMatch(std::stoll(id));
    if (by_id) return by_id;
  }
  return m;
}

Status ValidateFps(const std::optional<double>& fps) {
  if (fps && !(*fps > 0 && *fps < 1000)) {
    return InvalidArgument(fmt::format("--fps: must be in (0, 1000), got {}", *fps));
  }
  return OkStatus();
}

}  // namespace

Result<Match> RunMatchAdd(const MatchCommand& c) {
  if (c.id.empty()) return InvalidArgument("--id: the new match's name is required");
  TL_RETURN_IF_ERROR(ValidateFps(c.fps));
  TagStoreOptions o;
  o.path = c.db;
  TL_ASSIGN_OR_RETURN(auto store, TagStore::Create(o));
  Match m;
  m.name = c.id;
  m.video_path = c.video;
  m.fps_hint = c.fps;
  m.home_team = c.home.value_or("");
  m.away_team = c.away.value_or("");
  return store->AddMatch(m);
}

Result<std::vector<Match>> RunMatchList(const std::filesystem::path& db) {
  TL_ASSIGN_OR_RETURN(auto store, OpenExistingStore(db));
  return store->ListMatches();
}

Result<Match> RunMatchSetVideo(const MatchCommand& c) {
  if (c.video.empty()) return InvalidArgument("--video: the video path is required");
  TL_RETURN_IF_ERROR(ValidateFps(c.fps));
  TL_ASSIGN_OR_RETURN(auto store, OpenExistingStore(c.db));
  TL_ASSIGN_OR_RETURN(Match m, FindMatchByNameOrId(*store, c.id));
  m.video_path = c.video;
  if (c.fps) m.fps_hint = c.fps;
  if (c.home) m.home_team = *c.home;
  if (c.away) m.away_team = *c.away;
  return store->UpdateMatch(m);
}

Result<int> InitTagDatabase(const std::filesystem::path& db) {
  TagStoreOptions o;
  o.path = db;
  TL_ASSIGN_OR_RETURN(auto store, TagStore::Create(o));
  return store->SchemaVersion();
}

Result<Tag> RunAddTag(const AddTagCommand& c) {
  TL_ASSIGN_OR_RETURN(auto store, OpenExistingStore(c.db));
  TL_ASSIGN_OR_RETURN(Match m, FindOrCreateMatch(*store, c.match, "", true));
  if (c.analyst.empty()) return InvalidArgument("--analyst: required");
  TL_ASSIGN_OR_RETURN(Analyst a, store->GetOrAddAnalyst(c.analyst));
  Tag t;
  t.match_id = m.id;
  t.analyst_id = a.id;
  t.code = c.code;
  t.start_ms = c.start_s * 1000.0;
  t.end_ms = c.end_s.value_or(c.start_s) * 1000.0;
  t.players = c.players;
  t.team = c.team;
  t.x_m = c.x_m;
  t.y_m = c.y_m;
  t.notes = c.notes;
  for (const auto& q : c.qualifiers) {
    size_t eq = q.find('=');
    if (eq == std::string::npos || eq == 0) {
      return InvalidArgument("--qualifier '" + q + "': expected NAME=VALUE");
    }
    t.qualifiers[q.substr(0, eq)] = q.substr(eq + 1);
  }
  if (c.schema || c.builtin_schema) {
    TagSchema schema;
    if (c.schema) {
      TL_ASSIGN_OR_RETURN(schema, ReadTagSchemaFile(*c.schema));
    } else {
      schema = BuiltinSchema();
    }
    auto issues = CheckTagsAgainstSchema(schema, {t});
    if (!issues.empty())
      return InvalidArgument("tag does not fit the schema: " + issues.front().message);
  }
  return store->AddTag(t);
}

Result<std::vector<Tag>> RunListTags(const ListTagsCommand& c) {
  TL_ASSIGN_OR_RETURN(auto store, OpenExistingStore(c.db));
  TagFilter f;
  if (!c.match.empty()) {
    TL_ASSIGN_OR_RETURN(Match m, store->FindMatch(c.match));
    f.match_id = m.id;
  }
  if (!c.analyst.empty()) {
    TL_ASSIGN_OR_RETURN(Analyst a, store->FindAnalyst(c.analyst));
    f.analyst_id = a.id;
  }
  f.code_prefix = c.code_prefix;
  if (c.from_s) f.from_ms = *c.from_s * 1000.0;
  if (c.to_s) f.to_ms = *c.to_s * 1000.0;
  return store->ListTags(f);
}

Result<ImportSummary> RunImportTags(const ImportTagsCommand& c) {
  // Parse fully before touching the database: a malformed file stores nothing.
  TL_ASSIGN_OR_RETURN(auto parsed, ReadTagFile(c.file, c.format, c.metrica));
  TL_ASSIGN_OR_RETURN(auto store, OpenExistingStore(c.db));
  TL_ASSIGN_OR_RETURN(Match m, FindOrCreateMatch(*store, c.match, c.video_path, true));
  std::string analyst = c.analyst;
  if (analyst.empty() &&
      (c.format == TagFileFormat::kMetricaCsv || c.format == TagFileFormat::kMetricaJson)) {
    analyst = "metrica";
  }
  return ImportTags(*store, m.id, analyst, parsed);
}

Result<std::string> RunExportTags(const ExportTagsCommand& c) {
  TL_ASSIGN_OR_RETURN(auto store, OpenExistingStore(c.db));
  TL_ASSIGN_OR_RETURN(Match m, store->FindMatch(c.match));
  TL_ASSIGN_OR_RETURN(auto tags, store->ListTags({.match_id = m.id}));
  switch (c.format) {
    case TagFileFormat::kCsv: {
      TL_ASSIGN_OR_RETURN(auto analysts, store->ListAnalysts());
      return FormatTagCsv(tags, analysts);
    }
    case TagFileFormat::kSportscodeXml:
      return FormatSportscodeXml(tags);
    default:
      return InvalidArgument("--format: export supports csv and xml");
  }
}

Result<std::vector<RosterEntry>> ParseRosterCsv(std::string_view text, std::string_view source) {
  TL_ASSIGN_OR_RETURN(CsvTable t, ParseCsv(text, {}, std::string(source)));
  TL_ASSIGN_OR_RETURN(size_t c_player, t.RequireColumn("player"));
  auto c_name = t.Column("name");
  auto c_team = t.Column("team");
  auto c_role = t.Column("role");
  auto c_shirt = t.Column("shirt_number");
  auto c_track = t.Column("track_id");
  std::set<std::string> seen;
  std::vector<RosterEntry> out;
  for (const auto& row : t.rows) {
    RosterEntry e;
    e.player = std::string(Trim(row.fields[c_player]));
    if (e.player.empty()) return ParseError(t.Where(row) + ": column 'player': empty");
    if (!seen.insert(e.player).second) {
      return ParseError(t.Where(row) + ": column 'player': '" + e.player + "' appears twice");
    }
    if (c_name) e.name = std::string(Trim(row.fields[*c_name]));
    if (c_team) e.team = std::string(Trim(row.fields[*c_team]));
    if (c_role) e.role = std::string(Trim(row.fields[*c_role]));
    if (c_shirt && !Trim(row.fields[*c_shirt]).empty()) {
      TL_ASSIGN_OR_RETURN(long long n, t.GetInt(row, *c_shirt));
      e.shirt_number = static_cast<int>(n);
    }
    if (c_track && !Trim(row.fields[*c_track]).empty()) {
      TL_ASSIGN_OR_RETURN(long long id, t.GetInt(row, *c_track));
      e.track_id = id;
    }
    out.push_back(std::move(e));
  }
  return out;
}

Result<int> RunImportRoster(const RosterCommand& c) {
  TL_ASSIGN_OR_RETURN(std::string text, ReadFileToString(c.file));
  TL_ASSIGN_OR_RETURN(auto roster, ParseRosterCsv(text, c.file.string()));
  TL_ASSIGN_OR_RETURN(auto store, OpenExistingStore(c.db));
  TL_ASSIGN_OR_RETURN(Match m, FindOrCreateMatch(*store, c.match, "", true));
  TL_RETURN_IF_ERROR(store->SetRoster(m.id, roster));
  return static_cast<int>(roster.size());
}

Result<std::vector<SchemaIssue>> RunSchemaCheck(const SchemaCheckCommand& c) {
  TagSchema schema;
  if (c.schema) {
    TL_ASSIGN_OR_RETURN(schema, ReadTagSchemaFile(*c.schema));
  } else {
    schema = BuiltinSchema();
  }
  auto issues = ValidateSchema(schema);
  if (c.db) {
    TL_ASSIGN_OR_RETURN(auto store, OpenExistingStore(*c.db));
    TagFilter f;
    if (!c.match.empty()) {
      TL_ASSIGN_OR_RETURN(Match m, store->FindMatch(c.match));
      f.match_id = m.id;
    }
    TL_ASSIGN_OR_RETURN(auto tags, store->ListTags(f));
    auto data = CheckTagsAgainstSchema(schema, tags);
    issues.insert(issues.end(), data.begin(), data.end());
  }
  return issues;
}

Status RunSetMatchSchema(const MatchSchemaCommand& c) {
  Json j;
  std::string source = "<builtin schema>";
  if (c.schema) {
    TL_ASSIGN_OR_RETURN(j, ReadJsonFile(*c.schema));
    source = c.schema->string();
  } else {
    TL_ASSIGN_OR_RETURN(j, ParseJson(BuiltinSchemaJson(), source));
  }
  TL_ASSIGN_OR_RETURN(auto store, OpenExistingStore(c.db));
  TL_ASSIGN_OR_RETURN(Match m, store->FindMatch(c.match));
  return SetMatchSchema(*store, m.id, j, source);
}

Result<Json> RunShowMatchSchema(const MatchSchemaCommand& c) {
  TL_ASSIGN_OR_RETURN(auto store, OpenExistingStore(c.db));
  TL_ASSIGN_OR_RETURN(Match m, store->FindMatch(c.match));
  TL_ASSIGN_OR_RETURN(std::optional<std::string> text, store->GetMatchSchema(m.id));
  Json schema;
  if (text) {
    TL_ASSIGN_OR_RETURN(schema, ParseJson(*text, fmt::format("schema of match '{}'", m.name)));
  } else {
    TL_ASSIGN_OR_RETURN(schema, ParseJson(BuiltinSchemaJson(), "<builtin schema>"));
  }
  return Json{{"match", m.name}, {"own", text.has_value()}, {"schema", schema}};
}

Result<TagAgreementReport> RunTagAgreement(const TagAgreementCommand& c) {
  if (c.raters.size() < 2)
    return InvalidArgument("--raters: give at least two analyst names, e.g. alice,bob");
  TL_ASSIGN_OR_RETURN(auto store, OpenExistingStore(c.db));
  TL_ASSIGN_OR_RETURN(Match m, store->FindMatch(c.match));
  std::vector<std::vector<Tag>> tags;
  for (const auto& name : c.raters) {
    TL_ASSIGN_OR_RETURN(Analyst a, store->FindAnalyst(name));
    TL_ASSIGN_OR_RETURN(auto t, store->ListTags({.match_id = m.id, .analyst_id = a.id}));
    tags.push_back(std::move(t));
  }
  return ComputeTagAgreement(tags, c.raters, c.options);
}

Result<MergeSummary> RunMergeTracking(const MergeTrackingCommand& c) {
  TL_ASSIGN_OR_RETURN(auto rows, ReadTrackingCsv(c.tracking));
  TL_ASSIGN_OR_RETURN(auto store, OpenExistingStore(c.db));
  TL_ASSIGN_OR_RETURN(Match m, store->FindMatch(c.match));
  TL_ASSIGN_OR_RETURN(auto tags, store->ListTags({.match_id = m.id}));
  TL_ASSIGN_OR_RETURN(auto roster, store->ListRoster(m.id));
  MergeSummary summary;
  TL_ASSIGN_OR_RETURN(auto contexts,
                      MergeTagsWithTracking(tags, rows, roster, c.options, &summary));
  TL_RETURN_IF_ERROR(store->PutContexts(contexts));
  return summary;
}

Result<QueryTagsResult> RunQueryTags(const QueryTagsCommand& c) {
  TL_ASSIGN_OR_RETURN(TagQuery query, TagQuery::Parse(c.where));
  TL_ASSIGN_OR_RETURN(auto store, OpenExistingStore(c.db));
  std::optional<match_id_t> match_id;
  std::string match_video;
  if (!c.match.empty()) {
    TL_ASSIGN_OR_RETURN(Match m, store->FindMatch(c.match));
    match_id = m.id;
    match_video = m.video_path;
  }
  QueryTagsResult out;
  TL_ASSIGN_OR_RETURN(out.hits, RunTagQuery(*store, match_id, query));
  if (c.clips_dir) {
    std::filesystem::path video = c.video ? *c.video : std::filesystem::path(match_video);
    if (video.empty())
      return InvalidArgument("--clips: give --video (the match has no video path)");
    TagSchema schema;
    if (c.schema) {
      TL_ASSIGN_OR_RETURN(schema, ReadTagSchemaFile(*c.schema));
    } else if (match_id) {
      TL_ASSIGN_OR_RETURN(schema, SchemaOfMatch(*store, *match_id, BuiltinSchema()));
    } else {
      schema = BuiltinSchema();
    }
    std::vector<Tag> tags;
    for (const auto& h : out.hits) tags.push_back(h.tag);
    out.clips = PlanClips(tags, schema, *c.clips_dir, video);
    TL_RETURN_IF_ERROR(CutClips(video, out.clips, c.clip_options));
  }
  return out;
}

std::string_view ToString(AgreementTableLayout layout) {
  switch (layout) {
    case AgreementTableLayout::kRaters:
      return "raters";
    case AgreementTableLayout::kCounts:
      return "counts";
    case AgreementTableLayout::kContingency:
      return "contingency";
  }
  return "raters";
}

std::optional<AgreementTableLayout> AgreementTableLayoutFromString(std::string_view name) {
  if (name == "raters") return AgreementTableLayout::kRaters;
  if (name == "counts") return AgreementTableLayout::kCounts;
  if (name == "contingency") return AgreementTableLayout::kContingency;
  return std::nullopt;
}

std::string_view ToString(AgreementMethod method) {
  switch (method) {
    case AgreementMethod::kCohen:
      return "cohen";
    case AgreementMethod::kFleiss:
      return "fleiss";
    case AgreementMethod::kKrippendorff:
      return "krippendorff";
  }
  return "cohen";
}

std::optional<AgreementMethod> AgreementMethodFromString(std::string_view name) {
  if (name == "cohen") return AgreementMethod::kCohen;
  if (name == "fleiss") return AgreementMethod::kFleiss;
  if (name == "krippendorff") return AgreementMethod::kKrippendorff;
  return std::nullopt;
}

namespace {

bool IsMissing(std::string_view v) {
  v = Trim(v);
  return v.empty() || v == "NA" || v == "na" || v == "NaN" || v == "nan" || v == ".";
}

Result<std::vector<std::vector<double>>> NumberTable(const CsvTable& t) {
  std::vector<std::vector<double>> out;
  for (const auto& row : t.rows) {
    std::vector<double> r;
    for (size_t c = 0; c < row.fields.size(); ++c) {
      TL_ASSIGN_OR_RETURN(double v, t.GetDouble(row, c));
      r.push_back(v);
    }
    out.push_back(std::move(r));
  }
  return out;
}

// Category index per distinct label: numeric order when every label is a
// number (so weights and ordinal ranks follow the values), else text order.
std::map<std::string, int> CategoryIndex(const CsvTable& t) {
  std::set<std::string> labels;
  for (const auto& row : t.rows) {
    for (const auto& f : row.fields) {
      if (!IsMissing(f)) labels.insert(std::string(Trim(f)));
    }
  }
  std::vector<std::string> order(labels.begin(), labels.end());
  bool numeric = std::all_of(order.begin(), order.end(),
                             [](const auto& s) { return ParseDouble(s).has_value(); });
  if (numeric) {
    std::sort(order.begin(), order.end(),
              [](const auto& a, const auto& b) { return *ParseDouble(a) < *ParseDouble(b); });
  }
  std::map<std::string, int> index;
  for (size_t i = 0; i < order.size(); ++i) index[order[i]] = static_cast<int>(i);
  return index;
}

}  // namespace

Result<AgreementResult> RunStatsAgreement(const StatsAgreementCommand& c) {
  TL_ASSIGN_OR_RETURN(CsvTable t, ReadCsvFile(c.table));
  AgreementTableLayout layout =
      c.layout.value_or(c.method == AgreementMethod::kCohen    ? AgreementTableLayout::kContingency
                        : c.method == AgreementMethod::kFleiss ? AgreementTableLayout::kCounts
                                                               : AgreementTableLayout::kRaters);
  std::string where = c.table.string();
  if (t.rows.empty()) return InvalidArgument(where + ": the table has no rows");
  switch (c.method) {
    case AgreementMethod::kCohen: {
      ContingencyTable table;
      if (layout == AgreementTableLayout::kContingency) {
        TL_ASSIGN_OR_RETURN(table, NumberTable(t));
        if (table.size() != t.header.size()) {
          return InvalidArgument(
              fmt::format("{}: a contingency table must be square; it has {} rows and {} columns",
                          where, table.size(), t.header.size()));
        }
      } else if (layout == AgreementTableLayout::kRaters) {
        if (t.header.size() != 2) {
          return InvalidArgument(
              fmt::format("{}: Cohen's kappa needs exactly 2 rater columns, found {} (use "
                          "--method fleiss or krippendorff for more raters)",
                          where, t.header.size()));
        }
        auto index = CategoryIndex(t);
        std::vector<std::optional<int>> a, b;
        for (const auto& row : t.rows) {
          a.push_back(IsMissing(row.fields[0])
                          ? std::nullopt
                          : std::optional<int>(index[std::string(Trim(row.fields[0]))]));
          b.push_back(IsMissing(row.fields[1])
                          ? std::nullopt
                          : std::optional<int>(index[std::string(Trim(row.fields[1]))]));
        }
        TL_ASSIGN_OR_RETURN(table, ContingencyFromRatings(a, b, static_cast<int>(index.size())));
      } else {
        return InvalidArgument(
            "--layout counts: Cohen's kappa reads a contingency table or a 2-rater matrix");
      }
      auto r = CohenKappa(table, c.weights);
      if (!r) return std::unexpected(r.error().WithContext(where));
      return r;
    }
    case AgreementMethod::kFleiss: {
      std::vector<std::vector<double>> counts;
      if (layout == AgreementTableLayout::kCounts) {
        TL_ASSIGN_OR_RETURN(counts, NumberTable(t));
      } else if (layout == AgreementTableLayout::kRaters) {
        auto index = CategoryIndex(t);
        std::vector<std::vector<std::optional<int>>> ratings;
        for (const auto& row : t.rows) {
          std::vector<std::optional<int>> r;
          for (const auto& f : row.fields) {
            if (IsMissing(f)) {
              return InvalidArgument(
                  fmt::format("{}: Fleiss' kappa needs complete rows; line {} has a missing "
                              "rating (use --method krippendorff)",
                              where, row.line));
            }
            r.push_back(index[std::string(Trim(f))]);
          }
          ratings.push_back(std::move(r));
        }
        TL_ASSIGN_OR_RETURN(counts, CountsFromRatings(ratings, static_cast<int>(index.size())));
      } else {
        return InvalidArgument(
            "--layout contingency: Fleiss' kappa reads counts or a rater matrix");
      }
      auto r = FleissKappa(counts);
      if (!r) return std::unexpected(r.error().WithContext(where));
      return r;
    }
    case AgreementMethod::kKrippendorff: {
      if (layout != AgreementTableLayout::kRaters) {
        return InvalidArgument(
            "--layout: Krippendorff's alpha reads a rater matrix (--layout raters)");
      }
      bool nominal = c.level == MeasurementLevel::kNominal;
      auto index = CategoryIndex(t);
      std::vector<std::vector<std::optional<double>>> units;
      for (const auto& row : t.rows) {
        std::vector<std::optional<double>> u;
        for (size_t k = 0; k < row.fields.size(); ++k) {
          if (IsMissing(row.fields[k])) {
            u.push_back(std::nullopt);
            continue;
          }
          if (nominal) {
            u.push_back(static_cast<double>(index[std::string(Trim(row.fields[k]))]));
          } else {
            auto v = ParseDouble(row.fields[k]);
            if (!v) {
              return ParseError(fmt::format("{}: column '{}': {} data must be numbers, got '{}'",
                                            t.Where(row), t.header[k], ToString(c.level),
                                            row.fields[k]));
            }
            u.push_back(*v);
          }
        }
        units.push_back(std::move(u));
      }
      auto r = KrippendorffAlpha(units, c.level);
      if (!r) return std::unexpected(r.error().WithContext(where));
      return r;
    }
  }
  return InvalidArgument("unknown method");
}

Json AgreementJson(const StatsAgreementCommand& c, const AgreementResult& r) {
  Json out = {
      {"method", std::string(ToString(c.method))},
      {"value", JsonOrNull(r.value)},
      {"se", JsonOrNull(r.se)},
      {"ci95", r.ci95 ? Json::array({(*r.ci95)[0], (*r.ci95)[1]}) : Json(nullptr)},
      {"observed", JsonOrNull(r.observed)},
      {"expected", JsonOrNull(r.expected)},
      {"n", r.n},
      {"se0", JsonOrNull(r.se0)},
      {"z", JsonOrNull(r.z)},
      {"label", std::string(LandisKochLabel(r.value))},
      {"weights", c.method == AgreementMethod::kCohen ? Json(std::string(ToString(c.weights)))
                                                      : Json(nullptr)},
      {"level", c.method == AgreementMethod::kKrippendorff ? Json(std::string(ToString(c.level)))
                                                           : Json(nullptr)},
      {"note", r.note.empty() ? Json(nullptr) : Json(r.note)}};
  return out;
}

Result<Json> RunMigrate(const std::string& from, const std::string& to) {
  if (from.empty()) return InvalidArgument("--from: the source tag store is required");
  if (to.empty()) return InvalidArgument("--to: the target tag store is required");
  if (from == to) return InvalidArgument("--from and --to name the same tag store");
  TL_ASSIGN_OR_RETURN(auto source, OpenExistingStore(from));
  TagStoreOptions o;
  o.path = to;
  TL_ASSIGN_OR_RETURN(auto target, TagStore::Create(o));
  TL_ASSIGN_OR_RETURN(TagStoreDump dump, source->Dump());
  TL_RETURN_IF_ERROR(target->Restore(dump));
  // Read the copy back: it must equal the source row for row.
  TL_ASSIGN_OR_RETURN(TagStoreDump copy, target->Dump());
  const Json a = ToJson(dump), b = ToJson(copy);
  for (const auto& [table, rows] : a.items()) {
    if (b[table] != rows) {
      return InternalError(fmt::format(
          "tags migrate: table '{}' of {} differs from {} after the copy ({} vs {} rows)", table,
          to, from, rows.size(), b[table].size()));
    }
  }
  TL_ASSIGN_OR_RETURN(revision_t revision, target->CurrentRevision());
  Json out = {{"from", from},
              {"to", to},
              {"from_backend", std::string(ToString(BackendFor(from)))},
              {"to_backend", std::string(ToString(BackendFor(to)))},
              {"revision", revision}};
  for (const auto& [table, rows] : a.items()) out[table] = rows.size();
  LogInfo("tags migrate: {} -> {}: {} matches, {} tags, {} history rows", from, to,
          dump.matches.size(), dump.tags.size(), dump.edits.size());
  return out;
}

}  // namespace touchline::tagging
