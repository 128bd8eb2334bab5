#include "touchline/io/event_tracking.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <map>
#include <pugixml.hpp>

#include "touchline/io/provider_tracking.h"
#include "touchline/track/tracking_table.h"
#include "touchline/util/csv.h"
#include "touchline/util/file.h"
#include "touchline/util/strings.h"

namespace touchline::io {
namespace {

using events::AttackDirection;
using events::PlayerInfo;
using events::PlayerRole;
using events::TeamSide;
using events::TrackingData;
using events::TrackingFrame;

std::string ProviderParameter(const pugi::xml_node& parent, std::string_view name) {
  for (auto p : parent.children("ProviderParameter")) {
    if (name == p.child_value("Name")) return p.child_value("Value");
  }
  return "";
}

// A NaN or empty field is "not seen"; anything else must be a number.
Result<std::optional<double>> OptionalNumber(std::string_view field, std::string_view where) {
  const auto f = Trim(field);
  if (f.empty() || ToLower(f) == "nan") return std::optional<double>();
  auto v = ParseDouble(f);
  if (!v) return ParseError(fmt::format("{}: not a number: '{}'", where, f));
  if (!std::isfinite(*v)) return std::optional<double>();
  return std::optional<double>(*v);
}

Status Finalise(TrackingData& data) {
  TL_RETURN_IF_ERROR(events::ValidateTrackingData(data));
  events::ComputeSpeeds(data);
  events::InferAttackDirections(data);
  return OkStatus();
}

}  // namespace

// Goalkeeper of each team: the player who stands deepest, i.e. whose mean x
// within each period is farthest from the halfway line (averaged over the
// periods, since teams change ends).
void InferGoalkeepers(TrackingData& data) {
  std::map<std::pair<int, int>, std::pair<double, int>> sums;  // (player, period) -> sum x, n.
  for (const auto& f : data.frames) {
    for (const auto& p : f.players) {
      auto& s = sums[{p.player, f.period}];
      s.first += p.x_m;
      ++s.second;
    }
  }
  std::vector<double> depth(data.players.size(), 0);
  std::vector<int> periods(data.players.size(), 0);
  for (const auto& [key, s] : sums) {
    depth[static_cast<size_t>(key.first)] += std::abs(s.first / s.second - data.pitch_length_m / 2);
    ++periods[static_cast<size_t>(key.first)];
  }
  for (TeamSide team : {TeamSide::kHome, TeamSide::kAway}) {
    int best = -1;
    double best_depth = -1;
    for (size_t i = 0; i < data.players.size(); ++i) {
      if (data.players[i].team != team || periods[i] == 0) continue;
      const double d = depth[i] / periods[i];
      if (d > best_depth) {
        best_depth = d;
        best = static_cast<int>(i);
      }
    }
    if (best >= 0) data.players[static_cast<size_t>(best)].role = PlayerRole::kGoalkeeper;
  }
}

std::string_view ToString(TrackingFormat format) {
  switch (format) {
    case TrackingFormat::kMetricaEpts:
      return "metrica-epts";
    case TrackingFormat::kMetricaCsv:
      return "metrica-csv";
    case TrackingFormat::kTouchlineTracks:
      return "touchline";
    case TrackingFormat::kSportecXml:
      return "sportec";
    case TrackingFormat::kTracabDat:
      return "tracab";
    case TrackingFormat::kSkillCorner:
      return "skillcorner";
    case TrackingFormat::kPff:
      return "pff";
  }
  return "";
}

Result<TrackingFormat> TrackingFormatFromString(std::string_view name) {
  for (auto f : {TrackingFormat::kMetricaEpts, TrackingFormat::kMetricaCsv,
                 TrackingFormat::kTouchlineTracks, TrackingFormat::kSportecXml,
                 TrackingFormat::kTracabDat, TrackingFormat::kSkillCorner, TrackingFormat::kPff}) {
    if (ToString(f) == name) return f;
  }
  return InvalidArgument(
      fmt::format("unknown tracking format '{}' (expected metrica-epts, metrica-csv, touchline, "
                  "sportec, tracab, skillcorner or pff)",
                  name));
}

Result<TrackingFormat> SniffTrackingFormat(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return NotFound(fmt::format("{}: cannot open", path.string()));
  std::string line;
  while (std::getline(in, line) && Trim(line).empty()) {
  }
  if (StartsWith(Trim(line), "<")) {
    // XML: DFL positions name <PutDataRequest> and <Positions> near the top.
    std::string head = line;
    for (std::string more; head.size() < 4096 && std::getline(in, more);) head += "\n" + more;
    if (head.find("<PutDataRequest") != std::string::npos &&
        head.find("<Positions") != std::string::npos)
      return TrackingFormat::kSportecXml;
    return InvalidArgument(fmt::format(
        "{}:1: XML that is not DFL positions (<PutDataRequest><Positions>); give --format",
        path.string()));
  }
  if (StartsWith(Trim(line), "{") && line.find("\"ball_data\"") != std::string::npos &&
      line.find("\"player_data\"") != std::string::npos)
    return TrackingFormat::kSkillCorner;
  if (StartsWith(Trim(line), "{") && line.find("\"gameRefId\"") != std::string::npos &&
      line.find("\"homePlayers") != std::string::npos)
    return TrackingFormat::kPff;
  if (StartsWith(line, ",,,Home") || StartsWith(line, ",,,Away"))
    return TrackingFormat::kMetricaCsv;
  if (StartsWith(line, "frame,")) return TrackingFormat::kTouchlineTracks;
  const auto colon = line.find(':');
  if (colon != std::string::npos && colon > 0 && ParseInt(line.substr(0, colon))) {
    // TRACAB's ball part: x,y,z,speed,owner (H/A),state (Alive/Dead)[,...].
    const auto parts = Split(line, ':');
    if (parts.size() >= 3) {
      const auto ball = Split(parts[2], ',');
      if (ball.size() >= 6 && (ball[4] == "H" || ball[4] == "A") &&
          (StartsWith(ball[5], "Alive") || StartsWith(ball[5], "Dead")))
        return TrackingFormat::kTracabDat;
    }
    return TrackingFormat::kMetricaEpts;
  }
  return InvalidArgument(
      fmt::format("{}:1: cannot tell the tracking format from '{}' (give --format)", path.string(),
                  line.substr(0, 40)));
}

Result<TrackingData> ParseMetricaEpts(std::string_view tracking_text, std::string_view metadata_xml,
                                      std::string_view tracking_source,
                                      std::string_view metadata_source) {
  const std::string msrc(metadata_source), tsrc(tracking_source);
  pugi::xml_document doc;
  auto parsed = doc.load_buffer(metadata_xml.data(), metadata_xml.size());
  if (!parsed) {
    return ParseError(
        fmt::format("{}: offset {}: XML: {}", msrc, parsed.offset, parsed.description()));
  }
  const pugi::xml_node meta = doc.child("main").child("Metadata");
  if (!meta) return ParseError(msrc + ": no <main><Metadata> element (not EPTS metadata)");
  TrackingData data;
  data.source = tsrc;
  const pugi::xml_node global = meta.child("GlobalConfig");
  auto rate = ParseDouble(global.child_value("FrameRate"));
  if (!rate || !(*rate > 0))
    return ParseError(msrc + ": GlobalConfig/FrameRate: expected a positive number");
  const pugi::xml_node session = meta.child("Sessions").child("Session");
  if (auto length = ParseDouble(session.child("FieldSize").child_value("Width"))) {
    data.pitch_length_m = *length;
  }
  if (auto width = ParseDouble(session.child("FieldSize").child_value("Height"))) {
    data.pitch_width_m = *width;
  }
  // Periods: [start, end] frame ranges from the provider parameters.
  struct Range {
    int period;
    long long first, last;
  };
  std::vector<Range> ranges;
  const pugi::xml_node params = global.child("ProviderGlobalParameters");
  const char* names[4] = {"first_half", "second_half", "first_extra_half", "second_extra_half"};
  for (int p = 0; p < 4; ++p) {
    auto a = ParseInt(ProviderParameter(params, std::string(names[p]) + "_start"));
    auto b = ParseInt(ProviderParameter(params, std::string(names[p]) + "_end"));
    if (a && b) ranges.push_back({p + 1, *a, *b});
  }
  // Teams: the local team of the score is home, else the first listed.
  std::string home_id =
      session.child("MatchParameters").child("Score").attribute("idLocalTeam").value();
  std::map<std::string, TeamSide> team_of;
  for (auto t : meta.child("Teams").children("Team")) {
    const std::string id = t.attribute("id").value();
    if (home_id.empty()) home_id = id;
    const TeamSide side = id == home_id ? TeamSide::kHome : TeamSide::kAway;
    team_of[id] = side;
    const std::string dir =
        ProviderParameter(t.child("ProviderTeamsParameters"), "attack_direction_first_half");
    if (auto d = events::AttackDirectionFromString(dir); d && !ranges.empty()) {
      AttackDirection home_dir = *d;
      if (side == TeamSide::kAway) {
        home_dir = *d == AttackDirection::kLeftToRight ? AttackDirection::kRightToLeft
                                                       : AttackDirection::kLeftToRight;
      }
      // Stated for the first half only; later periods are inferred from the
      // data (the excerpts' metadata names a "second half" that is not one).
      data.periods = {events::PeriodInfo{1, home_dir, true}};
    }
  }
  if (team_of.size() != 2)
    return ParseError(fmt::format("{}: Teams: expected 2 teams, found {}", msrc, team_of.size()));
  std::map<std::string, int> player_index;
  for (auto p : meta.child("Players").children("Player")) {
    const std::string id = p.attribute("id").value();
    auto team = team_of.find(p.attribute("teamId").value());
    if (team == team_of.end()) {
      return ParseError(fmt::format("{}: Player '{}': unknown teamId '{}'", msrc, id,
                                    p.attribute("teamId").value()));
    }
    PlayerInfo info{id, p.child_value("Name"), team->second, PlayerRole::kOutfield};
    if (info.name.empty()) info.name = id;
    if (ProviderParameter(p.child("ProviderPlayerParameters"), "position_type") == "Goalkeeper")
      info.role = PlayerRole::kGoalkeeper;
    player_index[id] = static_cast<int>(data.players.size());
    data.players.push_back(std::move(info));
  }
  // Channels: playerChannelId -> (player index, channel "x"/"y"/...).
  std::map<std::string, std::pair<int, std::string>> channel;
  for (auto c : meta.child("PlayerChannels").children("PlayerChannel")) {
    auto it = player_index.find(c.attribute("playerId").value());
    if (it == player_index.end()) {
      return ParseError(fmt::format("{}: PlayerChannel '{}': unknown playerId '{}'", msrc,
                                    c.attribute("id").value(), c.attribute("playerId").value()));
    }
    channel[c.attribute("id").value()] = {it->second, c.attribute("channelId").value()};
  }
  const pugi::xml_node spec =
      meta.parent().child("DataFormatSpecifications").child("DataFormatSpecification");
  if (!spec) return ParseError(msrc + ": no DataFormatSpecification");
  // Layout: frame ':' players (';' between players, ',' within) ':' ball.
  std::vector<pugi::xml_node> registers;
  for (auto r : spec.children()) registers.push_back(r);
  if (registers.size() != 3 || std::string(registers[0].name()) != "StringRegister") {
    return Unsupported(msrc +
                       ": DataFormatSpecification: only frameCount, players, ball registers "
                       "are read");
  }
  struct Slot {
    int player = -1;
    int x = -1, y = -1;  // Field positions within the player's register.
  };
  std::vector<Slot> slots;
  for (auto reg : registers[1].children("SplitRegister")) {
    Slot slot;
    int k = 0;
    for (auto ref : reg.children("PlayerChannelRef")) {
      auto it = channel.find(ref.attribute("playerChannelId").value());
      if (it == channel.end()) {
        return ParseError(fmt::format("{}: PlayerChannelRef '{}': no such PlayerChannel", msrc,
                                      ref.attribute("playerChannelId").value()));
      }
      slot.player = it->second.first;
      if (it->second.second == "x") slot.x = k;
      if (it->second.second == "y") slot.y = k;
      ++k;
    }
    if (slot.x < 0 || slot.y < 0)
      return ParseError(
          fmt::format("{}: player register {}: no x and y channels", msrc, slots.size() + 1));
    slots.push_back(slot);
  }
  int ball_x = -1, ball_y = -1, k = 0;
  for (auto ref : registers[2].children("BallChannelRef")) {
    const std::string c = ref.attribute("channelId").value();
    if (c == "x") ball_x = k;
    if (c == "y") ball_y = k;
    ++k;
  }
  if (ball_x < 0 || ball_y < 0) return ParseError(msrc + ": ball register: no x and y channels");
  const double L = data.pitch_length_m, W = data.pitch_width_m;
  int line_no = 0;
  for (auto line : Split(tracking_text, '\n')) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (Trim(line).empty()) continue;
    const std::string where = fmt::format("{}:{}", tsrc, line_no);
    const auto parts = Split(line, ':');
    if (parts.size() != 3)
      return ParseError(
          fmt::format("{}: expected frame:players:ball, found {} ':' fields", where, parts.size()));
    auto frame = ParseInt(parts[0]);
    if (!frame) return ParseError(fmt::format("{}: frame '{}' is not an integer", where, parts[0]));
    TrackingFrame f;
    f.frame = *frame;
    f.time_s = static_cast<double>(*frame) / *rate;
    f.period = ranges.empty() ? 1 : ranges.front().period;
    for (const auto& r : ranges) {
      if (*frame >= r.first) f.period = r.period;
    }
    const auto players = Split(parts[1], ';');
    if (players.size() != slots.size()) {
      return ParseError(fmt::format("{}: {} player registers, metadata describes {}", where,
                                    players.size(), slots.size()));
    }
    for (size_t s = 0; s < slots.size(); ++s) {
      const auto fields = Split(players[s], ',');
      if (static_cast<int>(fields.size()) <= std::max(slots[s].x, slots[s].y)) {
        return ParseError(fmt::format("{}: player {} ('{}'): too few fields", where, s + 1,
                                      data.players[static_cast<size_t>(slots[s].player)].id));
      }
      const std::string field_where =
          fmt::format("{}: player {} ('{}')", where, s + 1,
                      data.players[static_cast<size_t>(slots[s].player)].id);
      TL_ASSIGN_OR_RETURN(
          auto x, OptionalNumber(fields[static_cast<size_t>(slots[s].x)], field_where + " x"));
      TL_ASSIGN_OR_RETURN(
          auto y, OptionalNumber(fields[static_cast<size_t>(slots[s].y)], field_where + " y"));
      if (x && y) f.players.push_back({slots[s].player, *x * L, *y * W, 0});
    }
    const auto ball = Split(parts[2], ',');
    if (static_cast<int>(ball.size()) <= std::max(ball_x, ball_y))
      return ParseError(where + ": ball: too few fields");
    TL_ASSIGN_OR_RETURN(auto bx,
                        OptionalNumber(ball[static_cast<size_t>(ball_x)], where + ": ball x"));
    TL_ASSIGN_OR_RETURN(auto by,
                        OptionalNumber(ball[static_cast<size_t>(ball_y)], where + ": ball y"));
    if (bx && by) f.ball = events::BallState{*bx * L, *by * W};
    data.frames.push_back(std::move(f));
  }
  if (data.frames.empty()) return ParseError(tsrc + ": no frames");
  TL_RETURN_IF_ERROR(Finalise(data));
  return data;
}

Result<TrackingData> ReadMetricaEpts(const std::filesystem::path& tracking,
                                     const std::filesystem::path& metadata) {
  TL_ASSIGN_OR_RETURN(std::string text, ReadFileToString(tracking));
  TL_ASSIGN_OR_RETURN(std::string xml, ReadFileToString(metadata));
  return ParseMetricaEpts(text, xml, tracking.string(), metadata.string());
}

Status MetricaCsvOptions::Validate() const {
  if (!(pitch_length_m > pitch_width_m && pitch_width_m > 0))
    return InvalidArgument("metrica csv: pitch_length_m must exceed pitch_width_m > 0");
  return OkStatus();
}

Result<TrackingData> ParseMetricaCsv(std::string_view home_text, std::string_view away_text,
                                     std::string_view home_source, std::string_view away_source,
                                     const MetricaCsvOptions& options) {
  TL_RETURN_IF_ERROR(options.Validate());
  TrackingData data;
  data.source = fmt::format("{} + {}", home_source, away_source);
  data.pitch_length_m = options.pitch_length_m;
  data.pitch_width_m = options.pitch_width_m;
  std::map<long long, size_t> frame_slot;
  for (int t = 0; t < 2; ++t) {
    const std::string src(t == 0 ? home_source : away_source);
    CsvOptions co;
    co.has_header = false;
    co.require_rectangular = false;
    TL_ASSIGN_OR_RETURN(CsvTable table, ParseCsv(t == 0 ? home_text : away_text, co, src));
    if (table.rows.size() < 3)
      return ParseError(src + ": expected 3 header rows (team, jersey, columns)");
    const auto& names = table.rows[2].fields;
    if (names.size() < 5 || Trim(names[0]) != "Period" || Trim(names[1]) != "Frame" ||
        Trim(names[2]) != "Time [s]") {
      return ParseError(fmt::format("{}:{}: expected columns Period,Frame,Time [s],...", src,
                                    table.rows[2].line));
    }
    const TeamSide side = t == 0 ? TeamSide::kHome : TeamSide::kAway;
    // Player columns: a name at column c (x) and an empty name at c+1 (y).
    std::vector<std::pair<size_t, int>> columns;  // (x column, player index)
    size_t ball_column = 0;
    for (size_t c = 3; c + 1 < names.size() + 1; ++c) {
      const std::string name(Trim(names[c]));
      if (name.empty()) continue;
      if (name == "Ball") {
        ball_column = c;
        continue;
      }
      columns.push_back({c, static_cast<int>(data.players.size())});
      data.players.push_back(PlayerInfo{std::string(t == 0 ? "home_" : "away_") + name, name, side,
                                        PlayerRole::kOutfield});
    }
    for (size_t r = 3; r < table.rows.size(); ++r) {
      const CsvRow& row = table.rows[r];
      const std::string where = table.Where(row);
      if (row.fields.size() != names.size()) {
        return ParseError(fmt::format("{}: {} fields, the header has {}", where, row.fields.size(),
                                      names.size()));
      }
      auto period = ParseInt(row.fields[0]);
      auto frame = ParseInt(row.fields[1]);
      auto time = ParseDouble(row.fields[2]);
      if (!period) return ParseError(where + ": column 'Period': not an integer");
      if (!frame) return ParseError(where + ": column 'Frame': not an integer");
      if (!time) return ParseError(where + ": column 'Time [s]': not a number");
      auto [it, inserted] = frame_slot.try_emplace(*frame, data.frames.size());
      if (inserted) {
        TrackingFrame f;
        f.frame = *frame;
        f.period = static_cast<int>(*period);
        f.time_s = *time;
        data.frames.push_back(f);
      }
      TrackingFrame& f = data.frames[it->second];
      for (const auto& [c, player] : columns) {
        TL_ASSIGN_OR_RETURN(auto x, OptionalNumber(row.fields[c], fmt::format("{}: column '{}' x",
                                                                              where, names[c])));
        TL_ASSIGN_OR_RETURN(
            auto y,
            OptionalNumber(row.fields[c + 1], fmt::format("{}: column '{}' y", where, names[c])));
        if (x && y)
          f.players.push_back({player, *x * options.pitch_length_m, *y * options.pitch_width_m, 0});
      }
      if (ball_column > 0 && ball_column + 1 < row.fields.size()) {
        TL_ASSIGN_OR_RETURN(auto bx,
                            OptionalNumber(row.fields[ball_column], where + ": column 'Ball' x"));
        TL_ASSIGN_OR_RETURN(
            auto by, OptionalNumber(row.fields[ball_column + 1], where + ": column 'Ball' y"));
        if (bx && by)
          f.ball = events::BallState{*bx * options.pitch_length_m, *by * options.pitch_width_m};
      }
    }
  }
  std::sort(data.frames.begin(), data.frames.end(),
            [](const TrackingFrame& a, const TrackingFrame& b) { return a.time_s < b.time_s; });
  if (data.frames.empty()) return ParseError(data.source + ": no frames");
  InferGoalkeepers(data);
  TL_RETURN_IF_ERROR(Finalise(data));
  return data;
}

Result<TrackingData> ReadMetricaCsv(const std::filesystem::path& home,
                                    const std::filesystem::path& away,
                                    const MetricaCsvOptions& options) {
  TL_ASSIGN_OR_RETURN(std::string h, ReadFileToString(home));
  TL_ASSIGN_OR_RETURN(std::string a, ReadFileToString(away));
  return ParseMetricaCsv(h, a, home.string(), away.string(), options);
}

Status TouchlineTracksOptions::Validate() const {
  if (!(pitch_length_m > pitch_width_m && pitch_width_m > 0))
    return InvalidArgument("tracks: pitch_length_m must exceed pitch_width_m > 0");
  return OkStatus();
}

Result<TrackingData> ParseTouchlineTracks(std::string_view text, std::string_view source,
                                          const TouchlineTracksOptions& options) {
  TL_RETURN_IF_ERROR(options.Validate());
  TL_ASSIGN_OR_RETURN(auto rows, ParseTrackingCsv(text, std::string(source)));
  TrackingData data;
  data.source = std::string(source);
  data.pitch_length_m = options.pitch_length_m;
  data.pitch_width_m = options.pitch_width_m;
  std::map<frame_index_t, TrackingFrame> frames;
  std::map<track_id_t, int> player_index;
  std::map<frame_index_t, std::pair<int, double>> ball_rank;
  std::map<track_id_t, int> ball_track_rows;
  for (const auto& r : rows)
    if (r.role == Role::kBall && r.x_m && r.y_m) ++ball_track_rows[r.track_id];
  for (const auto& r : rows) {
    TrackingFrame& f = frames[r.frame];
    f.frame = r.frame;
    f.time_s = r.time_ms / 1000.0;
    if (!r.x_m || !r.y_m) continue;
    if (r.role == Role::kBall) {
      // Several ball candidates in one frame: keep the one of the ball track
      // seen in the most frames (the ball, not a short-lived object by the
      // touchline), then the most confident.
      const std::pair<int, double> rank{ball_track_rows[r.track_id], r.confidence};
      if (!f.ball || rank > ball_rank[r.frame]) {
        f.ball = events::BallState{*r.x_m, *r.y_m, std::nullopt};
        // Predicted boxes count (the ball tracker's estimate, as its pitch
        // position is); rows without a box (zero size) have no image position.
        if (r.box.w_px > 0 && r.box.h_px > 0)
          f.ball->image = events::ImagePosition{r.foot_px.x, r.foot_px.y, 0};
        ball_rank[r.frame] = rank;
      }
      continue;
    }
    if (r.role != Role::kPlayer && r.role != Role::kGoalkeeper) continue;
    if (r.team != "A" && r.team != "B") continue;
    auto [it, inserted] =
        player_index.try_emplace(r.track_id, static_cast<int>(data.players.size()));
    if (inserted) {
      data.players.push_back(PlayerInfo{
          fmt::format("track-{}", r.track_id), fmt::format("track {}", r.track_id),
          r.team == "A" ? TeamSide::kHome : TeamSide::kAway,
          r.role == Role::kGoalkeeper ? PlayerRole::kGoalkeeper : PlayerRole::kOutfield});
    }
    events::PlayerState state{it->second, *r.x_m, *r.y_m, r.speed_mps.value_or(0), std::nullopt};
    if (r.box.w_px > 0 && r.box.h_px > 0)
      state.image = events::ImagePosition{r.foot_px.x, r.foot_px.y, r.box.h_px};
    f.players.push_back(state);
  }
  for (auto& [index, f] : frames) data.frames.push_back(std::move(f));
  if (data.frames.empty()) return ParseError(data.source + ": no rows");
  TL_RETURN_IF_ERROR(events::ValidateTrackingData(data));
  events::ComputeSpeeds(data);
  events::InferAttackDirections(data);
  return data;
}

Result<TrackingData> ReadTouchlineTracks(const std::filesystem::path& path,
                                         const TouchlineTracksOptions& options) {
  TL_ASSIGN_OR_RETURN(std::string text, ReadFileToString(path));
  return ParseTouchlineTracks(text, path.string(), options);
}

Result<TrackingData> ReadTrackingForEvents(const std::filesystem::path& path,
                                           const std::optional<std::filesystem::path>& metadata,
                                           std::optional<TrackingFormat> format) {
  if (!format) {
    TL_ASSIGN_OR_RETURN(format, SniffTrackingFormat(path));
  }
  switch (*format) {
    case TrackingFormat::kMetricaEpts: {
      std::filesystem::path meta = metadata.value_or(path.parent_path() / "metadata.xml");
      if (!metadata && !std::filesystem::exists(meta))
        return InvalidArgument(path.string() + ": EPTS tracking needs --metadata (metadata.xml)");
      return ReadMetricaEpts(path, meta);
    }
    case TrackingFormat::kMetricaCsv: {
      std::filesystem::path away;
      if (metadata) {
        away = *metadata;
      } else {
        std::string name = path.filename().string();
        for (auto [a, b] : {std::pair{"home", "away"}, std::pair{"Home", "Away"}}) {
          if (auto pos = name.find(a); pos != std::string::npos) {
            name.replace(pos, 4, b);
            away = path.parent_path() / name;
            break;
          }
        }
        if (away.empty())
          return InvalidArgument(path.string() +
                                 ": Metrica CSV: give the away team's file with --metadata");
      }
      return ReadMetricaCsv(path, away);
    }
    case TrackingFormat::kTouchlineTracks:
      return ReadTouchlineTracks(path);
    case TrackingFormat::kSportecXml:
      if (!metadata)
        return InvalidArgument(path.string() +
                               ": DFL/Sportec positions need --metadata (the match information "
                               "XML)");
      return ReadSportecTracking(path, *metadata);
    case TrackingFormat::kTracabDat:
      if (!metadata)
        return InvalidArgument(path.string() +
                               ": TRACAB .dat needs --metadata (the TRACAB XML metadata)");
      return ReadTracabDat(path, *metadata);
    case TrackingFormat::kSkillCorner:
      if (!metadata)
        return InvalidArgument(path.string() +
                               ": SkillCorner tracking needs --metadata (the match meta data "
                               "JSON)");
      return ReadSkillCornerTracking(path, *metadata);
    case TrackingFormat::kPff: {
      if (!metadata)
        return InvalidArgument(path.string() +
                               ": PFF tracking needs --metadata (the metadata JSON)");
      std::string name = metadata->filename().string();
      const auto pos = name.find("metadata");
      if (pos == std::string::npos)
        return InvalidArgument(metadata->string() +
                               ": PFF: cannot find the rosters file (expected the metadata "
                               "file's name with 'metadata' replaced by 'rosters')");
      name.replace(pos, 8, "rosters");
      return ReadPffTracking(path, *metadata, metadata->parent_path() / name);
    }
  }
  return Unsupported("unknown tracking format");
}

}  // namespace touchline::io
