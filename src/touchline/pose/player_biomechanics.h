// Biomechanics over time, per tracked player: one sample per pose (the rows
// of biomechanics.csv), per-player summaries (posture, arm swing, stride
// frequency, the chapter's posture fatigue index) and kick analyses at
// ball-speed peaks near a player's foot, with the goalkeeper's set position
// before kicks towards a goal. Definitions and failure cases:
// doc/biomechanics.md.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "touchline/detect/detection.h"
#include "touchline/geometry/homography.h"
#include "touchline/pose/biomechanics.h"
#include "touchline/pose/keypoints.h"
#include "touchline/track/tracking_table.h"
#include "touchline/util/status.h"

namespace touchline {

struct FatigueOptions {
  // Early and late windows in seconds of video time. nullopt = proportional
  // to the video: the chapter's t < 15' and t > 75' of a 90' match, i.e. the
  // first and last sixth of the video (a clip is not a match).
  std::optional<std::pair<double, double>> early_s;
  std::optional<std::pair<double, double>> late_s;
  // Seconds with a reliable trunk lean needed in each window.
  int min_seconds = 3;
};

struct KickOptions {
  // A kick is a rise of the (median-filtered) ball speed by at least this
  // much between the 200 ms before and after a frame ...
  double min_speed_gain_mps = 4.0;
  // ... to at least this speed ...
  double min_speed_after_mps = 6.0;
  // ... with a player's ankle within this many body heights of the ball on
  // screen. Kicks closer than min_separation_ms keep the larger gain.
  double max_ankle_distance = 0.35;
  double min_separation_ms = 500;
  // A kick is towards a goal when the ball's direction after it crosses that
  // goal line within this distance of the goal's centre (half the goal
  // width, 3.66 m, plus 3 m for the direction's uncertainty).
  double goal_half_width_margin_m = 6.66;
};

struct BiomechanicsRunOptions {
  BiomechanicsOptions angles;
  FatigueOptions fatigue;
  KickOptions kicks;
  // Arm swing amplitude is measured over windows of this length.
  double arm_swing_window_ms = 1000;
  // Stride frequency needs runs of visible ankles at least this long.
  double stride_min_run_ms = 1500;
  // Angular velocities use neighbours at most this far apart in time.
  double max_gap_ms = 200;
  double pitch_length_m = 105;
  double pitch_width_m = 68;

  Status Validate() const;
};

// One row of biomechanics.csv.
struct BiomechanicsSample {
  frame_index_t frame = kInvalidFrameIndex;
  time_ms_t time_ms = 0;
  track_id_t track_id = kInvalidTrackId;
  Role role = Role::kUnknown;
  std::string team;
  bool reliable = false;
  PoseAngles angles;
  std::optional<PitchHeading> body_facing;
  std::optional<PitchHeading> head_facing;
  // d(knee flexion)/dt, deg/s (the chapter's omega), central differences.
  std::optional<double> knee_velocity_left_dps, knee_velocity_right_dps;
};

struct FatigueIndex {
  double value = 0;           // Late / early mean trunk lean.
  double standard_error = 0;  // Delta method over per-second means.
  double early_trunk_lean_deg = 0;
  double late_trunk_lean_deg = 0;
  int early_seconds = 0;
  int late_seconds = 0;
};

struct PlayerBiomechanics {
  track_id_t track_id = kInvalidTrackId;
  Role role = Role::kUnknown;
  std::string team;
  int samples = 0;
  int reliable_samples = 0;
  // Medians over reliable samples.
  std::optional<double> trunk_lean_deg;
  std::optional<double> knee_flexion_deg;  // Both legs.
  std::optional<double> arm_swing_amplitude_deg;
  std::optional<double> stride_frequency_hz;
  std::optional<FatigueIndex> fatigue;
  std::string fatigue_note;  // Why there is no index, when there is none.
};

struct GoalkeeperSetPosition {
  track_id_t track_id = kInvalidTrackId;
  int frames = 0;  // Poses in the 0.5 s before the kick.
  std::optional<double> knee_flexion_deg;
  // Wrists above the ankles, in body heights (box height): ~0.5 hands at the
  // hips, ~0.75 at the chest.
  std::optional<double> hand_height;
};

struct KickAnalysis {
  frame_index_t frame = kInvalidFrameIndex;
  time_ms_t time_ms = 0;
  track_id_t track_id = kInvalidTrackId;  // The kicker.
  std::string kicking_leg;                // "left" or "right".
  double ball_speed_before_mps = 0;
  double ball_speed_after_mps = 0;
  std::optional<double> plant_foot_distance_m;  // Through the homography.
  double plant_foot_distance_body_heights = 0;  // On screen.
  std::optional<double> knee_flexion_deg;       // Kicking leg at impact.
  std::optional<double> knee_velocity_dps;
  // Angle between the kicker's run-up (pitch velocity in the 0.5 s before)
  // and the ball's direction after the kick, degrees in [0, 180].
  std::optional<double> approach_angle_deg;
  bool towards_goal = false;
  std::optional<GoalkeeperSetPosition> goalkeeper;
};

struct BiomechanicsReport {
  std::vector<BiomechanicsSample> samples;  // Sorted by track, then time.
  std::vector<PlayerBiomechanics> players;  // Sorted by track id.
  std::vector<KickAnalysis> kicks;          // Sorted by time.
};

// `poses`: smoothed poses of tracked people (any order); `rows`: tracks.csv
// rows of the same run (roles, teams, pitch positions, the ball);
// `homographies`: image->pitch per frame where calibrated.
Result<BiomechanicsReport> AnalyzeBiomechanics(
    const std::vector<PoseKeypoints>& poses, const std::vector<TrackingRow>& rows,
    const std::map<frame_index_t, Homography>& homographies, const BiomechanicsRunOptions& options);

// Stride frequency (Hz) of one run: zero crossings (with hysteresis) of the
// signed ankle separation along the direction of travel, two steps per
// stride. nullopt with fewer than two crossings.
std::optional<double> StrideFrequencyHz(const std::vector<double>& times_ms,
                                        const std::vector<double>& separation,
                                        double hysteresis = 0.04);

std::string FormatBiomechanicsCsvHeader();
std::string FormatBiomechanicsCsvRow(const BiomechanicsSample& s);

}  // namespace touchline
