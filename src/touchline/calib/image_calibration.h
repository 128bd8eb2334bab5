// Calibration of one broadcast frame from its pixels alone, by any camera
// (main camera, high side or corner views of one box, reverse angle, behind
// the goal): the learned pitch landmarks (pitch_landmarks.h) give
// keypoint <-> pitch correspondences, MAGSAC++ (cv::USAC_MAGSAC, with the
// degeneracy checks of homography_estimation.h) fits the homography, the
// truncated-chamfer polish of the pitch tracker pulls the projected markings
// onto the detected line pixels, and an acceptance test decides whether the
// result is kept:
//   - at least min_inliers landmarks agree with the homography within the
//     inlier threshold (after the polish),
//   - the projected markings land on line pixels (precision, the pitch
//     tracker's alignment score) on at least min_supported_markings distinct
//     markings, or the landmarks alone are strong (min_strong_inliers).
// The quality figure is the harmonic mean of the alignment precision and the
// share of landmark inliers. When the model finds too few landmarks or its
// result is refused, method kBoth falls back to the line search of
// line_calibration.h (main camera only).
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "touchline/calib/line_calibration.h"
#include "touchline/calib/pitch_landmarks.h"
#include "touchline/geometry/homography.h"
#include "touchline/geometry/pitch_model.h"
#include "touchline/math/box.h"
#include "touchline/util/status.h"

namespace touchline {

enum class ImageCalibrationMethod {
  kLines,  // The line search alone (CalibrateFromLines).
  kModel,  // The landmark model alone.
  kBoth,   // The model, then the line search when the model's result is refused.
};
std::string_view ToString(ImageCalibrationMethod method);
// "lines", "model", "both".
Result<ImageCalibrationMethod> ImageCalibrationMethodFromString(std::string_view text);

struct ImageCalibrationOptions {
  ImageCalibrationMethod method = ImageCalibrationMethod::kBoth;
  PitchLandmarkOptions landmarks;
  // Fewest landmarks to try a fit (4 determine a homography; a fifth lets
  // MAGSAC refuse one wrong point).
  int min_landmarks = 5;
  // MAGSAC++ inlier threshold, px of a 1920-wide frame (scaled with the
  // frame width): the model's points are good to a few px at 1080p, a wrong
  // or mirrored keypoint is off by tens to hundreds.
  double inlier_threshold_px = 15.0;
  int min_inliers = 5;
  // And at least this share of the landmarks found must be inliers.
  double min_inlier_share = 0.6;
  // With at least this many inliers the landmarks alone are accepted when
  // the lines confirm the fit only loosely (precision within 2 x band_px at
  // least min_strong_precision_wide): worn or shadowed paint.
  int min_strong_inliers = 8;
  double min_strong_precision_wide = 0.1;
  // Lines: detected and the polish run on the frame scaled to this width.
  int working_width_px = 960;
  // Chamfer polish gates (px at the working width), widest first.
  std::vector<double> refine_gates_px = {8.0, 5.0, 3.0};
  // Alignment band (px at the working width) and the acceptance thresholds.
  // The acceptance thresholds (min_inlier_share, min_precision,
  // min_supported_markings, min_strong_*; min_inliers kept >= 5 so that a
  // fit has a redundant point) were chosen for the shipped landmark model,
  // run at its input size (pitch_landmarks.h: 512x288), on the
  // pitch-keypoints train split by
  // train/pitch_landmarks/choose_acceptance.py (the largest set accepted
  // with >= 97 % of the accepted images correct; bench/RESULTS.md), not on
  // valid.
  double band_px = 2.0;
  double min_precision = 0.2;
  int min_supported_markings = 1;
  int min_marking_support = 5;
  // The line search (fallback, and the shape filter of the line pixels).
  LineCalibrationOptions lines;

  Status Validate() const;
};

struct ImageCalibration {
  Homography homography;                                           // Full-frame image_from_pitch.
  ImageCalibrationMethod source = ImageCalibrationMethod::kModel;  // kModel or kLines.
  int landmarks = 0;                                               // Detected above min_confidence.
  int landmark_inliers = 0;    // Within the threshold of the final homography.
  double landmark_rms_px = 0;  // Of the inliers, full-frame px.
  bool polished = false;       // The chamfer polish changed the homography.
  double precision = 0;        // Alignment score of the final homography (0..1).
  double precision_wide =
      0;              // The same within 2 x band_px (a loose check, reported for threshold choice).
  double recall = 0;  // Line search only (see LineCalibration).
  int supported_markings = 0;
  int line_pixels = 0;
  double quality = 0;  // 0..1, see the header comment.
  std::string
      model_refusal;  // Why the model's result was not used (kBoth falling back), else empty.
  std::vector<PitchLandmark> detected;  // The landmarks, full-frame px.
};

// Holds the loaded model; not thread-safe (one per thread).
class ImageCalibrator {
 public:
  // Loads the landmark model unless method is kLines.
  static Result<std::unique_ptr<ImageCalibrator>> Create(
      const ImageCalibrationOptions& options = {});

  // Errors: InvalidArgument for an empty or non-BGR image; NotFound when no
  // calibration is accepted (the message says why, for each method tried).
  // `model_attempt`, when given, receives the model's result also when it
  // is refused (figures for evaluation and threshold choice).
  Result<ImageCalibration> Calibrate(const cv::Mat& bgr, const PitchModel& pitch,
                                     const std::vector<Box>& exclude = {},
                                     ImageCalibration* model_attempt = nullptr);

  const ImageCalibrationOptions& options() const { return options_; }

 private:
  friend Result<ImageCalibration> CalibrateFromImage(const cv::Mat&, const PitchModel&,
                                                     const std::vector<Box>&,
                                                     const ImageCalibrationOptions&);
  explicit ImageCalibrator(ImageCalibrationOptions options) : options_(std::move(options)) {}
  Result<ImageCalibration> FromModel(const cv::Mat& bgr, const PitchModel& pitch,
                                     const std::vector<Box>& exclude, ImageCalibration* attempt);

  ImageCalibrationOptions options_;
  std::unique_ptr<PitchLandmarkModel> model_;
};

// The same as a function, like CalibrateFromLines: the model is loaded once
// per process and options (model path, method) and shared under a lock.
Result<ImageCalibration> CalibrateFromImage(const cv::Mat& bgr, const PitchModel& pitch,
                                            const std::vector<Box>& exclude = {},
                                            const ImageCalibrationOptions& options = {});

}  // namespace touchline
