// Calibration (pitch homography) evaluation on real datasets, behind
// `touchline eval calibration`. Three folder layouts are recognised:
//  - pitch-keypoints: <dir>/<split>/labels/*.txt, YOLOv8-pose labels of the 32
//    pitch keypoints (images stretched to 640x640 from an original size,
//    1920x1080 by default). Leave-one-out per image: fit on the other visible
//    points, predict the held-out one; in-sample outliers are flagged.
//  - worldcup2014: <dir>/UoT_soccer/<split>_homographies.csv, ground-truth
//    template->image homographies (Homayounfar et al. 2017 / Chen & Little
//    2019, template in yards 115 x 74, images 1280x720). Correspondences are
//    generated from the ground truth at the visible pitch keypoints with
//    seeded Gaussian pixel noise, re-estimated and compared with the truth
//    over the visible pitch (metres, pixels) and by IoU (whole pitch and
//    visible part, as in Jiang et al. WACV 2020 / Chen & Little 2019).
//  - cvat-points: <dir>/*_keypoints.xml, CVAT 1.1 <points> whose label is the
//    pitch position "(x,y)" in metres (SoccerTrack wide cameras). Reports
//    in-sample and leave-one-out error with and without k1/k2 distortion.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "touchline/calib/calibration.h"
#include "touchline/calib/homography_estimation.h"
#include "touchline/geometry/homography.h"
#include "touchline/io/calibration_labels.h"
#include "touchline/util/json.h"
#include "touchline/util/status.h"

namespace touchline {

enum class CalibrationDatasetLayout { kPitchKeypoints, kWorldCup2014, kCvatPoints };
std::string_view ToString(CalibrationDatasetLayout layout);
Result<CalibrationDatasetLayout> CalibrationDatasetLayoutFromString(std::string_view text);

struct CalibrationEvalOptions {
  // Split folder (pitch-keypoints) or homography file prefix (worldcup2014:
  // "test" or "train_val"; "train" and "valid" select "train_val").
  std::string split = "valid";
  // Estimator used for every fit.
  HomographyOptions homography;
  // pitch-keypoints: size the labels were stretched from.
  cv::Size original_size_px{1920, 1080};
  // pitch-keypoints: images need this many visible points (the held-out one
  // plus an over-determined fit on the rest).
  int min_points = 6;
  // pitch-keypoints: flag images whose in-sample mean residual exceeds
  // max(flag_min_px, median + flag_mad_factor * 1.4826 * MAD) over images.
  double flag_mad_factor = 5.0;
  double flag_min_px = 10.0;
  // worldcup2014: Gaussian pixel noise (sigma per axis) on generated points.
  double noise_px = 1.0;
  // worldcup2014: seed of the noise (per image: seed + image index).
  int seed = 0;
  // worldcup2014: image size of the ground truth.
  cv::Size wc14_image_size_px{1280, 720};
  // worldcup2014: grid spacing for the error over the visible pitch (m).
  double grid_spacing_m = 1.0;
  // Evaluate at most this many images (0 = all), taken evenly across the set.
  int max_images = 0;

  Status Validate() const;
};

// Median, 90th percentile (linear interpolation between order statistics,
// as numpy.percentile's default) and mean; NaN when empty.
struct Distribution {
  int count = 0;
  double median = 0;
  double p90 = 0;
  double mean = 0;
};
Distribution Summarise(std::vector<double> values);
double Percentile(std::vector<double> values, double q);

struct CalibrationEvalReport {
  CalibrationDatasetLayout layout = CalibrationDatasetLayout::kPitchKeypoints;
  std::string dataset;
  std::string split;
  int images_total = 0;    // Labelled images / ground-truth entries found.
  int images = 0;          // Evaluated.
  int images_skipped = 0;  // Too few visible points.
  int fits_failed = 0;     // Estimation returned an error (degenerate subset, ...).
  int points = 0;  // Held-out predictions (pitch-keypoints) / correspondences used (worldcup2014).
  Distribution reprojection_px;
  Distribution pitch_error_m;
  std::optional<Distribution> iou_whole;
  std::optional<Distribution> iou_part;
  std::vector<std::string> flagged;
  // Layout-specific figures (in-sample residuals, per-camera distortion
  // results, ...), written as is.
  OrderedJson extra;
};

// Detects the layout of `dataset_dir` (see above).
Result<CalibrationDatasetLayout> DetectCalibrationLayout(const std::filesystem::path& dataset_dir);

Result<CalibrationEvalReport> EvaluateCalibration(const std::filesystem::path& dataset_dir,
                                                  const CalibrationEvalOptions& options);

// The report as the JSON of doc/cli.md ("images", "points",
// "reprojection_px", "pitch_error_m", "iou_whole", "flagged", ...).
OrderedJson CalibrationEvalReportToJson(const CalibrationEvalReport& report);

// --- Pieces, exposed for tests (the dataset readers are in io/calibration_labels.h)

// IoU_whole (Jiang et al., WACV 2020): the pitch rectangle T against G(T),
// G = gt^-1 o est, i.e. the whole pitch projected into the image by the
// estimate and brought back through the ground truth. Rasterised on cells of
// `cell_m`; `clip_to_pitch` = true reproduces the published implementation,
// whose canvas is the template itself (so G(T) is clipped to T and the score
// is |G(T) n T| / |T|); false (the default) uses a canvas three times the
// pitch in each direction so that spill-over beyond the lines counts too.
struct IouWholeOptions {
  double cell_m = 0.5;
  bool clip_to_pitch = false;
};
double IouWhole(const Homography& gt, const Homography& est, double length_m, double width_m,
                const IouWholeOptions& options = {});
// The same IoU computed exactly on polygons (used to check the raster);
// nullopt when G(T) is not a convex quadrilateral in front of both cameras.
std::optional<double> IouWholeExact(const Homography& gt, const Homography& est, double length_m,
                                    double width_m);
// IoU of the pitch areas the image shows under gt and under est (SCCvSD's
// iou_on_template: the image warped onto the template by each homography).
std::optional<double> IouPart(const Homography& gt, const Homography& est, cv::Size image_size_px,
                              double length_m, double width_m);

}  // namespace touchline
