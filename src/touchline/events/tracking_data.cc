#include "touchline/events/tracking_data.h"

#include <fmt/format.h>

#include <cmath>
#include <map>

namespace touchline::events {

std::string_view ToString(TeamSide side) { return side == TeamSide::kHome ? "home" : "away"; }

Result<TeamSide> TeamSideFromString(std::string_view name) {
  if (name == "home") return TeamSide::kHome;
  if (name == "away") return TeamSide::kAway;
  return InvalidArgument(fmt::format("unknown team side '{}' (expected home or away)", name));
}

std::string_view ToString(PlayerRole role) {
  return role == PlayerRole::kGoalkeeper ? "goalkeeper" : "outfield";
}

Result<PlayerRole> PlayerRoleFromString(std::string_view name) {
  if (name == "outfield") return PlayerRole::kOutfield;
  if (name == "goalkeeper") return PlayerRole::kGoalkeeper;
  return InvalidArgument(
      fmt::format("unknown player role '{}' (expected outfield or goalkeeper)", name));
}

std::string_view ToString(AttackDirection direction) {
  return direction == AttackDirection::kLeftToRight ? "left_to_right" : "right_to_left";
}

Result<AttackDirection> AttackDirectionFromString(std::string_view name) {
  if (name == "left_to_right") return AttackDirection::kLeftToRight;
  if (name == "right_to_left") return AttackDirection::kRightToLeft;
  return InvalidArgument(
      fmt::format("unknown attack direction '{}' (expected left_to_right or right_to_left)", name));
}

AttackDirection TrackingData::Direction(TeamSide side, int period) const {
  AttackDirection home = AttackDirection::kLeftToRight;
  for (const auto& p : periods) {
    if (p.period == period) home = p.home_direction;
  }
  if (side == TeamSide::kHome) return home;
  return home == AttackDirection::kLeftToRight ? AttackDirection::kRightToLeft
                                               : AttackDirection::kLeftToRight;
}

Status ValidateTrackingData(const TrackingData& data) {
  if (!(data.pitch_length_m > data.pitch_width_m && data.pitch_width_m > 0 &&
        std::isfinite(data.pitch_length_m))) {
    return InvalidArgument(fmt::format("{}: pitch {} x {} m: length must exceed width > 0",
                                       data.source, data.pitch_length_m, data.pitch_width_m));
  }
  double last_time = -INFINITY;
  for (const auto& f : data.frames) {
    if (!std::isfinite(f.time_s) || f.time_s <= last_time) {
      return InvalidArgument(fmt::format("{}: frame {}: time {} s is not after the previous {} s",
                                         data.source, f.frame, f.time_s, last_time));
    }
    last_time = f.time_s;
    for (const auto& p : f.players) {
      if (p.player < 0 || p.player >= static_cast<int>(data.players.size())) {
        return InvalidArgument(fmt::format("{}: frame {}: player index {} out of range",
                                           data.source, f.frame, p.player));
      }
      if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m)) {
        return InvalidArgument(fmt::format("{}: frame {}: player {}: non-finite position",
                                           data.source, f.frame, data.players[p.player].id));
      }
    }
    if (f.ball && (!std::isfinite(f.ball->x_m) || !std::isfinite(f.ball->y_m))) {
      return InvalidArgument(
          fmt::format("{}: frame {}: non-finite ball position", data.source, f.frame));
    }
  }
  return OkStatus();
}

void ComputeSpeeds(TrackingData& data) {
  // Per player: (frame index, slot) of every sighting, in time order.
  std::vector<std::vector<std::pair<size_t, size_t>>> seen(data.players.size());
  for (size_t i = 0; i < data.frames.size(); ++i) {
    for (size_t k = 0; k < data.frames[i].players.size(); ++k) {
      seen[static_cast<size_t>(data.frames[i].players[k].player)].push_back({i, k});
    }
  }
  // A gap longer than this is not differenced across (the player left the view).
  constexpr double kMaxGapS = 1.0;
  for (const auto& s : seen) {
    for (size_t j = 0; j < s.size(); ++j) {
      const size_t a = j > 0 ? j - 1 : j;
      const size_t b = j + 1 < s.size() ? j + 1 : j;
      const auto& fa = data.frames[s[a].first];
      const auto& fb = data.frames[s[b].first];
      const double dt = fb.time_s - fa.time_s;
      auto& p = data.frames[s[j].first].players[s[j].second];
      if (a == b || dt <= 0 || dt > 2 * kMaxGapS) {
        p.speed_mps = 0;
        continue;
      }
      const auto& pa = fa.players[s[a].second];
      const auto& pb = fb.players[s[b].second];
      p.speed_mps = std::hypot(pb.x_m - pa.x_m, pb.y_m - pa.y_m) / dt;
    }
  }
}

void InferAttackDirections(TrackingData& data) {
  // Per period: mean x of the home goalkeeper, of the away goalkeeper, and of
  // each team's players.
  struct Sums {
    double gk_x[2] = {0, 0};
    int gk_n[2] = {0, 0};
    double x[2] = {0, 0};
    int n[2] = {0, 0};
  };
  std::map<int, Sums> sums;
  for (const auto& f : data.frames) {
    Sums& s = sums[f.period];
    for (const auto& p : f.players) {
      const PlayerInfo& info = data.players[static_cast<size_t>(p.player)];
      const int t = info.team == TeamSide::kHome ? 0 : 1;
      s.x[t] += p.x_m;
      ++s.n[t];
      if (info.role == PlayerRole::kGoalkeeper) {
        s.gk_x[t] += p.x_m;
        ++s.gk_n[t];
      }
    }
  }
  for (const auto& [period, s] : sums) {
    bool stated = false;
    for (const auto& p : data.periods) stated |= p.period == period && p.from_metadata;
    if (stated) continue;
    // Home defends the left goal when its goalkeeper stands left of the away
    // goalkeeper (or, lacking goalkeepers, its mean x is smaller).
    double home_x = 0, away_x = 0;
    if (s.gk_n[0] > 0 && s.gk_n[1] > 0) {
      home_x = s.gk_x[0] / s.gk_n[0];
      away_x = s.gk_x[1] / s.gk_n[1];
    } else if (s.n[0] > 0 && s.n[1] > 0) {
      home_x = s.x[0] / s.n[0];
      away_x = s.x[1] / s.n[1];
    }
    PeriodInfo info{
        period, home_x <= away_x ? AttackDirection::kLeftToRight : AttackDirection::kRightToLeft,
        false};
    bool replaced = false;
    for (auto& p : data.periods) {
      if (p.period == period) {
        p = info;
        replaced = true;
      }
    }
    if (!replaced) data.periods.push_back(info);
  }
}

}  // namespace touchline::events
