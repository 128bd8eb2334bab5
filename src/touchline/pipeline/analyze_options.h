// Options of `touchline analyze`: the mode (post-match or real-time), the
// model, the calibration, every stage's options, and a JSON config file that
// overrides them (format in doc/formats.md, "analyze config").
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "touchline/calib/line_calibration.h"
#include "touchline/calib/pitch_tracker.h"
#include "touchline/detect/detector.h"
#include "touchline/pipeline/carry_stage.h"
#include "touchline/pipeline/pose_stage.h"
#include "touchline/team/team_classifier.h"
#include "touchline/team/team_voter.h"
#include "touchline/team/torso_color.h"
#include "touchline/track/ball_tracker.h"
#include "touchline/track/camera_motion.h"
#include "touchline/track/tracker.h"
#include "touchline/util/json.h"
#include "touchline/util/status.h"
#include "touchline/video/shot_cut.h"

namespace touchline {

// Post-match: every pass, larger input, refined output. Real-time: one
// online pass with bounded per-frame latency and a lighter configuration.
enum class AnalyzeMode { kPostMatch, kRealTime };
std::string_view ToString(AnalyzeMode mode);
// Accepts "postmatch" and "realtime".
std::optional<AnalyzeMode> AnalyzeModeFromString(std::string_view name);

struct AnalyzeOptions {
  // The detector's pitch mask is on: people off the pitch (staff, ball boys,
  // the crowd) would otherwise be tracked and, worse, clustered as a "team".
  //
  // Camera motion with 500 corners, not BoT-SORT's 1000 (`touchline track`
  // keeps those): BoT-SORT finds them at half of 1080p, analyze at most
  // 640 px wide (camera_motion.max_width_px), so 500 is about the same
  // density of corners per image area; on a 1080p clip the estimated motion
  // moves by at most 0.6 px at the frame's corners and the track stage
  // costs 2 ms a frame less (bench/RESULTS.md, sixth session). The corners
  // are followed from frame to frame and found afresh only when fewer than
  // half remain (camera_motion.refill_fraction; BoT-SORT finds them on
  // every frame): corner finding was a third of the estimate's cost, and
  // the motion moves by at most 0.16 px at the frame's corners on the DFL
  // clip (bench/RESULTS.md, seventh session).
  AnalyzeOptions() {
    detector.pitch_mask.enabled = true;
    camera_motion.max_corners = 500;
    camera_motion.refill_fraction = 0.5;
  }

  std::string video;    // Input: file, folder or stream (video/frame_source.h).
  std::string out_dir;  // Output folder (created).
  // Replace the outputs of an earlier run in out_dir (and only those files);
  // without it such a folder is refused (pipeline/run_folder.h). Not a config
  // file key: replacing results is decided on the command line.
  bool overwrite = false;
  // Post-match mode: a checkpoint every this many seconds of video (0 =
  // none), so that --resume continues a run that was killed (checkpoint.h).
  double checkpoint_every_s = 300.0;
  // Continue the run of out_dir from its checkpoint instead of starting.
  bool resume = false;
  // The --config file the options were read from (fingerprinted by the
  // checkpoint: its keys shape the rows); empty when none.
  std::string config_file;
  AnalyzeMode mode = AnalyzeMode::kPostMatch;
  // calib.json (`touchline calibrate`) for the first frame; empty = find the
  // calibration from the pitch lines (auto_calibration below).
  std::string calibration;
  // While the clip is uncalibrated (no --calibration, after a camera cut
  // that re-anchoring on the last homography could not bridge, or after the
  // calibration was lost), calibrate from the image alone (the landmark
  // model, backed by the line search: calib/image_calibration.h), right
  // after a cut and otherwise at most once every
  // auto_calibration_interval_frames frames. Off: frames stay uncalibrated
  // until a given calibration. Interval 0: the mode's default
  // (ApplyModeDefaults): 12 post-match; 25 in real time, where a model try
  // (about 50 ms of both cores) on a view that cannot be calibrated would
  // otherwise take a tenth of the machine from the live frames.
  bool auto_calibration = true;
  int auto_calibration_interval_frames = 0;
  // While tries keep failing in a shot, the gap between them doubles up to
  // this many frames (frame_policy.h; at least the interval above).
  int auto_calibration_max_interval_frames = 25;
  // The line search backs up the landmark model after N, 3N, 7N, ...
  // failed tries in a shot (N = this; frame_policy.h); 0: never. -1: the
  // mode's default (ApplyModeDefaults): 10 post-match, 0 in real time. With
  // the shipped landmark model the line search calibrated no image
  // correctly that the model refused on pitch-keypoints train and valid or
  // players-on-pitch (bench/RESULTS.md), at ten times its cost: rarely.
  int line_search_every_tries = -1;
  LineCalibrationOptions line_calibration;
  // Detector model; empty = DefaultDetectorModel() (detect/detector.h: the
  // soccer-trained YOLOX-nano in models/, card beside it).
  std::string model;
  // Detector input size (px, multiples of 32); 0 = the mode's default:
  // post-match 960x544 (players of a wide shot stay >= 10 px tall), real-time
  // 640x352 (about half the compute).
  int input_width_px = 0;
  int input_height_px = 0;
  // Set by ApplyModeDefaults when the size above was filled from the mode
  // (not given).
  bool input_size_default = false;
  // detections.jsonl (`touchline detect`, detect/detections_file.h) to use
  // instead of running the detector: re-analysing with cached detections,
  // or ground-truth boxes in tests. Its frames must match the video's.
  std::string detections;
  long long max_frames = 0;  // Stop after this many frames; 0 = all.
  // Detector runs per video second (pipeline/frame_policy.h); between them
  // the boxes are carried by optical flow (pipeline/carry_stage.h). 0 =
  // every frame; negative = the mode's default (10 Hz in both modes).
  double detection_hz = -1;
  // A tracked calibration is pulled onto the pitch lines every this many
  // frames and follows the camera by flow alone in between; 0 = the mode's
  // default (5).
  int line_refine_interval_frames = 0;
  // Read a video file at its own frame rate, as a live feed (real time):
  // frames that arrive while the pipeline is busy are dropped and counted
  // (summary.json "dropped_frames"). Streams are always live.
  bool live = false;
  // Decode and detection in threads of their own beside the other stages
  // (pipeline/online_pass.h); the outputs are the same either way.
  bool threads = true;
  CarryStageOptions carry;
  bool write_videos = true;          // annotated.mp4 and radar.mp4.
  std::string video_codec = "mp4v";  // VideoWriter FourCC (always available in FFmpeg).

  DetectorOptions detector;  // model/size filled from the fields above.
  TorsoColorOptions torso;
  TeamClusterOptions team;
  TeamVoterOptions voter;
  // Torso colours gathered before the team colours are fitted (about 10
  // frames of a wide shot), and frames over which they are spread.
  int team_fit_samples = 120;
  int team_fit_min_frames = 8;
  TrackerOptions tracker;
  CameraMotionOptions camera_motion;  // Used for tracking while uncalibrated.
  PitchTrackerOptions pitch_tracker;
  ShotCutOptions shot_cut;

  // Physical limits. Top sprint speeds in elite football are about
  // 9.5-10.5 m/s (Bundesliga's published record is 36.5 km/h = 10.1 m/s);
  // 12 m/s leaves room for foot-point noise. Shots reach about 35-40 m/s.
  double max_player_speed_mps = 12.0;
  double max_ball_speed_mps = 40.0;
  // A ball detection farther than this from the predicted ball position
  // (px, when uncalibrated) starts a new ball track instead of a jump.
  double max_ball_jump_px = 120.0;
  // The ball track ends when no ball is seen for this long (ms).
  double ball_max_lost_ms = 500.0;
  // Ball tracker (track/ball_tracker.h): kalman (default: multiple
  // hypotheses, gap filling, possession) or greedy (the earlier nearest-
  // neighbour tracker; it uses the three fields above). ball_window: the
  // kalman tracker's detection window (one small full-resolution pass
  // around the predicted ball when no frame detection fits it), post-match
  // only (real time keeps its latency budget) and not with --detections.
  BallTrackerKind ball_tracker = BallTrackerKind::kKalman;
  bool ball_window = true;
  // Post-match: gaps of at most this long are filled by interpolation
  // (players, ball); fragments ending and starting within link_max_gap_ms
  // with a plausible distance are linked into one identity.
  double max_gap_fill_ms = 1000.0;
  double link_max_gap_ms = 2000.0;
  // Post-match: centred moving-average window for pitch positions (ms);
  // real-time: exponential smoothing of speed with this time constant.
  double smoothing_window_ms = 320.0;
  // Sprint: speed above sprint_speed_mps for at least sprint_min_duration_s
  // (7 m/s = 25.2 km/h, the DFL/Bundesliga sprint threshold; >= 1 s as in
  // Di Salvo et al. 2010).
  double sprint_speed_mps = 7.0;
  double sprint_min_duration_s = 1.0;
  // Annotated frames: foot-point trail length (ms).
  double trail_ms = 1000.0;
  // Post-match pose pass (pipeline/pose_stage.h): pose.csv, biomechanics.csv,
  // skeletons on annotated.mp4, a "pose" object in summary.json. Off by
  // default: the shared model costs ~20 ms per person on 2 cores, i.e. 0.2-
  // 0.4 s per frame of a wide shot with 10-20 people, more than detection
  // and tracking together, and most broadcast players are below the ~100 px
  // a pose needs (the chapter; such poses are marked unreliable). Real-time
  // mode refuses it (the chapter: real-time pipelines skip pose).
  bool pose = false;
  PoseStageOptions pose_stage;

  // Fills model and input size from the mode where not set.
  void ApplyModeDefaults();
  Status Validate() const;
};

// Applies a config JSON object (keys as in doc/formats.md "analyze config")
// over `options`. Unknown keys and wrong types are errors naming the key and
// `source`.
Status ApplyAnalyzeConfig(const Json& config, std::string_view source, AnalyzeOptions* options);
Status LoadAnalyzeConfig(const std::string& path, AnalyzeOptions* options);

}  // namespace touchline
