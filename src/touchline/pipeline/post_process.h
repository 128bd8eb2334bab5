// The post-match passes over the rows of pass one (never over frames, and
// with bounded windows, so memory does not grow with match length):
//  1. fragment summaries (one small record per track) and global linking of
//     fragments that end and start close in time and place with the same
//     team class into one identity, plus each identity's majority team and
//     role over all its rows (so early rows, written before the team colours
//     were known, get their team too);
//  2. a streaming refinement with a delay window: linear interpolation of
//     gaps up to max_gap_fill_ms when the implied speed is plausible, a
//     centred moving average of pitch positions, speeds from the smoothed
//     positions, and statistics.
#pragma once

#include <filesystem>
#include <map>

#include "touchline/pipeline/analyze_options.h"
#include "touchline/io/tracking_outputs.h"
#include "touchline/pipeline/player_stats.h"
#include "touchline/util/status.h"

namespace touchline {

struct PostProcessOptions {
  double max_player_speed_mps = 12.0;
  double max_ball_speed_mps = 40.0;
  double max_gap_fill_ms = 1000.0;
  double link_max_gap_ms = 2000.0;
  double smoothing_window_ms = 320.0;
  StatsOptions stats;

  static PostProcessOptions From(const AnalyzeOptions& options);
};

struct PostProcessSummary {
  int fragments = 0;
  int links = 0;               // Fragments joined to an earlier one.
  long long interpolated = 0;  // Rows added by gap filling.
  long long rows = 0;          // Rows written.
  std::map<track_id_t, PlayerStats> players;
};

// Reads frames.csv + the raw tracks (pass one), writes the final outputs
// through `writer`.
Result<PostProcessSummary> PostProcessTracks(const std::filesystem::path& frames_csv,
                                             const std::filesystem::path& raw_tracks_csv,
                                             const PostProcessOptions& options, OutputWriter* writer);

}  // namespace touchline
