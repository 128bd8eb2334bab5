// The tracking model that event detection reads: frames with their time,
// every player's pitch position (Touchline's pitch frame, doc/concepts.md)
// and speed, the ball when it is known, and per period the attacking
// direction of each team. Readers of provider formats (io/) and of
// Touchline's own tracks.csv fill it; the rule and learned engines only read it.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "touchline/util/status.h"

namespace touchline::events {

// The two teams. Touchline's tracks.csv team "A" is kHome and "B" kAway;
// providers' home/local team is kHome.
enum class TeamSide { kHome, kAway };
std::string_view ToString(TeamSide side);  // "home", "away"
Result<TeamSide> TeamSideFromString(std::string_view name);
inline TeamSide Opponent(TeamSide side) {
  return side == TeamSide::kHome ? TeamSide::kAway : TeamSide::kHome;
}

enum class PlayerRole { kOutfield, kGoalkeeper };
std::string_view ToString(PlayerRole role);  // "outfield", "goalkeeper"
Result<PlayerRole> PlayerRoleFromString(std::string_view name);

// Direction a team attacks in, in Touchline's pitch frame: kLeftToRight
// attacks the goal at x = pitch length.
enum class AttackDirection { kLeftToRight, kRightToLeft };
std::string_view ToString(AttackDirection direction);  // "left_to_right", "right_to_left"
Result<AttackDirection> AttackDirectionFromString(std::string_view name);

struct PlayerInfo {
  std::string id;    // Provider or track id, unique in the match ("P3578", "track-7").
  std::string name;  // Display name ("Player 11"); may equal id.
  TeamSide team = TeamSide::kHome;
  PlayerRole role = PlayerRole::kOutfield;
};

// Where an object was seen in the video image, for tracking derived from
// video (Touchline's own tracks.csv; providers' tracking has none). The rule
// engine judges who controls the ball here when the ball and the player both
// have one: a broadcast calibration's depth error puts a ball that is at a
// player's feet in the image metres from him on the pitch.
struct ImagePosition {
  double x_px = 0;  // Foot point (a player's box bottom centre; the ball's).
  double y_px = 0;
  double height_px = 0;  // Height of a player's box (0 for the ball).
};

struct PlayerState {
  int player = -1;  // Index into TrackingData::players.
  double x_m = 0;   // Pitch position (doc/concepts.md).
  double y_m = 0;
  double speed_mps = 0;  // Filled by ComputeSpeeds when the source has none.
  std::optional<ImagePosition> image;
};

struct BallState {
  double x_m = 0;
  double y_m = 0;
  std::optional<ImagePosition> image;
};

struct TrackingFrame {
  long long frame = 0;               // Provider frame number (or 0-based decode index).
  int period = 1;                    // 1, 2 (halves), 3, 4 (extra time).
  double time_s = 0;                 // Match clock in seconds (the video's or the provider's own).
  std::vector<PlayerState> players;  // Players seen in this frame only.
  std::optional<BallState> ball;     // Missing: not tracked in this frame.
};

struct PeriodInfo {
  int period = 1;
  AttackDirection home_direction = AttackDirection::kLeftToRight;
  // true: stated by the provider's metadata; false: inferred from where the
  // goalkeepers (or the teams' mean x) stand (InferAttackDirections).
  bool from_metadata = false;
};

struct TrackingData {
  std::string source;  // File name(s) for messages.
  double pitch_length_m = 105;
  double pitch_width_m = 68;
  std::vector<PlayerInfo> players;
  std::vector<PeriodInfo> periods;    // One per period present in frames.
  std::vector<TrackingFrame> frames;  // Increasing time.

  // Direction of `side` in `period` (left to right when the period is unknown).
  AttackDirection Direction(TeamSide side, int period) const;
};

// Checks increasing times, player indices in range, finite coordinates and a
// valid pitch size; the message names the source and frame.
Status ValidateTrackingData(const TrackingData& data);

// Fills every player's speed_mps from positions by a central difference over
// the frames where that player is seen (times from each frame, never a
// nominal rate).
void ComputeSpeeds(TrackingData& data);

// Adds or replaces PeriodInfo for every period in frames whose direction is
// not stated by metadata: the home team attacks away from the side its
// goalkeeper (or, without one, its players' mean x) stands on in that period.
void InferAttackDirections(TrackingData& data);

}  // namespace touchline::events
