#include "touchline/tagging/internal/tag_rows.h"

#include <fmt/format.h>

#include <chrono>
#include <ctime>

namespace touchline::tagging::internal {

std::string NowIso8601() {
  auto now = std::chrono::system_clock::now();
  auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count();
  std::time_t secs = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  return fmt::format("{:04d}-{:02d}-{:02d}T{:02d}:{:02d}:{:02d}.{:03d}Z", tm.tm_year + 1900,
                     tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                     static_cast<int>(ms % 1000));
}

std::string QualifiersJson(const Tag& tag) {
  Json j = Json::object();
  for (const auto& [k, v] : tag.qualifiers) j[k] = v;
  return j.dump();
}

std::string PlayersJson(const Tag& tag) { return Json(tag.players).dump(); }

Status ParseTagJsonColumns(const std::string& qualifiers, const std::string& players,
                           const std::string& where, Tag* t) {
  TL_ASSIGN_OR_RETURN(Json q, ParseJson(qualifiers, where + " qualifiers"));
  if (!q.is_object()) return ParseError(where + ": column 'qualifiers' is not a JSON object");
  for (const auto& [k, v] : q.items())
    t->qualifiers[k] = v.is_string() ? v.get<std::string>() : v.dump();
  TL_ASSIGN_OR_RETURN(Json p, ParseJson(players, where + " players"));
  if (!p.is_array()) return ParseError(where + ": column 'players' is not a JSON array");
  for (const auto& v : p) t->players.push_back(v.is_string() ? v.get<std::string>() : v.dump());
  return OkStatus();
}

}  // namespace touchline::tagging::internal
