// The tag store under SIGKILL: three writer processes add and edit tags in
// one SQLite database at once and report each write on a pipe only after the
// store call returned (what the HTTP API acknowledges with 201/200); all of
// them are killed at once mid-stream. The reopened store must pass SQLite's
// integrity check and hold every acknowledged write.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <map>
#include <vector>

#include "touchline/tagging/internal/sqlite_db.h"
#include "touchline/tagging/tag_store.h"
#include "touchline/testing/test_data.h"

namespace touchline::tagging {
namespace {

// One acknowledged write, written to the pipe in one write() (atomic below
// PIPE_BUF, so a kill never leaves half a record).
struct Ack {
  char kind;    // 'a': tag added; 'u': tag edited.
  int index;    // The writer's running number of the write.
  tag_id_t id;  // The tag written.
};

std::string ExternalId(int writer, int index) {
  return "w" + std::to_string(writer) + "-" + std::to_string(index);
}

// Child: adds tags and edits every third one's notes until killed.
[[noreturn]] void Writer(const std::filesystem::path& path, int writer, int ack_fd) {
  TagStoreOptions options;
  options.path = path;
  auto store = TagStore::Create(options);
  if (!store) _exit(10);
  auto analyst = (*store)->GetOrAddAnalyst("writer" + std::to_string(writer));
  auto match = (*store)->FindMatch("shared");
  if (!analyst || !match) _exit(11);
  for (int i = 0;; ++i) {
    Tag tag;
    tag.match_id = match->id;
    tag.analyst_id = analyst->id;
    tag.start_ms = i * 40.0;
    tag.end_ms = tag.start_ms;
    tag.code = "attacking.pass";
    tag.qualifiers = {{"outcome", "complete"}};
    tag.players = {"A" + std::to_string(writer)};
    tag.external_id = ExternalId(writer, i);
    auto added = (*store)->AddTag(tag);
    if (!added) _exit(12);
    Ack ack{'a', i, added->id};
    if (write(ack_fd, &ack, sizeof ack) != sizeof ack) _exit(13);
    if (i % 3 == 2) {
      Tag edited = *added;
      edited.notes = "edit " + std::to_string(i);
      auto updated = (*store)->UpdateTag(edited, analyst->id);
      if (!updated) _exit(14);
      Ack edit_ack{'u', i, updated->id};
      if (write(ack_fd, &edit_ack, sizeof edit_ack) != sizeof edit_ack) _exit(15);
    }
  }
}

std::string RawQuery(const std::filesystem::path& path, const std::string& sql) {
  auto db = internal::SqliteDb::Open(path.string(), false, 10000);
  if (!db) return "open failed: " + db.error().message;
  auto stmt = db->Prepare(sql);
  if (!stmt) return "prepare failed: " + stmt.error().message;
  std::string out;
  while (true) {
    auto row = stmt->Step();
    if (!row) return "step failed: " + row.error().message;
    if (!*row) break;
    if (!out.empty()) out += "\n";
    out += stmt->ColumnText(0);
  }
  return out;
}

TEST(TagStoreKill, ConcurrentWritersKilledLoseNothingAcknowledged) {
  const auto path = testing::TempDir() / "tags.db";
  {
    TagStoreOptions options;
    options.path = path;
    auto store = TagStore::Create(options);
    ASSERT_TRUE(store) << store.error().ToString();
    ASSERT_TRUE((*store)->AddMatch({.name = "shared"}));
  }
  constexpr int kWriters = 3;
  constexpr int kMinAddsBeforeKill = 8;
  std::vector<pid_t> pids;
  std::vector<int> fds;
  for (int w = 0; w < kWriters; ++w) {
    int p[2];
    ASSERT_EQ(pipe(p), 0);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      close(p[0]);
      Writer(path, w, p[1]);
    }
    close(p[1]);
    pids.push_back(pid);
    fds.push_back(p[0]);
  }
  // Acknowledged writes per writer: added tag id by index, last edit per tag.
  std::vector<std::map<int, tag_id_t>> added(kWriters);
  std::vector<std::map<tag_id_t, int>> edited(kWriters);
  const auto read_ack = [&](int w) {
    Ack ack{};
    const ssize_t n = read(fds[w], &ack, sizeof ack);
    if (n == 0) return false;
    EXPECT_EQ(n, static_cast<ssize_t>(sizeof ack)) << "half an acknowledgement";
    if (n != sizeof ack) return false;
    if (ack.kind == 'a') added[w][ack.index] = ack.id;
    if (ack.kind == 'u') edited[w][ack.id] = ack.index;
    return true;
  };
  // Let every writer get well into its stream, then kill them all at once.
  for (int w = 0; w < kWriters; ++w) {
    while (added[w].size() < static_cast<size_t>(kMinAddsBeforeKill)) {
      ASSERT_TRUE(read_ack(w)) << "writer " << w << " stopped before the kill";
    }
  }
  for (pid_t pid : pids) kill(pid, SIGKILL);
  for (int w = 0; w < kWriters; ++w) {
    int status = 0;
    ASSERT_EQ(waitpid(pids[w], &status, 0), pids[w]);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
        << "writer " << w << " ended before the kill (exit " << WEXITSTATUS(status) << ")";
    while (read_ack(w)) {
    }
    close(fds[w]);
  }

  EXPECT_EQ(RawQuery(path, "PRAGMA integrity_check"), "ok");
  EXPECT_EQ(RawQuery(path, "PRAGMA foreign_key_check"), "");
  TagStoreOptions options;
  options.path = path;
  options.create_if_missing = false;
  auto store = TagStore::Create(options);
  ASSERT_TRUE(store) << store.error().ToString();
  auto tags = (*store)->ListTags({});
  ASSERT_TRUE(tags) << tags.error().ToString();
  std::map<tag_id_t, Tag> by_id;
  for (const Tag& t : *tags) by_id[t.id] = t;
  size_t acknowledged = 0;
  for (int w = 0; w < kWriters; ++w) {
    for (const auto& [index, id] : added[w]) {
      ++acknowledged;
      auto it = by_id.find(id);
      ASSERT_NE(it, by_id.end()) << "acknowledged tag " << ExternalId(w, index) << " (id " << id
                                 << ") is lost";
      EXPECT_EQ(it->second.external_id, ExternalId(w, index));
      EXPECT_EQ(it->second.players, std::vector<std::string>{"A" + std::to_string(w)});
    }
    for (const auto& [id, index] : edited[w]) {
      EXPECT_EQ(by_id.at(id).notes, "edit " + std::to_string(index))
          << "acknowledged edit of tag " << id << " is lost";
    }
    // A write the kill cut off between commit and acknowledgement may be
    // stored; nothing else beyond what was acknowledged.
    size_t stored = 0;
    for (const Tag& t : *tags) stored += t.external_id.starts_with("w" + std::to_string(w) + "-");
    EXPECT_GE(stored, added[w].size());
    EXPECT_LE(stored, added[w].size() + 1) << "writer " << w;
  }
  EXPECT_GE(acknowledged, static_cast<size_t>(kWriters * kMinAddsBeforeKill));
  // Every stored tag has its creation in the history, and the store takes
  // new writes after the crash.
  EXPECT_EQ(RawQuery(path,
                     "SELECT count(*) FROM tags t WHERE NOT EXISTS (SELECT 1 FROM tag_edits e "
                     "WHERE e.tag_id = t.id AND e.kind = 'create')"),
            "0");
  auto analyst = (*store)->GetOrAddAnalyst("after");
  ASSERT_TRUE(analyst);
  Tag tag;
  tag.match_id = by_id.begin()->second.match_id;
  tag.analyst_id = analyst->id;
  tag.code = "attacking.shot";
  EXPECT_TRUE((*store)->AddTag(tag));
}

}  // namespace
}  // namespace touchline::tagging
