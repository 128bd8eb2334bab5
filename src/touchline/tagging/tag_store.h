// The tag store: matches (videos), analysts, tagging sessions, tags and their
// append-only edit history, the per-match roster and the tracking context
// merged onto tags. TagStore is an interface with two implementations: SQLite
// (a file, the embedded default) and PostgreSQL (a club server database,
// chosen by a postgresql:// URI); doc/database.md describes both schemas,
// their migrations and the crash/concurrency guarantees.
//
// Every write is one transaction; several processes may write the same
// database at once (SQLite WAL + busy timeout; PostgreSQL serialises writers
// with an advisory lock). Each change to a tag gets a
// new store-wide revision number, so a UI can poll "what changed since the
// revision I last saw" cheaply (ChangesSince).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "touchline/detect/detection.h"
#include "touchline/util/ids.h"
#include "touchline/util/json.h"
#include "touchline/util/status.h"

namespace touchline::tagging {

using match_id_t = std::int64_t;
inline constexpr match_id_t kInvalidMatchId = -1;
using analyst_id_t = std::int64_t;
inline constexpr analyst_id_t kInvalidAnalystId = -1;
using session_id_t = std::int64_t;
inline constexpr session_id_t kInvalidSessionId = -1;
// Store-wide change counter: strictly increasing in commit order. 0 means
// "before any change".
using revision_t = std::int64_t;

// A match and the video the tags refer to.
struct Match {
  match_id_t id = kInvalidMatchId;
  std::string name;        // Unique, e.g. "2024-08-17 home v Rovers".
  std::string video_path;  // Path or URL of the video; may be empty.
  // Nominal frame rate of the video, only as a hint for the UI's frame
  // stepping; tag times are always presentation timestamps in ms.
  std::optional<double> fps_hint;
  std::string created_at;  // ISO 8601 UTC, set by the store.
  // The two teams' names (home = team "A" of tracks.csv, away = "B"); may be empty.
  std::string home_team;
  std::string away_team;
};

struct Analyst {
  analyst_id_t id = kInvalidAnalystId;
  std::string name;  // Unique, e.g. "alice".
  std::string created_at;
};

// One sitting of one analyst on one match (tags may name their session).
struct Session {
  session_id_t id = kInvalidSessionId;
  match_id_t match_id = kInvalidMatchId;
  analyst_id_t analyst_id = kInvalidAnalystId;
  std::string label;                    // Free text, e.g. "first half, live".
  std::string started_at;               // ISO 8601 UTC, set by the store.
  std::optional<std::string> ended_at;  // Set by EndSession.
};

// One tag: a coded moment or interval of the match video.
struct Tag {
  tag_id_t id = kInvalidTagId;  // Assigned by the store.
  match_id_t match_id = kInvalidMatchId;
  analyst_id_t analyst_id = kInvalidAnalystId;
  session_id_t session_id = kInvalidSessionId;  // kInvalidSessionId: none.
  time_ms_t start_ms = 0;                       // Video time (PTS) of the start, ms.
  time_ms_t end_ms = 0;  // Video time of the end; == start_ms for instant codes.
  // Hierarchical code, dot separated: "attacking.pass.through_ball".
  std::string code;
  // Qualifier name -> value, e.g. {"outcome": "complete", "body_part": "left_foot"}.
  std::map<std::string, std::string> qualifiers;
  // Player labels as in the match roster (first = the player the tag is about).
  std::vector<std::string> players;
  std::string team;  // Team the tag is about ("A"/"B" as in tracks.csv, or a name); may be empty.
  std::optional<double> x_m;  // Pitch location (doc/concepts.md), both or neither.
  std::optional<double> y_m;
  std::string notes;
  std::string created_at;   // ISO 8601 UTC, set by the store.
  std::string updated_at;   // ISO 8601 UTC, set by the store.
  revision_t revision = 0;  // Revision of the last change, set by the store.
  // Id of the tag in the file it was imported from (Sportscode instance ID,
  // Metrica event index); empty for tags made in Touchline. Exports write it
  // back so a round trip keeps the ids.
  std::string external_id;
  // The clip window fixed when the tag was made: the press time minus the
  // code's lead and the end plus its lag, with the lead/lag in force then
  // (the web UI stamps it on every press, as Sportscode's code windows do).
  // Both or neither; window_start_ms <= start_ms, window_end_ms >= end_ms.
  // Absent (imports, the CLI): clips apply the schema's lead/lag.
  std::optional<double> window_start_ms;
  std::optional<double> window_end_ms;
};

// Checks a tag's own fields (times, code, location), naming the bad field.
Status ValidateTag(const Tag& tag);

enum class EditKind { kCreate, kUpdate, kDelete };
std::string_view ToString(EditKind kind);
std::optional<EditKind> EditKindFromString(std::string_view name);

// One row of the append-only edit history. Rows are never updated or
// deleted, even when the tag itself is deleted.
struct TagEdit {
  revision_t revision = 0;  // Store revision this edit created.
  tag_id_t tag_id = kInvalidTagId;
  match_id_t match_id = kInvalidMatchId;
  EditKind kind = EditKind::kCreate;
  analyst_id_t editor_id = kInvalidAnalystId;  // Who made the edit; invalid: unknown.
  std::string at;                              // ISO 8601 UTC.
  std::string before_json;                     // The tag before the edit as JSON ("" for kCreate).
  std::string after_json;                      // The tag after the edit as JSON ("" for kDelete).
};

// Filter for ListTags; unset fields do not filter.
struct TagFilter {
  std::optional<match_id_t> match_id;
  std::optional<analyst_id_t> analyst_id;
  std::optional<session_id_t> session_id;
  // Tags whose [start_ms, end_ms] intersects [from_ms, to_ms] (either bound optional).
  std::optional<time_ms_t> from_ms;
  std::optional<time_ms_t> to_ms;
  // Code prefix on whole segments: "attacking.pass" matches
  // "attacking.pass" and "attacking.pass.cross" but not "attacking.passive".
  std::string code_prefix;
  int limit = 0;  // 0: no limit. Results are ordered by start_ms, then id.
};

// What changed after a given revision (for polling clients).
struct TagChanges {
  revision_t revision = 0;        // Store revision at the time of the query.
  std::vector<Tag> changed;       // Created or updated tags that still exist.
  std::vector<tag_id_t> deleted;  // Tags deleted after the given revision.
};

// A player of a match: maps the label used in tags to a tracking track and a
// team and playing position (e.g. "CM"), so queries can ask player.role = CM.
struct RosterEntry {
  match_id_t match_id = kInvalidMatchId;
  std::string player;  // Label used in Tag::players, unique per match.
  std::string name;    // Display name; may be empty.
  std::string team;    // "A"/"B" as in tracks.csv.
  std::string role;    // Position code: GK, CB, FB, DM, CM, AM, W, ST, ...
  std::optional<int> shirt_number;
  track_id_t track_id = kInvalidTrackId;  // Track in tracks.csv; invalid: not tracked.
};

// Position of one tracked object at the merged moment.
struct ContextPosition {
  track_id_t track_id = kInvalidTrackId;
  std::string player;  // Roster label when the roster maps this track; else empty.
  std::string team;    // "A"/"B" or empty.
  Role role = Role::kUnknown;
  double x_m = 0;
  double y_m = 0;
};

// Shape of one team at the merged moment (outfield players with a pitch
// position; the goalkeeper is excluded from every figure).
struct TeamShape {
  std::string team;             // "A" or "B".
  int outfield_players = 0;     // Players counted.
  double own_goal_x_m = 0;      // x of the goal line the team defends (0 or pitch length).
  double defensive_line_m = 0;  // Distance of the deepest outfield player from own goal line.
  double width_m = 0;           // max y - min y.
  double depth_m = 0;           // Distance between deepest and most advanced player along x.
  double centroid_x_m = 0;
  double centroid_y_m = 0;
};

// Tracking context attached to one tag by `tags merge-tracking`.
struct TagContext {
  tag_id_t tag_id = kInvalidTagId;
  frame_index_t frame = kInvalidFrameIndex;      // Chosen tracking frame.
  time_ms_t tracking_time_ms = 0;                // Its timestamp.
  std::string direction;                         // nearest|backward|forward used.
  double tolerance_ms = 0;                       // Tolerance used.
  std::optional<ContextPosition> tagged_player;  // The tag's first player, if tracked then.
  std::vector<ContextPosition> positions;        // Every object with a pitch position.
  std::vector<TeamShape> teams;                  // One per team present.
};

enum class TagStoreBackend { kSqlite, kPostgres };
std::string_view ToString(TagStoreBackend backend);
std::optional<TagStoreBackend> TagStoreBackendFromString(std::string_view name);

// True for a PostgreSQL connection URI (postgresql://... or postgres://...):
// every --db takes either such a URI or an SQLite file path.
bool IsPostgresUri(std::string_view db);
// The backend a --db value names (kPostgres for a URI, else kSqlite).
TagStoreBackend BackendFor(std::string_view db);

struct TagStoreOptions {
  // Ignored when `path` is a PostgreSQL URI (that always means kPostgres).
  TagStoreBackend backend = TagStoreBackend::kSqlite;
  // SQLite: database file path (":memory:" for a private in-memory store).
  // PostgreSQL: a libpq connection URI, postgresql://user[:pw]@host[:port]/db
  // (or ?host=/socket/dir); the database must exist (createdb).
  std::filesystem::path path;
  // Create the database (SQLite) or the tables (PostgreSQL) when missing;
  // otherwise a missing file or an uninitialised database is kNotFound.
  bool create_if_missing = true;
  // How long a writer waits for another process's write transaction before
  // failing with "database is locked", ms. Tag writes are short, so 10 s is
  // generous even when two analysts import at once. PostgreSQL: the same
  // wait for the writer lock (lock_timeout).
  int busy_timeout_ms = 10000;

  Status Validate() const;
};

// Everything a store holds, with ids, timestamps and revisions as stored
// (`touchline tags migrate` copies a store through this).
struct TagStoreDump {
  struct SchemaRow {
    match_id_t match_id = kInvalidMatchId;
    std::string schema_json;
    std::string set_at;
  };
  struct ContextRow {
    tag_id_t tag_id = kInvalidTagId;
    frame_index_t frame = kInvalidFrameIndex;
    double tracking_time_ms = 0;
    std::string context_json;
  };
  std::vector<Match> matches;         // By id.
  std::vector<Analyst> analysts;      // By id.
  std::vector<Session> sessions;      // By id.
  std::vector<Tag> tags;              // By id.
  std::vector<TagEdit> edits;         // By revision.
  std::vector<RosterEntry> roster;    // By match, player.
  std::vector<SchemaRow> schemas;     // By match.
  std::vector<ContextRow> contexts;   // By tag.
};

// A tag store. Methods return errors as values (SQLite errors are converted
// at the adapter). A store object is used by one thread at a time; separate
// processes or separate store objects may use the same database concurrently.
class TagStore {
 public:
  // Opens (and creates/migrates to the latest schema version) a store.
  static Result<std::unique_ptr<TagStore>> Create(const TagStoreOptions& options);
  virtual ~TagStore() = default;

  // Schema version after migration (PRAGMA user_version for SQLite).
  virtual int SchemaVersion() const = 0;
  // Latest revision committed to the store (0 when no tag was ever written).
  virtual Result<revision_t> CurrentRevision() = 0;

  // Matches. AddMatch ignores match.id and returns the stored match.
  // A duplicate name is kInvalidArgument.
  virtual Result<Match> AddMatch(const Match& match) = 0;
  virtual Result<Match> GetMatch(match_id_t id) = 0;
  // kNotFound when there is no match with that name.
  virtual Result<Match> FindMatch(std::string_view name) = 0;
  virtual Result<std::vector<Match>> ListMatches() = 0;
  // Replaces the stored match with id match.id (name, video, fps hint,
  // teams); created_at stays. kNotFound for an unknown id, kInvalidArgument
  // for a name another match has.
  virtual Result<Match> UpdateMatch(const Match& match) = 0;

  // Analysts. GetOrAddAnalyst returns the existing analyst of that name or adds one.
  virtual Result<Analyst> AddAnalyst(std::string_view name) = 0;
  virtual Result<Analyst> FindAnalyst(std::string_view name) = 0;
  virtual Result<Analyst> GetOrAddAnalyst(std::string_view name) = 0;
  virtual Result<std::vector<Analyst>> ListAnalysts() = 0;

  // Sessions.
  virtual Result<Session> StartSession(match_id_t match_id, analyst_id_t analyst_id,
                                       std::string_view label) = 0;
  virtual Status EndSession(session_id_t id) = 0;
  virtual Result<std::vector<Session>> ListSessions(match_id_t match_id) = 0;

  // Tags. AddTag ignores tag.id/timestamps/revision and returns the stored tag.
  virtual Result<Tag> AddTag(const Tag& tag) = 0;
  // Adds all tags in ONE transaction: either all are stored or none
  // (the import path). Returns the new ids in input order.
  virtual Result<std::vector<tag_id_t>> AddTags(const std::vector<Tag>& tags) = 0;
  virtual Result<Tag> GetTag(tag_id_t id) = 0;
  // Replaces the stored tag with id tag.id (match_id may not change); the
  // old version goes to the history. editor_id: who edits (may be invalid).
  virtual Result<Tag> UpdateTag(const Tag& tag, analyst_id_t editor_id) = 0;
  // UpdateTag only when the stored tag is still at `expected_revision`
  // (compare-and-swap inside the write transaction); otherwise
  // kFailedPrecondition and nothing changes. Field-level edits (the HTTP
  // PATCH route) read, merge and write with this, so two editors never
  // overwrite each other's fields.
  virtual Result<Tag> UpdateTagIfRevision(const Tag& tag, revision_t expected_revision,
                                          analyst_id_t editor_id) = 0;
  // Deletes a tag (and its merged context); the history keeps its last version.
  virtual Status DeleteTag(tag_id_t id, analyst_id_t editor_id) = 0;
  virtual Result<std::vector<Tag>> ListTags(const TagFilter& filter) = 0;
  // Every edit of one tag, oldest first (also for deleted tags).
  virtual Result<std::vector<TagEdit>> TagHistory(tag_id_t id) = 0;
  // Tags created/updated/deleted after `since`, optionally of one match only.
  virtual Result<TagChanges> ChangesSince(revision_t since, std::optional<match_id_t> match_id) = 0;

  // Roster of a match: SetRoster replaces the whole roster in one transaction.
  virtual Status SetRoster(match_id_t match_id, const std::vector<RosterEntry>& entries) = 0;
  virtual Result<std::vector<RosterEntry>> ListRoster(match_id_t match_id) = 0;

  // The tagging schema of a match (its JSON text, doc/formats.md), stored
  // with the match so every analyst and every later tool tags and clips it
  // with the same code book. SetMatchSchema replaces it (the JSON must be an
  // object; parse and validate it with tagging/schema.h first);
  // GetMatchSchema returns nullopt when the match has none (tools then use
  // their default schema). Errors name the match.
  virtual Status SetMatchSchema(match_id_t match_id, const std::string& schema_json) = 0;
  virtual Result<std::optional<std::string>> GetMatchSchema(match_id_t match_id) = 0;

  // Merged tracking context: PutContexts replaces the context of each given
  // tag, all in one transaction.
  virtual Status PutContexts(const std::vector<TagContext>& contexts) = 0;
  // nullopt when the tag has no merged context.
  virtual Result<std::optional<TagContext>> GetContext(tag_id_t tag_id) = 0;

  // Every row of the store, read from one consistent snapshot.
  virtual Result<TagStoreDump> Dump() = 0;
  // Writes a dump into this store, keeping ids, timestamps and revisions,
  // in one transaction. The store must hold no matches, analysts or tag
  // history (kFailedPrecondition otherwise; nothing is written). New tags
  // made later never reuse an id of the dump, deleted tags included.
  virtual Status Restore(const TagStoreDump& dump) = 0;
};

// JSON forms of the value types (the edit history stores ToJson(tag); the
// HTTP API and exports use the same objects). Field names are the struct
// member names; optional fields are null when unset.
Json ToJson(const Match& match);
Json ToJson(const Analyst& analyst);
Json ToJson(const Session& session);
Json ToJson(const Tag& tag);
Json ToJson(const TagEdit& edit);
Json ToJson(const RosterEntry& entry);
Json ToJson(const TagContext& context);
// Every table of a dump as {"matches": [...], "analysts": [...], ...}.
Json ToJson(const TagStoreDump& dump);
// Reads a tag from JSON (as ToJson writes it; id, timestamps and revision
// may be missing). Errors name `where` and the field.
Result<Tag> TagFromJson(const Json& json, std::string_view where);
Result<TagContext> TagContextFromJson(const Json& json, std::string_view where);

}  // namespace touchline::tagging
