// The online pass of `touchline analyze` as a sequence of stages with one
// small interface. A frame travels through them as one FrameWork record:
//
//   decode -> cut -> [policy: plan the frame] -> detect -> carry -> calibrate
//          -> track -> team -> ball -> write (-> render in real time)
//
// Each stage lives in its own file (pipeline/*_stage.h) with its options
// (a `Validate()` naming the bad field) and its state, and is tested on its
// own. What is decided per frame (when to detect, when to re-anchor the
// calibration on the lines, when to re-calibrate from the lines, what a
// camera cut resets) is decided in one place, pipeline/frame_policy.h, and
// written into FrameWork::plan before the stages run. The runner
// (pipeline/online_pass.h) wires them, runs decode and detection in threads
// of their own with bounded queues between them, and times every stage.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string_view>
#include <vector>

#include "touchline/calib/pitch_tracker.h"
#include "touchline/detect/detection.h"
#include "touchline/geometry/homography.h"
#include "touchline/team/torso_color.h"
#include "touchline/track/tracking_table.h"
#include "touchline/util/status.h"
#include "touchline/video/frame.h"

namespace touchline {

// What the policy decided for one frame (frame_policy.h).
struct FramePlan {
  // Run the detector on this frame; otherwise the boxes are carried from
  // the previous frame by optical flow (carry_stage.h).
  bool detect = true;
  // Anchor the calibration on the given calibration (--calibration): the
  // first frame.
  bool anchor_given = false;
  // While calibrated: pull the homography onto the pitch lines this frame;
  // otherwise it follows the camera by optical flow alone.
  bool refine_lines = true;
  // Drop a calibration that has been misaligned for too long before this
  // frame is processed.
  bool drop_calibration = false;
  // While uncalibrated: calibration from the pitch lines alone is due this
  // frame (it costs about a second, so it is rate-limited).
  bool try_lines = false;
  // With try_lines: the line search may follow when the landmark model's
  // calibration is refused; false: the model alone (a forward pass of tens
  // of ms, where the line search costs up to a second).
  bool line_search = true;
  // While uncalibrated: try the lines before the last homography (after a
  // cut the last homography belongs to another view).
  bool lines_first = false;
};

// How the calibrate stage got this frame's calibration (for the policy).
enum class CalibrationStep {
  kNone,        // No calibration and nothing tried.
  kGiven,       // Anchored on the given calibration.
  kTracked,     // Followed from the previous frame.
  kFromLast,    // Re-anchored on the last homography after a loss.
  kFromLines,   // Calibration from the lines was tried (accepted or not).
  kLastFailed,  // Uncalibrated, the last homography did not re-anchor, lines not due.
};

// One frame and everything the stages found in it.
struct FrameWork {
  Frame frame;
  // Monotonic seconds when the frame was available to the pipeline (for
  // the real-time latency).
  double arrival_s = 0;
  bool cut = false;  // A camera cut starts a new shot here (cut_stage.h).
  FramePlan plan;
  // Detections: people (person, player, goalkeeper, referee) and balls.
  // `detected` says whether they come from the detector (or the detections
  // file) this frame; false when carried by flow.
  bool detected = false;
  std::vector<Detection> people;
  std::vector<Detection> balls;
  // The frame in grey (full size), made once by the first stage that needs it.
  cv::Mat gray;
  // Calibration (calibrate_stage.h): the tracker's state and, when valid,
  // the homography and the part of the pitch the image shows.
  PitchTrackState calibration;
  CalibrationStep calibration_step = CalibrationStep::kNone;
  std::optional<Homography> homography;
  std::optional<ValidityRegion> region;
  // Image motion since the previous frame, when estimated: by the calibrate
  // stage (the pitch tracker's flow) while calibrated, else by the track stage.
  std::optional<cv::Matx23d> camera_motion;
  // Rows of this frame (track, team and ball stages), and for each player
  // row the index into `people` of its detection.
  std::vector<TrackingRow> rows;
  std::vector<int> row_person;
  // Tracks the tracker removed in this frame (their per-track state goes).
  std::vector<track_id_t> removed_tracks;

  std::vector<Box> PeopleBoxes() const;
  const cv::Mat& Gray();
};

// A textured BGR frame (seeded blurred noise, `shift_px` to the right) for
// the stages' warm-ups: real time runs each stage's OpenCV paths once on
// frames of the video's size before the live feed starts, so that the
// first frames do not pay OpenCV's first-call costs (buffers, thread pool,
// network set-up) as a stall.
cv::Mat WarmUpFrame(cv::Size size, int shift_px = 0);
// The same frame in grey.
cv::Mat WarmUpGray(cv::Size size, int shift_px = 0);

class Stage {
 public:
  virtual ~Stage() = default;
  // Short name, the key of summary.json "stage_ms".
  virtual std::string_view Name() const = 0;
  // Processes one frame, in decode order. An error stops the run.
  virtual Status Process(FrameWork& work) = 0;
  // A camera cut at the next frame: forget what belongs to the previous
  // shot (each stage documents what it keeps).
  virtual void OnCut() {}
};

}  // namespace touchline
