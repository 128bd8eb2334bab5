// The tag store suite, run against both backends (SQLite files and a real
// PostgreSQL 15 cluster started by the test, testing/services.h): CRUD, edit
// history, revisions and polling, filters, migrations, bad databases, and
// the two guarantees of doc/database.md: a process killed mid-import leaves
// either none or all of that import's tags (and earlier data intact), and
// two processes writing at once both succeed. Then dump/restore (`tags
// migrate`) between the backends.
#include <gtest/gtest.h>
#include <libpq-fe.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <set>
#include <thread>

#include "touchline/tagging/internal/postgres_tag_store.h"
#include "touchline/tagging/internal/sqlite_tag_store.h"
#include "touchline/tagging/tag_commands.h"
#include "touchline/tagging/tag_store.h"
#include "touchline/testing/services.h"
#include "touchline/testing/test_data.h"

namespace touchline::tagging {
namespace {

std::unique_ptr<TagStore> OpenStore(const std::string& db) {
  TagStoreOptions options;
  options.path = db;
  auto store = TagStore::Create(options);
  EXPECT_TRUE(store.has_value()) << (store ? "" : store.error().ToString());
  return store ? std::move(*store) : nullptr;
}

Tag MakeTag(match_id_t match, analyst_id_t analyst, double start_ms, std::string code) {
  Tag t;
  t.match_id = match;
  t.analyst_id = analyst;
  t.start_ms = start_ms;
  t.end_ms = start_ms + 1000;
  t.code = std::move(code);
  return t;
}

// Runs SQL through a separate raw connection (sqlite3 or libpq). Returns the
// first column of the first row ("" for no rows), or "<error: message>".
std::string RawQuery(const std::string& db_uri, const std::string& sql) {
  if (IsPostgresUri(db_uri)) {
    PGconn* conn = PQconnectdb(db_uri.c_str());
    std::string out;
    if (PQstatus(conn) != CONNECTION_OK) {
      out = std::string("<error: ") + PQerrorMessage(conn) + ">";
    } else {
      PGresult* r = PQexec(conn, sql.c_str());
      auto st = PQresultStatus(r);
      if (st == PGRES_TUPLES_OK) {
        out = PQntuples(r) > 0 ? PQgetvalue(r, 0, 0) : "";
      } else if (st == PGRES_COMMAND_OK) {
        out = "";
      } else {
        out = std::string("<error: ") + PQresultErrorMessage(r) + ">";
      }
      PQclear(r);
    }
    PQfinish(conn);
    return out;
  }
  sqlite3* db = nullptr;
  sqlite3_open_v2(db_uri.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr);
  sqlite3_stmt* st = nullptr;
  std::string out;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) == SQLITE_OK) {
    int rc = sqlite3_step(st);
    if (rc == SQLITE_ROW) {
      const unsigned char* t = sqlite3_column_text(st, 0);
      out = t ? reinterpret_cast<const char*>(t) : "";
    } else if (rc != SQLITE_DONE) {
      out = std::string("<error: ") + sqlite3_errmsg(db) + ">";
    }
  } else {
    out = std::string("<error: ") + sqlite3_errmsg(db) + ">";
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return out;
}

// Runs several statements through a raw connection; "" on success, else the error.
std::string RawExec(const std::string& db_uri, const std::string& sql) {
  if (IsPostgresUri(db_uri)) return RawQuery(db_uri, sql);
  sqlite3* db = nullptr;
  sqlite3_open(db_uri.c_str(), &db);
  char* err = nullptr;
  std::string out;
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    out = std::string("<error: ") + (err ? err : "?") + ">";
  }
  sqlite3_free(err);
  sqlite3_close(db);
  return out;
}

// Each test gets fresh databases of its backend: SQLite files in the test's
// temporary folder, or new databases on the shared PostgreSQL cluster.
class TagStoreTest : public ::testing::TestWithParam<TagStoreBackend> {
 protected:
  void SetUp() override { dir_ = testing::TempDir(); }
  bool IsPostgres() const { return GetParam() == TagStoreBackend::kPostgres; }
  std::string NewDb(const std::string& name = "tags.db") {
    if (!IsPostgres()) return (dir_ / name).string();
    std::string uri = testing::NewPostgresDatabase();
    EXPECT_FALSE(uri.empty());
    return uri;
  }
  int LatestVersion() const {
    return IsPostgres() ? internal::LatestPostgresSchemaVersion()
                        : internal::LatestSqliteSchemaVersion();
  }
  std::string StoredVersion(const std::string& db) {
    return RawQuery(db,
                    IsPostgres() ? "SELECT version FROM touchline_schema" : "PRAGMA user_version");
  }
  std::filesystem::path dir_;
};

std::string BackendName(const ::testing::TestParamInfo<TagStoreBackend>& info) {
  return info.param == TagStoreBackend::kPostgres ? "Postgres" : "Sqlite";
}

INSTANTIATE_TEST_SUITE_P(Backends, TagStoreTest,
                         ::testing::Values(TagStoreBackend::kSqlite, TagStoreBackend::kPostgres),
                         BackendName);

TEST(TagStoreSchema, BothBackendsHaveTheSameMigrations) {
  // One PostgreSQL migration per SQLite migration, with the same meaning.
  EXPECT_EQ(internal::LatestPostgresSchemaVersion(), internal::LatestSqliteSchemaVersion());
}

TEST_P(TagStoreTest, NominalCrudAndHistory) {
  auto store = OpenStore(NewDb());
  ASSERT_TRUE(store);
  EXPECT_EQ(store->SchemaVersion(), LatestVersion());
  auto match = store->AddMatch({.name = "home v away", .video_path = "m.mp4", .fps_hint = 25.0});
  ASSERT_TRUE(match) << match.error().ToString();
  auto alice = store->AddAnalyst("alice");
  ASSERT_TRUE(alice);
  auto session = store->StartSession(match->id, alice->id, "first half");
  ASSERT_TRUE(session) << session.error().ToString();

  Tag t = MakeTag(match->id, alice->id, 1500, "attacking.pass.through_ball");
  t.session_id = session->id;
  t.qualifiers = {{"outcome", "complete"}, {"body_part", "right_foot"}};
  t.players = {"H7", "H9"};
  t.team = "A";
  t.x_m = 60.5;
  t.y_m = 20.25;
  t.notes = "split the centre backs";
  t.external_id = "P7";
  auto added = store->AddTag(t);
  ASSERT_TRUE(added) << added.error().ToString();
  EXPECT_GT(added->id, 0);
  EXPECT_EQ(added->code, t.code);
  EXPECT_EQ(added->qualifiers, t.qualifiers);
  EXPECT_EQ(added->players, t.players);
  EXPECT_EQ(added->x_m, t.x_m);
  EXPECT_EQ(added->session_id, session->id);
  EXPECT_EQ(added->external_id, "P7");
  EXPECT_EQ(added->revision, 1);
  EXPECT_FALSE(added->created_at.empty());

  Tag edited = *added;
  edited.code = "attacking.pass.long";
  edited.qualifiers["outcome"] = "incomplete";
  auto bob = store->AddAnalyst("bob");
  ASSERT_TRUE(bob);
  auto updated = store->UpdateTag(edited, bob->id);
  ASSERT_TRUE(updated) << updated.error().ToString();
  EXPECT_EQ(updated->revision, 2);
  auto reread = store->GetTag(added->id);
  ASSERT_TRUE(reread);
  EXPECT_EQ(reread->code, "attacking.pass.long");
  EXPECT_EQ(reread->qualifiers.at("outcome"), "incomplete");
  EXPECT_EQ(reread->created_at, added->created_at);

  ASSERT_TRUE(store->DeleteTag(added->id, alice->id));
  EXPECT_FALSE(store->GetTag(added->id));
  auto history = store->TagHistory(added->id);
  ASSERT_TRUE(history);
  ASSERT_EQ(history->size(), 3u);
  EXPECT_EQ((*history)[0].kind, EditKind::kCreate);
  EXPECT_EQ((*history)[1].kind, EditKind::kUpdate);
  EXPECT_EQ((*history)[1].editor_id, bob->id);
  EXPECT_EQ((*history)[2].kind, EditKind::kDelete);
  // The history keeps every version: before of the update is the original.
  auto before = ParseJson((*history)[1].before_json);
  ASSERT_TRUE(before);
  EXPECT_EQ((*before)["code"], "attacking.pass.through_ball");
  auto last = TagFromJson(*ParseJson((*history)[2].before_json), "history");
  ASSERT_TRUE(last) << last.error().ToString();
  EXPECT_EQ(last->code, "attacking.pass.long");
  ASSERT_TRUE(store->EndSession(session->id));
  auto sessions = store->ListSessions(match->id);
  ASSERT_TRUE(sessions);
  ASSERT_EQ(sessions->size(), 1u);
  EXPECT_TRUE((*sessions)[0].ended_at.has_value());
}

TEST_P(TagStoreTest, HistoryIsAppendOnlyAtTheDatabaseLevel) {
  auto path = NewDb();
  {
    auto store = OpenStore(path);
    auto m = store->AddMatch({.name = "m"});
    auto a = store->AddAnalyst("a");
    ASSERT_TRUE(store->AddTag(MakeTag(m->id, a->id, 0, "x")));
  }
  std::string err = RawExec(path, "DELETE FROM tag_edits");
  EXPECT_NE(err.find("append-only"), std::string::npos) << err;
  err = RawExec(path, "UPDATE tag_edits SET kind = 'update'");
  EXPECT_NE(err.find("append-only"), std::string::npos) << err;
  if (IsPostgres()) {
    err = RawExec(path, "TRUNCATE tag_edits");
    EXPECT_NE(err.find("append-only"), std::string::npos) << err;
  }
  EXPECT_EQ(RawQuery(path, "SELECT count(*) FROM tag_edits"), "1");
}

TEST_P(TagStoreTest, ChangesSinceReportsNewUpdatedAndDeletedTags) {
  auto store = OpenStore(NewDb());
  auto m1 = store->AddMatch({.name = "m1"});
  auto m2 = store->AddMatch({.name = "m2"});
  auto a = store->AddAnalyst("a");
  auto t1 = store->AddTag(MakeTag(m1->id, a->id, 0, "shot"));
  auto t2 = store->AddTag(MakeTag(m1->id, a->id, 10, "shot"));
  auto t3 = store->AddTag(MakeTag(m2->id, a->id, 20, "shot"));
  ASSERT_TRUE(t1 && t2 && t3);
  auto seen = store->CurrentRevision();
  ASSERT_TRUE(seen);
  EXPECT_EQ(*seen, 3);
  auto none = store->ChangesSince(*seen, m1->id);
  ASSERT_TRUE(none);
  EXPECT_TRUE(none->changed.empty());
  EXPECT_TRUE(none->deleted.empty());
  Tag t2e = *t2;
  t2e.notes = "late";
  ASSERT_TRUE(store->UpdateTag(t2e, a->id));
  ASSERT_TRUE(store->DeleteTag(t1->id, a->id));
  auto t4 = store->AddTag(MakeTag(m1->id, a->id, 30, "pass"));
  ASSERT_TRUE(t4);
  auto changes = store->ChangesSince(*seen, m1->id);
  ASSERT_TRUE(changes);
  EXPECT_EQ(changes->revision, 6);
  ASSERT_EQ(changes->changed.size(), 2u);
  EXPECT_EQ(changes->changed[0].id, t2->id);
  EXPECT_EQ(changes->changed[1].id, t4->id);
  ASSERT_EQ(changes->deleted.size(), 1u);
  EXPECT_EQ(changes->deleted[0], t1->id);
  auto other = store->ChangesSince(*seen, m2->id);
  ASSERT_TRUE(other);
  EXPECT_TRUE(other->changed.empty());
  auto all = store->ChangesSince(0, std::nullopt);
  ASSERT_TRUE(all);
  EXPECT_EQ(all->changed.size(), 3u);
}

TEST_P(TagStoreTest, FilterByAnalystTimeAndCodePrefix) {
  auto store = OpenStore(NewDb());
  auto m = store->AddMatch({.name = "m"});
  auto a = store->AddAnalyst("a");
  auto b = store->AddAnalyst("b");
  ASSERT_TRUE(store->AddTags({MakeTag(m->id, a->id, 0, "attacking.pass.short"),
                              MakeTag(m->id, a->id, 5000, "attacking.pass"),
                              MakeTag(m->id, b->id, 9000, "attacking.passive"),
                              MakeTag(m->id, b->id, 20000, "attacking.shot.open_play")}));
  auto passes = store->ListTags({.match_id = m->id, .code_prefix = "attacking.pass"});
  ASSERT_TRUE(passes);
  ASSERT_EQ(passes->size(), 2u);  // not "attacking.passive"
  auto by_b = store->ListTags({.analyst_id = b->id});
  ASSERT_TRUE(by_b);
  EXPECT_EQ(by_b->size(), 2u);
  // [4500, 9500] intersects [5000,6000] and [9000,10000], and [0,1000] not.
  auto window = store->ListTags({.from_ms = 4500.0, .to_ms = 9500.0});
  ASSERT_TRUE(window);
  ASSERT_EQ(window->size(), 2u);
  EXPECT_EQ((*window)[0].start_ms, 5000);
  auto limited = store->ListTags({.match_id = m->id, .limit = 1});
  ASSERT_TRUE(limited);
  EXPECT_EQ(limited->size(), 1u);
}

TEST_P(TagStoreTest, RosterAndContextRoundTrip) {
  auto store = OpenStore(NewDb());
  auto m = store->AddMatch({.name = "m"});
  auto a = store->AddAnalyst("a");
  ASSERT_TRUE(store->SetRoster(m->id, {{.player = "H8",
                                        .name = "Eight",
                                        .team = "A",
                                        .role = "CM",
                                        .shirt_number = 8,
                                        .track_id = 12},
                                       {.player = "A4", .team = "B", .role = "CB"}}));
  auto roster = store->ListRoster(m->id);
  ASSERT_TRUE(roster);
  ASSERT_EQ(roster->size(), 2u);
  EXPECT_EQ((*roster)[1].player, "H8");
  EXPECT_EQ((*roster)[1].track_id, 12);
  EXPECT_EQ((*roster)[0].track_id, kInvalidTrackId);
  EXPECT_FALSE(store->SetRoster(m->id, {{.player = "X"}, {.player = "X"}}));  // duplicate label
  auto kept = store->ListRoster(m->id);
  ASSERT_TRUE(kept);
  EXPECT_EQ(kept->size(), 2u);  // failed replace rolled back

  auto t = store->AddTag(MakeTag(m->id, a->id, 100, "shot"));
  TagContext c;
  c.tag_id = t->id;
  c.frame = 7;
  c.tracking_time_ms = 120;
  c.direction = "nearest";
  c.tolerance_ms = 500;
  c.tagged_player = ContextPosition{12, "H8", "A", Role::kPlayer, 50, 30};
  c.positions = {*c.tagged_player, {13, "", "B", Role::kGoalkeeper, 100, 34}};
  c.teams = {{"A", 1, 0, 50, 0, 0, 50, 30}};
  ASSERT_TRUE(store->PutContexts({c}));
  auto got = store->GetContext(t->id);
  ASSERT_TRUE(got);
  ASSERT_TRUE(got->has_value());
  EXPECT_EQ((*got)->frame, 7);
  EXPECT_EQ((*got)->positions.size(), 2u);
  EXPECT_EQ((*got)->positions[1].role, Role::kGoalkeeper);
  EXPECT_EQ((*got)->tagged_player->player, "H8");
  EXPECT_DOUBLE_EQ((*got)->teams[0].defensive_line_m, 50);
  // Deleting the tag removes its context (ON DELETE CASCADE).
  ASSERT_TRUE(store->DeleteTag(t->id, a->id));
  auto gone = store->GetContext(t->id);
  ASSERT_TRUE(gone);
  EXPECT_FALSE(gone->has_value());
}

TEST_P(TagStoreTest, ReopenKeepsDataAndSetsPragmas) {
  auto path = NewDb();
  {
    auto store = OpenStore(path);
    auto m = store->AddMatch({.name = "m"});
    auto a = store->AddAnalyst("a");
    ASSERT_TRUE(store->AddTag(MakeTag(m->id, a->id, 0, "x")));
  }
  auto store = OpenStore(path);
  auto tags = store->ListTags({});
  ASSERT_TRUE(tags);
  EXPECT_EQ(tags->size(), 1u);
  EXPECT_EQ(StoredVersion(path), std::to_string(LatestVersion()));
  if (!IsPostgres()) EXPECT_EQ(RawQuery(path, "PRAGMA journal_mode"), "wal");
}

TEST_P(TagStoreTest, InvalidInput) {
  auto store = OpenStore(NewDb());
  auto m = store->AddMatch({.name = "m"});
  auto a = store->AddAnalyst("a");
  auto dup = store->AddMatch({.name = "m"});
  ASSERT_FALSE(dup);
  EXPECT_NE(dup.error().message.find("already exists"), std::string::npos);
  Tag bad = MakeTag(m->id, a->id, 100, "x");
  bad.end_ms = 50;
  auto r = store->AddTag(bad);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("end_ms"), std::string::npos) << r.error().message;
  Tag no_code = MakeTag(m->id, a->id, 100, "");
  EXPECT_FALSE(store->AddTag(no_code));
  Tag half_xy = MakeTag(m->id, a->id, 100, "x");
  half_xy.x_m = 3;
  EXPECT_FALSE(store->AddTag(half_xy));
  // Foreign keys: unknown match.
  auto orphan = store->AddTag(MakeTag(999, a->id, 100, "x"));
  ASSERT_FALSE(orphan);
  std::string lower = orphan.error().message;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  EXPECT_NE(lower.find("foreign key"), std::string::npos) << orphan.error().message;
  // A batch with one bad tag stores nothing.
  auto batch = store->AddTags({MakeTag(m->id, a->id, 0, "x"), MakeTag(999, a->id, 0, "x")});
  EXPECT_FALSE(batch);
  auto tags = store->ListTags({});
  ASSERT_TRUE(tags);
  EXPECT_TRUE(tags->empty());
  EXPECT_FALSE(store->GetTag(12345));
  EXPECT_FALSE(store->DeleteTag(12345, a->id));
  Tag ghost = MakeTag(m->id, a->id, 0, "x");
  ghost.id = 4242;
  EXPECT_FALSE(store->UpdateTag(ghost, a->id));
}

TEST_P(TagStoreTest, DegenerateEmptyTextsStayEmptyNotNull) {
  auto store = OpenStore(NewDb());
  auto m = store->AddMatch({.name = "m"});
  auto a = store->AddAnalyst("a");
  // A default string_view has a null data pointer; it must bind '' (the
  // columns are NOT NULL), not SQL NULL.
  auto s = store->StartSession(m->id, a->id, std::string_view());
  ASSERT_TRUE(s) << s.error().ToString();
  EXPECT_EQ(s->label, "");
  Tag t = MakeTag(m->id, a->id, 0, "x");
  auto added = store->AddTag(t);
  ASSERT_TRUE(added);
  EXPECT_EQ(added->notes, "");
  EXPECT_EQ(added->team, "");
}

TEST_P(TagStoreTest, BadDatabases) {
  if (IsPostgres()) {
    // No such database on the server: kNotFound naming it.
    std::string existing = NewDb();
    ASSERT_FALSE(existing.empty());
    std::string missing_uri = existing;
    missing_uri.replace(missing_uri.find("@/") + 2,
                        missing_uri.find('?') - missing_uri.find("@/") - 2, "no_such_db");
    TagStoreOptions options;
    options.path = missing_uri;
    auto missing = TagStore::Create(options);
    ASSERT_FALSE(missing);
    EXPECT_EQ(missing.error().code, ErrorCode::kNotFound) << missing.error().ToString();
    EXPECT_NE(missing.error().message.find("no_such_db"), std::string::npos);
    // A database without a tag store, opened without create: kNotFound
    // with the command that makes one; nothing is created.
    options.path = existing;
    options.create_if_missing = false;
    auto empty = TagStore::Create(options);
    ASSERT_FALSE(empty);
    EXPECT_EQ(empty.error().code, ErrorCode::kNotFound);
    EXPECT_NE(empty.error().message.find("tags init"), std::string::npos) << empty.error().message;
    EXPECT_EQ(RawQuery(existing, "SELECT to_regclass('touchline_schema') IS NULL"), "t");
    // No server at that socket: an I/O error naming the URI, with the
    // password (if any) hidden.
    options.path = "postgresql://touchline:secret@/db?host=/nonexistent/socket/dir";
    auto down = TagStore::Create(options);
    ASSERT_FALSE(down);
    EXPECT_EQ(down.error().code, ErrorCode::kIo);
    EXPECT_NE(down.error().message.find("/nonexistent/socket/dir"), std::string::npos);
    EXPECT_EQ(down.error().message.find("secret"), std::string::npos) << down.error().message;
    // A URI-looking path is never taken for a file; a SQLite path is refused
    // by the PostgreSQL backend.
    options.path = "tags.db";
    options.backend = TagStoreBackend::kPostgres;
    EXPECT_FALSE(TagStore::Create(options));
    // A database from a newer touchline is refused.
    { OpenStore(existing); }
    ASSERT_EQ(RawExec(existing, "UPDATE touchline_schema SET version = 99"), "");
    options = TagStoreOptions();
    options.path = existing;
    auto refused = TagStore::Create(options);
    ASSERT_FALSE(refused);
    EXPECT_NE(refused.error().message.find("newer"), std::string::npos) << refused.error().message;
    return;
  }
  auto dir = testing::TempDir();
  TagStoreOptions options;
  options.path = dir / "missing.db";
  options.create_if_missing = false;
  auto missing = TagStore::Create(options);
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
  EXPECT_NE(missing.error().message.find("missing.db"), std::string::npos);

  std::ofstream(dir / "junk.db") << "this is not a database, just some text padding it out......"
                                 << std::string(4096, 'x');
  options.path = dir / "junk.db";
  options.create_if_missing = true;
  auto junk = TagStore::Create(options);
  ASSERT_FALSE(junk);
  EXPECT_NE(junk.error().message.find("junk.db"), std::string::npos) << junk.error().message;

  // A database from a newer touchline (higher user_version) is refused.
  auto newer = dir / "newer.db";
  { OpenStore(newer); }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(newer.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "PRAGMA user_version=99", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  options.path = newer;
  auto refused = TagStore::Create(options);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("newer"), std::string::npos) << refused.error().message;

  options.path = "";
  EXPECT_FALSE(TagStore::Create(options));
}

TEST_P(TagStoreTest, MigratesVersionOneDatabase) {
  // A database left at schema version 1 (before roster/context) gains the
  // version-2 tables on open and keeps its tags.
  auto path = NewDb("v1.db");
  {
    auto store = OpenStore(path);
    auto m = store->AddMatch({.name = "m"});
    auto a = store->AddAnalyst("a");
    ASSERT_TRUE(store->AddTag(MakeTag(m->id, a->id, 0, "x")));
  }
  ASSERT_EQ(
      RawExec(path, std::string("DROP TABLE tag_context; DROP TABLE roster; ALTER TABLE tags DROP "
                                "COLUMN external_id; ALTER TABLE tags DROP COLUMN window_start_ms; "
                                "ALTER TABLE tags DROP COLUMN window_end_ms; DROP TABLE "
                                "match_schemas; ALTER TABLE matches DROP COLUMN home_team; ALTER "
                                "TABLE matches DROP COLUMN away_team; ") +
                        (IsPostgres() ? "UPDATE touchline_schema SET version = 1"
                                      : "PRAGMA user_version=1")),
      "");
  EXPECT_EQ(StoredVersion(path), "1");
  auto store = OpenStore(path);
  ASSERT_TRUE(store);
  EXPECT_EQ(StoredVersion(path), std::to_string(LatestVersion()));
  EXPECT_EQ(RawQuery(path, "SELECT count(*) FROM tags"), "1");
  EXPECT_TRUE(store->SetRoster(1, {{.player = "P1"}}));
}

TEST_P(TagStoreTest, KeepsTheClipWindowStampedOnPress) {
  auto db = NewDb("w.db");
  auto store = OpenStore(db);
  auto m = store->AddMatch({.name = "m"});
  auto a = store->AddAnalyst("a");
  Tag t = MakeTag(m->id, a->id, 5000, "attacking.pass");
  t.window_start_ms = 2000;
  t.window_end_ms = 8000;
  auto added = store->AddTag(t);
  ASSERT_TRUE(added) << added.error().ToString();
  auto back = store->GetTag(added->id);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->window_start_ms, 2000);
  EXPECT_EQ(back->window_end_ms, 8000);
  // A window that does not contain the tag, or half a window, is refused
  // and nothing is stored.
  Tag bad = t;
  bad.window_start_ms = 6000;
  auto r = store->AddTag(bad);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("window_start_ms"), std::string::npos) << r.error().message;
  bad = t;
  bad.window_end_ms.reset();
  EXPECT_FALSE(store->AddTag(bad));
  EXPECT_EQ(RawQuery(db, "SELECT count(*) FROM tags"), "1");
}

TEST_P(TagStoreTest, KeepsEachMatchsSchema) {
  auto store = OpenStore(NewDb("s.db"));
  auto a = store->AddMatch({.name = "a"});
  auto b = store->AddMatch({.name = "b"});
  auto none = store->GetMatchSchema(a->id);
  ASSERT_TRUE(none);
  EXPECT_FALSE(none->has_value());
  ASSERT_TRUE(store->SetMatchSchema(a->id, R"({"name": "one", "codes": []})"));
  ASSERT_TRUE(store->SetMatchSchema(a->id, R"({"name": "two", "codes": []})"));  // Replaces.
  auto got = store->GetMatchSchema(a->id);
  ASSERT_TRUE(got && got->has_value());
  EXPECT_NE((*got)->find("two"), std::string::npos);
  EXPECT_FALSE(store->GetMatchSchema(b->id)->has_value());
  // Not an object, not JSON, or no such match: refused, nothing changes.
  EXPECT_FALSE(store->SetMatchSchema(a->id, "[1, 2]"));
  EXPECT_FALSE(store->SetMatchSchema(a->id, "{not json"));
  auto missing = store->SetMatchSchema(999, R"({"codes": []})");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("999"), std::string::npos) << missing.error().message;
  EXPECT_NE(store->GetMatchSchema(a->id)->value().find("two"), std::string::npos);
}

// Child process body: exits 0 on success, 1 on failure.
[[noreturn]] void ChildAddTags(const std::string& path, const std::string& analyst, int count) {
  TagStoreOptions options;
  options.path = path;
  auto store = TagStore::Create(options);
  if (!store) _exit(1);
  auto a = (*store)->GetOrAddAnalyst(analyst);
  auto m = (*store)->FindMatch("shared");
  if (!a || !m) _exit(1);
  for (int i = 0; i < count; ++i) {
    if (!(*store)->AddTag(MakeTag(m->id, a->id, i * 10.0, "attacking.pass"))) _exit(1);
  }
  _exit(0);
}

TEST_P(TagStoreTest, TwoProcessesWriteTheSameMatchAtOnce) {
  auto path = NewDb();
  {
    auto store = OpenStore(path);
    ASSERT_TRUE(store->AddMatch({.name = "shared"}));
  }
  constexpr int kPerProcess = 150;
  pid_t p1 = fork();
  if (p1 == 0) ChildAddTags(path, "alice", kPerProcess);
  pid_t p2 = fork();
  if (p2 == 0) ChildAddTags(path, "bob", kPerProcess);
  int s1 = 0, s2 = 0;
  waitpid(p1, &s1, 0);
  waitpid(p2, &s2, 0);
  ASSERT_TRUE(WIFEXITED(s1) && WEXITSTATUS(s1) == 0) << "first writer failed";
  ASSERT_TRUE(WIFEXITED(s2) && WEXITSTATUS(s2) == 0) << "second writer failed";
  auto store = OpenStore(path);
  auto tags = store->ListTags({});
  ASSERT_TRUE(tags);
  EXPECT_EQ(tags->size(), 2u * kPerProcess);
  std::set<revision_t> revisions;
  for (const auto& t : *tags) revisions.insert(t.revision);
  EXPECT_EQ(revisions.size(), 2u * kPerProcess);  // every write got its own revision
  EXPECT_EQ(*revisions.rbegin(), static_cast<revision_t>(2 * kPerProcess));
  auto analysts = store->ListAnalysts();
  ASSERT_TRUE(analysts);
  EXPECT_EQ(analysts->size(), 2u);
  if (!IsPostgres()) EXPECT_EQ(RawQuery(path, "PRAGMA integrity_check"), "ok");
}

TEST_P(TagStoreTest, KilledMidImportLeavesNoneOrAllOfIt) {
  auto path = NewDb();
  match_id_t match_id = kInvalidMatchId;
  analyst_id_t analyst_id = kInvalidAnalystId;
  {
    auto store = OpenStore(path);
    auto m = store->AddMatch({.name = "shared"});
    auto a = store->AddAnalyst("alice");
    match_id = m->id;
    analyst_id = a->id;
    // Earlier, committed data that must survive.
    for (int i = 0; i < 5; ++i)
      ASSERT_TRUE(store->AddTag(MakeTag(m->id, a->id, i * 100.0, "earlier")));
  }
  bool killed_mid_import = false;
  // The import must still be running when the kill lands; grow it until it is.
  for (int count = 20000; count <= 320000 && !killed_mid_import; count *= 2) {
    int pipe_fds[2];
    ASSERT_EQ(pipe(pipe_fds), 0);
    pid_t child = fork();
    if (child == 0) {
      close(pipe_fds[0]);
      std::vector<Tag> batch;
      for (int i = 0; i < count; ++i) {
        batch.push_back(
            MakeTag(match_id, analyst_id, i * 40.0, "imported.n" + std::to_string(count)));
      }
      TagStoreOptions options;
      options.path = path;
      auto store = TagStore::Create(options);
      if (!store) _exit(1);
      char start = 's';
      if (write(pipe_fds[1], &start, 1) != 1) _exit(1);
      bool ok = (*store)->AddTags(batch).has_value();
      char done = ok ? 'd' : 'f';
      if (write(pipe_fds[1], &done, 1) != 1) _exit(1);
      _exit(ok ? 0 : 1);
    }
    close(pipe_fds[1]);
    char c = 0;
    ASSERT_EQ(read(pipe_fds[0], &c, 1), 1);
    ASSERT_EQ(c, 's');
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    ssize_t n = read(pipe_fds[0], &c, 1);  // 'd' when the import finished before the kill
    close(pipe_fds[0]);
    killed_mid_import = WIFSIGNALED(status) && n == 0;

    auto store = OpenStore(path);
    ASSERT_TRUE(store);
    if (!IsPostgres()) {
      EXPECT_EQ(RawQuery(path, "PRAGMA integrity_check"), "ok");
      EXPECT_EQ(RawQuery(path, "PRAGMA foreign_key_check"), "");
    }
    auto earlier = store->ListTags({.code_prefix = "earlier"});
    ASSERT_TRUE(earlier);
    EXPECT_EQ(earlier->size(), 5u);
    auto imported = store->ListTags({.code_prefix = "imported.n" + std::to_string(count)});
    ASSERT_TRUE(imported);
    if (killed_mid_import) {
      EXPECT_EQ(imported->size(), 0u) << "half an import survived a kill";
    } else {
      // Finished before the kill: all of it is there; retry bigger.
      EXPECT_EQ(imported->size(), static_cast<size_t>(count));
    }
    // Every tag has exactly its creation row in the history (no half tag).
    EXPECT_EQ(
        RawQuery(path,
                 "SELECT count(*) FROM tags t WHERE NOT EXISTS (SELECT 1 FROM tag_edits e WHERE "
                 "e.tag_id = t.id AND e.kind = 'create' AND e.revision <= t.revision)"),
        "0");
    EXPECT_EQ(
        RawQuery(path,
                 "SELECT count(*) FROM tag_edits e WHERE e.kind = 'create' AND NOT EXISTS (SELECT "
                 "1 FROM tags t WHERE t.id = e.tag_id) AND NOT EXISTS (SELECT 1 FROM tag_edits d "
                 "WHERE d.tag_id = e.tag_id AND d.kind = 'delete')"),
        "0");
  }
  EXPECT_TRUE(killed_mid_import) << "could not kill the import while it was running";
  // The store is writable after the crash.
  auto store = OpenStore(path);
  EXPECT_TRUE(store->AddTag(MakeTag(match_id, analyst_id, 1, "after")));
}

// Fills a store with one of everything: two matches (teams, fps), analysts,
// an ended session, tags with every field, an update, a deletion, a roster,
// a match schema and merged context.
void FillStore(TagStore& store) {
  auto m1 = store.AddMatch({.name = "home v away",
                            .video_path = "a.mp4",
                            .fps_hint = 29.97,
                            .home_team = "Home",
                            .away_team = "Away"});
  auto m2 = store.AddMatch({.name = "cup"});
  auto alice = store.AddAnalyst("alice");
  auto bob = store.GetOrAddAnalyst("bob");
  ASSERT_TRUE(m1 && m2 && alice && bob);
  auto s = store.StartSession(m1->id, alice->id, "live");
  ASSERT_TRUE(s);
  ASSERT_TRUE(store.EndSession(s->id));
  Tag t = MakeTag(m1->id, alice->id, 1234.5, "attacking.pass.cross");
  t.session_id = s->id;
  t.qualifiers = {{"outcome", "complete"}, {"quote", "it's \"fine\" \u00e9"}};
  t.players = {"H7", "H9"};
  t.team = "A";
  t.x_m = 0.1;  // Not exact in binary: must survive the text round trip.
  t.y_m = 68.0 / 3.0;
  t.notes = "line one\nline two";
  t.external_id = "SC-1";
  t.window_start_ms = 1000;
  t.window_end_ms = 4000.25;
  auto ids =
      store.AddTags({t, MakeTag(m1->id, bob->id, 5000, "defending.tackle"),
                     MakeTag(m2->id, bob->id, 10, "shot"), MakeTag(m2->id, bob->id, 20, "x")});
  ASSERT_TRUE(ids) << ids.error().ToString();
  auto first = store.GetTag((*ids)[0]);
  ASSERT_TRUE(first);
  Tag edited = *first;
  edited.notes = "edited";
  ASSERT_TRUE(store.UpdateTag(edited, bob->id));
  ASSERT_TRUE(store.DeleteTag((*ids)[3], alice->id));  // The highest id: only in the history now.
  ASSERT_TRUE(store.SetRoster(m1->id, {{.player = "H7",
                                        .name = "Seven",
                                        .team = "A",
                                        .role = "W",
                                        .shirt_number = 7,
                                        .track_id = 3},
                                       {.player = "H9", .team = "A"}}));
  ASSERT_TRUE(store.SetMatchSchema(m1->id, R"({"name": "club", "codes": []})"));
  TagContext c;
  c.tag_id = (*ids)[0];
  c.frame = 31;
  c.tracking_time_ms = 1240.04;
  c.direction = "nearest";
  c.positions = {{3, "H7", "A", Role::kPlayer, 52.5, 34}};
  ASSERT_TRUE(store.PutContexts({c}));
}

// tags migrate, SQLite -> PostgreSQL -> SQLite: every row comes back equal
// (ids, timestamps, revisions, history, schemas, roster, context), the
// copies keep working (new ids and revisions continue after the copied
// ones, never reusing a deleted tag's id), and a non-empty target is
// refused with nothing written.
TEST(TagStoreMigrate, SqliteToPostgresAndBackKeepsEverything) {
  auto dir = testing::TempDir();
  const std::string sqlite_a = (dir / "a.db").string();
  const std::string sqlite_b = (dir / "b.db").string();
  const std::string pg = testing::NewPostgresDatabase();
  ASSERT_FALSE(pg.empty());
  TagStoreDump original;
  {
    auto store = OpenStore(sqlite_a);
    ASSERT_TRUE(store);
    FillStore(*store);
    auto d = store->Dump();
    ASSERT_TRUE(d);
    original = *d;
  }
  ASSERT_EQ(original.matches.size(), 2u);
  ASSERT_EQ(original.tags.size(), 3u);
  ASSERT_EQ(original.edits.size(), 6u);  // 4 creates, 1 update, 1 delete

  auto there = RunMigrate(sqlite_a, pg);
  ASSERT_TRUE(there) << there.error().ToString();
  EXPECT_EQ((*there)["tags"], 3);
  EXPECT_EQ((*there)["edits"], 6);
  EXPECT_EQ((*there)["schemas"], 1);
  EXPECT_EQ((*there)["contexts"], 1);
  EXPECT_EQ((*there)["to_backend"], "postgresql");
  auto back = RunMigrate(pg, sqlite_b);
  ASSERT_TRUE(back) << back.error().ToString();
  for (const std::string& db : {pg, sqlite_b}) {
    auto store = OpenStore(db);
    ASSERT_TRUE(store);
    auto d = store->Dump();
    ASSERT_TRUE(d);
    EXPECT_EQ(ToJson(*d), ToJson(original)) << db;
    // The copy is a working store: the next tag gets a new id above the
    // deleted one, and the next revision follows the copied history.
    auto m = store->FindMatch("cup");
    auto a = store->FindAnalyst("alice");
    ASSERT_TRUE(m && a);
    auto added = store->AddTag(MakeTag(m->id, a->id, 30, "new"));
    ASSERT_TRUE(added) << added.error().ToString();
    EXPECT_GT(added->id, original.edits.back().tag_id) << db;
    EXPECT_EQ(added->revision, 7) << db;
    auto m3 = store->AddMatch({.name = "third"});
    ASSERT_TRUE(m3) << m3.error().ToString();
    EXPECT_EQ(m3->id, 3) << db;
  }
  // A target that already holds data is refused and left as it was.
  auto again = RunMigrate(sqlite_a, pg);
  ASSERT_FALSE(again);
  EXPECT_EQ(again.error().code, ErrorCode::kFailedPrecondition);
  EXPECT_NE(again.error().message.find("not empty"), std::string::npos) << again.error().message;
  EXPECT_EQ(RawQuery(pg, "SELECT count(*) FROM tags"), "4");
  // Bad arguments: a missing source names it; the same store twice.
  auto missing = RunMigrate((dir / "missing.db").string(), (dir / "c.db").string());
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
  EXPECT_FALSE(std::filesystem::exists(dir / "c.db"));
  EXPECT_FALSE(RunMigrate(sqlite_a, sqlite_a));
}

// The same through the command line: `tags add` into SQLite, `tags migrate`
// to PostgreSQL, `tags add` and `tags list --db postgresql://...` there,
// and `tags migrate` back into a new SQLite file, which lists the same.
TEST(TagStoreMigrate, CommandLineBothWays) {
  auto dir = testing::TempDir();
  const std::string pg = testing::NewPostgresDatabase();
  ASSERT_FALSE(pg.empty());
  const std::string a = (dir / "a.db").string(), b = (dir / "b.db").string();
  auto q = [](const std::string& s) { return "'" + s + "'"; };
  ASSERT_EQ(testing::RunTouchline("tags init --db " + q(a)).exit_code, 0);
  for (const char* code : {"attacking.pass", "attacking.shot"}) {
    auto added =
        testing::RunTouchline("tags add --db " + q(a) + " --match derby --analyst alice --code " +
                              code + " --start-s 12.5 --player H7 --qualifier outcome=complete");
    ASSERT_EQ(added.exit_code, 0) << added.err;
  }
  auto there = testing::RunTouchline("tags migrate --from " + q(a) + " --to " + q(pg));
  ASSERT_EQ(there.exit_code, 0) << there.err;
  Json counts = ParseJson(there.out).value_or(Json());
  EXPECT_EQ(counts["tags"], 2) << there.out;
  EXPECT_EQ(counts["edits"], 2);
  EXPECT_EQ(counts["matches"], 1);
  auto more =
      testing::RunTouchline("tags add --db " + q(pg) +
                            " --match derby --analyst bob --code defending.tackle --start-s 30");
  ASSERT_EQ(more.exit_code, 0) << more.err;
  auto listed_pg = testing::RunTouchline("tags list --db " + q(pg));
  ASSERT_EQ(listed_pg.exit_code, 0) << listed_pg.err;
  EXPECT_NE(listed_pg.out.find("defending.tackle"), std::string::npos) << listed_pg.out;
  auto back = testing::RunTouchline("tags migrate --from " + q(pg) + " --to " + q(b));
  ASSERT_EQ(back.exit_code, 0) << back.err;
  EXPECT_EQ(ParseJson(back.out).value_or(Json())["tags"], 3);
  auto listed_b = testing::RunTouchline("tags list --db " + q(b));
  ASSERT_EQ(listed_b.exit_code, 0) << listed_b.err;
  EXPECT_EQ(listed_b.out, listed_pg.out);
  // Into a store that has data: refused, exit 1, nothing changes.
  auto refused = testing::RunTouchline("tags migrate --from " + q(a) + " --to " + q(b));
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("not empty"), std::string::npos) << refused.err;
  EXPECT_EQ(testing::RunTouchline("tags list --db " + q(b)).out, listed_pg.out);
  // An uninitialised PostgreSQL database is not created by a read command.
  const std::string empty = testing::NewPostgresDatabase();
  auto none = testing::RunTouchline("tags list --db " + q(empty));
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_NE(none.err.find("tags init"), std::string::npos) << none.err;
}

// Two store objects (two processes' worth of connections) on one
// PostgreSQL database see each other's writes; a stale revision loses.
TEST(TagStorePostgres, TwoConnectionsSeeEachOthersTagsAndConflicts) {
  const std::string pg = testing::NewPostgresDatabase();
  ASSERT_FALSE(pg.empty());
  auto one = OpenStore(pg);
  auto two = OpenStore(pg);
  ASSERT_TRUE(one && two);
  auto m = one->AddMatch({.name = "m"});
  auto a = one->AddAnalyst("a");
  ASSERT_TRUE(m && a);
  auto t = one->AddTag(MakeTag(m->id, a->id, 0, "shot"));
  ASSERT_TRUE(t);
  auto seen = two->ChangesSince(0, m->id);
  ASSERT_TRUE(seen);
  ASSERT_EQ(seen->changed.size(), 1u);
  EXPECT_EQ(seen->changed[0].id, t->id);
  Tag e1 = *t;
  e1.notes = "from two";
  ASSERT_TRUE(two->UpdateTagIfRevision(e1, t->revision, a->id));
  Tag e2 = *t;
  e2.notes = "stale from one";
  auto stale = one->UpdateTagIfRevision(e2, t->revision, a->id);
  ASSERT_FALSE(stale);
  EXPECT_EQ(stale.error().code, ErrorCode::kFailedPrecondition);
  EXPECT_EQ(one->GetTag(t->id)->notes, "from two");
}

}  // namespace
}  // namespace touchline::tagging
