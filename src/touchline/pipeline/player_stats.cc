#include "touchline/pipeline/player_stats.h"

#include <algorithm>
#include <cmath>

namespace touchline {

void AccumulateStats(const TrackingRow& row, const StatsOptions& o,
                     std::map<track_id_t, PlayerStats>* stats) {
  if (row.role == Role::kBall) return;
  PlayerStats& s = (*stats)[row.track_id];
  s.track_id = row.track_id;
  s.role = row.role;
  if (!row.team.empty()) s.team = row.team;
  ++s.frames;
  if (!row.x_m || !row.y_m) return;
  ++s.frames_on_pitch;
  bool move_anchor = !s.last_x_m || row.time_ms - s.last_time_ms > o.max_step_gap_ms;
  if (!move_anchor) {
    const double step = std::hypot(*row.x_m - *s.last_x_m, *row.y_m - *s.last_y_m);
    if (step >= o.min_step_m) {
      s.distance_m += step;
      move_anchor = true;
    }
  }
  if (row.speed_mps) {
    s.top_speed_mps = std::max(s.top_speed_mps, *row.speed_mps);
    if (*row.speed_mps > o.sprint_speed_mps) {
      if (s.above_since_ms < 0) {
        s.above_since_ms = row.time_ms;
        s.sprint_counted = false;
      }
      if (!s.sprint_counted && row.time_ms - s.above_since_ms >= 1000.0 * o.sprint_min_duration_s) {
        ++s.sprints;
        s.sprint_counted = true;
      }
    } else {
      s.above_since_ms = -1;
    }
  }
  if (move_anchor) {
    s.last_x_m = row.x_m;
    s.last_y_m = row.y_m;
  }
  s.last_time_ms = row.time_ms;
}

}  // namespace touchline
