// Football events detected from tracking data (doc/events.md has the
// definitions) and Touchline's events.json / events.csv files
// (doc/formats.md). Instantaneous events have end_s == start_s; durational
// ones (carry, pass flight, ball out of play) span start..end.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "touchline/events/tracking_data.h"
#include "touchline/util/status.h"

namespace touchline::events {

enum class EventType {
  kPass,          // Ball played by a player; received (success) or not (failure).
  kCarry,         // A player in control of the ball, from first to last touch.
  kRecovery,      // The team without the ball gains control of a loose ball.
  kBallLost,      // The team in possession loses control (bad pass, tackle, loose touch).
  kInterception,  // A pass cut out by the opponent (the receiver's side); also a recovery.
  kChallenge,     // Two opponents contest the ball within a few metres.
  kShot,          // Fast ball towards the goal mouth.
  kGoal,          // Ball over the goal line between the posts.
  kBallOut,       // The touch that sends the ball over a touchline or goal line.
  kThrowIn,       // Restarts: the first touch after the ball was dead.
  kCorner,
  kGoalKick,
  kKickOff,
  kFreeKick,
};
std::string_view ToString(EventType type);  // "pass", "carry", "ball_lost", "goal_kick", ...
Result<EventType> EventTypeFromString(std::string_view name);
inline constexpr int kNumEventTypes = 14;
bool IsRestart(EventType type);

// Pass types of the built-in tagging schema (attacking.pass.*): lengths
// short < 15 m, medium 15-30 m, long >= 30 m; cross and through ball take
// precedence over the length.
enum class PassType { kShort, kMedium, kLong, kCross, kThroughBall };
std::string_view ToString(PassType type);  // "short", "medium", "long", "cross", "through_ball"
Result<PassType> PassTypeFromString(std::string_view name);

enum class Outcome { kNone, kSuccess, kFailure };
std::string_view ToString(Outcome outcome);  // "", "success", "failure"
Result<Outcome> OutcomeFromString(std::string_view name);

// Which engine produced an event.
enum class EventSource { kRules, kLearned, kHybrid, kGroundTruth };
std::string_view ToString(EventSource source);  // "rules", "learned", "hybrid", "ground_truth"
Result<EventSource> EventSourceFromString(std::string_view name);

struct Event {
  EventType type = EventType::kPass;
  double start_s = 0;  // Match clock (TrackingFrame::time_s).
  double end_s = 0;
  long long start_frame = 0;  // Tracking frame numbers of start and end.
  long long end_frame = 0;
  int period = 1;
  std::optional<TeamSide> team;  // The acting team.
  std::string player;            // Acting player's id (PlayerInfo::id); empty: unknown.
  std::string receiver;          // Passes: the team-mate who received it.
  std::optional<double> start_x_m, start_y_m;  // Where it started (pitch frame).
  std::optional<double> end_x_m, end_y_m;      // Where it ended.
  std::optional<PassType> pass_type;           // Passes only.
  Outcome outcome = Outcome::kNone;
  double confidence = 1;  // 0..1, see doc/events.md.
  EventSource source = EventSource::kRules;
};

// State events: the ball in play, and which team has possession.
enum class SpanKind { kBallInPlay, kPossession };
std::string_view ToString(SpanKind kind);  // "ball_in_play", "possession"
Result<SpanKind> SpanKindFromString(std::string_view name);

struct PlaySpan {
  SpanKind kind = SpanKind::kBallInPlay;
  std::optional<TeamSide> team;  // kPossession: the team in possession.
  double start_s = 0;
  double end_s = 0;
};

// Pass length class of the built-in schema for a length in metres.
PassType PassTypeForLength(double length_m);

// events.json: {"format": "touchline-events", "version": 1, "source": ...,
// "pitch": {...}, "events": [...]}; events.csv: one row per event.
std::string FormatEventsJson(const std::vector<Event>& events,
                             const std::vector<PlaySpan>& spans = {},
                             const TrackingData* tracking = nullptr);
std::string FormatEventsCsv(const std::vector<Event>& events);
Result<std::vector<Event>> ParseEventsJson(std::string_view text, std::string_view source);
Result<std::vector<Event>> ReadEventsJson(const std::filesystem::path& path);

}  // namespace touchline::events
