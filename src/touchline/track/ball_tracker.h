// Online ball trackers: one ball track over per-frame ball detections.
// BallTracker::Create builds the tracker BallTrackerOptions::kind names:
//  - greedy: the detection nearest to where the ball was, within a plausible
//    reach (analyze's original tracker, the baseline);
//  - kalman: constant-velocity Kalman filters in image and pitch coordinates,
//    several hypotheses while detections are ambiguous, a full-resolution
//    detection window around the prediction, bounded and plausible gap
//    filling, and possession (the ball held at a player's feet while unseen);
//    see kalman_ball_tracker.h.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <span>
#include <string_view>

#include "touchline/detect/detection.h"
#include "touchline/geometry/homography.h"
#include "touchline/track/tracking_table.h"
#include "touchline/util/ids.h"
#include "touchline/util/status.h"

namespace touchline {

class Detector;

// Ball track ids live in their own range so they never collide with the
// player tracker's ids (which count up from 1).
inline constexpr track_id_t kFirstBallTrackId = 1000000;

enum class BallTrackerKind { kGreedy, kKalman };
std::string_view ToString(BallTrackerKind kind);
// Accepts "greedy" and "kalman".
std::optional<BallTrackerKind> BallTrackerKindFromString(std::string_view name);

// Greedy nearest-neighbour tracker (the baseline).
struct GreedyBallOptions {
  // Shots reach about 35-40 m/s: a pitch-space jump faster than this (plus
  // 1 m of projection noise) is not the same ball.
  double max_speed_mps = 40.0;
  // A detection farther than this from the last ball position (px) starts a
  // new ball track instead of a jump.
  double max_jump_px = 120.0;
  // The ball track ends when no ball is seen for this long (ms).
  double max_lost_ms = 500.0;
  Status Validate() const;
};

// What a ball tracker sees of one frame. Only time_ms and balls are needed;
// the rest lets a tracker do more (pitch motion, a detection window,
// possession) and is ignored by the greedy tracker.
struct BallFrame {
  frame_index_t frame = kInvalidFrameIndex;
  time_ms_t time_ms = 0;                           // Must not decrease (equal: a repeated frame).
  std::span<const Detection> balls;                // Ball detections of the frame detector.
  std::span<const Detection> people;               // Person/player/goalkeeper/referee detections.
  std::optional<Homography> homography;            // Image <- pitch, when calibrated.
  std::optional<cv::Matx23d> image_from_previous;  // Camera motion since the previous frame.
  const cv::Mat* image = nullptr;                  // BGR frame, for a detection window.
};

class BallTracker {
 public:
  virtual ~BallTracker() = default;
  // The ball of this frame (role kBall, box, foot point = centre, pitch
  // position and speed when calibrated, visible=false when predicted), or
  // nothing when the tracker has no ball. An error only from the window
  // detector or a bad input (named).
  virtual Result<std::optional<TrackingRow>> Update(const BallFrame& frame) = 0;
  // Forgets the ball (after a camera cut); ids keep counting.
  virtual void Reset() = 0;
  // Forward passes of the window detector so far (0 without one).
  virtual long long WindowPasses() const { return 0; }
};

std::unique_ptr<BallTracker> MakeGreedyBallTracker(const GreedyBallOptions& options);

}  // namespace touchline
