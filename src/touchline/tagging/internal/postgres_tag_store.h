// PostgreSQL implementation of TagStore over libpq (schema, migrations and
// guarantees in doc/database.md, "PostgreSQL").
#pragma once

#include <memory>
#include <string_view>
#include <vector>

#include "touchline/tagging/internal/pg_db.h"
#include "touchline/tagging/tag_store.h"

namespace touchline::tagging::internal {

// The numbered PostgreSQL migrations (the same meaning, one for one, as the
// SQLite ones: migration i brings the schema from version i-1 to i).
const std::vector<std::string_view>& PostgresMigrations();
int LatestPostgresSchemaVersion();

class PostgresTagStore final : public TagStore {
 public:
  static Result<std::unique_ptr<PostgresTagStore>> Open(const TagStoreOptions& options);

  int SchemaVersion() const override { return schema_version_; }
  Result<revision_t> CurrentRevision() override;

  Result<Match> AddMatch(const Match& match) override;
  Result<Match> GetMatch(match_id_t id) override;
  Result<Match> FindMatch(std::string_view name) override;
  Result<std::vector<Match>> ListMatches() override;
  Result<Match> UpdateMatch(const Match& match) override;

  Result<Analyst> AddAnalyst(std::string_view name) override;
  Result<Analyst> FindAnalyst(std::string_view name) override;
  Result<Analyst> GetOrAddAnalyst(std::string_view name) override;
  Result<std::vector<Analyst>> ListAnalysts() override;

  Result<Session> StartSession(match_id_t match_id, analyst_id_t analyst_id,
                               std::string_view label) override;
  Status EndSession(session_id_t id) override;
  Result<std::vector<Session>> ListSessions(match_id_t match_id) override;

  Result<Tag> AddTag(const Tag& tag) override;
  Result<std::vector<tag_id_t>> AddTags(const std::vector<Tag>& tags) override;
  Result<Tag> GetTag(tag_id_t id) override;
  Result<Tag> UpdateTag(const Tag& tag, analyst_id_t editor_id) override;
  Result<Tag> UpdateTagIfRevision(const Tag& tag, revision_t expected_revision,
                                  analyst_id_t editor_id) override;
  Status DeleteTag(tag_id_t id, analyst_id_t editor_id) override;
  Result<std::vector<Tag>> ListTags(const TagFilter& filter) override;
  Result<std::vector<TagEdit>> TagHistory(tag_id_t id) override;
  Result<TagChanges> ChangesSince(revision_t since, std::optional<match_id_t> match_id) override;

  Status SetRoster(match_id_t match_id, const std::vector<RosterEntry>& entries) override;
  Result<std::vector<RosterEntry>> ListRoster(match_id_t match_id) override;
  Status SetMatchSchema(match_id_t match_id, const std::string& schema_json) override;
  Result<std::optional<std::string>> GetMatchSchema(match_id_t match_id) override;

  Status PutContexts(const std::vector<TagContext>& contexts) override;
  Result<std::optional<TagContext>> GetContext(tag_id_t tag_id) override;

  Result<TagStoreDump> Dump() override;
  Status Restore(const TagStoreDump& dump) override;

 private:
  explicit PostgresTagStore(PgDb db) : db_(std::move(db)) {}
  Status Migrate(bool create);
  Result<Tag> UpdateTagChecked(const Tag& tag, std::optional<revision_t> expected,
                               analyst_id_t editor_id);
  // Inserts one tag with revision `revision` and its history row, inside
  // the caller's write transaction.
  Result<tag_id_t> InsertTagLocked(const Tag& tag, const std::string& now, revision_t revision);
  Status AppendEdit(revision_t revision, tag_id_t tag_id, match_id_t match_id, EditKind kind,
                    analyst_id_t editor_id, const std::string& at, const std::string& before,
                    const std::string& after);
  Result<std::vector<Tag>> QueryTags(const std::string& where_sql,
                                     const std::vector<PgParam>& params);
  Result<std::vector<TagEdit>> QueryEdits(const std::string& where_sql,
                                          const std::vector<PgParam>& params);

  PgDb db_;
  int schema_version_ = 0;
};

}  // namespace touchline::tagging::internal
