// The operations behind `touchline tags ...` and `touchline stats
// agreement`, one function per command, each taking an options struct and
// returning a result value; exe/tags_command.cc and exe/stats_command.cc
// only parse flags and print. Tests call these functions directly.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "touchline/math/agreement.h"
#include "touchline/tagging/clips.h"
#include "touchline/tagging/merge.h"
#include "touchline/tagging/query.h"
#include "touchline/tagging/schema.h"
#include "touchline/tagging/tag_agreement.h"
#include "touchline/tagging/tag_io.h"
#include "touchline/tagging/tag_store.h"
#include "touchline/util/json.h"

namespace touchline::tagging {

// Opens an existing tag database (kNotFound with a hint when missing).
Result<std::unique_ptr<TagStore>> OpenExistingStore(const std::filesystem::path& db);
// Finds a match by name, creating it (with video_path) when `create` is set.
Result<Match> FindOrCreateMatch(TagStore& store, const std::string& name,
                                const std::string& video_path, bool create);

// tags init: creates or migrates the database; returns its schema version.
Result<int> InitTagDatabase(const std::filesystem::path& db);

// tags match add|list|set-video: register a match with its video and teams,
// list matches, point a match at another video. `id` is the match's name or
// its numeric id (set-video); add refuses a name that exists.
struct MatchCommand {
  std::filesystem::path db;
  std::string id;     // Name (add: the new match's name).
  std::string video;  // Path of the video, as `serve --media` sees it (relative to it).
  std::optional<double> fps;  // Frame-rate hint for the UI.
  std::optional<std::string> home, away;
};
Result<Match> RunMatchAdd(const MatchCommand& c);
Result<std::vector<Match>> RunMatchList(const std::filesystem::path& db);
Result<Match> RunMatchSetVideo(const MatchCommand& c);

struct AddTagCommand {
  std::filesystem::path db;
  std::string match;
  std::string analyst;
  std::string code;
  double start_s = 0;
  std::optional<double> end_s;  // Default: start_s.
  std::vector<std::string> players;
  std::vector<std::string> qualifiers;  // "name=value" items.
  std::string team;
  std::optional<double> x_m, y_m;
  std::string notes;
  std::optional<std::filesystem::path> schema;  // Check the code/qualifiers against it.
  bool builtin_schema = false;                  // Check against the built-in schema.
};
Result<Tag> RunAddTag(const AddTagCommand& c);

struct ListTagsCommand {
  std::filesystem::path db;
  std::string match;    // Empty: every match.
  std::string analyst;  // Empty: every analyst.
  std::string code_prefix;
  std::optional<double> from_s, to_s;
};
Result<std::vector<Tag>> RunListTags(const ListTagsCommand& c);

struct ImportTagsCommand {
  std::filesystem::path db;
  std::string match;
  std::filesystem::path file;
  TagFileFormat format = TagFileFormat::kCsv;
  std::string analyst;     // For tags whose file names no analyst.
  std::string video_path;  // Stored when the match is created.
  MetricaImportOptions metrica;
};
Result<ImportSummary> RunImportTags(const ImportTagsCommand& c);

struct ExportTagsCommand {
  std::filesystem::path db;
  std::string match;
  TagFileFormat format = TagFileFormat::kCsv;  // csv or xml.
};
Result<std::string> RunExportTags(const ExportTagsCommand& c);

// Roster CSV (doc/formats.md): player,name,team,role,shirt_number,track_id.
Result<std::vector<RosterEntry>> ParseRosterCsv(std::string_view text, std::string_view source);
struct RosterCommand {
  std::filesystem::path db;
  std::string match;
  std::filesystem::path file;
};
Result<int> RunImportRoster(const RosterCommand& c);

struct SchemaCheckCommand {
  std::optional<std::filesystem::path> schema;  // Unset: the built-in schema.
  std::optional<std::filesystem::path> db;      // Also check the codes used there...
  std::string match;                            // ...in this match (empty: all).
};
Result<std::vector<SchemaIssue>> RunSchemaCheck(const SchemaCheckCommand& c);

// tags schema --set / --show: a match's own schema (tagging/match_schema.h).
struct MatchSchemaCommand {
  std::filesystem::path db;
  std::string match;
  std::optional<std::filesystem::path> schema;  // --set: unset = the built-in schema.
};
Status RunSetMatchSchema(const MatchSchemaCommand& c);
// {"match": name, "own": true|false, "schema": the match's schema JSON, or
// the built-in one when it has none}.
Result<Json> RunShowMatchSchema(const MatchSchemaCommand& c);

struct TagAgreementCommand {
  std::filesystem::path db;
  std::string match;
  std::vector<std::string> raters;  // Analyst names.
  TagAgreementOptions options;
};
Result<TagAgreementReport> RunTagAgreement(const TagAgreementCommand& c);

struct MergeTrackingCommand {
  std::filesystem::path db;
  std::string match;
  std::filesystem::path tracking;  // tracks.csv
  MergeOptions options;
};
Result<MergeSummary> RunMergeTracking(const MergeTrackingCommand& c);

struct QueryTagsCommand {
  std::filesystem::path db;
  std::string match;  // Empty: every match.
  std::string where;
  std::optional<std::filesystem::path> clips_dir;
  std::optional<std::filesystem::path> video;   // Default: the match's video_path.
  // Lead/lag; default: the match's own schema (with --match), else built-in.
  std::optional<std::filesystem::path> schema;
  ClipOptions clip_options;
};
struct QueryTagsResult {
  std::vector<QueryHit> hits;
  std::vector<Clip> clips;  // Cut clips (empty without clips_dir).
};
Result<QueryTagsResult> RunQueryTags(const QueryTagsCommand& c);

// stats agreement: the three CSV layouts of doc/formats.md.
enum class AgreementTableLayout {
  kRaters,       // One column per rater, one row per item, empty/NA = missing.
  kCounts,       // One column per category, one row per item: counts (Fleiss).
  kContingency,  // Square k x k table of counts (Cohen).
};
std::string_view ToString(AgreementTableLayout layout);
std::optional<AgreementTableLayout> AgreementTableLayoutFromString(std::string_view name);

enum class AgreementMethod { kCohen, kFleiss, kKrippendorff };
std::string_view ToString(AgreementMethod method);
std::optional<AgreementMethod> AgreementMethodFromString(std::string_view name);

struct StatsAgreementCommand {
  std::filesystem::path table;
  AgreementMethod method = AgreementMethod::kCohen;
  // Unset: cohen -> contingency, fleiss -> counts, krippendorff -> raters.
  std::optional<AgreementTableLayout> layout;
  KappaWeights weights = KappaWeights::kNone;           // Cohen only.
  MeasurementLevel level = MeasurementLevel::kNominal;  // Krippendorff only.
};
Result<AgreementResult> RunStatsAgreement(const StatsAgreementCommand& c);
// {"method", "value", "se", "ci95", "observed", "expected", "n", ...}.
Json AgreementJson(const StatsAgreementCommand& c, const AgreementResult& r);

// tags migrate: copies every row of the store `from` into the empty (or not
// yet existing) store `to`, either backend to either backend, keeping ids,
// timestamps, revisions and the whole edit history; then reads `to` back
// and checks it equals `from` row for row. `to` must be empty
// (kFailedPrecondition, nothing written). Returns the counts per table:
// {"from", "to", "matches", "analysts", "sessions", "tags", "edits",
// "roster", "schemas", "contexts", "revision"}.
Result<Json> RunMigrate(const std::string& from, const std::string& to);

}  // namespace touchline::tagging
