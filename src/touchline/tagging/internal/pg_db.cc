#include "touchline/tagging/internal/pg_db.h"

#include <fmt/format.h>
#include <libpq-fe.h>

#include <charconv>
#include <utility>

namespace touchline::tagging::internal {

namespace {

// SQLSTATE classes (PostgreSQL manual, appendix A) to our codes.
ErrorCode CodeForSqlState(std::string_view state) {
  if (state == "3D000" || state == "42P01") return ErrorCode::kNotFound;  // no database / table
  if (state.starts_with("23") || state.starts_with("22") || state == "P0001")
    return ErrorCode::kInvalidArgument;  // constraint, bad data, our RAISE
  if (state.starts_with("08") || state.starts_with("40") || state.starts_with("53") ||
      state.starts_with("57") || state == "55P03")  // connection, rollback, resources, lock timeout
    return ErrorCode::kIo;
  if (state.starts_with("28")) return ErrorCode::kFailedPrecondition;  // authorisation
  return ErrorCode::kInternal;
}

std::string TrimMessage(const char* msg) {
  std::string s = msg ? msg : "";
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

void IgnoreNotice(void*, const char*) {}

}  // namespace

PgParam PgInt(std::int64_t v) { return std::to_string(v); }
PgParam PgDouble(double v) { return fmt::format("{}", v); }
PgParam PgOptionalDouble(const std::optional<double>& v) { return v ? PgDouble(*v) : PgParam(); }
PgParam PgIdOrNull(std::int64_t id, std::int64_t invalid) {
  return id == invalid ? PgParam() : PgInt(id);
}
PgParam PgText(std::string_view v) { return std::string(v); }

std::string RedactPostgresUri(std::string_view uri) {
  std::string s(uri);
  // user:password@host
  auto scheme = s.find("://");
  if (scheme != std::string::npos) {
    auto at = s.find('@', scheme + 3);
    auto slash = s.find('/', scheme + 3);
    if (at != std::string::npos && (slash == std::string::npos || at < slash)) {
      auto colon = s.find(':', scheme + 3);
      if (colon != std::string::npos && colon < at) s.replace(colon + 1, at - colon - 1, "***");
    }
  }
  // ...?password=secret&...
  auto pw = s.find("password=");
  if (pw != std::string::npos) {
    auto end = s.find('&', pw);
    s.replace(pw + 9, (end == std::string::npos ? s.size() : end) - pw - 9, "***");
  }
  return s;
}

PgResult::PgResult(PgResult&& other) noexcept : res_(std::exchange(other.res_, nullptr)) {}
PgResult& PgResult::operator=(PgResult&& other) noexcept {
  if (this != &other) {
    if (res_) PQclear(res_);
    res_ = std::exchange(other.res_, nullptr);
  }
  return *this;
}
PgResult::~PgResult() {
  if (res_) PQclear(res_);
}
int PgResult::Rows() const { return res_ ? PQntuples(res_) : 0; }
bool PgResult::IsNull(int row, int col) const { return PQgetisnull(res_, row, col) != 0; }
std::string PgResult::Text(int row, int col) const {
  if (IsNull(row, col)) return "";
  return std::string(PQgetvalue(res_, row, col), static_cast<size_t>(PQgetlength(res_, row, col)));
}
std::int64_t PgResult::Int(int row, int col) const {
  const char* v = PQgetvalue(res_, row, col);
  std::int64_t out = 0;
  std::from_chars(v, v + PQgetlength(res_, row, col), out);
  return out;
}
double PgResult::Double(int row, int col) const {
  const char* v = PQgetvalue(res_, row, col);
  double out = 0;
  std::from_chars(v, v + PQgetlength(res_, row, col), out);
  return out;
}
std::optional<double> PgResult::OptionalDouble(int row, int col) const {
  if (IsNull(row, col)) return std::nullopt;
  return Double(row, col);
}
std::int64_t PgResult::Affected() const {
  const char* n = res_ ? PQcmdTuples(res_) : "";
  std::int64_t out = 0;
  std::from_chars(n, n + std::char_traits<char>::length(n), out);
  return out;
}

Result<PgDb> PgDb::Connect(const std::string& uri) {
  PgDb db;
  db.name_ = RedactPostgresUri(uri);
  // connect_timeout first so that the URI may override it; the URI is
  // expanded from "dbname".
  const char* keys[] = {"connect_timeout", "application_name", "dbname", nullptr};
  const char* values[] = {"10", "touchline", uri.c_str(), nullptr};
  db.conn_ = PQconnectdbParams(keys, values, /*expand_dbname=*/1);
  if (!db.conn_) return IoError(db.name_ + ": cannot connect (out of memory)");
  if (PQstatus(db.conn_) != CONNECTION_OK) {
    std::string msg = TrimMessage(PQerrorMessage(db.conn_));
    ErrorCode code = ErrorCode::kIo;
    if (msg.find("does not exist") != std::string::npos &&
        msg.find("database") != std::string::npos)
      code = ErrorCode::kNotFound;
    else if (msg.find("invalid") != std::string::npos && msg.find("URI") != std::string::npos)
      code = ErrorCode::kInvalidArgument;
    return MakeError(
        code, fmt::format("{}: cannot connect to the PostgreSQL tag store: {}", db.name_, msg));
  }
  PQsetNoticeProcessor(db.conn_, IgnoreNotice, nullptr);
  return db;
}

PgDb::PgDb(PgDb&& other) noexcept
    : conn_(std::exchange(other.conn_, nullptr)), name_(std::move(other.name_)) {}
PgDb& PgDb::operator=(PgDb&& other) noexcept {
  if (this != &other) {
    if (conn_) PQfinish(conn_);
    conn_ = std::exchange(other.conn_, nullptr);
    name_ = std::move(other.name_);
  }
  return *this;
}
PgDb::~PgDb() {
  if (conn_) PQfinish(conn_);
}

Status PgDb::Exec(std::string_view sql) {
  TL_ASSIGN_OR_RETURN(PgResult r, Query(sql));
  return OkStatus();
}

Result<PgResult> PgDb::Query(std::string_view sql, const std::vector<PgParam>& params) {
  std::string text(sql);
  pg_result* res = nullptr;
  if (params.empty()) {
    // PQexec allows several statements (migrations).
    res = PQexec(conn_, text.c_str());
  } else {
    std::vector<const char*> values;
    values.reserve(params.size());
    for (const auto& p : params) values.push_back(p ? p->c_str() : nullptr);
    res = PQexecParams(conn_, text.c_str(), static_cast<int>(params.size()), nullptr, values.data(),
                       nullptr, nullptr, 0);
  }
  PgResult out(res);
  ExecStatusType st = res ? PQresultStatus(res) : PGRES_FATAL_ERROR;
  if (st == PGRES_COMMAND_OK || st == PGRES_TUPLES_OK || st == PGRES_EMPTY_QUERY) return out;
  const char* state = res ? PQresultErrorField(res, PG_DIAG_SQLSTATE) : nullptr;
  std::string msg = TrimMessage(res ? PQresultErrorMessage(res) : PQerrorMessage(conn_));
  if (msg.empty()) msg = TrimMessage(PQerrorMessage(conn_));
  ErrorCode code = state ? CodeForSqlState(state) : ErrorCode::kIo;
  return MakeError(code, fmt::format("{}: {}", name_, msg));
}

Result<std::int64_t> PgDb::QueryInt(std::string_view sql, const std::vector<PgParam>& params) {
  TL_ASSIGN_OR_RETURN(PgResult r, Query(sql, params));
  if (r.Rows() < 1 || r.IsNull(0, 0))
    return InternalError(fmt::format("{}: query returned no value: {}", name_, sql));
  return r.Int(0, 0);
}

Result<PgTransaction> PgTransaction::Begin(PgDb* db, Kind kind) {
  if (kind == Kind::kSnapshot) {
    TL_RETURN_IF_ERROR(db->Exec("BEGIN ISOLATION LEVEL REPEATABLE READ READ ONLY"));
    return PgTransaction(db);
  }
  TL_RETURN_IF_ERROR(db->Exec("BEGIN"));
  PgTransaction tx(db);
  TL_RETURN_IF_ERROR(db->Exec(fmt::format("SELECT pg_advisory_xact_lock({})", kPgWriterLockKey)));
  return tx;
}

PgTransaction::PgTransaction(PgTransaction&& other) noexcept
    : db_(std::exchange(other.db_, nullptr)) {}

PgTransaction::~PgTransaction() {
  if (db_) (void)db_->Exec("ROLLBACK");
}

Status PgTransaction::Commit() {
  PgDb* db = std::exchange(db_, nullptr);
  if (!db) return InternalError("transaction already finished");
  auto status = db->Exec("COMMIT");
  if (!status) (void)db->Exec("ROLLBACK");
  return status;
}

}  // namespace touchline::tagging::internal
