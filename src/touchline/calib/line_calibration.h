// Calibration of a broadcast frame from its pitch lines alone, with no
// keypoints given: the white line pixels on the grass (DetectPitchLinePixels)
// are matched to the pitch model by searching the pose of the main camera.
//
// The main camera of a broadcast stands on the near side, roughly level with
// the halfway line, 10-40 m up and 15-70 m behind the near touchline, and
// turns (pan, tilt) and zooms. So instead of guessing line correspondences
// (which the symmetric pitch makes ambiguous) we search that camera's
// parameters: a coarse grid over the look-at point on the pitch, the
// horizontal field of view and a few camera positions, scored by how well
// the projected markings and the detected line pixels explain each other;
// then a pattern search (Hooke & Jeeves 1961) over position, look-at point,
// field of view and roll from the best few grid cells; then the 8-parameter
// homography polish of RefineHomographyToLines (truncated chamfer,
// Levenberg-Marquardt). The symmetric score is what makes this work:
//   precision = share of projected marking samples (inside the image) near a
//               line pixel, so a pose that draws markings on bare grass loses;
//   recall    = share of line pixels near a projected marking, so a pose that
//               explains one line and ignores the rest (a too-close zoom) loses.
// Both are "soft" (1 - d/tau, truncated) during the search so the score
// varies smoothly with the pose, and hard (within band_px) at the end; the
// result is accepted only if both hard figures pass their thresholds.
// Camera positions behind the far touchline are not searched: Touchline's
// pitch frame is defined from the main camera (doc/concepts.md), so a view
// from the far side would come out mirrored.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "touchline/calib/pitch_tracker.h"
#include "touchline/geometry/homography.h"
#include "touchline/geometry/pitch_model.h"
#include "touchline/math/box.h"
#include "touchline/util/status.h"

namespace touchline {

struct LineCalibrationOptions {
  PitchLineOptions lines;
  // Shape filter on the connected groups of line pixels (8-connected): a
  // group stays if its bounding box is at least min_line_length_frac of the
  // frame width long, or min_elongation times longer than wide, or filled
  // to at most max_blob_fill; compact blobs (white shirts, socks, the ball,
  // board lettering) are dropped before the search.
  double min_line_length_frac = 0.06;
  double min_elongation = 4.0;
  double max_blob_fill = 0.2;
  // The search runs on the frame scaled to this width (px); the result is in
  // full-frame pixels. Line detection uses the full frame.
  int working_width_px = 480;
  // Camera positions of the coarse grid: distance behind the near touchline
  // and height above the pitch (m), camera level with the halfway line. The
  // pattern search then moves the camera freely (x too).
  std::vector<double> camera_distance_m = {25.0, 50.0};
  std::vector<double> camera_height_m = {14.0, 28.0};
  // Horizontal field of view of the coarse grid (degrees, log-spaced steps).
  double min_fov_deg = 8.0;
  double max_fov_deg = 80.0;
  int fov_steps = 12;
  // Look-at grid spacing on the pitch (m) and how far beyond the pitch the
  // look-at point may lie (m).
  double target_step_m = 4.0;
  double target_margin_m = 8.0;
  // Grid cells refined by pattern search (the best, at least this far apart
  // in look-at point, so one basin does not take every slot).
  int refine_candidates = 6;
  // Soft-score truncation (px at the working scale) for the grid and for
  // the pattern-search rounds.
  double grid_tau_px = 8.0;
  // The coarse grid is first scored on a thinned set (every
  // grid_prefilter_thin-th marking sample and line pixel); only the grid_prefilter_keep best
  // cells of that pass are scored on the full set. The grid is about four
  // fifths of the search's cost and nearly all of its cells put the
  // markings on bare grass, so the thinned pass ranks them well enough;
  // 0: score every cell on the full set.
  int grid_prefilter_keep = 400;
  int grid_prefilter_thin = 4;
  std::vector<double> search_tau_px = {6.0, 3.0};
  // Then the 8-parameter truncated-chamfer fit (RefineHomographyToLines) at
  // these gates (px at the working scale), widest first.
  std::vector<double> chamfer_gates_px = {20.0, 12.0, 8.0, 5.0, 3.0};
  // Marking samples spacing (pitch m) and the most line pixels used for
  // recall (a seeded random subset).
  double sample_spacing_m = 1.0;
  int max_line_pixels = 600;
  // Fewest line pixels (full frame) to try at all, and fewest marking
  // samples a pose must put inside the image.
  int min_line_pixels = 150;
  int min_samples_in_image = 30;
  // Acceptance, measured at full resolution: precision = alignment score
  // within band_px (as the pitch tracker reports it), recall = share of line
  // pixels within band_px of a projected marking.
  double band_px = 3.0;
  // Recall's band is wider: detected line pixels spread over the painted
  // width and its blur (4-6 px across on a 1080p wide shot), so a pixel at
  // the edge of a line is a few px from the marking's centre line.
  double recall_band_px = 5.0;
  double min_precision = 0.6;
  double min_recall = 0.45;
  // And the lines must pin the homography down: at least this many distinct
  // markings (a touchline, the halfway line, the centre circle, a side of a
  // penalty area, ...) each with at least min_marking_support samples within
  // band_px. Two crossing lines alone (a zoom on the halfway line meeting a
  // touchline) fit many homographies equally well.
  int min_supported_markings = 3;
  int min_marking_support = 6;

  Status Validate() const;
};

struct LineCalibration {
  Homography homography;  // Full-frame image_from_pitch.
  double precision = 0;   // See LineCalibrationOptions.
  double recall = 0;
  double score = 0;       // Harmonic mean of precision and recall.
  double focal_length_px = 0;       // Of the searched camera (full frame).
  cv::Point3d camera_position_m;    // Of the searched camera, before the polish.
  int line_pixels = 0;              // Detected (full frame, players excluded).
  int supported_markings = 0;       // See min_supported_markings.
  int poses_scored = 0;             // Grid cells plus pattern-search steps.
};

// Calibrates `bgr` from its pitch lines; `exclude` boxes (players) are
// removed from the line pixels. Errors: InvalidArgument for an empty or
// non-BGR image or bad options; NotFound when too few line pixels are seen
// or no pose explains them well enough (the message gives the best
// precision/recall found).
Result<LineCalibration> CalibrateFromLines(const cv::Mat& bgr, const PitchModel& pitch,
                                           const std::vector<Box>& exclude = {},
                                           const LineCalibrationOptions& options = {});

// The shape filter of LineCalibrationOptions applied to a line mask.
cv::Mat KeepLineShapedComponents(const cv::Mat& line_mask, const LineCalibrationOptions& options);

// Recall of a homography: the share of the given line pixels (full frame)
// within band_px of a projected marking, computed through the pitch plane
// (each pixel is back-projected, its nearest marking point found on a 5 cm
// pitch raster and projected again). Pixels above the horizon count as
// unexplained. Exposed for evaluation and tests.
double LineRecall(const std::vector<cv::Point2f>& line_pixels, const PitchModel& pitch,
                  const Homography& homography, double band_px);

}  // namespace touchline
