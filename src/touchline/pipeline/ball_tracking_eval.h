// `touchline eval ball`: per-frame ball track recall and precision of the
// ball trackers (track/ball_tracker.h) against ground truth, every tracker on
// the same input in the same run.
//  - SoccerTrack (soccertrack-samples/sample_bbdf.csv, the ball is object 300
//    in every frame): ball and player detections made from the ground truth
//    with `synth detections` (pipeline/synthetic_detections.h: seeded misses
//    and jitter), plus misses where the ball is inside a player's box
//    (occlusion at the feet) and false "balls" at players' feet and heads
//    (what detectors confuse with the ball). Scores the association part.
//  - DFL label frames (football-players-detection, one frame at a time): the
//    detection window on real broadcast frames, with the prediction off the
//    true ball by a seeded error; scored beside the full-frame detector.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "touchline/detect/detector.h"
#include "touchline/pipeline/synthetic_detections.h"
#include "touchline/track/ball_tracker.h"
#include "touchline/util/json.h"
#include "touchline/util/status.h"

namespace touchline {

// Per-frame score of one ball track. A frame's output is a true positive when
// its centre is within match_radius_px of the ground-truth ball centre.
struct BallTrackScore {
  std::string tracker;
  long long frames = 0;         // Frames scored.
  long long truth_frames = 0;   // Frames with a ground-truth ball.
  long long output_frames = 0;  // Frames where the tracker gave a ball.
  long long true_positives = 0;
  long long predicted_outputs = 0;  // Outputs with visible=false (gap filling, possession).
  long long predicted_true_positives = 0;
  double recall = 0;         // true_positives / truth_frames.
  double precision = 0;      // true_positives / output_frames (1 when no output).
  double mean_error_px = 0;  // Over true positives.
  int tracks = 0;            // Distinct ball track ids output.
};

struct SoccerTrackBallEvalOptions {
  std::string bbdf_path;  // SoccerTrack bbdf CSV.
  // 1-based frame range scored (inclusive); 0 = from the first / to the last.
  long long first_frame = 0;
  long long last_frame = 0;
  double fps = 25.0;
  // Ball detections: synth detections on the ball's ground truth.
  SynthDetectionsOptions ball;
  // Player detections (for possession): synth detections on the players'.
  SynthDetectionsOptions players;
  // Extra miss probability while the ball centre is inside a player's
  // ground-truth box (hidden at the feet).
  double occlusion_miss_rate = 0.7;
  // False balls per frame (Poisson mean): at a random player's feet (70 %)
  // or head (30 %), ball-sized, score U(0.05, 0.7).
  double clutter_per_frame = 0.5;
  double match_radius_px = 10.0;
  std::uint64_t seed = 1;
  Status Validate() const;
};

struct BallEvalReport {
  std::string source;
  // The synthetic ball detections themselves: frames with a detection within
  // the radius (recall) and the share of detections that are the ball.
  double detection_recall = 0;
  double detection_precision = 0;
  std::vector<BallTrackScore> trackers;
};

// Runs each of `trackers` (named, in order) on the same synthetic detections.
Result<BallEvalReport> EvaluateBallTrackersOnSoccerTrack(
    const SoccerTrackBallEvalOptions& options,
    const std::vector<std::pair<std::string, BallTrackerOptions>>& trackers);

struct WindowBallEvalOptions {
  std::string dataset_dir;  // YOLO-format dataset with data.yaml.
  std::string split = "valid";
  int unstretch_width_px = 0;  // Resize each image to this size first (0 = as stored).
  int unstretch_height_px = 0;
  DetectorOptions frame_detector;   // The frame detector (its input size, e.g. 960x544).
  DetectorOptions window_detector;  // Input size = the window.
  // The prediction handed to the window: the true ball centre moved by a
  // uniformly random offset of at most this many pixels (seeded).
  double prior_error_px = 48.0;
  double match_radius_px = 0;  // 0 = the ground-truth box's larger side + 4 px.
  float min_score = 0.1f;      // Best ball detection must score at least this.
  std::uint64_t seed = 1;
  int max_images = 0;
  Status Validate() const;
};

struct WindowBallEvalReport {
  int images = 0;
  int images_with_ball = 0;
  // Best ball detection per image (>= min_score): recall over images with a
  // ball, precision over images where one was output.
  double frame_recall = 0, frame_precision = 0;
  double window_recall = 0, window_precision = 0;
  double frame_ms = 0;   // Mean detector time per frame (all passes).
  double window_ms = 0;  // Mean time of one window pass.
};

Result<WindowBallEvalReport> EvaluateBallWindow(const WindowBallEvalOptions& options);

OrderedJson BallEvalReportToJson(const BallEvalReport& report);
OrderedJson WindowBallEvalReportToJson(const WindowBallEvalReport& report);

}  // namespace touchline
