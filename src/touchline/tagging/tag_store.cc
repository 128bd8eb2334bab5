#include "touchline/tagging/tag_store.h"

#include <fmt/format.h>

#include <cmath>

#include "touchline/tagging/internal/postgres_tag_store.h"
#include "touchline/tagging/internal/sqlite_tag_store.h"

namespace touchline::tagging {

Status ValidateTag(const Tag& tag) {
  if (tag.code.empty()) return InvalidArgument("tag field 'code': empty");
  if (!std::isfinite(tag.start_ms) || tag.start_ms < 0) {
    return InvalidArgument(
        fmt::format("tag field 'start_ms': must be a finite time >= 0, got {}", tag.start_ms));
  }
  if (!std::isfinite(tag.end_ms) || tag.end_ms < tag.start_ms) {
    return InvalidArgument(fmt::format("tag field 'end_ms': must be >= start_ms ({}), got {}",
                                       tag.start_ms, tag.end_ms));
  }
  if (tag.x_m.has_value() != tag.y_m.has_value()) {
    return InvalidArgument("tag fields 'x_m'/'y_m': give both or neither");
  }
  if (tag.x_m && (!std::isfinite(*tag.x_m) || !std::isfinite(*tag.y_m))) {
    return InvalidArgument("tag fields 'x_m'/'y_m': must be finite");
  }
  for (const auto& [name, value] : tag.qualifiers) {
    if (name.empty()) return InvalidArgument("tag field 'qualifiers': empty qualifier name");
  }
  for (const auto& p : tag.players) {
    if (p.empty()) return InvalidArgument("tag field 'players': empty player label");
  }
  if (tag.window_start_ms.has_value() != tag.window_end_ms.has_value()) {
    return InvalidArgument("tag fields 'window_start_ms'/'window_end_ms': give both or neither");
  }
  if (tag.window_start_ms) {
    if (!std::isfinite(*tag.window_start_ms) || *tag.window_start_ms < 0 || *tag.window_start_ms > tag.start_ms) {
      return InvalidArgument(fmt::format("tag field 'window_start_ms': must be in [0, start_ms ({})], got {}",
                                         tag.start_ms, *tag.window_start_ms));
    }
    if (!std::isfinite(*tag.window_end_ms) || *tag.window_end_ms < tag.end_ms) {
      return InvalidArgument(fmt::format("tag field 'window_end_ms': must be >= end_ms ({}), got {}", tag.end_ms,
                                         *tag.window_end_ms));
    }
  }
  return OkStatus();
}

std::string_view ToString(EditKind kind) {
  switch (kind) {
    case EditKind::kCreate:
      return "create";
    case EditKind::kUpdate:
      return "update";
    case EditKind::kDelete:
      return "delete";
  }
  return "create";
}

std::optional<EditKind> EditKindFromString(std::string_view name) {
  if (name == "create") return EditKind::kCreate;
  if (name == "update") return EditKind::kUpdate;
  if (name == "delete") return EditKind::kDelete;
  return std::nullopt;
}

std::string_view ToString(TagStoreBackend backend) {
  switch (backend) {
    case TagStoreBackend::kSqlite:
      return "sqlite";
    case TagStoreBackend::kPostgres:
      return "postgresql";
  }
  return "sqlite";
}

std::optional<TagStoreBackend> TagStoreBackendFromString(std::string_view name) {
  if (name == "sqlite") return TagStoreBackend::kSqlite;
  if (name == "postgresql" || name == "postgres") return TagStoreBackend::kPostgres;
  return std::nullopt;
}

bool IsPostgresUri(std::string_view db) {
  return db.starts_with("postgresql://") || db.starts_with("postgres://");
}

TagStoreBackend BackendFor(std::string_view db) {
  return IsPostgresUri(db) ? TagStoreBackend::kPostgres : TagStoreBackend::kSqlite;
}

Status TagStoreOptions::Validate() const {
  if (path.empty())
    return InvalidArgument(
        "TagStoreOptions.path: empty (give the database file or a postgresql:// URI)");
  if (backend == TagStoreBackend::kPostgres && !IsPostgresUri(path.string())) {
    return InvalidArgument(fmt::format(
        "TagStoreOptions.path: the PostgreSQL backend needs a postgresql:// URI, got '{}'",
        path.string()));
  }
  if (busy_timeout_ms < 0) {
    return InvalidArgument(
        fmt::format("TagStoreOptions.busy_timeout_ms: must be >= 0, got {}", busy_timeout_ms));
  }
  return OkStatus();
}

Result<std::unique_ptr<TagStore>> TagStore::Create(const TagStoreOptions& options) {
  TL_RETURN_IF_ERROR(options.Validate());
  const TagStoreBackend backend =
      IsPostgresUri(options.path.string()) ? TagStoreBackend::kPostgres : options.backend;
  switch (backend) {
    case TagStoreBackend::kSqlite: {
      TL_ASSIGN_OR_RETURN(auto store, internal::SqliteTagStore::Open(options));
      return std::unique_ptr<TagStore>(std::move(store));
    }
    case TagStoreBackend::kPostgres: {
      TL_ASSIGN_OR_RETURN(auto store, internal::PostgresTagStore::Open(options));
      return std::unique_ptr<TagStore>(std::move(store));
    }
  }
  return Unsupported("unknown tag store backend");
}

namespace {

Json IdOrNull(std::int64_t id) { return id < 0 ? Json(nullptr) : Json(id); }
Json OptOrNull(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

Json ToJson(const ContextPosition& p) {
  return Json{{"track_id", p.track_id}, {"player", p.player},
              {"team", p.team},         {"role", std::string(ToString(p.role))},
              {"x_m", p.x_m},           {"y_m", p.y_m}};
}

Result<ContextPosition> PositionFromJson(const Json& j, const std::string& where) {
  ContextPosition p;
  TL_ASSIGN_OR_RETURN(double id, JsonNumber(j, "track_id", where));
  p.track_id = static_cast<track_id_t>(id);
  if (auto it = j.find("player"); it != j.end() && it->is_string())
    p.player = it->get<std::string>();
  if (auto it = j.find("team"); it != j.end() && it->is_string()) p.team = it->get<std::string>();
  if (auto it = j.find("role"); it != j.end() && it->is_string()) {
    auto role = RoleFromString(it->get<std::string>());
    if (!role)
      return ParseError(where + ": field 'role': unknown role '" + it->get<std::string>() + "'");
    p.role = *role;
  }
  TL_ASSIGN_OR_RETURN(p.x_m, JsonNumber(j, "x_m", where));
  TL_ASSIGN_OR_RETURN(p.y_m, JsonNumber(j, "y_m", where));
  return p;
}

}  // namespace

Json ToJson(const Match& m) {
  return Json{{"id", IdOrNull(m.id)},
              {"name", m.name},
              {"video_path", m.video_path},
              {"fps_hint", OptOrNull(m.fps_hint)},
              {"created_at", m.created_at},
              {"home_team", m.home_team},
              {"away_team", m.away_team}};
}

Json ToJson(const Analyst& a) {
  return Json{{"id", IdOrNull(a.id)}, {"name", a.name}, {"created_at", a.created_at}};
}

Json ToJson(const Session& s) {
  return Json{{"id", IdOrNull(s.id)},
              {"match_id", IdOrNull(s.match_id)},
              {"analyst_id", IdOrNull(s.analyst_id)},
              {"label", s.label},
              {"started_at", s.started_at},
              {"ended_at", s.ended_at ? Json(*s.ended_at) : Json(nullptr)}};
}

Json ToJson(const Tag& t) {
  Json qualifiers = Json::object();
  for (const auto& [k, v] : t.qualifiers) qualifiers[k] = v;
  return Json{{"id", IdOrNull(t.id)},
              {"match_id", IdOrNull(t.match_id)},
              {"analyst_id", IdOrNull(t.analyst_id)},
              {"session_id", IdOrNull(t.session_id)},
              {"start_ms", t.start_ms},
              {"end_ms", t.end_ms},
              {"code", t.code},
              {"qualifiers", qualifiers},
              {"players", t.players},
              {"team", t.team},
              {"x_m", OptOrNull(t.x_m)},
              {"y_m", OptOrNull(t.y_m)},
              {"notes", t.notes},
              {"created_at", t.created_at},
              {"updated_at", t.updated_at},
              {"revision", t.revision},
              {"external_id", t.external_id},
              {"window_start_ms", OptOrNull(t.window_start_ms)},
              {"window_end_ms", OptOrNull(t.window_end_ms)}};
}

Json ToJson(const TagEdit& e) {
  auto parse_or_null = [](const std::string& text) {
    if (text.empty()) return Json(nullptr);
    Json j = Json::parse(text, nullptr, /*allow_exceptions=*/false);
    return j.is_discarded() ? Json(text) : j;
  };
  return Json{{"revision", e.revision},
              {"tag_id", e.tag_id},
              {"match_id", e.match_id},
              {"kind", std::string(ToString(e.kind))},
              {"editor_id", IdOrNull(e.editor_id)},
              {"at", e.at},
              {"before", parse_or_null(e.before_json)},
              {"after", parse_or_null(e.after_json)}};
}

Json ToJson(const RosterEntry& r) {
  return Json{{"match_id", IdOrNull(r.match_id)},
              {"player", r.player},
              {"name", r.name},
              {"team", r.team},
              {"role", r.role},
              {"shirt_number", r.shirt_number ? Json(*r.shirt_number) : Json(nullptr)},
              {"track_id", IdOrNull(r.track_id)}};
}

Json ToJson(const TagContext& c) {
  Json positions = Json::array();
  for (const auto& p : c.positions) positions.push_back(ToJson(p));
  Json teams = Json::array();
  for (const auto& t : c.teams) {
    teams.push_back(Json{{"team", t.team},
                         {"outfield_players", t.outfield_players},
                         {"own_goal_x_m", t.own_goal_x_m},
                         {"defensive_line_m", t.defensive_line_m},
                         {"width_m", t.width_m},
                         {"depth_m", t.depth_m},
                         {"centroid_x_m", t.centroid_x_m},
                         {"centroid_y_m", t.centroid_y_m}});
  }
  return Json{{"tag_id", c.tag_id},
              {"frame", c.frame},
              {"tracking_time_ms", c.tracking_time_ms},
              {"direction", c.direction},
              {"tolerance_ms", c.tolerance_ms},
              {"tagged_player", c.tagged_player ? ToJson(*c.tagged_player) : Json(nullptr)},
              {"positions", positions},
              {"teams", teams}};
}

Result<Tag> TagFromJson(const Json& j, std::string_view where_view) {
  std::string where(where_view);
  if (!j.is_object()) return ParseError(where + ": expected a JSON object for a tag");
  Tag t;
  auto optional_id = [&](const char* key, std::int64_t* out) -> Status {
    auto it = j.find(key);
    if (it == j.end() || it->is_null()) return OkStatus();
    if (!it->is_number_integer())
      return ParseError(where + ": field '" + key + "': expected an integer id");
    *out = it->get<std::int64_t>();
    return OkStatus();
  };
  TL_RETURN_IF_ERROR(optional_id("id", &t.id));
  TL_RETURN_IF_ERROR(optional_id("match_id", &t.match_id));
  TL_RETURN_IF_ERROR(optional_id("analyst_id", &t.analyst_id));
  TL_RETURN_IF_ERROR(optional_id("session_id", &t.session_id));
  TL_ASSIGN_OR_RETURN(t.code, JsonString(j, "code", where));
  TL_ASSIGN_OR_RETURN(t.start_ms, JsonNumber(j, "start_ms", where));
  t.end_ms = t.start_ms;
  if (auto it = j.find("end_ms"); it != j.end() && !it->is_null()) {
    TL_ASSIGN_OR_RETURN(t.end_ms, JsonNumber(j, "end_ms", where));
  }
  if (auto it = j.find("qualifiers"); it != j.end() && !it->is_null()) {
    if (!it->is_object()) return ParseError(where + ": field 'qualifiers': expected an object");
    for (const auto& [k, v] : it->items()) {
      if (!v.is_string())
        return ParseError(where + ": field 'qualifiers." + k + "': expected a string");
      t.qualifiers[k] = v.get<std::string>();
    }
  }
  if (auto it = j.find("players"); it != j.end() && !it->is_null()) {
    if (!it->is_array())
      return ParseError(where + ": field 'players': expected an array of strings");
    for (const auto& v : *it) {
      if (!v.is_string())
        return ParseError(where + ": field 'players': expected an array of strings");
      t.players.push_back(v.get<std::string>());
    }
  }
  auto optional_string = [&](const char* key, std::string* out) -> Status {
    auto it = j.find(key);
    if (it == j.end() || it->is_null()) return OkStatus();
    if (!it->is_string()) return ParseError(where + ": field '" + key + "': expected a string");
    *out = it->get<std::string>();
    return OkStatus();
  };
  TL_RETURN_IF_ERROR(optional_string("team", &t.team));
  TL_RETURN_IF_ERROR(optional_string("notes", &t.notes));
  TL_RETURN_IF_ERROR(optional_string("external_id", &t.external_id));
  TL_RETURN_IF_ERROR(optional_string("created_at", &t.created_at));
  TL_RETURN_IF_ERROR(optional_string("updated_at", &t.updated_at));
  auto optional_number = [&](const char* key, std::optional<double>* out) -> Status {
    auto it = j.find(key);
    if (it == j.end() || it->is_null()) return OkStatus();
    if (!it->is_number()) return ParseError(where + ": field '" + key + "': expected a number");
    *out = it->get<double>();
    return OkStatus();
  };
  TL_RETURN_IF_ERROR(optional_number("x_m", &t.x_m));
  TL_RETURN_IF_ERROR(optional_number("y_m", &t.y_m));
  TL_RETURN_IF_ERROR(optional_number("window_start_ms", &t.window_start_ms));
  TL_RETURN_IF_ERROR(optional_number("window_end_ms", &t.window_end_ms));
  if (auto it = j.find("revision"); it != j.end() && it->is_number_integer())
    t.revision = it->get<revision_t>();
  auto status = ValidateTag(t);
  if (!status) return std::unexpected(status.error().WithContext(where));
  return t;
}

Result<TagContext> TagContextFromJson(const Json& j, std::string_view where_view) {
  std::string where(where_view);
  if (!j.is_object()) return ParseError(where + ": expected a JSON object for a tag context");
  TagContext c;
  TL_ASSIGN_OR_RETURN(double tag_id, JsonNumber(j, "tag_id", where));
  c.tag_id = static_cast<tag_id_t>(tag_id);
  TL_ASSIGN_OR_RETURN(double frame, JsonNumber(j, "frame", where));
  c.frame = static_cast<frame_index_t>(frame);
  TL_ASSIGN_OR_RETURN(c.tracking_time_ms, JsonNumber(j, "tracking_time_ms", where));
  if (auto it = j.find("direction"); it != j.end() && it->is_string())
    c.direction = it->get<std::string>();
  if (auto it = j.find("tolerance_ms"); it != j.end() && it->is_number())
    c.tolerance_ms = it->get<double>();
  if (auto it = j.find("tagged_player"); it != j.end() && !it->is_null()) {
    TL_ASSIGN_OR_RETURN(auto p, PositionFromJson(*it, where + ": tagged_player"));
    c.tagged_player = p;
  }
  if (auto it = j.find("positions"); it != j.end() && it->is_array()) {
    for (size_t i = 0; i < it->size(); ++i) {
      TL_ASSIGN_OR_RETURN(auto p,
                          PositionFromJson((*it)[i], fmt::format("{}: positions[{}]", where, i)));
      c.positions.push_back(std::move(p));
    }
  }
  if (auto it = j.find("teams"); it != j.end() && it->is_array()) {
    for (size_t i = 0; i < it->size(); ++i) {
      const Json& tj = (*it)[i];
      std::string tw = fmt::format("{}: teams[{}]", where, i);
      TeamShape s;
      TL_ASSIGN_OR_RETURN(s.team, JsonString(tj, "team", tw));
      TL_ASSIGN_OR_RETURN(double n, JsonNumber(tj, "outfield_players", tw));
      s.outfield_players = static_cast<int>(n);
      TL_ASSIGN_OR_RETURN(s.own_goal_x_m, JsonNumber(tj, "own_goal_x_m", tw));
      TL_ASSIGN_OR_RETURN(s.defensive_line_m, JsonNumber(tj, "defensive_line_m", tw));
      TL_ASSIGN_OR_RETURN(s.width_m, JsonNumber(tj, "width_m", tw));
      TL_ASSIGN_OR_RETURN(s.depth_m, JsonNumber(tj, "depth_m", tw));
      TL_ASSIGN_OR_RETURN(s.centroid_x_m, JsonNumber(tj, "centroid_x_m", tw));
      TL_ASSIGN_OR_RETURN(s.centroid_y_m, JsonNumber(tj, "centroid_y_m", tw));
      c.teams.push_back(s);
    }
  }
  return c;
}

Json ToJson(const TagStoreDump& d) {
  auto list = [](const auto& rows) {
    Json out = Json::array();
    for (const auto& r : rows) out.push_back(ToJson(r));
    return out;
  };
  Json schemas = Json::array();
  for (const auto& s : d.schemas)
    schemas.push_back({{"match_id", s.match_id}, {"schema_json", s.schema_json}, {"set_at", s.set_at}});
  Json contexts = Json::array();
  for (const auto& c : d.contexts) {
    contexts.push_back({{"tag_id", c.tag_id},
                        {"frame", c.frame},
                        {"tracking_time_ms", c.tracking_time_ms},
                        {"context_json", c.context_json}});
  }
  return Json{{"matches", list(d.matches)}, {"analysts", list(d.analysts)},
              {"sessions", list(d.sessions)}, {"tags", list(d.tags)},
              {"edits", list(d.edits)},       {"roster", list(d.roster)},
              {"schemas", schemas},           {"contexts", contexts}};
}

}  // namespace touchline::tagging
