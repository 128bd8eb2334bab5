// Tests of the SQLite tag store: CRUD, edit history, revisions and polling,
// filters, migrations, bad files, and the two guarantees of doc/database.md:
// a process killed mid-import leaves either none or all of that import's tags
// (and earlier data intact), and two processes writing at once both succeed.
#include "touchline/tagging/tag_store.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <set>
#include <thread>

#include "touchline/tagging/internal/sqlite_tag_store.h"
#include "touchline/testing/test_data.h"

namespace touchline::tagging {
namespace {

std::unique_ptr<TagStore> OpenStore(const std::filesystem::path& path) {
  TagStoreOptions options;
  options.path = path;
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

// Runs a scalar SQL query through a separate raw connection.
std::string RawQuery(const std::filesystem::path& path, const std::string& sql) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* st = nullptr;
  std::string out = "<error>";
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) == SQLITE_OK) {
    int rc = sqlite3_step(st);
    if (rc == SQLITE_ROW) {
      const unsigned char* t = sqlite3_column_text(st, 0);
      out = t ? reinterpret_cast<const char*>(t) : "";
    } else if (rc == SQLITE_DONE) {
      out = "";  // no rows
    }
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return out;
}

TEST(TagStore, NominalCrudAndHistory) {
  auto dir = testing::TempDir();
  auto store = OpenStore(dir / "tags.db");
  ASSERT_TRUE(store);
  EXPECT_EQ(store->SchemaVersion(), internal::LatestSqliteSchemaVersion());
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

TEST(TagStore, HistoryIsAppendOnlyAtTheDatabaseLevel) {
  auto dir = testing::TempDir();
  auto path = dir / "tags.db";
  {
    auto store = OpenStore(path);
    auto m = store->AddMatch({.name = "m"});
    auto a = store->AddAnalyst("a");
    ASSERT_TRUE(store->AddTag(MakeTag(m->id, a->id, 0, "x")));
  }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  EXPECT_NE(sqlite3_exec(db, "DELETE FROM tag_edits", nullptr, nullptr, &err), SQLITE_OK);
  ASSERT_NE(err, nullptr);
  EXPECT_NE(std::string(err).find("append-only"), std::string::npos) << err;
  sqlite3_free(err);
  EXPECT_NE(sqlite3_exec(db, "UPDATE tag_edits SET kind = 'update'", nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
}

TEST(TagStore, ChangesSinceReportsNewUpdatedAndDeletedTags) {
  auto dir = testing::TempDir();
  auto store = OpenStore(dir / "tags.db");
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

TEST(TagStore, FilterByAnalystTimeAndCodePrefix) {
  auto dir = testing::TempDir();
  auto store = OpenStore(dir / "tags.db");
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

TEST(TagStore, RosterAndContextRoundTrip) {
  auto dir = testing::TempDir();
  auto store = OpenStore(dir / "tags.db");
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

TEST(TagStore, ReopenKeepsDataAndSetsPragmas) {
  auto dir = testing::TempDir();
  auto path = dir / "tags.db";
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
  EXPECT_EQ(RawQuery(path, "PRAGMA user_version"),
            std::to_string(internal::LatestSqliteSchemaVersion()));
  EXPECT_EQ(RawQuery(path, "PRAGMA journal_mode"), "wal");
}

TEST(TagStore, InvalidInput) {
  auto dir = testing::TempDir();
  auto store = OpenStore(dir / "tags.db");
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
  EXPECT_NE(orphan.error().message.find("FOREIGN KEY"), std::string::npos)
      << orphan.error().message;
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

TEST(TagStore, DegenerateEmptyTextsStayEmptyNotNull) {
  auto dir = testing::TempDir();
  auto store = OpenStore(dir / "tags.db");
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

TEST(TagStore, BadDatabaseFiles) {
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

TEST(TagStore, MigratesVersionOneDatabase) {
  // A database left at schema version 1 (before roster/context) gains the
  // version-2 tables on open and keeps its tags.
  auto dir = testing::TempDir();
  auto path = dir / "v1.db";
  {
    auto store = OpenStore(path);
    auto m = store->AddMatch({.name = "m"});
    auto a = store->AddAnalyst("a");
    ASSERT_TRUE(store->AddTag(MakeTag(m->id, a->id, 0, "x")));
  }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(
      sqlite3_exec(
          db,
          "DROP TABLE tag_context; DROP TABLE roster; ALTER TABLE tags DROP COLUMN external_id; "
          "ALTER TABLE tags DROP COLUMN window_start_ms; ALTER TABLE tags DROP COLUMN window_end_ms; "
          "DROP TABLE match_schemas; "
          "ALTER TABLE matches DROP COLUMN home_team; ALTER TABLE matches DROP COLUMN away_team; "
          "PRAGMA user_version=1",
          nullptr, nullptr, nullptr),
      SQLITE_OK);
  sqlite3_close(db);
  auto store = OpenStore(path);
  ASSERT_TRUE(store);
  EXPECT_EQ(RawQuery(path, "PRAGMA user_version"),
            std::to_string(internal::LatestSqliteSchemaVersion()));
  EXPECT_EQ(RawQuery(path, "SELECT count(*) FROM tags"), "1");
  EXPECT_TRUE(store->SetRoster(1, {{.player = "P1"}}));
}

TEST(TagStore, KeepsTheClipWindowStampedOnPress) {
  auto dir = testing::TempDir();
  auto store = OpenStore(dir / "w.db");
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
  EXPECT_EQ(RawQuery(dir / "w.db", "SELECT count(*) FROM tags"), "1");
}

TEST(TagStore, KeepsEachMatchsSchema) {
  auto dir = testing::TempDir();
  auto store = OpenStore(dir / "s.db");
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
[[noreturn]] void ChildAddTags(const std::filesystem::path& path, const std::string& analyst,
                               int count) {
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

TEST(TagStore, TwoProcessesWriteTheSameMatchAtOnce) {
  auto dir = testing::TempDir();
  auto path = dir / "tags.db";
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
  EXPECT_EQ(RawQuery(path, "PRAGMA integrity_check"), "ok");
}

TEST(TagStore, KilledMidImportLeavesNoneOrAllOfIt) {
  auto dir = testing::TempDir();
  auto path = dir / "tags.db";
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
    EXPECT_EQ(RawQuery(path, "PRAGMA integrity_check"), "ok");
    EXPECT_EQ(RawQuery(path, "PRAGMA foreign_key_check"), "");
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

}  // namespace
}  // namespace touchline::tagging
