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
  std::vector<PositionEvalFrame> per_frame;
  double ms_calibrate = 0, ms_detect = 0;  // Per frame.
  OrderedJson ToJson(bool with_frames) const;
};

Result<PositionEvalReport> EvaluatePositions(const std::filesystem::path& dataset_dir,
                                             const PositionEvalOptions& options);

}  // namespace touchline
