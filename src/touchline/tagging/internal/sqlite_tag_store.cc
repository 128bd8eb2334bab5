#include "touchline/tagging/internal/sqlite_tag_store.h"

#include "touchline/tagging/internal/tag_rows.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <ctime>

namespace touchline::tagging::internal {

namespace {

// Numbered migrations: migration i (1-based) brings user_version from i-1 to
// i. Never edit a released migration; append a new one (doc/database.md).
const std::vector<std::string_view>& Migrations() {
  static const std::vector<std::string_view> kMigrations = {
      // 1: matches, analysts, sessions, tags, append-only edit history.
      R"sql(
CREATE TABLE matches(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE CHECK(name <> ''),
  video_path TEXT NOT NULL DEFAULT '',
  fps_hint REAL CHECK(fps_hint IS NULL OR fps_hint > 0),
  created_at TEXT NOT NULL);
CREATE TABLE analysts(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE CHECK(name <> ''),
  created_at TEXT NOT NULL);
CREATE TABLE sessions(
  id INTEGER PRIMARY KEY,
  match_id INTEGER NOT NULL REFERENCES matches(id),
  analyst_id INTEGER NOT NULL REFERENCES analysts(id),
  label TEXT NOT NULL DEFAULT '',
  started_at TEXT NOT NULL,
  ended_at TEXT);
CREATE TABLE tags(
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  match_id INTEGER NOT NULL REFERENCES matches(id),
  analyst_id INTEGER NOT NULL REFERENCES analysts(id),
  session_id INTEGER REFERENCES sessions(id),
  start_ms REAL NOT NULL CHECK(start_ms >= 0),
  end_ms REAL NOT NULL CHECK(end_ms >= start_ms),
  code TEXT NOT NULL CHECK(code <> ''),
  qualifiers TEXT NOT NULL DEFAULT '{}' CHECK(json_valid(qualifiers)),
  players TEXT NOT NULL DEFAULT '[]' CHECK(json_valid(players)),
  team TEXT NOT NULL DEFAULT '',
  x_m REAL,
  y_m REAL,
  notes TEXT NOT NULL DEFAULT '',
  created_at TEXT NOT NULL,
  updated_at TEXT NOT NULL,
  revision INTEGER NOT NULL,
  CHECK((x_m IS NULL) = (y_m IS NULL)));
CREATE INDEX tags_match_start ON tags(match_id, start_ms);
CREATE INDEX tags_match_revision ON tags(match_id, revision);
CREATE INDEX tags_revision ON tags(revision);
CREATE TABLE tag_edits(
  revision INTEGER PRIMARY KEY AUTOINCREMENT,
  tag_id INTEGER NOT NULL,
  match_id INTEGER NOT NULL REFERENCES matches(id),
  kind TEXT NOT NULL CHECK(kind IN ('create', 'update', 'delete')),
  editor_id INTEGER REFERENCES analysts(id),
  at TEXT NOT NULL,
  before_json TEXT CHECK(before_json IS NULL OR json_valid(before_json)),
  after_json TEXT CHECK(after_json IS NULL OR json_valid(after_json)));
CREATE INDEX tag_edits_tag ON tag_edits(tag_id);
CREATE TRIGGER tag_edits_no_update BEFORE UPDATE ON tag_edits
  BEGIN SELECT RAISE(ABORT, 'tag_edits is append-only'); END;
CREATE TRIGGER tag_edits_no_delete BEFORE DELETE ON tag_edits
  BEGIN SELECT RAISE(ABORT, 'tag_edits is append-only'); END;
)sql",
      // 2: roster (tag player label -> track, team, position) and merged
      // tracking context per tag.
      R"sql(
CREATE TABLE roster(
  match_id INTEGER NOT NULL REFERENCES matches(id),
  player TEXT NOT NULL CHECK(player <> ''),
  name TEXT NOT NULL DEFAULT '',
  team TEXT NOT NULL DEFAULT '',
  role TEXT NOT NULL DEFAULT '',
  shirt_number INTEGER,
  track_id INTEGER,
  PRIMARY KEY(match_id, player));
CREATE TABLE tag_context(
  tag_id INTEGER PRIMARY KEY REFERENCES tags(id) ON DELETE CASCADE,
  frame INTEGER NOT NULL,
  tracking_time_ms REAL NOT NULL,
  context_json TEXT NOT NULL CHECK(json_valid(context_json)));
)sql",
      // 3: the id a tag had in the file it was imported from.
      R"sql(
ALTER TABLE tags ADD COLUMN external_id TEXT NOT NULL DEFAULT '';
)sql",
      // 4: the clip window fixed when the tag was made (press time minus the
      // code's lead, plus its lag); NULL = apply the schema's lead/lag.
      R"sql(
ALTER TABLE tags ADD COLUMN window_start_ms REAL CHECK(window_start_ms IS NULL OR window_start_ms >= 0);
ALTER TABLE tags ADD COLUMN window_end_ms REAL;
)sql",
      // 5: the tagging schema of a match.
      R"sql(
CREATE TABLE match_schemas(
  match_id INTEGER PRIMARY KEY REFERENCES matches(id),
  schema_json TEXT NOT NULL CHECK(json_valid(schema_json) AND json_type(schema_json) = 'object'),
  set_at TEXT NOT NULL);
)sql",
      // 6: the two teams of a match (`tags match add --home --away`).
      R"sql(
ALTER TABLE matches ADD COLUMN home_team TEXT NOT NULL DEFAULT '';
ALTER TABLE matches ADD COLUMN away_team TEXT NOT NULL DEFAULT '';
)sql",
  };
  return kMigrations;
}

constexpr const char* kTagColumns =
    "id, match_id, analyst_id, session_id, start_ms, end_ms, code, qualifiers, players, team, x_m, "
    "y_m, "
    "notes, created_at, updated_at, revision, external_id, window_start_ms, window_end_ms";

Result<Tag> ReadTagRow(const Statement& st, const std::string& db_path) {
  Tag t;
  t.id = st.ColumnInt(0);
  t.match_id = st.ColumnInt(1);
  t.analyst_id = st.ColumnInt(2);
  t.session_id = st.IsNull(3) ? kInvalidSessionId : st.ColumnInt(3);
  t.start_ms = st.ColumnDouble(4);
  t.end_ms = st.ColumnDouble(5);
  t.code = st.ColumnText(6);
  std::string where = fmt::format("{}: tag {}", db_path, t.id);
  TL_RETURN_IF_ERROR(ParseTagJsonColumns(st.ColumnText(7), st.ColumnText(8), where, &t));
  t.team = st.ColumnText(9);
  t.x_m = st.ColumnOptionalDouble(10);
  t.y_m = st.ColumnOptionalDouble(11);
  t.notes = st.ColumnText(12);
  t.created_at = st.ColumnText(13);
  t.updated_at = st.ColumnText(14);
  t.revision = st.ColumnInt(15);
  t.external_id = st.ColumnText(16);
  t.window_start_ms = st.ColumnOptionalDouble(17);
  t.window_end_ms = st.ColumnOptionalDouble(18);
  return t;
}

Match ReadMatchRow(const Statement& st) {
  Match m;
  m.id = st.ColumnInt(0);
  m.name = st.ColumnText(1);
  m.video_path = st.ColumnText(2);
  m.fps_hint = st.ColumnOptionalDouble(3);
  m.created_at = st.ColumnText(4);
  m.home_team = st.ColumnText(5);
  m.away_team = st.ColumnText(6);
  return m;
}

Status BindTagFields(Statement& st, const Tag& tag) {
  TL_RETURN_IF_ERROR(st.BindInt(1, tag.match_id));
  TL_RETURN_IF_ERROR(st.BindInt(2, tag.analyst_id));
  TL_RETURN_IF_ERROR(st.BindIdOrNull(3, tag.session_id, kInvalidSessionId));
  TL_RETURN_IF_ERROR(st.BindDouble(4, tag.start_ms));
  TL_RETURN_IF_ERROR(st.BindDouble(5, tag.end_ms));
  TL_RETURN_IF_ERROR(st.BindText(6, tag.code));
  TL_RETURN_IF_ERROR(st.BindText(7, QualifiersJson(tag)));
  TL_RETURN_IF_ERROR(st.BindText(8, PlayersJson(tag)));
  TL_RETURN_IF_ERROR(st.BindText(9, tag.team));
  TL_RETURN_IF_ERROR(st.BindOptionalDouble(10, tag.x_m));
  TL_RETURN_IF_ERROR(st.BindOptionalDouble(11, tag.y_m));
  TL_RETURN_IF_ERROR(st.BindText(12, tag.notes));
  TL_RETURN_IF_ERROR(st.BindText(16, tag.external_id));
  TL_RETURN_IF_ERROR(st.BindOptionalDouble(17, tag.window_start_ms));
  TL_RETURN_IF_ERROR(st.BindOptionalDouble(18, tag.window_end_ms));
  return OkStatus();
}

// Appends one history row; returns its revision.
// The revision is given explicitly (the caller computed it to embed it in
// after_json) so that tag row, history row and JSON always agree.
Status AppendEdit(SqliteDb& db, revision_t revision, tag_id_t tag_id, match_id_t match_id,
                  EditKind kind, analyst_id_t editor_id, const std::string& now,
                  const std::string& before, const std::string& after) {
  TL_ASSIGN_OR_RETURN(Statement st,
                      db.Prepare("INSERT INTO tag_edits(tag_id, match_id, kind, editor_id, at, "
                                 "before_json, after_json, revision) "
                                 "VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)"));
  TL_RETURN_IF_ERROR(st.BindInt(8, revision));
  TL_RETURN_IF_ERROR(st.BindInt(1, tag_id));
  TL_RETURN_IF_ERROR(st.BindInt(2, match_id));
  TL_RETURN_IF_ERROR(st.BindText(3, ToString(kind)));
  TL_RETURN_IF_ERROR(st.BindIdOrNull(4, editor_id, kInvalidAnalystId));
  TL_RETURN_IF_ERROR(st.BindText(5, now));
  TL_RETURN_IF_ERROR(before.empty() ? st.BindNull(6) : st.BindText(6, before));
  TL_RETURN_IF_ERROR(after.empty() ? st.BindNull(7) : st.BindText(7, after));
  auto run = st.Run();
  if (!run) return std::unexpected(run.error().WithContext("appending tag history"));
  return OkStatus();
}

// Next revision, inside a write transaction (so no other writer can take it).
Result<revision_t> NextRevision(SqliteDb& db) {
  return db.QueryInt("SELECT COALESCE(MAX(revision), 0) + 1 FROM tag_edits");
}

Status WithContext(Status status, std::string_view context) {
  if (!status) return std::unexpected(status.error().WithContext(context));
  return status;
}

}  // namespace

int LatestSqliteSchemaVersion() { return static_cast<int>(Migrations().size()); }

Result<std::unique_ptr<SqliteTagStore>> SqliteTagStore::Open(const TagStoreOptions& options) {
  std::string path = options.path.string();
  if (path != ":memory:" && !options.create_if_missing && !std::filesystem::exists(options.path)) {
    return NotFound(path + ": tag database does not exist (run 'touchline tags init --db " + path +
                    "')");
  }
  TL_ASSIGN_OR_RETURN(SqliteDb db,
                      SqliteDb::Open(path, options.create_if_missing, options.busy_timeout_ms));
  std::unique_ptr<SqliteTagStore> store(new SqliteTagStore(std::move(db)));
  // WAL lets readers run while one writer commits and survives a killed
  // writer without losing committed transactions. synchronous stays at its
  // default (FULL): human tags cannot be recomputed, so every commit is
  // flushed. The first statement also detects "file is not a database".
  TL_ASSIGN_OR_RETURN(Statement wal, store->db_.Prepare("PRAGMA journal_mode=WAL"));
  auto wal_row = wal.Step();
  if (!wal_row) return std::unexpected(wal_row.error().WithContext("opening tag database"));
  std::string mode = *wal_row ? wal.ColumnText(0) : "";
  wal = Statement();
  if (path != ":memory:" && mode != "wal") {
    return IoError(path + ": cannot switch the tag database to WAL journal mode (got '" + mode +
                   "')");
  }
  TL_RETURN_IF_ERROR(store->db_.Exec("PRAGMA foreign_keys=ON"));
  TL_RETURN_IF_ERROR(store->Migrate());
  return store;
}

Status SqliteTagStore::Migrate() {
  TL_ASSIGN_OR_RETURN(auto tx, WriteTransaction::Begin(&db_));
  TL_ASSIGN_OR_RETURN(std::int64_t version, db_.QueryInt("PRAGMA user_version"));
  const auto& migrations = Migrations();
  if (version > static_cast<std::int64_t>(migrations.size())) {
    return FailedPrecondition(
        fmt::format("{}: tag database schema version {} is newer than this touchline supports "
                    "({}); upgrade touchline",
                    db_.path(), version, migrations.size()));
  }
  for (size_t i = static_cast<size_t>(version); i < migrations.size(); ++i) {
    TL_RETURN_IF_ERROR(WithContext(db_.Exec(migrations[i]), fmt::format("migration {}", i + 1)));
    TL_RETURN_IF_ERROR(db_.Exec(fmt::format("PRAGMA user_version={}", i + 1)));
  }
  TL_RETURN_IF_ERROR(tx.Commit());
  schema_version_ = static_cast<int>(migrations.size());
  return OkStatus();
}

Result<revision_t> SqliteTagStore::CurrentRevision() {
  return db_.QueryInt("SELECT COALESCE(MAX(revision), 0) FROM tag_edits");
}

Result<Match> SqliteTagStore::AddMatch(const Match& match) {
  if (match.name.empty()) return InvalidArgument("match field 'name': empty");
  if (match.fps_hint && !(*match.fps_hint > 0))
    return InvalidArgument("match field 'fps_hint': must be > 0");
  TL_ASSIGN_OR_RETURN(auto tx, WriteTransaction::Begin(&db_));
  TL_ASSIGN_OR_RETURN(
      Statement st,
      db_.Prepare(
          "INSERT INTO matches(name, video_path, fps_hint, created_at, home_team, away_team) "
          "VALUES(?1, ?2, ?3, ?4, ?5, ?6)"));
  Match out = match;
  out.created_at = NowIso8601();
  TL_RETURN_IF_ERROR(st.BindText(1, match.name));
  TL_RETURN_IF_ERROR(st.BindText(2, match.video_path));
  TL_RETURN_IF_ERROR(st.BindOptionalDouble(3, match.fps_hint));
  TL_RETURN_IF_ERROR(st.BindText(4, out.created_at));
  TL_RETURN_IF_ERROR(st.BindText(5, match.home_team));
  TL_RETURN_IF_ERROR(st.BindText(6, match.away_team));
  auto run = st.Run();
  if (!run) {
    if (run.error().code == ErrorCode::kInvalidArgument) {
      return InvalidArgument(db_.path() + ": a match named '" + match.name + "' already exists");
    }
    return std::unexpected(run.error());
  }
  out.id = db_.LastInsertRowId();
  TL_RETURN_IF_ERROR(tx.Commit());
  return out;
}

Result<Match> SqliteTagStore::GetMatch(match_id_t id) {
  TL_ASSIGN_OR_RETURN(
      Statement st,
      db_.Prepare("SELECT id, name, video_path, fps_hint, created_at, home_team, away_team FROM matches WHERE id = ?1"));
  TL_RETURN_IF_ERROR(st.BindInt(1, id));
  TL_ASSIGN_OR_RETURN(bool row, st.Step());
  if (!row) return NotFound(fmt::format("{}: no match with id {}", db_.path(), id));
  return ReadMatchRow(st);
}

Result<Match> SqliteTagStore::FindMatch(std::string_view name) {
  TL_ASSIGN_OR_RETURN(
      Statement st,
      db_.Prepare(
          "SELECT id, name, video_path, fps_hint, created_at, home_team, away_team FROM matches WHERE name = ?1"));
  TL_RETURN_IF_ERROR(st.BindText(1, name));
  TL_ASSIGN_OR_RETURN(bool row, st.Step());
  if (!row) return NotFound(fmt::format("{}: no match named '{}'", db_.path(), name));
  return ReadMatchRow(st);
}

Result<std::vector<Match>> SqliteTagStore::ListMatches() {
  TL_ASSIGN_OR_RETURN(
      Statement st,
      db_.Prepare("SELECT id, name, video_path, fps_hint, created_at, home_team, away_team FROM matches ORDER BY id"));
  std::vector<Match> out;
  while (true) {
    TL_ASSIGN_OR_RETURN(bool row, st.Step());
    if (!row) break;
    out.push_back(ReadMatchRow(st));
  }
  return out;
}

Result<Match> SqliteTagStore::UpdateMatch(const Match& match) {
  if (match.name.empty()) return InvalidArgument("match field 'name': empty");
  if (match.fps_hint && !(*match.fps_hint > 0))
    return InvalidArgument("match field 'fps_hint': must be > 0");
  TL_ASSIGN_OR_RETURN(auto tx, WriteTransaction::Begin(&db_));
  TL_ASSIGN_OR_RETURN(Match before, GetMatch(match.id));
  TL_ASSIGN_OR_RETURN(Statement st,
                      db_.Prepare("UPDATE matches SET name = ?1, video_path = ?2, fps_hint = ?3, "
                                  "home_team = ?4, away_team = ?5 WHERE id = ?6"));
  TL_RETURN_IF_ERROR(st.BindText(1, match.name));
  TL_RETURN_IF_ERROR(st.BindText(2, match.video_path));
  TL_RETURN_IF_ERROR(st.BindOptionalDouble(3, match.fps_hint));
  TL_RETURN_IF_ERROR(st.BindText(4, match.home_team));
  TL_RETURN_IF_ERROR(st.BindText(5, match.away_team));
  TL_RETURN_IF_ERROR(st.BindInt(6, match.id));
  auto run = st.Run();
  if (!run) {
    if (run.error().code == ErrorCode::kInvalidArgument) {
      return InvalidArgument(db_.path() + ": a match named '" + match.name + "' already exists");
    }
    return std::unexpected(run.error());
  }
  TL_RETURN_IF_ERROR(tx.Commit());
  Match out = match;
  out.created_at = before.created_at;
  return out;
}

Result<Analyst> SqliteTagStore::AddAnalyst(std::string_view name) {
  if (name.empty()) return InvalidArgument("analyst field 'name': empty");
  TL_ASSIGN_OR_RETURN(auto tx, WriteTransaction::Begin(&db_));
  TL_ASSIGN_OR_RETURN(Statement st,
                      db_.Prepare("INSERT INTO analysts(name, created_at) VALUES(?1, ?2)"));
  Analyst a;
  a.name = std::string(name);
  a.created_at = NowIso8601();
  TL_RETURN_IF_ERROR(st.BindText(1, name));
  TL_RETURN_IF_ERROR(st.BindText(2, a.created_at));
  auto run = st.Run();
  if (!run) {
    if (run.error().code == ErrorCode::kInvalidArgument) {
      return InvalidArgument(
          fmt::format("{}: an analyst named '{}' already exists", db_.path(), name));
    }
    return std::unexpected(run.error());
  }
  a.id = db_.LastInsertRowId();
  TL_RETURN_IF_ERROR(tx.Commit());
  return a;
}

Result<Analyst> SqliteTagStore::FindAnalyst(std::string_view name) {
  TL_ASSIGN_OR_RETURN(Statement st,
                      db_.Prepare("SELECT id, name, created_at FROM analysts WHERE name = ?1"));
  TL_RETURN_IF_ERROR(st.BindText(1, name));
  TL_ASSIGN_OR_RETURN(bool row, st.Step());
  if (!row) return NotFound(fmt::format("{}: no analyst named '{}'", db_.path(), name));
  return Analyst{st.ColumnInt(0), st.ColumnText(1), st.ColumnText(2)};
}

Result<Analyst> SqliteTagStore::GetOrAddAnalyst(std::string_view name) {
  if (name.empty()) return InvalidArgument("analyst field 'name': empty");
  // INSERT OR IGNORE then SELECT inside one write transaction, so two
  // processes adding the same analyst at once both get the same row.
  TL_ASSIGN_OR_RETURN(auto tx, WriteTransaction::Begin(&db_));
  TL_ASSIGN_OR_RETURN(
      Statement ins,
      db_.Prepare("INSERT OR IGNORE INTO analysts(name, created_at) VALUES(?1, ?2)"));
  TL_RETURN_IF_ERROR(ins.BindText(1, name));
  TL_RETURN_IF_ERROR(ins.BindText(2, NowIso8601()));
  TL_RETURN_IF_ERROR(ins.Run());
  ins = Statement();
  TL_ASSIGN_OR_RETURN(Analyst a, FindAnalyst(name));
  TL_RETURN_IF_ERROR(tx.Commit());
  return a;
}

Result<std::vector<Analyst>> SqliteTagStore::ListAnalysts() {
  TL_ASSIGN_OR_RETURN(Statement st,
                      db_.Prepare("SELECT id, name, created_at FROM analysts ORDER BY id"));
  std::vector<Analyst> out;
  while (true) {
    TL_ASSIGN_OR_RETURN(bool row, st.Step());
    if (!row) break;
    out.push_back(Analyst{st.ColumnInt(0), st.ColumnText(1), st.ColumnText(2)});
  }
  return out;
}

Result<Session> SqliteTagStore::StartSession(match_id_t match_id, analyst_id_t analyst_id,
                                             std::string_view label) {
  TL_ASSIGN_OR_RETURN(auto tx, WriteTransaction::Begin(&db_));
  TL_ASSIGN_OR_RETURN(Statement st,
                      db_.Prepare("INSERT INTO sessions(match_id, analyst_id, label, started_at) "
                                  "VALUES(?1, ?2, ?3, ?4)"));
  Session s;
  s.match_id = match_id;
  s.analyst_id = analyst_id;
  s.label = std::string(label);
  s.started_at = NowIso8601();
  TL_RETURN_IF_ERROR(st.BindInt(1, match_id));
  TL_RETURN_IF_ERROR(st.BindInt(2, analyst_id));
  TL_RETURN_IF_ERROR(st.BindText(3, label));
  TL_RETURN_IF_ERROR(st.BindText(4, s.started_at));
  auto run = st.Run();
  if (!run) {
    return std::unexpected(run.error().WithContext(fmt::format(
        "starting a session (match {} and analyst {} must exist)", match_id, analyst_id)));
  }
  s.id = db_.LastInsertRowId();
  TL_RETURN_IF_ERROR(tx.Commit());
  return s;
}

Status SqliteTagStore::EndSession(session_id_t id) {
  TL_ASSIGN_OR_RETURN(auto tx, WriteTransaction::Begin(&db_));
  TL_ASSIGN_OR_RETURN(Statement st, db_.Prepare("UPDATE sessions SET ended_at = ?1 WHERE id = ?2"));
  TL_RETURN_IF_ERROR(st.BindText(1, NowIso8601()));
  TL_RETURN_IF_ERROR(st.BindInt(2, id));
  TL_RETURN_IF_ERROR(st.Run());
  if (db_.Changes() == 0) return NotFound(fmt::format("{}: no session with id {}", db_.path(), id));
  return tx.Commit();
}

Result<std::vector<Session>> SqliteTagStore::ListSessions(match_id_t match_id) {
  TL_ASSIGN_OR_RETURN(Statement st,
                      db_.Prepare("SELECT id, match_id, analyst_id, label, started_at, ended_at "
                                  "FROM sessions WHERE match_id = ?1 ORDER BY id"));
  TL_RETURN_IF_ERROR(st.BindInt(1, match_id));
  std::vector<Session> out;
  while (true) {
    TL_ASSIGN_OR_RETURN(bool row, st.Step());
    if (!row) break;
    Session s;
    s.id = st.ColumnInt(0);
    s.match_id = st.ColumnInt(1);
    s.analyst_id = st.ColumnInt(2);
    s.label = st.ColumnText(3);
    s.started_at = st.ColumnText(4);
    if (!st.IsNull(5)) s.ended_at = st.ColumnText(5);
    out.push_back(std::move(s));
  }
  return out;
}

Result<tag_id_t> SqliteTagStore::InsertTagLocked(const Tag& tag, const std::string& now) {
  TL_RETURN_IF_ERROR(ValidateTag(tag));
  TL_ASSIGN_OR_RETURN(
      Statement st,
      db_.Prepare("INSERT INTO tags(match_id, analyst_id, session_id, start_ms, end_ms, code, "
                  "qualifiers, players, team, x_m, y_m, notes, created_at, updated_at, revision, "
                  "external_id, window_start_ms, window_end_ms) "
                  "VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?13, 0, ?16, ?17, ?18)"));
  TL_RETURN_IF_ERROR(BindTagFields(st, tag));
  TL_RETURN_IF_ERROR(st.BindText(13, now));
  auto run = st.Run();
  if (!run) {
    return std::unexpected(run.error().WithContext(
        fmt::format("adding tag '{}' at {} ms (match {}, analyst {}, session {} must exist)",
                    tag.code, tag.start_ms, tag.match_id, tag.analyst_id, tag.session_id)));
  }
  Tag stored = tag;
  stored.id = db_.LastInsertRowId();
  stored.created_at = now;
  stored.updated_at = now;
  // The revision is the history row's id, so tag and history agree; the
  // after_json therefore carries the revision it was stored with.
  TL_ASSIGN_OR_RETURN(revision_t rev, NextRevision(db_));
  stored.revision = rev;
  TL_RETURN_IF_ERROR(AppendEdit(db_, rev, stored.id, stored.match_id, EditKind::kCreate,
                                stored.analyst_id, now, "", ToJson(stored).dump()));
  TL_ASSIGN_OR_RETURN(Statement upd, db_.Prepare("UPDATE tags SET revision = ?1 WHERE id = ?2"));
  TL_RETURN_IF_ERROR(upd.BindInt(1, rev));
  TL_RETURN_IF_ERROR(upd.BindInt(2, stored.id));
  TL_RETURN_IF_ERROR(upd.Run());
  return stored.id;
}

Result<Tag> SqliteTagStore::AddTag(const Tag& tag) {
  TL_ASSIGN_OR_RETURN(auto ids, AddTags({tag}));
  return GetTag(ids.front());
}

Result<std::vector<tag_id_t>> SqliteTagStore::AddTags(const std::vector<Tag>& tags) {
  for (size_t i = 0; i < tags.size(); ++i) {
    auto status = ValidateTag(tags[i]);
    if (!status)
      return std::unexpected(
          status.error().WithContext(fmt::format("tag {} of {}", i + 1, tags.size())));
  }
  TL_ASSIGN_OR_RETURN(auto tx, WriteTransaction::Begin(&db_));
  std::string now = NowIso8601();
  std::vector<tag_id_t> ids;
  ids.reserve(tags.size());
  for (const auto& tag : tags) {
    TL_ASSIGN_OR_RETURN(tag_id_t id, InsertTagLocked(tag, now));
    ids.push_back(id);
  }
  TL_RETURN_IF_ERROR(tx.Commit());
  return ids;
}

Result<Tag> SqliteTagStore::GetTag(tag_id_t id) {
  TL_ASSIGN_OR_RETURN(auto tags, QueryTags("id = ?1", {SqlValue(std::int64_t{id})}));
  if (tags.empty()) return NotFound(fmt::format("{}: no tag with id {}", db_.path(), id));
  return tags.front();
}

Result<Tag> SqliteTagStore::UpdateTag(const Tag& tag, analyst_id_t editor_id) {
  return UpdateTagChecked(tag, std::nullopt, editor_id);
}

Result<Tag> SqliteTagStore::UpdateTagIfRevision(const Tag& tag, revision_t expected_revision,
                                                analyst_id_t editor_id) {
  return UpdateTagChecked(tag, expected_revision, editor_id);
}

Result<Tag> SqliteTagStore::UpdateTagChecked(const Tag& tag, std::optional<revision_t> expected,
                                             analyst_id_t editor_id) {
  TL_RETURN_IF_ERROR(ValidateTag(tag));
  TL_ASSIGN_OR_RETURN(auto tx, WriteTransaction::Begin(&db_));
  TL_ASSIGN_OR_RETURN(Tag before, GetTag(tag.id));
  // Checked inside the write transaction, so no other process can change the
  // tag between the check and the update.
  if (expected && before.revision != *expected) {
    return FailedPrecondition(fmt::format("tag {}: revision {} is stale, the tag is at revision {}",
                                          tag.id, *expected, before.revision));
  }
  if (before.match_id != tag.match_id) {
    return InvalidArgument(fmt::format("tag {}: field 'match_id' cannot change ({} -> {})", tag.id,
                                       before.match_id, tag.match_id));
  }
  std::string now = NowIso8601();
  Tag after = tag;
  after.created_at = before.created_at;
  after.updated_at = now;
  TL_ASSIGN_OR_RETURN(revision_t rev, NextRevision(db_));
  after.revision = rev;
  TL_RETURN_IF_ERROR(AppendEdit(db_, rev, tag.id, tag.match_id, EditKind::kUpdate, editor_id, now,
                                ToJson(before).dump(), ToJson(after).dump()));
  TL_ASSIGN_OR_RETURN(
      Statement st,
      db_.Prepare("UPDATE tags SET match_id = ?1, analyst_id = ?2, session_id = ?3, start_ms = ?4, "
                  "end_ms = ?5, code = ?6, qualifiers = ?7, players = ?8, team = ?9, x_m = ?10, "
                  "y_m = ?11, notes = ?12, updated_at = ?13, revision = ?14, external_id = ?16, "
                  "window_start_ms = ?17, window_end_ms = ?18 WHERE id = ?15"));
  TL_RETURN_IF_ERROR(BindTagFields(st, after));
  TL_RETURN_IF_ERROR(st.BindText(13, now));
  TL_RETURN_IF_ERROR(st.BindInt(14, rev));
  TL_RETURN_IF_ERROR(st.BindInt(15, tag.id));
  auto run = st.Run();
  if (!run) return std::unexpected(run.error().WithContext(fmt::format("updating tag {}", tag.id)));
  TL_RETURN_IF_ERROR(tx.Commit());
  return after;
}

Status SqliteTagStore::DeleteTag(tag_id_t id, analyst_id_t editor_id) {
  TL_ASSIGN_OR_RETURN(auto tx, WriteTransaction::Begin(&db_));
  TL_ASSIGN_OR_RETURN(Tag before, GetTag(id));
  std::string now = NowIso8601();
  TL_ASSIGN_OR_RETURN(revision_t rev, NextRevision(db_));
  TL_RETURN_IF_ERROR(AppendEdit(db_, rev, id, before.match_id, EditKind::kDelete, editor_id, now,
                                ToJson(before).dump(), ""));
  TL_ASSIGN_OR_RETURN(Statement st, db_.Prepare("DELETE FROM tags WHERE id = ?1"));
  TL_RETURN_IF_ERROR(st.BindInt(1, id));
  TL_RETURN_IF_ERROR(st.Run());
  return tx.Commit();
}

Result<std::vector<Tag>> SqliteTagStore::QueryTags(const std::string& where_sql,
                                                   const std::vector<SqlValue>& params) {
  std::string sql = fmt::format("SELECT {} FROM tags", kTagColumns);
  if (!where_sql.empty()) sql += " WHERE " + where_sql;
  sql += " ORDER BY start_ms, id";
  TL_ASSIGN_OR_RETURN(Statement st, db_.Prepare(sql));
  for (size_t i = 0; i < params.size(); ++i)
    TL_RETURN_IF_ERROR(st.Bind(static_cast<int>(i + 1), params[i]));
  std::vector<Tag> out;
  while (true) {
    TL_ASSIGN_OR_RETURN(bool row, st.Step());
    if (!row) break;
    TL_ASSIGN_OR_RETURN(Tag t, ReadTagRow(st, db_.path()));
    out.push_back(std::move(t));
  }
  return out;
}

Result<std::vector<Tag>> SqliteTagStore::ListTags(const TagFilter& filter) {
  std::vector<std::string> clauses;
  std::vector<SqlValue> params;
  auto param = [&](SqlValue v) {
    params.push_back(std::move(v));
    return fmt::format("?{}", params.size());
  };
  if (filter.match_id) clauses.push_back("match_id = " + param(std::int64_t{*filter.match_id}));
  if (filter.analyst_id)
    clauses.push_back("analyst_id = " + param(std::int64_t{*filter.analyst_id}));
  if (filter.session_id)
    clauses.push_back("session_id = " + param(std::int64_t{*filter.session_id}));
  if (filter.from_ms) clauses.push_back("end_ms >= " + param(*filter.from_ms));
  if (filter.to_ms) clauses.push_back("start_ms <= " + param(*filter.to_ms));
  if (!filter.code_prefix.empty()) {
    // Whole-segment prefix; substr comparison avoids LIKE's wildcard characters.
    std::string p1 = param(filter.code_prefix);
    std::string p2 = param(filter.code_prefix + ".");
    clauses.push_back(fmt::format("(code = {} OR substr(code, 1, length({})) = {})", p1, p2, p2));
  }
  std::string where;
  for (size_t i = 0; i < clauses.size(); ++i) where += (i ? " AND " : "") + clauses[i];
  if (filter.limit < 0) return InvalidArgument("TagFilter.limit: must be >= 0");
  TL_ASSIGN_OR_RETURN(auto tags, QueryTags(where, params));
  if (filter.limit > 0 && static_cast<int>(tags.size()) > filter.limit) tags.resize(filter.limit);
  return tags;
}

Result<std::vector<TagEdit>> SqliteTagStore::TagHistory(tag_id_t id) {
  TL_ASSIGN_OR_RETURN(Statement st,
                      db_.Prepare("SELECT revision, tag_id, match_id, kind, editor_id, at, "
                                  "before_json, after_json FROM tag_edits WHERE tag_id = ?1 "
                                  "ORDER BY revision"));
  TL_RETURN_IF_ERROR(st.BindInt(1, id));
  std::vector<TagEdit> out;
  while (true) {
    TL_ASSIGN_OR_RETURN(bool row, st.Step());
    if (!row) break;
    TagEdit e;
    e.revision = st.ColumnInt(0);
    e.tag_id = st.ColumnInt(1);
    e.match_id = st.ColumnInt(2);
    auto kind = EditKindFromString(st.ColumnText(3));
    if (!kind)
      return ParseError(fmt::format("{}: tag_edits row {}: unknown kind", db_.path(), e.revision));
    e.kind = *kind;
    e.editor_id = st.IsNull(4) ? kInvalidAnalystId : st.ColumnInt(4);
    e.at = st.ColumnText(5);
    e.before_json = st.ColumnText(6);
    e.after_json = st.ColumnText(7);
    out.push_back(std::move(e));
  }
  return out;
}

Result<TagChanges> SqliteTagStore::ChangesSince(revision_t since,
                                                std::optional<match_id_t> match_id) {
  // One read transaction: the revision, the changed tags and the deletions
  // come from the same snapshot, so a poller never misses a change.
  TL_ASSIGN_OR_RETURN(auto tx, ReadTransaction::Begin(&db_));
  TagChanges changes;
  TL_ASSIGN_OR_RETURN(changes.revision, CurrentRevision());
  std::vector<SqlValue> params = {SqlValue(std::int64_t{since})};
  std::string where = "revision > ?1";
  if (match_id) {
    where += " AND match_id = ?2";
    params.push_back(SqlValue(std::int64_t{*match_id}));
  }
  TL_ASSIGN_OR_RETURN(changes.changed, QueryTags(where, params));
  TL_ASSIGN_OR_RETURN(Statement st, db_.Prepare("SELECT DISTINCT tag_id FROM tag_edits WHERE " +
                                                where + " AND kind = 'delete' ORDER BY tag_id"));
  for (size_t i = 0; i < params.size(); ++i)
    TL_RETURN_IF_ERROR(st.Bind(static_cast<int>(i + 1), params[i]));
  while (true) {
    TL_ASSIGN_OR_RETURN(bool row, st.Step());
    if (!row) break;
    changes.deleted.push_back(st.ColumnInt(0));
  }
  return changes;
}

Status SqliteTagStore::SetRoster(match_id_t match_id, const std::vector<RosterEntry>& entries) {
  TL_ASSIGN_OR_RETURN(auto tx, WriteTransaction::Begin(&db_));
  TL_ASSIGN_OR_RETURN(Statement del, db_.Prepare("DELETE FROM roster WHERE match_id = ?1"));
  TL_RETURN_IF_ERROR(del.BindInt(1, match_id));
  TL_RETURN_IF_ERROR(del.Run());
  TL_ASSIGN_OR_RETURN(Statement st,
                      db_.Prepare("INSERT INTO roster(match_id, player, name, team, role, "
                                  "shirt_number, track_id) VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7)"));
  for (const auto& e : entries) {
    if (e.player.empty()) return InvalidArgument("roster field 'player': empty");
    TL_RETURN_IF_ERROR(st.Reset());
    TL_RETURN_IF_ERROR(st.BindInt(1, match_id));
    TL_RETURN_IF_ERROR(st.BindText(2, e.player));
    TL_RETURN_IF_ERROR(st.BindText(3, e.name));
    TL_RETURN_IF_ERROR(st.BindText(4, e.team));
    TL_RETURN_IF_ERROR(st.BindText(5, e.role));
    TL_RETURN_IF_ERROR(e.shirt_number ? st.BindInt(6, *e.shirt_number) : st.BindNull(6));
    TL_RETURN_IF_ERROR(st.BindIdOrNull(7, e.track_id, kInvalidTrackId));
    auto run = st.Run();
    if (!run) {
      return std::unexpected(run.error().WithContext(fmt::format(
          "roster player '{}' (duplicate label, or match {} missing)", e.player, match_id)));
    }
  }
  return tx.Commit();
}

Status SqliteTagStore::SetMatchSchema(match_id_t match_id, const std::string& schema_json) {
  TL_ASSIGN_OR_RETURN(auto tx, WriteTransaction::Begin(&db_));
  TL_ASSIGN_OR_RETURN(Statement st, db_.Prepare("INSERT INTO match_schemas(match_id, schema_json, set_at) "
                                                "VALUES(?1, ?2, ?3) ON CONFLICT(match_id) DO UPDATE SET "
                                                "schema_json = excluded.schema_json, set_at = excluded.set_at"));
  TL_RETURN_IF_ERROR(st.BindInt(1, match_id));
  TL_RETURN_IF_ERROR(st.BindText(2, schema_json));
  TL_RETURN_IF_ERROR(st.BindText(3, NowIso8601()));
  auto run = st.Run();
  if (!run) {
    return std::unexpected(run.error().WithContext(
        fmt::format("setting the schema of match {} (the match must exist; the schema must be a JSON object)",
                    match_id)));
  }
  return tx.Commit();
}

Result<std::optional<std::string>> SqliteTagStore::GetMatchSchema(match_id_t match_id) {
  TL_ASSIGN_OR_RETURN(Statement st, db_.Prepare("SELECT schema_json FROM match_schemas WHERE match_id = ?1"));
  TL_RETURN_IF_ERROR(st.BindInt(1, match_id));
  TL_ASSIGN_OR_RETURN(bool row, st.Step());
  if (!row) return std::optional<std::string>();
  return std::optional<std::string>(st.ColumnText(0));
}

Result<std::vector<RosterEntry>> SqliteTagStore::ListRoster(match_id_t match_id) {
  TL_ASSIGN_OR_RETURN(
      Statement st, db_.Prepare("SELECT match_id, player, name, team, role, shirt_number, track_id "
                                "FROM roster WHERE match_id = ?1 ORDER BY player"));
  TL_RETURN_IF_ERROR(st.BindInt(1, match_id));
  std::vector<RosterEntry> out;
  while (true) {
    TL_ASSIGN_OR_RETURN(bool row, st.Step());
    if (!row) break;
    RosterEntry e;
    e.match_id = st.ColumnInt(0);
    e.player = st.ColumnText(1);
    e.name = st.ColumnText(2);
    e.team = st.ColumnText(3);
    e.role = st.ColumnText(4);
    if (!st.IsNull(5)) e.shirt_number = static_cast<int>(st.ColumnInt(5));
    e.track_id = st.IsNull(6) ? kInvalidTrackId : st.ColumnInt(6);
    out.push_back(std::move(e));
  }
  return out;
}

Status SqliteTagStore::PutContexts(const std::vector<TagContext>& contexts) {
  TL_ASSIGN_OR_RETURN(auto tx, WriteTransaction::Begin(&db_));
  TL_ASSIGN_OR_RETURN(Statement st,
                      db_.Prepare("INSERT OR REPLACE INTO tag_context(tag_id, frame, "
                                  "tracking_time_ms, context_json) VALUES(?1, ?2, ?3, ?4)"));
  for (const auto& c : contexts) {
    TL_RETURN_IF_ERROR(st.Reset());
    TL_RETURN_IF_ERROR(st.BindInt(1, c.tag_id));
    TL_RETURN_IF_ERROR(st.BindInt(2, c.frame));
    TL_RETURN_IF_ERROR(st.BindDouble(3, c.tracking_time_ms));
    TL_RETURN_IF_ERROR(st.BindText(4, ToJson(c).dump()));
    auto run = st.Run();
    if (!run)
      return std::unexpected(run.error().WithContext(fmt::format("context of tag {}", c.tag_id)));
  }
  return tx.Commit();
}

Result<std::optional<TagContext>> SqliteTagStore::GetContext(tag_id_t tag_id) {
  TL_ASSIGN_OR_RETURN(Statement st,
                      db_.Prepare("SELECT context_json FROM tag_context WHERE tag_id = ?1"));
  TL_RETURN_IF_ERROR(st.BindInt(1, tag_id));
  TL_ASSIGN_OR_RETURN(bool row, st.Step());
  if (!row) return std::optional<TagContext>();
  std::string where = fmt::format("{}: context of tag {}", db_.path(), tag_id);
  TL_ASSIGN_OR_RETURN(Json j, ParseJson(st.ColumnText(0), where));
  TL_ASSIGN_OR_RETURN(TagContext c, TagContextFromJson(j, where));
  return std::optional<TagContext>(std::move(c));
}


Result<TagStoreDump> SqliteTagStore::Dump() {
  TL_ASSIGN_OR_RETURN(auto tx, ReadTransaction::Begin(&db_));
  TagStoreDump d;
  TL_ASSIGN_OR_RETURN(d.matches, ListMatches());
  TL_ASSIGN_OR_RETURN(d.analysts, ListAnalysts());
  for (const Match& m : d.matches) {
    TL_ASSIGN_OR_RETURN(auto sessions, ListSessions(m.id));
    d.sessions.insert(d.sessions.end(), sessions.begin(), sessions.end());
    TL_ASSIGN_OR_RETURN(auto roster, ListRoster(m.id));
    d.roster.insert(d.roster.end(), roster.begin(), roster.end());
  }
  std::sort(d.sessions.begin(), d.sessions.end(),
            [](const Session& a, const Session& b) { return a.id < b.id; });
  TL_ASSIGN_OR_RETURN(d.tags, QueryTags("", {}));
  std::sort(d.tags.begin(), d.tags.end(), [](const Tag& a, const Tag& b) { return a.id < b.id; });
  {
    TL_ASSIGN_OR_RETURN(Statement st,
                        db_.Prepare("SELECT DISTINCT tag_id FROM tag_edits ORDER BY tag_id"));
    std::vector<tag_id_t> ids;
    while (true) {
      TL_ASSIGN_OR_RETURN(bool row, st.Step());
      if (!row) break;
      ids.push_back(st.ColumnInt(0));
    }
    for (tag_id_t id : ids) {
      TL_ASSIGN_OR_RETURN(auto edits, TagHistory(id));
      d.edits.insert(d.edits.end(), edits.begin(), edits.end());
    }
    std::sort(d.edits.begin(), d.edits.end(),
              [](const TagEdit& a, const TagEdit& b) { return a.revision < b.revision; });
  }
  {
    TL_ASSIGN_OR_RETURN(Statement st, db_.Prepare("SELECT match_id, schema_json, set_at FROM "
                                                  "match_schemas ORDER BY match_id"));
    while (true) {
      TL_ASSIGN_OR_RETURN(bool row, st.Step());
      if (!row) break;
      d.schemas.push_back({st.ColumnInt(0), st.ColumnText(1), st.ColumnText(2)});
    }
  }
  {
    TL_ASSIGN_OR_RETURN(Statement st, db_.Prepare("SELECT tag_id, frame, tracking_time_ms, "
                                                  "context_json FROM tag_context ORDER BY tag_id"));
    while (true) {
      TL_ASSIGN_OR_RETURN(bool row, st.Step());
      if (!row) break;
      d.contexts.push_back({st.ColumnInt(0), st.ColumnInt(1), st.ColumnDouble(2), st.ColumnText(3)});
    }
  }
  return d;
}

Status SqliteTagStore::Restore(const TagStoreDump& d) {
  TL_ASSIGN_OR_RETURN(auto tx, WriteTransaction::Begin(&db_));
  TL_ASSIGN_OR_RETURN(std::int64_t existing,
                      db_.QueryInt("SELECT (SELECT count(*) FROM matches) + (SELECT count(*) FROM "
                                   "analysts) + (SELECT count(*) FROM tag_edits)"));
  if (existing != 0) {
    return FailedPrecondition(fmt::format(
        "{}: the target tag store is not empty (it has matches, analysts or tag history); "
        "migrate copies into an empty store only",
        db_.path()));
  }
  auto fail = [](const Error& e, std::string what) {
    return std::unexpected(e.WithContext("restoring " + what));
  };
  TL_ASSIGN_OR_RETURN(Statement m, db_.Prepare("INSERT INTO matches(id, name, video_path, fps_hint, "
                                               "created_at, home_team, away_team) "
                                               "VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7)"));
  for (const Match& x : d.matches) {
    TL_RETURN_IF_ERROR(m.Reset());
    TL_RETURN_IF_ERROR(m.BindInt(1, x.id));
    TL_RETURN_IF_ERROR(m.BindText(2, x.name));
    TL_RETURN_IF_ERROR(m.BindText(3, x.video_path));
    TL_RETURN_IF_ERROR(m.BindOptionalDouble(4, x.fps_hint));
    TL_RETURN_IF_ERROR(m.BindText(5, x.created_at));
    TL_RETURN_IF_ERROR(m.BindText(6, x.home_team));
    TL_RETURN_IF_ERROR(m.BindText(7, x.away_team));
    if (auto r = m.Run(); !r) return fail(r.error(), fmt::format("match {}", x.id));
  }
  TL_ASSIGN_OR_RETURN(Statement a,
                      db_.Prepare("INSERT INTO analysts(id, name, created_at) VALUES(?1, ?2, ?3)"));
  for (const Analyst& x : d.analysts) {
    TL_RETURN_IF_ERROR(a.Reset());
    TL_RETURN_IF_ERROR(a.BindInt(1, x.id));
    TL_RETURN_IF_ERROR(a.BindText(2, x.name));
    TL_RETURN_IF_ERROR(a.BindText(3, x.created_at));
    if (auto r = a.Run(); !r) return fail(r.error(), fmt::format("analyst {}", x.id));
  }
  TL_ASSIGN_OR_RETURN(Statement s,
                      db_.Prepare("INSERT INTO sessions(id, match_id, analyst_id, label, started_at, "
                                  "ended_at) VALUES(?1, ?2, ?3, ?4, ?5, ?6)"));
  for (const Session& x : d.sessions) {
    TL_RETURN_IF_ERROR(s.Reset());
    TL_RETURN_IF_ERROR(s.BindInt(1, x.id));
    TL_RETURN_IF_ERROR(s.BindInt(2, x.match_id));
    TL_RETURN_IF_ERROR(s.BindInt(3, x.analyst_id));
    TL_RETURN_IF_ERROR(s.BindText(4, x.label));
    TL_RETURN_IF_ERROR(s.BindText(5, x.started_at));
    TL_RETURN_IF_ERROR(x.ended_at ? s.BindText(6, *x.ended_at) : s.BindNull(6));
    if (auto r = s.Run(); !r) return fail(r.error(), fmt::format("session {}", x.id));
  }
  TL_ASSIGN_OR_RETURN(
      Statement t,
      db_.Prepare("INSERT INTO tags(match_id, analyst_id, session_id, start_ms, end_ms, code, "
                  "qualifiers, players, team, x_m, y_m, notes, created_at, updated_at, revision, "
                  "external_id, window_start_ms, window_end_ms, id) VALUES(?1, ?2, ?3, ?4, ?5, "
                  "?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19)"));
  tag_id_t max_tag_id = 0;
  for (const Tag& x : d.tags) {
    TL_RETURN_IF_ERROR(t.Reset());
    TL_RETURN_IF_ERROR(BindTagFields(t, x));
    TL_RETURN_IF_ERROR(t.BindText(13, x.created_at));
    TL_RETURN_IF_ERROR(t.BindText(14, x.updated_at));
    TL_RETURN_IF_ERROR(t.BindInt(15, x.revision));
    TL_RETURN_IF_ERROR(t.BindInt(19, x.id));
    if (auto r = t.Run(); !r) return fail(r.error(), fmt::format("tag {}", x.id));
    max_tag_id = std::max(max_tag_id, x.id);
  }
  for (const TagEdit& x : d.edits) {
    auto r = AppendEdit(db_, x.revision, x.tag_id, x.match_id, x.kind, x.editor_id, x.at,
                        x.before_json, x.after_json);
    if (!r) return fail(r.error(), fmt::format("history revision {}", x.revision));
    max_tag_id = std::max(max_tag_id, x.tag_id);
  }
  // AUTOINCREMENT remembers the largest id ever used; a tag that exists only
  // in the history (deleted) must not have its id handed out again.
  TL_ASSIGN_OR_RETURN(Statement seq,
                      db_.Prepare("UPDATE sqlite_sequence SET seq = max(seq, ?1) WHERE name = 'tags'"));
  TL_RETURN_IF_ERROR(seq.BindInt(1, max_tag_id));
  TL_RETURN_IF_ERROR(seq.Run());
  if (db_.Changes() == 0 && max_tag_id > 0) {
    TL_ASSIGN_OR_RETURN(Statement ins,
                        db_.Prepare("INSERT INTO sqlite_sequence(name, seq) VALUES('tags', ?1)"));
    TL_RETURN_IF_ERROR(ins.BindInt(1, max_tag_id));
    TL_RETURN_IF_ERROR(ins.Run());
  }
  TL_ASSIGN_OR_RETURN(Statement ro,
                      db_.Prepare("INSERT INTO roster(match_id, player, name, team, role, "
                                  "shirt_number, track_id) VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7)"));
  for (const RosterEntry& e : d.roster) {
    TL_RETURN_IF_ERROR(ro.Reset());
    TL_RETURN_IF_ERROR(ro.BindInt(1, e.match_id));
    TL_RETURN_IF_ERROR(ro.BindText(2, e.player));
    TL_RETURN_IF_ERROR(ro.BindText(3, e.name));
    TL_RETURN_IF_ERROR(ro.BindText(4, e.team));
    TL_RETURN_IF_ERROR(ro.BindText(5, e.role));
    TL_RETURN_IF_ERROR(e.shirt_number ? ro.BindInt(6, *e.shirt_number) : ro.BindNull(6));
    TL_RETURN_IF_ERROR(ro.BindIdOrNull(7, e.track_id, kInvalidTrackId));
    if (auto r = ro.Run(); !r) return fail(r.error(), "roster player '" + e.player + "'");
  }
  TL_ASSIGN_OR_RETURN(Statement sc, db_.Prepare("INSERT INTO match_schemas(match_id, schema_json, "
                                                "set_at) VALUES(?1, ?2, ?3)"));
  for (const auto& x : d.schemas) {
    TL_RETURN_IF_ERROR(sc.Reset());
    TL_RETURN_IF_ERROR(sc.BindInt(1, x.match_id));
    TL_RETURN_IF_ERROR(sc.BindText(2, x.schema_json));
    TL_RETURN_IF_ERROR(sc.BindText(3, x.set_at));
    if (auto r = sc.Run(); !r) return fail(r.error(), fmt::format("schema of match {}", x.match_id));
  }
  TL_ASSIGN_OR_RETURN(Statement cx, db_.Prepare("INSERT INTO tag_context(tag_id, frame, "
                                                "tracking_time_ms, context_json) VALUES(?1, ?2, ?3, ?4)"));
  for (const auto& x : d.contexts) {
    TL_RETURN_IF_ERROR(cx.Reset());
    TL_RETURN_IF_ERROR(cx.BindInt(1, x.tag_id));
    TL_RETURN_IF_ERROR(cx.BindInt(2, x.frame));
    TL_RETURN_IF_ERROR(cx.BindDouble(3, x.tracking_time_ms));
    TL_RETURN_IF_ERROR(cx.BindText(4, x.context_json));
    if (auto r = cx.Run(); !r) return fail(r.error(), fmt::format("context of tag {}", x.tag_id));
  }
  return tx.Commit();
}

}  // namespace touchline::tagging::internal
