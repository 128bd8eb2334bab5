// Rule-based event detection over tracking data: the "rule-based engine"
// and "post-processing" stages of the hybrid architecture in section 23.6 of
// the domain chapter. It finds who controls the ball frame by frame (nearest
// player within reach, with fly-by rejection), smooths that into control
// segments, and reads football from the sequence of segments and dead balls:
// carries, passes (receiver, outcome, type), possession changes (recovery,
// ball lost, interception, challenge), shots (smoothed ball speed towards
// the goal mouth), goals, balls out and the restarts after them. Rules,
// thresholds and where each default was chosen are in doc/events.md.
#pragma once

#include <string>
#include <vector>

#include "touchline/events/event.h"
#include "touchline/events/tracking_data.h"
#include "touchline/util/status.h"

namespace touchline::events {

struct RuleEngineOptions {
  // Control: a player controls the ball when it is within this distance of
  // him (metres). Reach plus tracking error; 1.5 m keeps Metrica's receptions
  // (ball on the player, < 0.3 m) and leaves fly-bys at 2 m out.
  double control_radius_m = 1.5;
  // Tracking from video (tracks.csv: image positions beside the pitch ones):
  // who is near the ball, and how fast it moves relative to him, is measured
  // in the image, in metres at the player's distance (his box height is
  // person_height_m), so the control, fly-by and challenge rules keep their
  // meaning where the calibration's depth error is metres. Provider tracking
  // has no image positions and is not affected.
  bool image_control = true;
  double person_height_m = 1.8;
  // A ball faster than this (m/s, smoothed) near a player only counts as a
  // touch when its velocity changes by at least touch_velocity_change_mps:
  // a pass flying past a player is not a touch.
  double flyby_speed_mps = 5.0;
  double touch_velocity_change_mps = 3.0;
  // Window before and after a frame over which the velocity change of a
  // touch is measured (s); 0.1 s is 2-3 frames at 25 fps.
  double touch_window_s = 0.1;
  // Half-width of the window for smoothed ball velocity (s); 0.12 s is 3
  // frames either side at 25 fps.
  double ball_smoothing_s = 0.12;
  // A control segment of another player shorter than this, inside one
  // player's control, is flicker and is removed (s).
  double flicker_s = 0.2;
  // Two segments of the same player are one carry when the gap between them
  // is shorter than this (s) and the ball stays within carry_radius_m.
  double carry_gap_s = 1.0;
  double carry_radius_m = 4.0;
  // The ball is dead when missing for longer than this (s).
  double missing_dead_s = 0.8;
  // The ball is out when beyond a touchline or goal line by more than this (m).
  double out_margin_m = 0.3;
  // A dead ball whose last seen position is within this of a line went out
  // over it; otherwise it is a stoppage (restart: free kick).
  double line_proximity_m = 3.0;
  // A possession change counts as a failed pass (plus interception) rather
  // than ball lost + recovery when the ball travelled at least this far (m).
  double failed_pass_min_m = 5.0;
  // Shots: smoothed speed just after the kick at least shot_min_speed_mps
  // (the chapter's rule uses 17 m/s on broadcast tracking; a lower value
  // keeps placed shots), kicked within shot_max_distance_m of the goal
  // centre, and the straight path crossing the goal line between the posts
  // widened by goal_mouth_margin_m each side.
  double shot_min_speed_mps = 12.0;
  double shot_max_distance_m = 30.0;
  // 4 m: chosen on synthetic training seeds 1-10 (doc/events.md): a shot
  // that misses still counts as one.
  double goal_mouth_margin_m = 4.0;
  // A goal needs the ball over the goal line (by out_margin_m) between the
  // posts plus goal_post_margin_m (ball radius and tracking error).
  double goal_post_margin_m = 0.25;
  // Challenge: an opponent within this distance of the ball when a player
  // takes control (m).
  double challenge_radius_m = 0.5;
  // Through ball: a forward pass of at least this length (m) received beyond
  // the opponents' last outfield defender.
  double through_ball_min_m = 10.0;
  // Hybrid: shot probability from the learned classifier that makes a kick a shot.
  double learned_shot_threshold = 0.5;
  // Events below this confidence are dropped (0: keep all).
  double min_confidence = 0.0;
  // Metrica's annotators log a carry for every reception, even a one-touch
  // pass; false keeps only carries of at least min_carry_s.
  bool carry_on_every_control = true;
  double min_carry_s = 0.5;

  Status Validate() const;
};

// What the ball did after a kick (the end of a control segment): the
// features of the learned shot classifier (events/kick_classifier.h), in the
// order of KickFeatureNames().
struct KickFeatures {
  double time_s = 0;
  long long frame = 0;
  double speed_after_mps = 0;     // Smoothed ball speed just after the kick.
  double distance_to_goal_m = 0;  // Ball to the attacked goal's centre.
  double goal_line_offset_m =
      99;                  // |y - W/2| where the straight path meets the goal line; 99 away.
  double cos_to_goal = 0;  // Cosine between the ball's direction and the goal centre.
  double travel_m = 0;     // Ball travel until the next control or dead ball.
  double flight_s = 0;     // Time until then.
  double ends_dead = 0;    // 1 when a dead ball follows before anyone controls it.
  double ends_over_goal_line = 0;        // 1 when it went over the attacked goal line (or in).
  double next_same_team = 0;             // 1 team-mate, 0 opponent, -1 nobody (dead ball or end).
  double nearest_opponent_m = 0;         // Opponent nearest the ball at the kick.
  double distance_from_goal_line_m = 0;  // Along x, to the attacked goal line.
};
const std::vector<std::string>& KickFeatureNames();
std::vector<float> KickFeatureVector(const KickFeatures& f);

// A learned decision whether a kick is a shot (the "ML classification
// engine" of the hybrid); the rules' own test is used without one.
class KickClassifier {
 public:
  virtual ~KickClassifier() = default;
  // Probability in 0..1 that the kick is a shot.
  virtual double ShotProbability(const KickFeatures& features) const = 0;
};

struct RuleEngineSummary {
  std::vector<Event> events;        // In start-time order.
  std::vector<KickFeatures> kicks;  // Every kick, in time order.
  std::vector<PlaySpan> spans;
  int frames = 0;
  int frames_with_ball = 0;
  int control_segments = 0;
  int flicker_removed = 0;
  int flybys_rejected = 0;
};

// Runs the rules. `data` needs speeds and directions (ComputeSpeeds,
// InferAttackDirections); the readers in io/ provide both.
// With `shots` (the hybrid), a kick is a shot when the classifier's
// probability is at least options.learned_shot_threshold; shots and goals
// then carry source kHybrid and the probability as confidence.
Result<RuleEngineSummary> DetectEventsByRules(const TrackingData& data,
                                              const RuleEngineOptions& options = {},
                                              const KickClassifier* shots = nullptr);

}  // namespace touchline::events
