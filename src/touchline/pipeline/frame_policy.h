// The per-frame policy of the online pass, in one place:
//
//  - When to detect. The detector runs at detection_hz detector runs per
//    video second (0: every frame), on the first frame and on the first
//    frame of every shot; a run is due when the frame time reaches the next
//    due time, which advances by 1/detection_hz, so 10 Hz on 25 fps video
//    detects frames 0, 3, 5, 8, 10, ... (10 per second on average). Between
//    detections the boxes are carried by optical flow (carry_stage.h) and
//    the tracker's Kalman filter is corrected with them.
//  - When to re-anchor the calibration on the pitch lines. While calibrated,
//    the homography follows the camera by optical flow every frame and is
//    pulled onto the painted lines every line_refine_interval_frames frames
//    (1: every frame), and on every frame after one whose calibration was
//    not valid.
//  - When to re-calibrate. The first frame is anchored on the given
//    calibration (--calibration). A calibration misaligned for more than
//    max_misaligned_frames frames in a row is dropped. While uncalibrated,
//    calibration from the pitch lines alone is tried right after a cut and
//    otherwise at most every auto_calibration_interval_frames frames (N);
//    while tries keep failing in a shot the gap doubles, N after the first,
//    2N after the second, up to auto_calibration_max_interval_frames (M,
//    a second at 25 fps): a view the calibration cannot read (a close-up, a
//    fixed fish-eye camera) costs a model try a second, not one every N
//    frames, and a view that becomes readable within a shot waits at most M
//    frames. After a cut the lines are tried before the last homography
//    (which belongs to another view), after a loss within a shot the last
//    homography first; a cut or a success restarts the gaps at N.
//    A try is the landmark model, backed by the line search after N, 3N,
//    7N, 15N, ... failed tries in the shot (N = line_search_every_tries;
//    the gap doubles each time; 0: never): the fallback for a view the
//    model keeps failing on. It costs a few tenths of a second of both
//    cores a try; on a shot's first try it added no correct calibration on
//    the 452 pitch-keypoints train and valid images (bench/RESULTS.md,
//    seventh session), and views it cannot calibrate either, such as
//    close-ups or a fixed fish-eye camera, would otherwise cost that every
//    N tries for as long as they last.
//  - What a cut resets (each stage's OnCut): the player tracker and its
//    per-track speed state, the camera-motion and flow state, the pitch
//    calibration, the ball track, the annotated video's trails; the next
//    frame is detected. Kept: the team colours and team votes (track ids are
//    never reused), the counters.
//
// Two halves with separate state, so they may run in different threads:
// PlanDetection runs where frames are decoded (before detection, in decode
// order), PlanCalibration/ObserveCalibration where the calibrate stage runs.
#pragma once

#include "touchline/math/state_io.h"
#include "touchline/pipeline/stage.h"
#include "touchline/util/status.h"

namespace touchline {

struct FramePolicyOptions {
  // Detector runs per video second; 0 = every frame.
  double detection_hz = 10.0;
  // Line re-anchoring of a tracked calibration every this many frames.
  int line_refine_interval_frames = 1;
  // Calibration from the lines while uncalibrated, at most every this many
  // frames (each try costs about a second on a CPU); false: never.
  bool auto_calibration = true;
  int auto_calibration_interval_frames = 12;
  // The gap between failed tries in a shot doubles up to this many frames
  // (at least auto_calibration_interval_frames; equal to it: no doubling).
  int auto_calibration_max_interval_frames = 25;
  // While a shot stays uncalibrated, the line search backs up the landmark
  // model after N, 3N, 7N, ... failed tries (N = this; the gap doubles);
  // the other tries use the model alone.
  int line_search_every_tries = 10;  // 0: never.
  // A second at 25 fps of bad alignment: stop trusting the calibration.
  int max_misaligned_frames = 25;
  // Anchor the first frame on a given calibration.
  bool has_given_calibration = false;

  Status Validate() const;
};

class FramePolicy {
 public:
  explicit FramePolicy(FramePolicyOptions options);
  const FramePolicyOptions& options() const { return options_; }

  // Sets work->plan.detect (work->frame and work->cut must be set). Call
  // once per frame in decode order.
  void PlanDetection(FrameWork* work);
  // Sets the calibration fields of work->plan. Call once per frame, in
  // order, before the calibrate stage; ObserveCalibration after it.
  void PlanCalibration(FrameWork* work);
  void ObserveCalibration(const FrameWork& work);

  long long detections_planned() const { return detections_planned_; }
  // Frames to wait, uncalibrated, after a try before the next one: N, 2N,
  // 4N, ... after 1, 2, 3, ... failed tries in the shot, at most M.
  int CalibrationTryGap() const;

  // The calibration half's state for a checkpoint (math/state_io.h). The
  // detection half is not saved: it runs ahead in the decode thread, and a
  // resumed run rebuilds it by planning the frames before the checkpoint
  // again (SkipOnlinePass, online_pass.h).
  void SaveCalibrationState(StateWriter& out) const;
  Status LoadCalibrationState(StateReader& in);

 private:
  FramePolicyOptions options_;
  // Detection.
  bool first_frame_ = true;
  double next_detection_ms_ = 0;
  long long detections_planned_ = 0;
  // Calibration.
  long long frames_ = 0;
  int frames_since_refine_ = 0;
  bool last_valid_ = false;
  int misaligned_frames_ = 0;
  int frames_since_lines_ = -1;  // -1: never tried.
  int failed_tries_ = 0;         // Calibration tries failed since the shot began or a success.
};

}  // namespace touchline
