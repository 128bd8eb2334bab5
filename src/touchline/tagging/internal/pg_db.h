// Thin RAII wrapper over libpq (PostgreSQL's C client) for the tag store:
// connection, parameterised queries in text format, transactions. Every
// libpq error becomes an Error value here, named by the database (with any
// password removed) and the SQLSTATE mapped to an ErrorCode; nothing above
// this file sees a PGresult.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "touchline/util/status.h"

struct pg_conn;
struct pg_result;

namespace touchline::tagging::internal {

// A query parameter in PostgreSQL's text form; nullopt is SQL NULL.
using PgParam = std::optional<std::string>;
PgParam PgInt(std::int64_t v);
PgParam PgDouble(double v);
PgParam PgOptionalDouble(const std::optional<double>& v);
PgParam PgIdOrNull(std::int64_t id, std::int64_t invalid);
PgParam PgText(std::string_view v);

// The rows of one query (text format). Not copyable; movable.
class PgResult {
 public:
  PgResult() = default;
  explicit PgResult(pg_result* res) : res_(res) {}
  PgResult(PgResult&& other) noexcept;
  PgResult& operator=(PgResult&& other) noexcept;
  PgResult(const PgResult&) = delete;
  PgResult& operator=(const PgResult&) = delete;
  ~PgResult();

  int Rows() const;
  bool IsNull(int row, int col) const;
  std::string Text(int row, int col) const;
  std::int64_t Int(int row, int col) const;
  double Double(int row, int col) const;
  std::optional<double> OptionalDouble(int row, int col) const;
  // Rows changed by an INSERT/UPDATE/DELETE.
  std::int64_t Affected() const;

 private:
  pg_result* res_ = nullptr;
};

// One connection. Not copyable; movable.
class PgDb {
 public:
  // Connects to `uri` (postgresql://...). A missing database is kNotFound,
  // an unreachable server kIo; both name the redacted URI.
  static Result<PgDb> Connect(const std::string& uri);
  PgDb() = default;
  PgDb(PgDb&& other) noexcept;
  PgDb& operator=(PgDb&& other) noexcept;
  PgDb(const PgDb&) = delete;
  PgDb& operator=(const PgDb&) = delete;
  ~PgDb();

  // Runs one or more statements without parameters or results.
  Status Exec(std::string_view sql);
  // Runs one statement with $1.. parameters.
  Result<PgResult> Query(std::string_view sql, const std::vector<PgParam>& params = {});
  Result<std::int64_t> QueryInt(std::string_view sql, const std::vector<PgParam>& params = {});
  // The URI without its password, for messages.
  const std::string& name() const { return name_; }

 private:
  pg_conn* conn_ = nullptr;
  std::string name_;
};

// The URI with any password (user:secret@ or password=...) replaced by "***".
std::string RedactPostgresUri(std::string_view uri);

// BEGIN ... COMMIT; rolls back when destroyed uncommitted. A write
// transaction takes the store's writer lock (a transaction-level advisory
// lock), so writers are serialised as with SQLite and revisions increase in
// commit order. A snapshot transaction reads one consistent snapshot
// (REPEATABLE READ, read only).
class PgTransaction {
 public:
  enum class Kind { kWrite, kSnapshot };
  static Result<PgTransaction> Begin(PgDb* db, Kind kind);
  PgTransaction(PgTransaction&& other) noexcept;
  PgTransaction& operator=(PgTransaction&&) = delete;
  PgTransaction(const PgTransaction&) = delete;
  ~PgTransaction();
  Status Commit();

 private:
  explicit PgTransaction(PgDb* db) : db_(db) {}
  PgDb* db_ = nullptr;
};

// Key of the advisory lock that serialises writers and migrations.
inline constexpr std::int64_t kPgWriterLockKey = 0x746c746167730001;  // "tltags" + 1

}  // namespace touchline::tagging::internal
