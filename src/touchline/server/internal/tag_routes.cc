// Routes over the tag store: matches, analysts, tags (create, read, update,
// delete, history) and the changes-since feed that keeps other analysts'
// timeline lanes fresh.
#include <fmt/format.h>

#include <map>

#include "touchline/server/internal/http_util.h"
#include "touchline/util/strings.h"

namespace touchline::server::internal {
namespace {

using tagging::Analyst;
using tagging::Match;
using tagging::Tag;

using Handler = std::function<void(const httplib::Request&, httplib::Response&)>;

// Runs `body` with the store locked; an error it returns becomes the JSON error reply.
Handler Locked(ServerState& state,
               std::function<Status(const httplib::Request&, httplib::Response&)> body) {
  return [&state, body = std::move(body)](const httplib::Request& req, httplib::Response& res) {
    std::lock_guard lock(state.store_mutex);
    auto status = body(req, res);
    if (!status) ReplyError(res, status.error());
  };
}

Result<std::map<tagging::analyst_id_t, std::string>> AnalystNames(tagging::TagStore& store) {
  TL_ASSIGN_OR_RETURN(auto analysts, store.ListAnalysts());
  std::map<tagging::analyst_id_t, std::string> names;
  for (const Analyst& a : analysts) names[a.id] = a.name;
  return names;
}

Json TagToApiJson(const Tag& tag, const std::map<tagging::analyst_id_t, std::string>& names) {
  Json j = tagging::ToJson(tag);
  const auto it = names.find(tag.analyst_id);
  j["analyst"] = it == names.end() ? "" : it->second;
  return j;
}

// The analyst named by the body's "analyst" field (created on first use: the
// sign-in is a name, the access token is the credential).
Result<Analyst> AnalystFromBody(tagging::TagStore& store, const Json& body) {
  TL_ASSIGN_OR_RETURN(std::string name, JsonString(body, "analyst", "request body"));
  name = std::string(Trim(name));
  if (name.empty()) return InvalidArgument("request body: field 'analyst': must not be empty");
  return store.GetOrAddAnalyst(name);
}

Result<Analyst> AnalystFromQuery(tagging::TagStore& store, const httplib::Request& req) {
  const auto name = StringParam(req, "analyst");
  if (!name || Trim(*name).empty()) {
    return InvalidArgument("parameter 'analyst': the editing analyst's name is required");
  }
  return store.GetOrAddAnalyst(std::string(Trim(*name)));
}

// Fields a client may set on a tag; id, analyst, times of storage and revision
// belong to the store.
Result<Tag> TagFromBody(const Json& body, tagging::match_id_t match_id,
                        tagging::analyst_id_t analyst_id) {
  Json j = body;
  j.erase("id");
  j.erase("analyst");
  j.erase("revision");
  j.erase("created_at");
  j.erase("updated_at");
  j["match_id"] = match_id;
  j["analyst_id"] = analyst_id;
  return tagging::TagFromJson(j, "request body");
}

}  // namespace

void RegisterTagRoutes(httplib::Server& http, ServerState& state) {
  http.Get("/api/matches", Locked(state, [&state](const auto&, auto& res) -> Status {
             TL_ASSIGN_OR_RETURN(auto matches, state.store->ListMatches());
             Json list = Json::array();
             for (const Match& m : matches) list.push_back(MatchToApiJson(state, m));
             ReplyJson(res, 200, Json{{"matches", list}});
             return OkStatus();
           }));

  http.Post("/api/matches", Locked(state, [&state](const auto& req, auto& res) -> Status {
              TL_ASSIGN_OR_RETURN(Json body, ParseJsonBody(req));
              Match match;
              TL_ASSIGN_OR_RETURN(match.name, JsonString(body, "name", "request body"));
              if (auto it = body.find("video_path"); it != body.end() && !it->is_null()) {
                if (!it->is_string()) {
                  return InvalidArgument("request body: field 'video_path': expected a string");
                }
                match.video_path = it->get<std::string>();
              }
              if (auto it = body.find("fps_hint"); it != body.end() && !it->is_null()) {
                if (!it->is_number() || it->get<double>() <= 0) {
                  return InvalidArgument("request body: field 'fps_hint': expected a number > 0");
                }
                match.fps_hint = it->get<double>();
              }
              TL_ASSIGN_OR_RETURN(Match stored, state.store->AddMatch(match));
              ReplyJson(res, 201, MatchToApiJson(state, stored));
              return OkStatus();
            }));

  http.Get(R"(/api/matches/(\d+))", Locked(state, [&state](const auto& req, auto& res) -> Status {
             TL_ASSIGN_OR_RETURN(auto id, PathId(req));
             TL_ASSIGN_OR_RETURN(Match match, state.store->GetMatch(id));
             ReplyJson(res, 200, MatchToApiJson(state, match));
             return OkStatus();
           }));

  http.Get("/api/analysts", Locked(state, [&state](const auto&, auto& res) -> Status {
             TL_ASSIGN_OR_RETURN(auto analysts, state.store->ListAnalysts());
             Json list = Json::array();
             for (const Analyst& a : analysts) list.push_back(tagging::ToJson(a));
             ReplyJson(res, 200, Json{{"analysts", list}});
             return OkStatus();
           }));

  // Sign-in: the analyst's name, created on first use.
  http.Post("/api/analysts", Locked(state, [&state](const auto& req, auto& res) -> Status {
              TL_ASSIGN_OR_RETURN(Json body, ParseJsonBody(req));
              Json named = body;
              if (!named.contains("analyst") && named.contains("name"))
                named["analyst"] = body["name"];
              TL_ASSIGN_OR_RETURN(Analyst analyst, AnalystFromBody(*state.store, named));
              ReplyJson(res, 200, tagging::ToJson(analyst));
              return OkStatus();
            }));

  http.Get(R"(/api/matches/(\d+)/tags)",
           Locked(state, [&state](const auto& req, auto& res) -> Status {
             TL_ASSIGN_OR_RETURN(auto match_id, PathId(req));
             TL_RETURN_IF_ERROR(state.store->GetMatch(match_id));
             tagging::TagFilter filter;
             filter.match_id = match_id;
             if (auto name = StringParam(req, "analyst")) {
               TL_ASSIGN_OR_RETURN(Analyst analyst, state.store->FindAnalyst(*name));
               filter.analyst_id = analyst.id;
             }
             if (auto prefix = StringParam(req, "code")) filter.code_prefix = *prefix;
             TL_ASSIGN_OR_RETURN(filter.from_ms, DoubleParam(req, "from_ms"));
             TL_ASSIGN_OR_RETURN(filter.to_ms, DoubleParam(req, "to_ms"));
             TL_ASSIGN_OR_RETURN(auto tags, state.store->ListTags(filter));
             TL_ASSIGN_OR_RETURN(auto names, AnalystNames(*state.store));
             TL_ASSIGN_OR_RETURN(auto revision, state.store->CurrentRevision());
             Json list = Json::array();
             for (const Tag& t : tags) list.push_back(TagToApiJson(t, names));
             ReplyJson(res, 200, Json{{"revision", revision}, {"tags", list}});
             return OkStatus();
           }));

  http.Post(R"(/api/matches/(\d+)/tags)",
            Locked(state, [&state](const auto& req, auto& res) -> Status {
              TL_ASSIGN_OR_RETURN(auto match_id, PathId(req));
              TL_RETURN_IF_ERROR(state.store->GetMatch(match_id));
              TL_ASSIGN_OR_RETURN(Json body, ParseJsonBody(req));
              TL_ASSIGN_OR_RETURN(Analyst analyst, AnalystFromBody(*state.store, body));
              TL_ASSIGN_OR_RETURN(Tag tag, TagFromBody(body, match_id, analyst.id));
              TL_ASSIGN_OR_RETURN(Tag stored, state.store->AddTag(tag));
              TL_ASSIGN_OR_RETURN(auto names, AnalystNames(*state.store));
              ReplyJson(res, 201, TagToApiJson(stored, names));
              return OkStatus();
            }));

  http.Get(R"(/api/tags/(\d+))", Locked(state, [&state](const auto& req, auto& res) -> Status {
             TL_ASSIGN_OR_RETURN(auto id, PathId(req));
             TL_ASSIGN_OR_RETURN(Tag tag, state.store->GetTag(id));
             TL_ASSIGN_OR_RETURN(auto names, AnalystNames(*state.store));
             ReplyJson(res, 200, TagToApiJson(tag, names));
             return OkStatus();
           }));

  // Replace: the body is the whole new tag plus "analyst" (the editor) and
  // "revision", the revision the client read. A full replacement without the
  // revision it replaces would silently drop what another analyst changed
  // meanwhile, so the revision is required (428 without it, 409 when stale,
  // with the current tag). The tag keeps its author; the old version goes to
  // the history. The write is a compare-and-swap on the revision.
  http.Put(
      R"(/api/tags/(\d+))", Locked(state, [&state](const auto& req, auto& res) -> Status {
        TL_ASSIGN_OR_RETURN(auto id, PathId(req));
        TL_ASSIGN_OR_RETURN(Json body, ParseJsonBody(req));
        TL_ASSIGN_OR_RETURN(Analyst editor, AnalystFromBody(*state.store, body));
        const auto rev = body.find("revision");
        if (rev == body.end() || rev->is_null()) {
          ReplyJson(
              res, 428,
              Json{{"error",
                    fmt::format("PUT /api/tags/{} replaces the whole tag: send the "
                                "\"revision\" it was read at, or use PATCH for a field-level edit",
                                id)}});
          return OkStatus();
        }
        if (!rev->is_number_integer()) {
          return InvalidArgument("request body: field 'revision': expected an integer");
        }
        const auto client_revision = rev->get<tagging::revision_t>();
        TL_ASSIGN_OR_RETURN(Tag existing, state.store->GetTag(id));
        TL_ASSIGN_OR_RETURN(auto names, AnalystNames(*state.store));
        auto conflict = [&](const Tag& current) {
          ReplyJson(res, 409,
                    Json{{"error", fmt::format("tag {} changed since revision {} (now {})", id,
                                               client_revision, current.revision)},
                         {"tag", TagToApiJson(current, names)}});
        };
        if (client_revision != existing.revision) {
          conflict(existing);
          return OkStatus();
        }
        TL_ASSIGN_OR_RETURN(Tag tag, TagFromBody(body, existing.match_id, existing.analyst_id));
        tag.id = id;
        if (!body.contains("session_id")) tag.session_id = existing.session_id;
        auto stored = state.store->UpdateTagIfRevision(tag, client_revision, editor.id);
        if (!stored) {
          if (stored.error().code != ErrorCode::kFailedPrecondition)
            return std::unexpected(stored.error());
          TL_ASSIGN_OR_RETURN(Tag current, state.store->GetTag(id));
          conflict(current);
          return OkStatus();
        }
        ReplyJson(res, 200, TagToApiJson(*stored, names));
        return OkStatus();
      }));

  // Field-level edit: the body is an RFC 7396 JSON Merge Patch of the tag
  // ({"qualifiers": {"outcome": "success"}} sets one qualifier and keeps the
  // others; null removes a member) plus "analyst" (the editor) and, optionally,
  // "revision": the revision the client edited. A stale revision is 409 with
  // the current tag, so the client can show what changed; without one the
  // patch is applied to the latest version. The read-merge-write runs as a
  // compare-and-swap on the revision (UpdateTagIfRevision), so an edit from
  // another process between the read and the write is never overwritten.
  http.Patch(
      R"(/api/tags/(\d+))", Locked(state, [&state](const auto& req, auto& res) -> Status {
        TL_ASSIGN_OR_RETURN(auto id, PathId(req));
        TL_ASSIGN_OR_RETURN(Json body, ParseJsonBody(req));
        TL_ASSIGN_OR_RETURN(Analyst editor, AnalystFromBody(*state.store, body));
        std::optional<tagging::revision_t> client_revision;
        if (auto it = body.find("revision"); it != body.end() && !it->is_null()) {
          if (!it->is_number_integer()) {
            return InvalidArgument("request body: field 'revision': expected an integer");
          }
          client_revision = it->get<tagging::revision_t>();
        }
        Json patch = body;
        for (const char* owned :
             {"analyst", "revision", "id", "match_id", "analyst_id", "created_at", "updated_at"}) {
          patch.erase(owned);
        }
        constexpr int kAttempts = 5;
        for (int attempt = 0;; ++attempt) {
          TL_ASSIGN_OR_RETURN(Tag current, state.store->GetTag(id));
          TL_ASSIGN_OR_RETURN(auto names, AnalystNames(*state.store));
          if (client_revision && *client_revision != current.revision) {
            ReplyJson(res, 409,
                      Json{{"error", fmt::format("tag {} changed since revision {} (now {})", id,
                                                 *client_revision, current.revision)},
                           {"tag", TagToApiJson(current, names)}});
            return OkStatus();
          }
          Json merged = tagging::ToJson(current);
          merged.merge_patch(patch);
          TL_ASSIGN_OR_RETURN(Tag tag, TagFromBody(merged, current.match_id, current.analyst_id));
          tag.id = id;
          auto stored = state.store->UpdateTagIfRevision(tag, current.revision, editor.id);
          if (stored) {
            ReplyJson(res, 200, TagToApiJson(*stored, names));
            return OkStatus();
          }
          if (stored.error().code != ErrorCode::kFailedPrecondition || attempt + 1 >= kAttempts) {
            return std::unexpected(stored.error());
          }
        }
      }));

  http.Delete(R"(/api/tags/(\d+))", Locked(state, [&state](const auto& req, auto& res) -> Status {
                TL_ASSIGN_OR_RETURN(auto id, PathId(req));
                TL_ASSIGN_OR_RETURN(Analyst editor, AnalystFromQuery(*state.store, req));
                TL_RETURN_IF_ERROR(state.store->DeleteTag(id, editor.id));
                TL_ASSIGN_OR_RETURN(auto revision, state.store->CurrentRevision());
                ReplyJson(res, 200, Json{{"deleted", id}, {"revision", revision}});
                return OkStatus();
              }));

  http.Get(R"(/api/tags/(\d+)/history)",
           Locked(state, [&state](const auto& req, auto& res) -> Status {
             TL_ASSIGN_OR_RETURN(auto id, PathId(req));
             TL_ASSIGN_OR_RETURN(auto edits, state.store->TagHistory(id));
             TL_ASSIGN_OR_RETURN(auto names, AnalystNames(*state.store));
             Json list = Json::array();
             for (const auto& e : edits) {
               Json j = tagging::ToJson(e);
               const auto it = names.find(e.editor_id);
               j["editor"] = it == names.end() ? "" : it->second;
               list.push_back(j);
             }
             ReplyJson(res, 200, Json{{"tag_id", id}, {"history", list}});
             return OkStatus();
           }));

  // Polling feed: GET ...?since=REV returns what changed after REV and the
  // revision to ask from next time.
  http.Get(R"(/api/matches/(\d+)/changes)",
           Locked(state, [&state](const auto& req, auto& res) -> Status {
             TL_ASSIGN_OR_RETURN(auto match_id, PathId(req));
             TL_ASSIGN_OR_RETURN(auto since, IntParam(req, "since"));
             if (since && *since < 0) return InvalidArgument("parameter 'since': must be >= 0");
             TL_ASSIGN_OR_RETURN(auto changes,
                                 state.store->ChangesSince(since.value_or(0), match_id));
             TL_ASSIGN_OR_RETURN(auto names, AnalystNames(*state.store));
             Json changed = Json::array();
             for (const Tag& t : changes.changed) changed.push_back(TagToApiJson(t, names));
             ReplyJson(res, 200,
                       Json{{"revision", changes.revision},
                            {"changed", changed},
                            {"deleted", changes.deleted}});
             return OkStatus();
           }));
}

}  // namespace touchline::server::internal
