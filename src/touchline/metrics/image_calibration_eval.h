// Scoring calibration from the image alone (calib/image_calibration.h) on a
// pitch-keypoints split, behind `touchline eval calibration --from-image`:
// every labelled image is calibrated from its pixels (no labels), by each
// method asked for, on the same images in one run; the labelled keypoints
// are the reference. Per image: the mean reprojection error of the labelled
// keypoints through the estimated homography (px of the original
// 1920x1080 frame) and the mean pitch distance of their back-projection (m).
// An image is "correct" when accepted with a mean error <= correct_px.
// Label audit: an image whose labelled keypoints are not themselves within
// correct_px of one homography (label_fit_px, the labels' own least-squares
// fit, > correct_px: a keypoint labelled where it is not) cannot be scored
// at correct_px by any estimate. Each method's `scorable` figures leave such
// images out; the top-level figures keep every image, and the images are
// listed (label_audit.unscorable_images).
// Method "both" is derived from the same runs of "model" and "lines"
// (the model's result when accepted, else the line search's), so it costs
// nothing extra and its time is the model's plus, on fallback, the lines'.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "touchline/calib/image_calibration.h"
#include "touchline/metrics/calibration_eval.h"
#include "touchline/util/json.h"
#include "touchline/util/status.h"

namespace touchline {

struct ImageCalibrationEvalOptions {
  std::string split = "valid";
  // Methods to score, in report order; the first is the report's top level.
  std::vector<ImageCalibrationMethod> methods = {ImageCalibrationMethod::kBoth};
  cv::Size original_size_px{1920, 1080};
  // Images are resized to this (true proportions) before calibration.
  cv::Size working_size_px{960, 540};
  int min_points = 4;
  double correct_px = 20.0;
  int max_images = 0;                   // 0 = all, else spread evenly.
  ImageCalibrationOptions calibration;  // method is set per scored method.

  Status Validate() const;
};

struct ImageCalibrationResult {
  bool accepted = false;
  ImageCalibrationMethod source = ImageCalibrationMethod::kModel;
  std::string error;
  double mean_px = 0, mean_m = 0;
  double ms = 0;
  double quality = 0, precision = 0, precision_wide = 0, rms_px = 0;
  int landmarks = 0, inliers = 0, supported_markings = 0;
};

struct ImageCalibrationEvalImage {
  std::string image;
  int points = 0;
  double label_fit_px = 0;
  // The model's attempt also when refused (for choosing thresholds).
  bool model_tried = false;
  ImageCalibrationResult model_attempt;
  std::vector<ImageCalibrationResult> results;  // Per options.methods.
};

struct ImageCalibrationMethodReport {
  ImageCalibrationMethod method = ImageCalibrationMethod::kBoth;
  int images = 0, accepted = 0, correct = 0;
  int from_model = 0, from_lines = 0;
  Distribution reprojection_px, pitch_error_m;  // Over accepted images.
  double ms_per_image = 0;
  // The same over the images whose labels pass the audit (above); its own
  // `scorable` is unused.
  std::vector<ImageCalibrationMethodReport> scorable;
};

struct ImageCalibrationEvalReport {
  std::string dataset, split;
  double correct_px = 0;
  std::vector<ImageCalibrationMethodReport> methods;
  std::vector<ImageCalibrationEvalImage> per_image;
  std::vector<std::string> unscorable_images;  // label_fit_px > correct_px.
  OrderedJson ToJson(bool with_images) const;
};

Result<ImageCalibrationEvalReport> EvaluateImageCalibration(
    const std::filesystem::path& dataset_dir, const ImageCalibrationEvalOptions& options);

}  // namespace touchline
