// Online ball trackers: one ball track over per-frame ball detections.
// BallTracker::Create builds the tracker BallTrackerOptions::kind names:
//  - greedy: the detection nearest to where the ball was, within a plausible
//    reach (analyze's original tracker, the baseline);
//  - kalman: constant-velocity Kalman filters in image and pitch coordinates,
//    several hypotheses while detections are ambiguous, a full-resolution
//    detection window around the prediction, bounded and plausible gap
//    filling, and possession (the ball held at a player's feet while unseen);
//    see KalmanBallOptions below.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <span>
#include <string_view>

#include "touchline/detect/detection.h"
#include "touchline/geometry/homography.h"
#include "touchline/math/state_io.h"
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
  // The whole state for a checkpoint (math/state_io.h); see Tracker.
  virtual void SaveState(StateWriter& out) const = 0;
  virtual Status LoadState(StateReader& in) = 0;
  // Forward passes of the window detector so far (0 without one).
  virtual long long WindowPasses() const { return 0; }
};

std::unique_ptr<BallTracker> MakeGreedyBallTracker(const GreedyBallOptions& options);

// The Kalman tracker (kalman_ball_tracker.cc):
//  - motion: constant-velocity Kalman filters (white-noise acceleration,
//    Bar-Shalom et al. 2001, ch. 6) on the ball centre in image pixels, moved
//    by the camera motion when given, and on the pitch position in metres when
//    calibrated; the pitch filter gives the speed and the physical gate;
//  - several hypotheses: while detections are ambiguous every gated
//    detection branches a hypothesis (plus a "missed" branch and births from
//    ungated detections); each hypothesis carries a score (detection score and
//    fit, a penalty per miss, exponential forgetting) and the best confirmed
//    one is the output (a single-target multiple-hypothesis tracker, Reid
//    1979, pruned to the best max_hypotheses);
//  - a detection window: when no frame detection fits the prediction, an
//    optional window detector runs on a full-resolution crop centred on it
//    (one small forward pass instead of tiling the whole frame);
//  - gap filling: an unseen ball is predicted (visible=false) for at most
//    max_predict_ms, its speed capped at max_speed_mps and slowed by rolling
//    friction, and a re-detection must be reachable at that speed (no
//    teleporting);
//  - possession: a slow ball lost within reach of a player's feet stays at
//    that player's feet (the nearest person detection, followed from frame to
//    frame) for at most possession_max_ms.
struct KalmanBallOptions {
  // Image filter: white-noise acceleration (px/s^2, std) and measurement
  // noise (px). A kick changes the ball's velocity within a frame, so the
  // acceleration noise is large.
  double image_accel_std_pxps2 = 2000.0;
  double image_measurement_std_px = 3.0;
  // Velocity prior of a new hypothesis (px/s, std): a typical ball speed in
  // the image, not the largest (a wide prior lets two false detections in a
  // row confirm a hypothesis).
  double birth_velocity_std_pxps = 600.0;
  // Pitch filter (when calibrated): acceleration (m/s^2) and measurement
  // noise (m, projection of a few pixels on a wide shot).
  double pitch_accel_std_mps2 = 40.0;
  double pitch_measurement_std_m = 0.5;
  // A detection fits a hypothesis when its squared Mahalanobis distance to
  // the prediction (image, 2 dof) is below this (13.8 = 99.9 %) or it lies
  // within min_gate_px of it.
  double gate_chi2 = 13.8;
  double min_gate_px = 6.0;
  // Physical limits: shots reach 35-40 m/s (pitch gate, + 1 m of projection
  // noise); uncalibrated, no ball moves more than max_speed_pxps.
  double max_speed_mps = 40.0;
  double max_speed_pxps = 3000.0;
  // Detections below this score are ignored.
  double min_score = 0.05;
  // Hypotheses kept after each frame.
  int max_hypotheses = 6;
  // A hypothesis is output once it has this many detections.
  int confirm_hits = 2;
  // Hypothesis score: score_forget * score + (hit: detection score + 1 -
  // d2 / gate_chi2; miss: -miss_penalty).
  double score_forget = 0.9;
  double miss_penalty = 0.4;
  // A hypothesis whose detections stay within static_radius_px for longer
  // than static_after_ms earns static_hit_weight of a hit: broadcast frames
  // hold fixed ball look-alikes (bench gear, markings, advertising) that are
  // detected in every frame, while the ball in play moves.
  double static_radius_px = 3.0;
  double static_after_ms = 1000.0;
  double static_hit_weight = 0.3;
  // Unseen ball: predicted (visible=false) for at most max_predict_ms after
  // its last detection; a hypothesis is dropped after max_lost_ms. Rolling
  // friction slows a predicted ball with this time constant.
  double max_predict_ms = 600.0;
  double max_lost_ms = 1200.0;
  double friction_time_constant_s = 2.0;
  // Possession: a ball lost at most possession_reach (x the person box
  // height) from a person's foot point, moving at most possession_max_pxps,
  // stays at that person's feet (at its offset from the foot point when
  // possession began) for at most possession_max_ms.
  double possession_reach = 0.3;
  double possession_max_pxps = 800.0;
  double possession_max_ms = 2000.0;
  // Detection window (with a window detector): side of the full-resolution
  // crop around the prediction, in pixels (the window detector's input size).
  int window_width_px = 320;
  int window_height_px = 320;
  Status Validate() const;
};

// window_detector (not owned, may be null): a detector whose input size is
// the window size, run on a full-resolution crop around the prediction when
// no frame detection fits.
std::unique_ptr<BallTracker> MakeKalmanBallTracker(const KalmanBallOptions& options,
                                                   Detector* window_detector);

struct BallTrackerOptions {
  BallTrackerKind kind = BallTrackerKind::kKalman;
  GreedyBallOptions greedy;  // Used when kind == kGreedy.
  KalmanBallOptions kalman;  // Used when kind == kKalman.
  Status Validate() const;
};

// Builds the tracker options.kind names; window_detector (not owned, may be
// null) is used by the kalman tracker only. Error naming the bad option.
Result<std::unique_ptr<BallTracker>> CreateBallTracker(const BallTrackerOptions& options,
                                                       Detector* window_detector = nullptr);

}  // namespace touchline
