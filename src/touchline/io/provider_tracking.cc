#include "touchline/io/provider_tracking.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <pugixml.hpp>

#include "touchline/io/event_tracking.h"
#include "touchline/util/file.h"
#include "touchline/util/strings.h"

namespace touchline::io {
namespace {

using events::PlayerInfo;
using events::PlayerRole;
using events::TeamSide;
using events::TrackingData;
using events::TrackingFrame;

// 1-based line of a node in the text it was parsed from.
int LineOf(std::string_view text, const pugi::xml_node& node) {
  const ptrdiff_t offset = node.offset_debug();
  if (offset < 0) return 0;
  const auto end = text.begin() + std::min<ptrdiff_t>(offset, static_cast<ptrdiff_t>(text.size()));
  return 1 + static_cast<int>(std::count(text.begin(), end, '\n'));
}

Status LoadXml(pugi::xml_document& doc, std::string_view text, const std::string& source) {
  auto parsed = doc.load_buffer(text.data(), text.size());
  if (!parsed) {
    const auto end =
        text.begin() + std::min<ptrdiff_t>(parsed.offset, static_cast<ptrdiff_t>(text.size()));
    return ParseError(fmt::format("{}:{}: XML: {}", source, 1 + std::count(text.begin(), end, '\n'),
                                  parsed.description()));
  }
  return OkStatus();
}

// A required numeric attribute; the message names file, line and attribute.
Result<double> NumberAttribute(const pugi::xml_node& node, const char* name,
                               std::string_view where) {
  const pugi::xml_attribute a = node.attribute(name);
  if (!a) return ParseError(fmt::format("{}: <{}> has no {}", where, node.name(), name));
  // Some TRACAB metadata writes a decimal comma ("105,00").
  std::string value = a.value();
  std::replace(value.begin(), value.end(), ',', '.');
  auto v = ParseDouble(value);
  if (!v || !std::isfinite(*v))
    return ParseError(
        fmt::format("{}: <{}> {}: not a number: '{}'", where, node.name(), name, a.value()));
  return *v;
}

Status CheckPitch(const TrackingData& data, const std::string& source) {
  if (!(data.pitch_length_m > data.pitch_width_m && data.pitch_width_m > 0))
    return ParseError(fmt::format("{}: pitch {} x {} m: length must exceed width > 0", source,
                                  data.pitch_length_m, data.pitch_width_m));
  return OkStatus();
}

Status Finish(TrackingData& data, bool infer_goalkeepers) {
  if (infer_goalkeepers) InferGoalkeepers(data);
  TL_RETURN_IF_ERROR(events::ValidateTrackingData(data));
  events::ComputeSpeeds(data);
  events::InferAttackDirections(data);
  return OkStatus();
}

int SportecPeriod(std::string_view section) {
  if (section == "firstHalf") return 1;
  if (section == "secondHalf") return 2;
  if (section == "firstHalfExtra") return 3;
  if (section == "secondHalfExtra") return 4;
  return 0;
}

std::optional<double> JsonNumber(const nlohmann::json& obj, const char* key) {
  auto it = obj.find(key);
  if (it == obj.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

// A string, or an integer written as one (ids are either, by provider).
std::string JsonText(const nlohmann::json& obj, const char* key) {
  auto it = obj.find(key);
  if (it == obj.end()) return "";
  if (it->is_string()) return it->get<std::string>();
  if (it->is_number_integer()) return std::to_string(it->get<long long>());
  return "";
}

bool HasPeriod(const TrackingData& data, int period) {
  return std::any_of(data.frames.begin(), data.frames.end(),
                     [&](const TrackingFrame& f) { return f.period == period; });
}

}  // namespace

Result<TrackingData> ParseSportecTracking(std::string_view positions_xml,
                                          std::string_view metadata_xml,
                                          std::string_view positions_source,
                                          std::string_view metadata_source) {
  const std::string psrc(positions_source), msrc(metadata_source);
  pugi::xml_document meta_doc, pos_doc;
  TL_RETURN_IF_ERROR(LoadXml(meta_doc, metadata_xml, msrc));
  const pugi::xml_node info = meta_doc.child("PutDataRequest").child("MatchInformation");
  if (!info)
    return ParseError(msrc +
                      ": no <PutDataRequest><MatchInformation> element (not DFL match "
                      "information)");
  TrackingData data;
  data.source = psrc;
  const pugi::xml_node env = info.child("Environment");
  const std::string env_where = fmt::format("{}:{}", msrc, LineOf(metadata_xml, env));
  TL_ASSIGN_OR_RETURN(data.pitch_length_m, NumberAttribute(env, "PitchX", env_where));
  TL_ASSIGN_OR_RETURN(data.pitch_width_m, NumberAttribute(env, "PitchY", env_where));
  TL_RETURN_IF_ERROR(CheckPitch(data, env_where));
  const std::string match_id = info.child("General").attribute("MatchId").value();
  std::map<std::string, TeamSide> team_of;
  std::map<std::string, int> player_index;
  for (auto team : info.child("Teams").children("Team")) {
    const std::string id = team.attribute("TeamId").value();
    const std::string role = team.attribute("Role").value();
    if (role != "home" && role != "guest") {
      return ParseError(fmt::format("{}:{}: Team '{}': Role '{}' (expected home or guest)", msrc,
                                    LineOf(metadata_xml, team), id, role));
    }
    const TeamSide side = role == "home" ? TeamSide::kHome : TeamSide::kAway;
    team_of[id] = side;
    for (auto p : team.child("Players").children("Player")) {
      PlayerInfo player;
      player.id = p.attribute("PersonId").value();
      player.name = p.attribute("Shortname").value();
      if (player.name.empty())
        player.name =
            fmt::format("{} {}", p.attribute("FirstName").value(), p.attribute("LastName").value());
      player.team = side;
      // DFL positions: "TW" (Torwart) is the goalkeeper.
      if (std::string_view(p.attribute("PlayingPosition").value()) == "TW")
        player.role = PlayerRole::kGoalkeeper;
      player_index[player.id] = static_cast<int>(data.players.size());
      data.players.push_back(std::move(player));
    }
  }
  if (team_of.size() != 2 || std::count_if(team_of.begin(), team_of.end(), [](const auto& t) {
                               return t.second == TeamSide::kHome;
                             }) != 1) {
    return ParseError(msrc + ": Teams: expected one home and one guest team");
  }

  TL_RETURN_IF_ERROR(LoadXml(pos_doc, positions_xml, psrc));
  const pugi::xml_node positions = pos_doc.child("PutDataRequest").child("Positions");
  if (!positions)
    return ParseError(psrc + ": no <PutDataRequest><Positions> element (not DFL positions)");
  for (auto m : positions.children("MetaData")) {
    const pugi::xml_node size = m.child("PitchSize");
    if (!size) continue;
    const std::string where = fmt::format("{}:{}", psrc, LineOf(positions_xml, size));
    TL_ASSIGN_OR_RETURN(double x, NumberAttribute(size, "X", where));
    TL_ASSIGN_OR_RETURN(double y, NumberAttribute(size, "Y", where));
    if (std::abs(x - data.pitch_length_m) > 0.01 || std::abs(y - data.pitch_width_m) > 0.01) {
      return ParseError(fmt::format(
          "{}: PitchSize {} x {} m, but the metadata {} says {} x {} m (not this match's "
          "metadata?)",
          where, x, y, msrc, data.pitch_length_m, data.pitch_width_m));
    }
  }
  const double half_l = data.pitch_length_m / 2, half_w = data.pitch_width_m / 2;
  std::map<long long, TrackingFrame> frames;
  for (auto set : positions.children("FrameSet")) {
    const std::string where = fmt::format("{}:{}", psrc, LineOf(positions_xml, set));
    const std::string set_match = set.attribute("MatchId").value();
    if (!match_id.empty() && !set_match.empty() && set_match != match_id) {
      return ParseError(fmt::format("{}: FrameSet of match '{}', but the metadata {} is of '{}'",
                                    where, set_match, msrc, match_id));
    }
    const std::string section = set.attribute("GameSection").value();
    const int period = SportecPeriod(section);
    if (period == 0)
      return ParseError(fmt::format("{}: FrameSet: unknown GameSection '{}'", where, section));
    const std::string team = set.attribute("TeamId").value();
    const std::string person = set.attribute("PersonId").value();
    const bool is_ball = team == "BALL";
    if (team == "referee") continue;
    int player = -1;
    if (!is_ball) {
      auto t = team_of.find(team);
      if (t == team_of.end())
        return ParseError(
            fmt::format("{}: FrameSet: TeamId '{}' is not a team of {}", where, team, msrc));
      auto p = player_index.find(person);
      if (p == player_index.end())
        return ParseError(
            fmt::format("{}: FrameSet: PersonId '{}' is not a player of {}", where, person, msrc));
      if (data.players[static_cast<size_t>(p->second)].team != t->second)
        return ParseError(fmt::format("{}: FrameSet: PersonId '{}' is not in team '{}' in {}",
                                      where, person, team, msrc));
      player = p->second;
    }
    for (auto fr : set.children("Frame")) {
      const std::string fwhere = fmt::format("{}:{}", psrc, LineOf(positions_xml, fr));
      auto n = ParseInt(fr.attribute("N").value());
      if (!n)
        return ParseError(
            fmt::format("{}: Frame N '{}' is not an integer", fwhere, fr.attribute("N").value()));
      TL_ASSIGN_OR_RETURN(double x, NumberAttribute(fr, "X", fwhere));
      TL_ASSIGN_OR_RETURN(double y, NumberAttribute(fr, "Y", fwhere));
      auto [it, inserted] = frames.try_emplace(*n);
      TrackingFrame& f = it->second;
      if (inserted) {
        f.frame = *n;
        f.period = period;
        f.time_s = static_cast<double>(*n) / kSportecFrameRate;
      } else if (f.period != period) {
        return ParseError(
            fmt::format("{}: frame {} is in {} and in period {}", fwhere, *n, section, f.period));
      }
      if (is_ball) {
        f.ball = events::BallState{x + half_l, half_w - y, std::nullopt};
      } else {
        f.players.push_back({player, x + half_l, half_w - y, 0, std::nullopt});
      }
    }
  }
  for (auto& [n, f] : frames) data.frames.push_back(std::move(f));
  if (data.frames.empty()) return ParseError(psrc + ": no frames");
  TL_RETURN_IF_ERROR(Finish(data, false));
  return data;
}

Result<TrackingData> ReadSportecTracking(const std::filesystem::path& positions,
                                         const std::filesystem::path& metadata) {
  TL_ASSIGN_OR_RETURN(std::string pos, ReadFileToString(positions));
  TL_ASSIGN_OR_RETURN(std::string meta, ReadFileToString(metadata));
  return ParseSportecTracking(pos, meta, positions.string(), metadata.string());
}

Result<TrackingData> ParseTracabDat(std::string_view tracking_text, std::string_view metadata_xml,
                                    std::string_view tracking_source,
                                    std::string_view metadata_source) {
  const std::string tsrc(tracking_source), msrc(metadata_source);
  pugi::xml_document doc;
  TL_RETURN_IF_ERROR(LoadXml(doc, metadata_xml, msrc));
  const pugi::xml_node root = doc.document_element();
  const pugi::xml_node match = root.child("match");
  if (!match)
    return ParseError(fmt::format("{}: no <match> element under <{}> (not TRACAB XML metadata)",
                                  msrc, root.name()));
  const std::string mwhere = fmt::format("{}:{}", msrc, LineOf(metadata_xml, match));
  TrackingData data;
  data.source = tsrc;
  TL_ASSIGN_OR_RETURN(const double rate, NumberAttribute(match, "iFrameRateFps", mwhere));
  if (!(rate > 0)) return ParseError(mwhere + ": iFrameRateFps must be positive");
  TL_ASSIGN_OR_RETURN(data.pitch_length_m, NumberAttribute(match, "fPitchXSizeMeters", mwhere));
  TL_ASSIGN_OR_RETURN(data.pitch_width_m, NumberAttribute(match, "fPitchYSizeMeters", mwhere));
  TL_RETURN_IF_ERROR(CheckPitch(data, mwhere));
  struct Range {
    int period;
    long long first, last;
  };
  std::vector<Range> ranges;
  for (auto p : match.children("period")) {
    const std::string where = fmt::format("{}:{}", msrc, LineOf(metadata_xml, p));
    auto id = ParseInt(p.attribute("iId").value());
    auto a = ParseInt(p.attribute("iStartFrame").value());
    auto b = ParseInt(p.attribute("iEndFrame").value());
    if (!id || !a || !b)
      return ParseError(where + ": <period> needs integer iId, iStartFrame and iEndFrame");
    if (*a == 0 && *b == 0) continue;  // A period that was not played.
    if (*b < *a) return ParseError(where + ": <period> ends before it starts");
    ranges.push_back({static_cast<int>(*id), *a, *b});
  }
  if (ranges.empty()) return ParseError(mwhere + ": no played <period>");
  // Rosters: (team, jersey) -> player index.
  std::map<std::pair<TeamSide, long long>, int> by_jersey;
  for (auto [tag, side] :
       {std::pair{"HomeTeam", TeamSide::kHome}, std::pair{"AwayTeam", TeamSide::kAway}}) {
    for (auto p : root.child(tag).child("Players").children("Player")) {
      auto jersey = ParseInt(p.child_value("JerseyNo"));
      if (!jersey)
        return ParseError(fmt::format("{}:{}: {} Player: JerseyNo '{}' is not an integer", msrc,
                                      LineOf(metadata_xml, p), tag, p.child_value("JerseyNo")));
      PlayerInfo info;
      info.id = p.child_value("PlayerId");
      info.name = fmt::format("{} {}", p.child_value("FirstName"), p.child_value("LastName"));
      if (Trim(info.name).empty()) info.name = info.id;
      info.team = side;
      by_jersey[{side, *jersey}] = static_cast<int>(data.players.size());
      data.players.push_back(std::move(info));
    }
  }
  const bool has_roster = !data.players.empty();
  const double half_l = data.pitch_length_m / 2, half_w = data.pitch_width_m / 2;
  int line_no = 0, outside = 0;
  for (auto line : Split(tracking_text, '\n')) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (Trim(line).empty()) continue;
    const std::string where = fmt::format("{}:{}", tsrc, line_no);
    const auto parts = Split(line, ':');
    if (parts.size() < 3)
      return ParseError(fmt::format("{}: expected frame:players:ball:, found {} ':' fields", where,
                                    parts.size()));
    auto frame = ParseInt(parts[0]);
    if (!frame) return ParseError(fmt::format("{}: frame '{}' is not an integer", where, parts[0]));
    const Range* range = nullptr;
    for (const auto& r : ranges)
      if (*frame >= r.first && *frame <= r.last) range = &r;
    if (!range) {
      ++outside;  // Before kick-off, half time, after the end.
      continue;
    }
    TrackingFrame f;
    f.frame = *frame;
    f.period = range->period;
    f.time_s = static_cast<double>(*frame) / rate;
    int chunk_no = 0;
    for (const auto& chunk : Split(parts[1], ';')) {
      if (Trim(chunk).empty()) continue;
      ++chunk_no;
      const auto fields = Split(chunk, ',');
      auto team = fields.size() >= 5 ? ParseInt(fields[0]) : std::nullopt;
      auto jersey = fields.size() >= 5 ? ParseInt(fields[2]) : std::nullopt;
      auto x = fields.size() >= 5 ? ParseDouble(fields[3]) : std::nullopt;
      auto y = fields.size() >= 5 ? ParseDouble(fields[4]) : std::nullopt;
      if (!team || !jersey || !x || !y || !std::isfinite(*x) || !std::isfinite(*y)) {
        return ParseError(
            fmt::format("{}: player {}: expected team,target,jersey,x,y[,speed], found '{}'", where,
                        chunk_no, chunk.substr(0, 40)));
      }
      if (*team != 0 && *team != 1) continue;  // Referees (3), unassigned (4, -1).
      const TeamSide side = *team == 1 ? TeamSide::kHome : TeamSide::kAway;
      auto it = by_jersey.find({side, *jersey});
      if (it == by_jersey.end()) {
        if (has_roster) {
          return ParseError(fmt::format("{}: player {}: {} jersey {} is not in the metadata {}",
                                        where, chunk_no, events::ToString(side), *jersey, msrc));
        }
        const std::string id = fmt::format("{}_{}", events::ToString(side), *jersey);
        it = by_jersey.emplace(std::pair{side, *jersey}, static_cast<int>(data.players.size()))
                 .first;
        data.players.push_back(PlayerInfo{id, id, side, PlayerRole::kOutfield});
      }
      f.players.push_back({it->second, *x / 100 + half_l, half_w - *y / 100, 0, std::nullopt});
    }
    auto ball_text = std::string(Trim(parts[2]));
    if (!ball_text.empty() && ball_text.back() == ';') ball_text.pop_back();
    const auto ball = Split(ball_text, ',');
    auto bx = !ball.empty() ? ParseDouble(ball[0]) : std::nullopt;
    auto by = ball.size() >= 2 ? ParseDouble(ball[1]) : std::nullopt;
    if (!bx || !by || !std::isfinite(*bx) || !std::isfinite(*by))
      return ParseError(
          fmt::format("{}: ball: expected x,y,z,speed,owner,state, found '{}'", where, parts[2]));
    f.ball = events::BallState{*bx / 100 + half_l, half_w - *by / 100, std::nullopt};
    data.frames.push_back(std::move(f));
  }
  if (data.frames.empty()) {
    return ParseError(fmt::format(
        "{}: no frame inside the periods of {} ({} frames outside them: not this match's "
        "metadata?)",
        tsrc, msrc, outside));
  }
  TL_RETURN_IF_ERROR(Finish(data, true));
  return data;
}

Result<TrackingData> ReadTracabDat(const std::filesystem::path& tracking,
                                   const std::filesystem::path& metadata) {
  TL_ASSIGN_OR_RETURN(std::string text, ReadFileToString(tracking));
  TL_ASSIGN_OR_RETURN(std::string xml, ReadFileToString(metadata));
  return ParseTracabDat(text, xml, tracking.string(), metadata.string());
}

Result<TrackingData> ParseSkillCornerTracking(std::string_view tracking_jsonl,
                                              std::string_view metadata_json,
                                              std::string_view tracking_source,
                                              std::string_view metadata_source) {
  using nlohmann::json;
  const std::string tsrc(tracking_source), msrc(metadata_source);
  json meta = json::parse(metadata_json, nullptr, false);
  if (meta.is_discarded() || !meta.is_object())
    return ParseError(msrc + ": not a JSON object (SkillCorner meta data)");
  TrackingData data;
  data.source = tsrc;
  auto length = JsonNumber(meta, "pitch_length");
  auto width = JsonNumber(meta, "pitch_width");
  if (!length || !width)
    return ParseError(msrc +
                      ": no numeric pitch_length and pitch_width (not SkillCorner meta data)");
  data.pitch_length_m = *length;
  data.pitch_width_m = *width;
  TL_RETURN_IF_ERROR(CheckPitch(data, msrc));
  auto team_id = [&](const char* key) -> std::optional<long long> {
    auto it = meta.find(key);
    if (it == meta.end() || !it->is_object() || !it->contains("id") || !(*it)["id"].is_number())
      return std::nullopt;
    return (*it)["id"].get<long long>();
  };
  const auto home = team_id("home_team"), away = team_id("away_team");
  if (!home || !away) return ParseError(msrc + ": home_team.id and away_team.id are required");
  std::map<long long, int> player_index;
  if (!meta.contains("players") || !meta["players"].is_array())
    return ParseError(msrc + ": no players array");
  for (const auto& p : meta["players"]) {
    auto id = JsonNumber(p, "id");
    auto team = JsonNumber(p, "team_id");
    if (!id || !team)
      return ParseError(fmt::format("{}: player {}: needs numeric id and team_id", msrc,
                                    player_index.size() + 1));
    const auto tid = static_cast<long long>(*team);
    if (tid != *home && tid != *away)
      return ParseError(fmt::format("{}: player {}: team_id {} is neither home_team nor away_team",
                                    msrc, static_cast<long long>(*id), tid));
    PlayerInfo info;
    info.id = std::to_string(static_cast<long long>(*id));
    if (p.contains("short_name") && p["short_name"].is_string())
      info.name = p["short_name"].get<std::string>();
    if (info.name.empty()) info.name = info.id;
    info.team = tid == *home ? TeamSide::kHome : TeamSide::kAway;
    if (p.contains("player_role") && p["player_role"].is_object() &&
        p["player_role"].value("acronym", "") == "GK")
      info.role = PlayerRole::kGoalkeeper;
    player_index[static_cast<long long>(*id)] = static_cast<int>(data.players.size());
    data.players.push_back(std::move(info));
  }
  std::vector<std::optional<events::AttackDirection>> sides;
  if (meta.contains("home_team_side") && meta["home_team_side"].is_array()) {
    for (const auto& side : meta["home_team_side"]) {
      auto d = side.is_string() ? events::AttackDirectionFromString(side.get<std::string>())
                                : InvalidArgument("not a string");
      if (!d)
        return ParseError(
            fmt::format("{}: home_team_side[{}]: expected left_to_right or "
                        "right_to_left",
                        msrc, sides.size()));
      sides.push_back(*d);
    }
  }
  const double half_l = data.pitch_length_m / 2, half_w = data.pitch_width_m / 2;
  int line_no = 0;
  for (auto line : Split(tracking_jsonl, '\n')) {
    ++line_no;
    if (Trim(line).empty()) continue;
    const std::string where = fmt::format("{}:{}", tsrc, line_no);
    json f = json::parse(line, nullptr, false);
    if (f.is_discarded() || !f.is_object())
      return ParseError(where + ": not a JSON object (truncated or malformed line)");
    auto frame = JsonNumber(f, "frame");
    if (!frame) return ParseError(where + ": no numeric \"frame\"");
    if (!f.contains("period") || f["period"].is_null()) continue;  // Not in a period.
    auto period = JsonNumber(f, "period");
    if (!period || *period < 1 || *period > 4)
      return ParseError(where + ": \"period\" must be 1 to 4 or null");
    TrackingFrame out;
    out.frame = static_cast<long long>(*frame);
    out.period = static_cast<int>(*period);
    out.time_s = static_cast<double>(out.frame) / kSkillCornerFrameRate;
    if (f.contains("ball_data") && f["ball_data"].is_object()) {
      auto bx = JsonNumber(f["ball_data"], "x"), by = JsonNumber(f["ball_data"], "y");
      if (bx && by) out.ball = events::BallState{*bx + half_l, half_w - *by, std::nullopt};
    }
    if (f.contains("player_data")) {
      if (!f["player_data"].is_array()) return ParseError(where + ": player_data is not an array");
      int k = 0;
      for (const auto& p : f["player_data"]) {
        ++k;
        auto id = JsonNumber(p, "player_id");
        auto x = JsonNumber(p, "x"), y = JsonNumber(p, "y");
        if (!id || !x || !y)
          return ParseError(
              fmt::format("{}: player_data[{}]: needs numeric player_id, x and y", where, k - 1));
        auto it = player_index.find(static_cast<long long>(*id));
        if (it == player_index.end())
          return ParseError(fmt::format("{}: player_data[{}]: player_id {} is not a player of {}",
                                        where, k - 1, static_cast<long long>(*id), msrc));
        out.players.push_back({it->second, *x + half_l, half_w - *y, 0, std::nullopt});
      }
    }
    data.frames.push_back(std::move(out));
  }
  if (data.frames.empty()) return ParseError(tsrc + ": no frame with a period");
  for (size_t i = 0; i < sides.size(); ++i) {
    const int period = static_cast<int>(i) + 1;
    if (HasPeriod(data, period) && sides[i]) data.periods.push_back({period, *sides[i], true});
  }
  TL_RETURN_IF_ERROR(Finish(data, false));
  return data;
}

Result<TrackingData> ReadSkillCornerTracking(const std::filesystem::path& tracking,
                                             const std::filesystem::path& metadata) {
  TL_ASSIGN_OR_RETURN(std::string text, ReadFileToString(tracking));
  TL_ASSIGN_OR_RETURN(std::string meta, ReadFileToString(metadata));
  return ParseSkillCornerTracking(text, meta, tracking.string(), metadata.string());
}

Result<TrackingData> ParsePffTracking(std::string_view tracking_jsonl,
                                      std::string_view metadata_json, std::string_view rosters_json,
                                      std::string_view tracking_source,
                                      std::string_view metadata_source,
                                      std::string_view rosters_source) {
  using nlohmann::json;
  const std::string tsrc(tracking_source), msrc(metadata_source), rsrc(rosters_source);
  json meta = json::parse(metadata_json, nullptr, false);
  if (meta.is_array() && meta.size() == 1) meta = meta[0];
  if (meta.is_discarded() || !meta.is_object() || !meta.contains("homeTeam"))
    return ParseError(msrc +
                      ": not PFF metadata (a JSON object, or a one-element array, with "
                      "homeTeam)");
  TrackingData data;
  data.source = tsrc;
  const std::string home_id = meta["homeTeam"].is_object() ? JsonText(meta["homeTeam"], "id") : "";
  const std::string away_id = meta.contains("awayTeam") && meta["awayTeam"].is_object()
                                  ? JsonText(meta["awayTeam"], "id")
                                  : "";
  if (home_id.empty() || away_id.empty())
    return ParseError(msrc + ": homeTeam.id and awayTeam.id are required");
  std::optional<double> length, width;
  if (meta.contains("stadium") && meta["stadium"].is_object() &&
      meta["stadium"].contains("pitches") && meta["stadium"]["pitches"].is_array() &&
      !meta["stadium"]["pitches"].empty()) {
    length = JsonNumber(meta["stadium"]["pitches"][0], "length");
    width = JsonNumber(meta["stadium"]["pitches"][0], "width");
  }
  if (!length || !width) return ParseError(msrc + ": no stadium.pitches[0].length and width");
  data.pitch_length_m = *length;
  data.pitch_width_m = *width;
  TL_RETURN_IF_ERROR(CheckPitch(data, msrc));

  json rosters = json::parse(rosters_json, nullptr, false);
  if (rosters.is_discarded() || !rosters.is_array())
    return ParseError(rsrc + ": not a JSON array (PFF rosters)");
  std::map<std::pair<TeamSide, std::string>, int> by_jersey;
  for (size_t i = 0; i < rosters.size(); ++i) {
    const json& r = rosters[i];
    if (!r.is_object() || !r.contains("player") || !r["player"].is_object() ||
        !r.contains("team") || !r["team"].is_object())
      return ParseError(fmt::format("{}: entry {}: needs player and team objects", rsrc, i));
    const std::string team = JsonText(r["team"], "id");
    if (team != home_id && team != away_id)
      return ParseError(
          fmt::format("{}: entry {}: team {} is neither homeTeam {} nor awayTeam {} "
                      "of {}",
                      rsrc, i, team, home_id, away_id, msrc));
    PlayerInfo info;
    info.id = JsonText(r["player"], "id");
    info.name = JsonText(r["player"], "nickname");
    if (info.name.empty()) info.name = info.id;
    info.team = team == home_id ? TeamSide::kHome : TeamSide::kAway;
    if (JsonText(r, "positionGroupType") == "GK") info.role = PlayerRole::kGoalkeeper;
    const std::string jersey = JsonText(r, "shirtNumber");
    if (info.id.empty() || jersey.empty())
      return ParseError(fmt::format("{}: entry {}: needs player.id and shirtNumber", rsrc, i));
    if (!by_jersey.emplace(std::pair{info.team, jersey}, static_cast<int>(data.players.size()))
             .second)
      return ParseError(fmt::format("{}: entry {}: {} shirt {} twice", rsrc, i,
                                    events::ToString(info.team), jersey));
    data.players.push_back(std::move(info));
  }

  const double half_l = data.pitch_length_m / 2, half_w = data.pitch_width_m / 2;
  int line_no = 0;
  for (auto line : Split(tracking_jsonl, '\n')) {
    ++line_no;
    if (Trim(line).empty()) continue;
    const std::string where = fmt::format("{}:{}", tsrc, line_no);
    json f = json::parse(line, nullptr, false);
    if (f.is_discarded() || !f.is_object())
      return ParseError(where + ": not a JSON object (truncated or malformed line)");
    auto frame = JsonNumber(f, "frameNum");
    auto video_ms = JsonNumber(f, "videoTimeMs");
    if (!frame || !video_ms) return ParseError(where + ": needs numeric frameNum and videoTimeMs");
    if (!f.contains("period") || f["period"].is_null()) continue;
    auto period = JsonNumber(f, "period");
    if (!period || *period < 1 || *period > 4)
      return ParseError(where + ": \"period\" must be 1 to 4 or null");
    TrackingFrame out;
    out.frame = static_cast<long long>(*frame);
    out.period = static_cast<int>(*period);
    out.time_s = *video_ms / 1000;
    for (auto [key, side] : {std::pair{"homePlayersSmoothed", TeamSide::kHome},
                             std::pair{"awayPlayersSmoothed", TeamSide::kAway}}) {
      if (!f.contains(key) || f[key].is_null()) continue;
      if (!f[key].is_array()) return ParseError(fmt::format("{}: {} is not an array", where, key));
      for (size_t k = 0; k < f[key].size(); ++k) {
        const json& p = f[key][k];
        const std::string jersey = p.is_object() ? JsonText(p, "jerseyNum") : "";
        auto x = p.is_object() ? JsonNumber(p, "x") : std::nullopt;
        auto y = p.is_object() ? JsonNumber(p, "y") : std::nullopt;
        if (jersey.empty() || !x || !y)
          return ParseError(
              fmt::format("{}: {}[{}]: needs jerseyNum and numeric x, y", where, key, k));
        auto it = by_jersey.find({side, jersey});
        if (it == by_jersey.end())
          return ParseError(fmt::format("{}: {}[{}]: {} jersey {} is not in the rosters {}", where,
                                        key, k, events::ToString(side), jersey, rsrc));
        out.players.push_back({it->second, *x + half_l, half_w - *y, 0, std::nullopt});
      }
    }
    if (f.contains("ballsSmoothed") && f["ballsSmoothed"].is_object()) {
      auto bx = JsonNumber(f["ballsSmoothed"], "x"), by = JsonNumber(f["ballsSmoothed"], "y");
      if (bx && by) out.ball = events::BallState{*bx + half_l, half_w - *by, std::nullopt};
    }
    data.frames.push_back(std::move(out));
  }
  if (data.frames.empty()) return ParseError(tsrc + ": no frame with a period");
  // Stated directions: period 1 (and 3) from the metadata, the next one the other way.
  auto flip = [](events::AttackDirection d) {
    return d == events::AttackDirection::kLeftToRight ? events::AttackDirection::kRightToLeft
                                                      : events::AttackDirection::kLeftToRight;
  };
  std::map<int, events::AttackDirection> stated;
  for (auto [key, first] :
       {std::pair{"homeTeamStartLeft", 1}, std::pair{"homeTeamStartLeftExtraTime", 3}}) {
    if (!meta.contains(key) || !meta[key].is_boolean()) continue;
    const auto d = meta[key].get<bool>() ? events::AttackDirection::kLeftToRight
                                         : events::AttackDirection::kRightToLeft;
    stated[first] = d;
    stated[first + 1] = flip(d);
  }
  for (const auto& [period, d] : stated) {
    if (HasPeriod(data, period)) data.periods.push_back({period, d, true});
  }
  TL_RETURN_IF_ERROR(Finish(data, false));
  return data;
}

Result<TrackingData> ReadPffTracking(const std::filesystem::path& tracking,
                                     const std::filesystem::path& metadata,
                                     const std::filesystem::path& rosters) {
  TL_ASSIGN_OR_RETURN(std::string text, ReadFileToString(tracking));
  TL_ASSIGN_OR_RETURN(std::string meta, ReadFileToString(metadata));
  TL_ASSIGN_OR_RETURN(std::string roster, ReadFileToString(rosters));
  return ParsePffTracking(text, meta, roster, tracking.string(), metadata.string(),
                          rosters.string());
}

}  // namespace touchline::io
