// Per-player statistics (distance, top speed, sprints) accumulated from a
// stream of tracking rows, so memory does not grow with match length; the
// players block of analyze's summary.json (doc/formats.md).
#pragma once

#include <map>
#include <optional>
#include <string>

#include "touchline/track/tracking_table.h"

namespace touchline {

// Player statistics from a stream of rows (pitch positions and speeds).
struct PlayerStats {
  track_id_t track_id = kInvalidTrackId;
  Role role = Role::kUnknown;
  std::string team;
  long long frames = 0;
  long long frames_on_pitch = 0;  // Rows with a pitch position.
  double distance_m = 0;
  double top_speed_mps = 0;
  int sprints = 0;
  // Running state: the last position distance was counted from, and the
  // time of the last row with a position.
  std::optional<double> last_x_m, last_y_m;
  time_ms_t last_time_ms = 0;
  double above_since_ms = -1;
  bool sprint_counted = false;
};

struct StatsOptions {
  double sprint_speed_mps = 7.0;
  double sprint_min_duration_s = 1.0;
  // Steps across a longer gap are not counted as distance (the player was
  // not seen; a straight line would under- or over-state it).
  double max_step_gap_ms = 1000.0;
  // Distance is summed between positions at least this far apart (a dead
  // band): summing every frame's step would add the position noise (a few
  // cm a frame from foot points and calibration) to the distance, which at
  // 25 fps inflates a jogging player's distance by tens of percent.
  double min_step_m = 0.25;
};

void AccumulateStats(const TrackingRow& row, const StatsOptions& options,
                     std::map<track_id_t, PlayerStats>* stats);

}  // namespace touchline
