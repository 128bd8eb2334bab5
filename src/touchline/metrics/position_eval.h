// End-to-end position error on real labels, behind `touchline eval
// positions`: broadcast frames labelled with both player boxes and pitch
// keypoints (the players-on-pitch set, ../shared/data/players-on-pitch:
// players_on_pitch.json) give every labelled person a position in metres.
// Each frame is calibrated from its pixels alone (calib/image_calibration.h),
// people are detected (detect/), their foot points (box bottom centres) are
// projected onto the pitch and matched one-to-one to the labelled people
// (goalkeepers, players, referees; the ball apart) within a gate, by the
// optimal assignment (math/linear_assignment.h) on pitch distance.
// Figures:
//   recall = matched / labelled people (over all frames, calibrated or not);
//   error_m over matched people;
//   calibration_error_m: the labelled foot points through the estimated
//     homography against their labelled positions, so detection is left out;
//   wrong_calibrations: calibrated frames whose labelled people land a
//     median of more than wrong_median_m from their positions.
// Frames whose keypoints or boxes come from a train split of their source
// are reported apart from the others (held_out), since the landmark model
// trained on pitch-keypoints train.
// Label audit: the truth is two human label sets joined by frame name, and
// on a few frames the keypoint labels do not describe the image (keypoints
// misplaced, or labelled on another moment of the shot). Each frame's
// labelled homography (image_from_pitch) is checked against the image
// alone, without the estimate: label_line_precision is the share of the
// pitch markings it projects into the image that land within
// label_band_px of a detected painted-line pixel (calib/pitch_tracker.h
// AlignmentScore). Frames below min_label_line_precision fail the audit;
// the `audited` figures leave them out (the `all` ones keep them), and
// every frame reports its value, so the audit can be checked by eye.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "touchline/calib/image_calibration.h"
#include "touchline/detect/detector.h"
#include "touchline/metrics/calibration_eval.h"
#include "touchline/util/json.h"
#include "touchline/util/status.h"

namespace touchline {

struct PositionEvalOptions {
  double gate_m = 2.0;
  double wrong_median_m = 2.0;
  // Label audit (above). The band is wide (labels are placed by hand on
  // 640 px images, and the homography fit spreads their error): 8 px at
  // 1920x1080. The threshold sits in the gap of the players-on-pitch
  // distribution (bench/RESULTS.md): every frame whose labels lie on the
  // painted lines scores well above it.
  double label_band_px = 8.0;
  double min_label_line_precision = 0.4;
  ImageCalibrationOptions calibration;
  DetectorOptions detector;  // model_path empty = DefaultDetectorModel() (with its card) at
                             // 960x544, as analyze.
  int max_frames = 0;        // 0 = all.

  Status Validate() const;
};

struct PositionEvalFrame {
  std::string frame;
  bool held_out = false;  // Neither half from a train split.
  bool calibrated = false;
  bool wrong = false;
  std::string error;
  int gt_players = 0, detections = 0, positioned = 0;
  double calibration_median_m = 0;
  double label_fit_px = 0;              // homography_rms_px of the labels' own fit.
  double label_line_precision = 0;      // See the label audit above.
  bool label_audit_failed = false;
  int line_pixels = 0;                  // Painted-line pixels detected (players excluded).
  double ms_calibrate = 0, ms_detect = 0;
};

struct PositionEvalSummary {
  int frames = 0, calibrated = 0, wrong_calibrations = 0, gt_players = 0, positioned = 0;
  Distribution error_m, calibration_error_m;
  OrderedJson ToJson() const;
};

struct PositionEvalReport {
  std::string dataset;
  double gate_m = 0;
  ImageCalibrationMethod method = ImageCalibrationMethod::kBoth;
  PositionEvalSummary all, held_out;
  // The frames that pass the label audit, and their held-out part.
  PositionEvalSummary audited, audited_held_out;
  std::vector<std::string> label_audit_failed;  // Frame names.
  double label_band_px = 0, min_label_line_precision = 0;
  std::vector<PositionEvalFrame> per_frame;
  double ms_calibrate = 0, ms_detect = 0;  // Per frame.
  OrderedJson ToJson(bool with_frames) const;
};

Result<PositionEvalReport> EvaluatePositions(const std::filesystem::path& dataset_dir,
                                             const PositionEvalOptions& options);

}  // namespace touchline
