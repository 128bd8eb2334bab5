// Keeping a pitch calibration valid while a broadcast camera pans, tilts and
// zooms: the frame-to-frame image motion of a camera turning about its centre
// is a homography for every scene point, so it is estimated from sparse
// optical flow (Shi-Tomasi corners, pyramidal Lucas-Kanade; Shi & Tomasi
// 1994, Bouguet 2000) on the background with the players masked out, fitted
// with RANSAC (Fischler & Bolles 1981), and composed with the previous
// frame's image_from_pitch. Drift is removed by re-anchoring on the pitch
// lines: white line pixels on the grass are detected, and the projected
// model markings are pulled onto them by minimising the truncated chamfer
// distance (the distance transform of the line pixels sampled at the
// projected marking points; Barrow et al. 1977, Borgefors 1986) over the 8
// homography parameters with Levenberg-Marquardt. The
// per-frame quality figure is the alignment score: the share of projected
// marking samples that land within a few pixels of a detected line pixel.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "touchline/geometry/homography.h"
#include "touchline/geometry/pitch_model.h"
#include "touchline/math/box.h"
#include "touchline/math/state_io.h"
#include "touchline/util/status.h"

namespace touchline {

struct PitchLineOptions {
  // A line pixel is brighter than its neighbourhood (white top-hat over a
  // square of this side, px at the working scale) by at least min_contrast
  // grey levels, and not strongly coloured (HSV saturation at most
  // max_saturation): pitch paint is white, grass is green.
  int tophat_size_px = 15;
  int min_contrast = 18;
  int max_saturation = 90;
  // Or, on strongly coloured grass (sunlight, saturated broadcasts, where
  // the paint picks up the grass colour), at least this much less saturated
  // than the mean of its grass_window_px neighbourhood. 0 disables.
  int min_saturation_drop = 25;
  // Line pixels count only inside the pitch region: the largest grass
  // region after a closing with a disc of this radius (px), holes filled,
  // so the stands, advertising boards and the sky do not.
  int grass_dilation_px = 9;
  // And only where the neighbourhood is mostly grass: at least this share of
  // the pixels in a square of side grass_window_px around a line pixel are
  // grass-coloured. A line is thin and lies on grass; the crowd, boards and
  // benches that the filled pitch region can still enclose (along the image
  // border) are not. 0 disables the check.
  double min_grass_share = 0.35;
  int grass_window_px = 21;
  // Connected groups of line pixels smaller than this are dropped: markings
  // are long, while bright specks (socks, the ball, grass glare, compression
  // noise) are small.
  int min_component_px = 25;

  Status Validate() const;
};

struct PitchTrackerOptions {
  PitchLineOptions lines;
  // Frames are processed at most this wide (px); the homographies are
  // always in full-frame pixels.
  int working_width_px = 960;
  // Optical flow features: count, quality level, minimum spacing (px).
  int max_features = 500;
  double feature_quality = 0.005;
  int feature_spacing_px = 10;
  // The RANSAC inliers of one frame pair, where they landed, are the next
  // pair's features (as a KLT tracker keeps its features); corners are
  // found afresh only when fewer than this fraction of max_features remain
  // off the players (1: every frame). Finding 500 spaced corners was most
  // of the tracker's cost on an 848 px frame (11 of 13 ms).
  double refill_fraction = 0.5;
  // Player boxes are grown by this much before masking them out (px).
  int box_margin_px = 6;
  // RANSAC reprojection threshold for the frame-to-frame homography (px at
  // the working scale), and the fewest inliers for a usable motion.
  double ransac_threshold_px = 1.5;
  int min_inliers = 25;
  // Line re-anchoring: the gates (px) of the coarse-to-fine rounds. A sample
  // farther than the gate from every line pixel adds a constant to the cost
  // (truncated chamfer), so clutter far from the model cannot pull it.
  bool refine_with_lines = true;
  std::vector<double> refine_gates_px = {8.0, 5.0, 3.0};
  // Fewest gated samples for a refit (lines of at least two directions must
  // be seen; 40 samples at 1 m spacing is about a penalty box).
  int min_refine_samples = 40;
  // A refinement is kept only when it does not lower the alignment score.
  // Spacing of the marking samples (pitch m) for refinement and scoring.
  double sample_spacing_m = 1.0;
  // Distance (px, full frame) within which a projected sample counts as on a
  // line for the alignment score. Lines are 12 cm wide: 2-6 px on a 1080p
  // wide shot.
  double alignment_band_px = 3.0;
  // A frame's calibration is reported valid when its alignment score is at
  // least this (and the motion was tracked).
  double min_valid_alignment = 0.25;

  Status Validate() const;
};

// Binary mask (CV_8U, 255 = line pixel) of white pitch-line pixels of `bgr`,
// with `exclude` boxes (players) cleared.
cv::Mat DetectPitchLinePixels(const cv::Mat& bgr, const std::vector<Box>& exclude,
                              const PitchLineOptions& options = {});

// Alignment of a homography with detected line pixels: the share (0..1) of
// marking samples projected inside the image (outside `exclude` boxes) that
// land within band_px of a line pixel; nullopt when fewer than 10 samples
// project into the image. `line_distance_px` is the distance transform
// (CV_32F) of the non-line pixels, e.g. from LineDistanceMap.
std::optional<double> AlignmentScore(const cv::Mat& line_distance_px, const PitchModel& pitch,
                                     const Homography& homography, const std::vector<Box>& exclude,
                                     double band_px, double sample_spacing_m = 1.0);

// Distance (px, CV_32F) from every pixel to the nearest line pixel.
cv::Mat LineDistanceMap(const cv::Mat& line_mask);

// Pulls the projected pitch markings onto the line pixels (truncated
// chamfer distance minimised by Levenberg-Marquardt, see the header
// comment); returns the refined homography, or nullopt when too few samples
// fall within the gates or nothing improved.
std::optional<Homography> RefineHomographyToLines(const cv::Mat& line_distance_px,
                                                  const PitchModel& pitch,
                                                  const Homography& initial,
                                                  const std::vector<Box>& exclude,
                                                  const PitchTrackerOptions& options = {});

struct PitchTrackState {
  std::optional<Homography> homography;  // Full-frame image_from_pitch for this frame.
  bool tracked = false;  // Frame-to-frame motion was estimated (or this is the anchor frame).
  bool refined = false;  // Line re-anchoring changed the homography.
  int flow_inliers = 0;  // RANSAC inliers of the frame-to-frame fit.
  std::optional<double> alignment;  // Quality figure, 0..1 (see AlignmentScore).
  bool valid = false;               // homography && tracked && alignment >= min_valid_alignment.
  // The camera's image motion from the previous frame to this one (full-
  // frame pixels, the RANSAC fit of the flow) when it was tracked by flow;
  // the track stage reuses it instead of estimating the motion again.
  std::optional<cv::Matx33d> image_from_previous;
};

// State: the previous frame and its homography.
class PitchTracker {
 public:
  PitchTracker(PitchModel pitch, PitchTrackerOptions options = {});

  // Sets the calibration of `bgr` (the anchor): the next Track() calls
  // propagate from it. Returns the anchor frame's state (alignment included).
  // `use_lines` false: no line detection on the anchor frame (no alignment
  // score, so not valid), for following the camera by flow alone.
  Result<PitchTrackState> Anchor(const cv::Mat& bgr, const Homography& homography,
                                 const std::vector<Box>& players = {}, bool use_lines = true);
  // Propagates the calibration to the next frame. Without an anchor (never
  // set, or after Reset) it returns a state without homography. Errors for
  // an empty frame or a frame whose size differs from the anchor's.
  // `use_lines` false: follow the camera by optical flow only, without
  // detecting the pitch lines (no re-anchoring, and the alignment score is
  // the last one measured): the cheap step between line re-anchorings.
  Result<PitchTrackState> Track(const cv::Mat& bgr, const std::vector<Box>& players = {},
                                bool use_lines = true);
  // Forgets the calibration (after a camera cut).
  void Reset();
  // The whole state (previous frame, homographies) for a checkpoint
  // (math/state_io.h); LoadState into a tracker made with the same pitch
  // and options continues exactly as the saved one would have.
  void SaveState(StateWriter& out) const;
  Status LoadState(StateReader& in);
  bool HasCalibration() const { return current_.has_value(); }
  // The last homography, also after Reset (a starting guess for re-anchoring).
  const std::optional<Homography>& LastHomography() const { return last_; }
  const PitchModel& pitch() const { return pitch_; }

 private:
  PitchTrackState Finish(const cv::Mat& bgr, const Homography& h, const std::vector<Box>& players,
                         bool tracked, int inliers, bool use_lines = true);

  PitchModel pitch_;
  PitchTrackerOptions options_;
  cv::Mat previous_gray_;  // Working scale.
  std::vector<cv::Point2f> features_;  // In previous_gray_, to follow next (working px).
  double scale_ = 1.0;     // Working / full.
  cv::Size frame_size_;
  std::optional<Homography> current_;
  std::optional<Homography> last_;
  std::optional<double> last_alignment_;  // Of the last frame whose lines were measured.
};

}  // namespace touchline
